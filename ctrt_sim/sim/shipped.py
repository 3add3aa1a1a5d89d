"""The shipped scenes and sweeps by name: found from anywhere, with a did-you-mean.

A path that is a file always wins. A bare name (no folder part, with or without
``.toml``) that is not a file is looked up among the files shipped with ctrt-sim
(:mod:`ctrt_sim._resources`); an unknown name is one line naming the closest
shipped ones. The command line and :func:`ctrt_sim.load_scene` use the same rule.
"""

from __future__ import annotations

import difflib
from pathlib import Path

from .._resources import first_sentence, shipped_files
from ..errors import SceneError
from ._schema import kind_of, read_toml


def _kinds() -> dict[str, tuple[str, Path]]:
    """Every shipped file: ``stem -> (kind, path)``, kind ``"scene"`` or ``"sweep"``."""
    return {p.stem: (kind_of(read_toml(p)) or "?", p) for p in shipped_files()}


def scenes() -> dict[str, str]:
    """The scenes shipped with ctrt-sim and what each shows, as ``ctrt-sim scenes`` lists them.

    Any of these names can be passed to :func:`ctrt_sim.load_scene` (or to
    ``ctrt-sim run``) from any folder. The shipped sweeps are listed by
    ``ctrt-sim scenes`` too; they are run with ``ctrt-sim sweep``.

    Returns
    -------
    dict of str to str
        Scene name (the file's name without ``.toml``) to its one-line
        description, sorted by name.
    """
    return {n: first_sentence(p) for n, (k, p) in _kinds().items() if k == "scene"}


def _closest(name: str, names) -> str:
    """``" (did you mean 'a'?)"``, ``" (did you mean 'a' or 'b'?)"``, or ``""``."""
    near = [f"'{m}'" for m in difflib.get_close_matches(name, list(names), n=3, cutoff=0.6)]
    if not near:
        return ""
    words = near[0] if len(near) == 1 else f"{', '.join(near[:-1])} or {near[-1]}"
    return f" (did you mean {words}?)"


def resolve(name, kind: str | None = "scene") -> Path:
    """The file a scene or sweep argument names: a file path, or a shipped name.

    Parameters
    ----------
    name : str or Path
        A file; or the name of a shipped file (``"classic_quarter"``, with or
        without ``.toml``), looked up when no file of that name exists here. A
        folder of that name (an earlier run's output, say) does not hide it.
    kind : {"scene", "sweep"} or None
        What the caller wants: the did-you-mean names the shipped files of this kind
        (None: of either kind).

    Returns
    -------
    Path
        The file (a path given with a folder part is returned as it is; reading
        it then says whether it exists).

    Raises
    ------
    SceneError
        A bare name that is neither a file nor a shipped name: one line with the
        closest shipped names.
    """
    p = Path(name)
    if p.is_file() or p.name != str(name):
        return p
    stem = p.stem if p.suffix == ".toml" else p.name
    found = {q.stem: q for q in shipped_files()}
    if stem in found:
        return found[stem]
    if p.exists():
        return p  # a folder: reading it says so
    kinds = _kinds()
    names = [n for n, (k, _) in kinds.items() if kind in (k, None)] or list(kinds)
    raise SceneError(
        f"{name}: no such file, and no shipped {kind or 'scene or sweep'} of that name"
        f"{_closest(stem, names)}; "
        "`ctrt-sim scenes` lists them",
        source=str(name),
    )
