"""Old import path, kept for scripts: ``from ctrt_sim.scene import load_scene``.

Scenes live in :mod:`ctrt_sim.sim.scene`; prefer ``ctrt_sim.load_scene``.
"""

from .sim.scene import Output, Scene, Units, load_scene, scene_from_dict  # noqa: F401
