"""Old import path, kept for scripts: ``from ctrt_sim.batch import equilibrium_batch``.

The batch solver lives in :mod:`ctrt_sim.model.batch`; prefer
``ctrt_sim.equilibrium_batch`` and ``ctrt_sim.release_tension_batch``.
"""

from .model.batch import equilibrium_batch, fold_family, release_tension_batch  # noqa: F401
