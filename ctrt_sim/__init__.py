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
from .scene import Scene, load_scene, scene_from_dict
from .simulate import Event, Result, simulate

__all__ = [
    "CtrtError",
    "Equilibrium",
    "Event",
    "InputError",
    "MATERIALS",
    "NoEquilibriumError",
    "Profile",
    "Result",
    "Scene",
    "SceneError",
    "SolverError",
    "T_max",
    "equilibrium",
    "equilibrium_at_hole",
    "get_material",
    "load_scene",
    "release_state",
    "release_tension",
    "scene_from_dict",
    "simulate",
]

__version__ = "0.1.0"
