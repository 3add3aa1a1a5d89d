"""Old import path, kept for scripts: ``from ctrt_sim.simulate import simulate``.

The simulator lives in :mod:`ctrt_sim.sim.stepper`; prefer ``ctrt_sim.simulate``.
"""

from .sim.result import COLUMNS, UNIT_COLUMNS, Event, Result  # noqa: F401
from .sim.stepper import Stepper, simulate  # noqa: F401
