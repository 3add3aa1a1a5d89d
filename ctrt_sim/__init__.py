"""ctrt-sim: the coin-through-the-rubber trick from first principles.

Lengths in coin radii R_c, tensions in T0 = 4 G h0 (paper conventions). The
package is layered, each layer importing only from those before it:
``errors`` and ``_checks``; ``model`` (materials, capstan, equilibrium);
``sim`` (push, scenes, events, the stepper); ``output`` (writers, animation,
plots); the wings ``figures``, ``sweep``, ``design`` and ``bench``; and ``cli``.
"""

from ._version import __version__
from .design import design, load_design
from .errors import (
    BeyondLimitError,
    CannotHoldError,
    CtrtError,
    InputError,
    LimitPointError,
    NoEquilibriumError,
    NotRealizableError,
    SceneError,
    SolverError,
    WorkerDiedError,
)
from .model.batch import equilibrium_batch, fold_family, release_tension_batch
from .model.catalog import MATERIALS, get_material, register_material
from .model.equilibrium import (
    T_max,
    equilibrium,
    equilibrium_at_hole,
    release_state,
    release_tension,
    rest_friction,
)
from .model.material import InvariantMaterial, Material, Parameter
from .model.state import Equilibrium, Profile
from .sim.result import Event, Result
from .sim.scene import Scene, load_scene, scene_from_dict
from .sim.shipped import scenes
from .sim.stepper import simulate

__all__ = [
    "BeyondLimitError",
    "CannotHoldError",
    "CtrtError",
    "Equilibrium",
    "Event",
    "InputError",
    "LimitPointError",
    "InvariantMaterial",
    "MATERIALS",
    "Material",
    "NoEquilibriumError",
    "NotRealizableError",
    "Parameter",
    "Profile",
    "Result",
    "Scene",
    "SceneError",
    "SolverError",
    "WorkerDiedError",
    "T_max",
    "__version__",
    "design",
    "equilibrium",
    "equilibrium_at_hole",
    "equilibrium_batch",
    "fold_family",
    "get_material",
    "load_design",
    "load_scene",
    "release_state",
    "release_tension",
    "register_material",
    "release_tension_batch",
    "rest_friction",
    "scene_from_dict",
    "scenes",
    "simulate",
]
