"""Which rows of an earlier ``sweep.csv`` a sweep reuses, and which it sets aside.

A row is reused only when its point's complete normalised input is the same. The input
is the point's scene as validated, :meth:`ctrt_sim.Scene.inputs` (the base file's
content with the grid values in, every default filled in: the material with every
parameter, the friction, the push, the solver), together with the ctrt-sim version
that computes it; its digest is the sha256 of that as canonical JSON (sorted keys),
stored in the last column of ``sweep.csv``. (A point its scene validation rejects is
digested from its scene as written.) Editing the base file, a single-value grid key,
the ``[units]`` or upgrading ctrt-sim therefore recomputes the points it changes. A
material that does not ship with ctrt-sim (a user's, registered or installed) is not
named by the version: its code is in the digest too (:func:`material_code`), so editing
it recomputes the points that use it.

Rows whose input changed and rows of points no longer in the grid are moved to
``sweep.stale.csv`` (which holds the rows the latest run set aside) before anything is
computed, so ``sweep.csv`` never mixes rows of two inputs. A ``sweep.csv`` written by an
earlier ctrt-sim, without the digest column, is moved there whole and recomputed.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import marshal
import os
from dataclasses import dataclass, field
from pathlib import Path

from .._version import __version__
from ..errors import SceneError
from ..sim.scene import scene_from_dict
from .spec import DIGEST_COLUMN, STALE_CSV, Sweep, cell
from .table import Table

NEW = "new"
CHANGED = "input changed"
UNDIGESTED = "no input digest: written by an earlier ctrt-sim"
GONE = "no longer in the grid"


def point_digest(scene_dict: dict) -> str:
    """The sha256 (hex) of one point's complete normalised input and the ctrt-sim version.

    Parameters
    ----------
    scene_dict : dict
        The point's scene, as :meth:`Sweep.point_scene` gives it.

    Returns
    -------
    str
        64 hex digits; equal for two points exactly when their normalised inputs are.
    """
    try:
        valid = scene_from_dict(scene_dict, source="sweep point")
    except SceneError:
        scene = {"invalid": scene_dict}
    else:
        scene = {"valid": valid.inputs()}
        code = material_code(type(valid.material))
        if code is not None:  # (a shipped material's digest is as before)
            scene["material_code"] = code
    text = json.dumps(
        {"ctrt_sim": __version__, "scene": scene},
        sort_keys=True,
        separators=(",", ":"),
        ensure_ascii=True,
        default=str,  # TOML dates in a rejected scene
    )
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def material_code(cls) -> str | None:
    """The sha256 (hex) of the code of a material class that does not ship with ctrt-sim,
    None for one that does (the ctrt-sim version names its code).

    The code is each source file that defines the class or one of its bases outside
    ctrt-sim (so helpers in those files count too); for a class with no source file (one
    defined in an interactive session), the compiled code of its methods and its other
    attributes. Equal for the same code, run to run.

    Parameters
    ----------
    cls : type
        A :class:`~ctrt_sim.Material` subclass.

    Returns
    -------
    str or None
    """
    own = [c for c in cls.__mro__[:-1] if c.__module__.partition(".")[0] != "ctrt_sim"]
    if not own:
        return None
    h = hashlib.sha256()
    for c in own:
        try:
            h.update(Path(inspect.getsourcefile(c)).read_bytes())
        except (TypeError, OSError):  # no file: its methods' compiled code instead
            for name, v in sorted(vars(c).items()):
                h.update(name.encode() + _attribute_code(v))
    return h.hexdigest()


def _attribute_code(v) -> bytes:
    """A class attribute as bytes: a function's (or property's) compiled code, another
    value's repr (none for an object known only by its address)."""
    v = getattr(v, "__func__", v)  # staticmethod, classmethod
    if isinstance(v, property):
        return b"".join(_attribute_code(f) for f in (v.fget, v.fset, v.fdel) if f)
    code = getattr(v, "__code__", None)
    if code is not None:
        return marshal.dumps(code)
    text = repr(v)
    return b"" if " at 0x" in text else text.encode()


@dataclass
class Plan:
    """What a run does with the rows on disk: ``todo`` ``(key, scene, source)`` to
    compute, ``reused`` keys, ``why`` (key -> why that point is computed), ``set_aside``
    (why old rows are not kept: reason -> count) and those rows' ``stale_keys``."""

    keys: list = field(default_factory=list)
    digests: dict = field(default_factory=dict)
    todo: list = field(default_factory=list)
    reused: list = field(default_factory=list)
    why: dict = field(default_factory=dict)  # key -> why it is computed
    set_aside: dict = field(default_factory=dict)
    stale_keys: list = field(default_factory=list)


def plan(sweep: Sweep, table: Table) -> Plan:
    """Compare the grid's points with the rows read into ``table``; writes nothing.

    Parameters
    ----------
    sweep : Sweep
        The sweep.
    table : Table
        Its ``sweep.csv``, already read.

    Returns
    -------
    Plan
    """
    pl = Plan()
    for p in sweep.points():
        key = tuple(cell(v) for v in p)
        scene = sweep.point_scene(p)
        pl.keys.append(key)
        pl.digests[key] = digest = point_digest(scene)
        row = table.rows.get(key)
        if row is not None and row[DIGEST_COLUMN] == digest:
            pl.reused.append(key)
            continue
        why = CHANGED if row is not None else UNDIGESTED if table.undigested else NEW
        pl.why[key] = why
        pl.todo.append((key, scene, f"{sweep.path} [{sweep.label(p)}]"))
    grid, kept = set(pl.keys), set(pl.reused)
    pl.stale_keys = [k for k in table.rows if k not in kept]
    gone = sum(1 for k in pl.stale_keys if k not in grid)
    for why, n in ((CHANGED, len(pl.stale_keys) - gone), (GONE, gone)):
        if n:
            pl.set_aside[why] = n
    if table.undigested:
        pl.set_aside[UNDIGESTED] = table.undigested
    return pl


def set_aside(pl: Plan, table: Table, out: Path) -> Path | None:
    """Move the rows the plan does not keep to ``out/sweep.stale.csv`` and rewrite
    ``sweep.csv`` with the kept rows only, in grid order; each file is replaced whole.

    Parameters
    ----------
    pl : Plan
        From :func:`plan`.
    table : Table
        The table it was made from.
    out : Path
        The output folder.

    Returns
    -------
    Path or None
        ``sweep.stale.csv`` when rows were set aside.
    """
    stale = out / STALE_CSV
    if table.undigested:
        os.replace(table.path, stale)  # the earlier version's file, as it was
        table.rows = {}
        return stale
    if not pl.stale_keys and not table.damaged:
        return None
    if pl.stale_keys:
        table.write_rows(stale, pl.stale_keys)
    for k in pl.stale_keys:
        del table.rows[k]
    table.rewrite(pl.keys)
    return stale if pl.stale_keys else None
