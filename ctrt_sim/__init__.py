"""ctrt-sim: the coin-through-the-rubber trick from first principles.

Lengths in coin radii R_c, tensions in T0 = 4 G h0 (paper conventions).
"""

from .equilibrium import (
    Equilibrium,
    Profile,
    T_max,
    equilibrium,
    equilibrium_at_hole,
    release_state,
    release_tension,
)
from .errors import CtrtError, InputError, NoEquilibriumError, SceneError, SolverError
from .materials import MATERIALS, get_material

__all__ = [
    "CtrtError",
    "Equilibrium",
    "InputError",
    "MATERIALS",
    "NoEquilibriumError",
    "Profile",
    "SceneError",
    "SolverError",
    "T_max",
    "equilibrium",
    "equilibrium_at_hole",
    "get_material",
    "release_state",
    "release_tension",
]

__version__ = "0.1.0"
