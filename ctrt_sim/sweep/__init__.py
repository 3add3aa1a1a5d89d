"""Parameter sweeps over a base scene and the "will the trick work?" map.

:mod:`spec` (the sweep file), :mod:`run` (points and the grid), :mod:`executors`
(local processes or Dask), :mod:`table` (the resumable CSV), :mod:`reuse` (which rows
are reused: the input digest), :mod:`report` (the command's words), :mod:`plot`,
:mod:`map` and :mod:`map_plot`.
"""

from ._values import range_values
from .run import SweepInterrupted, SweepRun, run_point, run_sweep
from .spec import Sweep, load_sweep, point_scene

__all__ = [
    "Sweep",
    "SweepInterrupted",
    "SweepRun",
    "load_sweep",
    "point_scene",
    "range_values",
    "run_point",
    "run_sweep",
]
