"""Parameter sweeps over a base scene and the "will the trick work?" map.

:mod:`spec` (the sweep file), :mod:`run` (points and the grid), :mod:`executors`
(local processes or Dask), :mod:`table` (the resumable CSV), :mod:`plot`,
:mod:`map` and :mod:`map_plot`.
"""

from .run import SweepRun, run_point, run_sweep
from .spec import Sweep, load_sweep, point_scene, range_values

__all__ = [
    "Sweep",
    "SweepRun",
    "load_sweep",
    "point_scene",
    "range_values",
    "run_point",
    "run_sweep",
]
