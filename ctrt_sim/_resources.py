"""The scenes and sweeps shipped with ctrt-sim, read as package data.

They live in the project's top-level ``scenarios/`` folder, installed as the
package ``ctrt_sim.scenarios``, and are always read through
``importlib.resources``: the package never reads files outside itself, so a
plain ``pip install`` has them too.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

PACKAGE = "ctrt_sim.scenarios"


def shipped_files() -> list[Path]:
    """Every shipped ``.toml`` file (scenes and sweeps), sorted by name."""
    root = resources.files(PACKAGE)
    return sorted(
        (Path(str(p)) for p in root.iterdir() if p.name.endswith(".toml")), key=lambda p: p.name
    )


def scenario_path(name: str) -> Path:
    """The path of a shipped file by its name, with or without ``.toml``.

    Raises
    ------
    FileNotFoundError
        No shipped file has that name.
    """
    stem = name[:-5] if name.endswith(".toml") else name
    for p in shipped_files():
        if p.stem == stem:
            return p
    raise FileNotFoundError(f"no shipped scene or sweep named {name!r}")
