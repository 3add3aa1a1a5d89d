"""The scenes and sweeps shipped with ctrt-sim, read as package data.

They live in the project's top-level ``scenarios/`` folder, installed as the
package ``ctrt_sim.scenarios``, and are always read through
``importlib.resources``: the package never reads files outside itself, so a
plain ``pip install`` has them too.
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

PACKAGE = "ctrt_sim.scenarios"
_SENTENCE_END = re.compile(r"(?<!Sect)(?<!Figs)(?<!Fig)(?<!Eqs)(?<!Eq)(?<!e\.g)\.\s+(?=[A-Z(])")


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


def first_sentence(path) -> str:
    """The first sentence of a file's leading ``#`` comment (a shipped file's description).

    Parameters
    ----------
    path : str or Path
        A TOML file.

    Returns
    -------
    str
        The sentence, or ``""`` when the file does not start with a comment.
    """
    words = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            words.append(line.lstrip("#").strip())
    text = " ".join(words)
    m = _SENTENCE_END.search(text)
    return text if m is None else text[: m.start() + 1]
