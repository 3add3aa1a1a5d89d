"""What a scene file may contain, and the checks of single values.

A scene is plain TOML data (read with the standard ``tomllib``; never
executable). Every problem is one line ``key.path = value: what is allowed``;
:class:`Problems` collects them so that a file with several mistakes is
reported at once.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from .._checks import RTOL_RANGE, fmt, suggest
from ..errors import CtrtError, SceneError
from ..model.catalog import material_class

MAX_OUTPUT_STEPS = 200_000
MAX_PUSH_STEPS = 1_000

# table -> key -> (kind, required, check). kind: "num", "int", "str", "steps".
SCHEMA: dict[str, dict[str, tuple]] = {
    "scene": {"name": ("str", False, None), "description": ("str", False, None)},
    "sheet": {"r_c": ("num", True, ("open", 0.0, 1.0)), "r_m": ("num", False, ("gt", 0.0))},
    # [material]: the model's own parameters are checked by the model (model_params)
    "material": {"model": ("str", False, None)},
    "friction": {"static": ("num", True, ("ge", 0.0)), "kinetic": ("num", False, ("ge", 0.0))},
    "slip": {"drag": ("num", True, ("gt", 0.0))},
    "push": {
        "dt": ("num", True, ("gt", 0.0)),
        "steps": ("steps", True, None),
        "start": ("num", False, ("ge", 0.0)),
    },
    "units": {
        "coin_radius_mm": ("num", True, ("gt", 0.0)),
        "coin_thickness_mm": ("num", False, ("gt", 0.0)),
        "cup_depth_mm": ("num", False, ("gt", 0.0)),
        "shear_modulus_MPa": ("num", True, ("gt", 0.0)),
        "thickness_mm": ("num", True, ("gt", 0.0)),
    },
    "output": {
        "animation": ("str", False, None),
        "fps": ("int", False, ("range", 1, 120)),
        "csv": ("str", False, None),
    },
    "solver": {"rtol": ("num", False, ("range", *RTOL_RANGE))},
}
REQUIRED_TABLES = ("sheet", "friction", "push")
SWEEP_TABLES = ("sweep", "grid", "map")
DESIGN_TABLES = ("design",)  # a design file (ctrt_sim.design) is known by its [design] table
COMMANDS = {"scene": "ctrt-sim run", "sweep": "ctrt-sim sweep", "design": "ctrt-sim design"}
MODEL_TABLE = "material"  # its other keys are the chosen model's parameters
STEP_KEYS = ("ramp_to", "duration", "hold")
STEP_CHECKS = {"ramp_to": ("ge", 0.0), "duration": ("gt", 0.0), "hold": ("gt", 0.0)}


def model_params(model: str) -> tuple[str, ...]:
    """The parameter names of material ``model`` (empty for an unknown one), from the
    material's own declaration: the keys ``[material]`` may have besides ``model``."""
    try:
        return tuple(p.name for p in material_class(model).parameters)
    except CtrtError:
        return ()


class Problems:
    """One-line problems found in a file, each with the key it is about."""

    def __init__(self):
        self.items: list[tuple[str, str]] = []

    def add(self, key: str | None, text: str) -> None:
        self.items.append((key, text))

    def append(self, text: str) -> None:
        """A problem whose text names its key itself (sweep files)."""
        self.items.append((None, text))

    def __len__(self) -> int:
        return len(self.items)

    def raise_if_any(self, source: str) -> None:
        """Raise one :class:`SceneError` naming every problem (joined with ``"; "``)."""
        if self.items:
            texts = [t for _, t in self.items]
            raise SceneError(
                f"{source}: " + "; ".join(texts),
                source=source,
                problems=texts,
                key=self.items[0][0],
            )


def limit_problem(v: float, check) -> str | None:
    """What a finite number ``v`` breaks of the limit ``check`` (``("open", lo, hi)``,
    ``("gt", lo)``, ``("ge", lo)``, ``("range", lo, hi)`` or None), e.g. ``"must be >= 0"``;
    None when it keeps it."""
    if not check:
        return None
    op, *lim = check
    ok = {
        "open": lambda: lim[0] < v < lim[1],
        "gt": lambda: v > lim[0],
        "ge": lambda: v >= lim[0],
        "range": lambda: lim[0] <= v <= lim[1],
    }[op]()
    if ok:
        return None
    if op == "open":
        return f"must be in ({lim[0]:g}, {lim[1]:g})"
    if op == "range":
        return f"must be in [{lim[0]:g}, {lim[1]:g}]"
    return f"must be {'>' if op == 'gt' else '>='} {lim[0]:g}"


def check_value(key: str, v, kind: str, check, probs: Problems):
    """``v`` if it is of ``kind`` and passes ``check``, else None (problem added)."""
    if kind in ("num", "int"):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            probs.add(key, f"{key} = {fmt(v)}: must be a number")
            return None
        if kind == "int" and not isinstance(v, int):
            probs.add(key, f"{key} = {fmt(v)}: must be a whole number")
            return None
        if not math.isfinite(v):
            probs.add(key, f"{key} = {fmt(v)}: must be finite")
            return None
        what = limit_problem(v, check)
        if what is not None:
            probs.add(key, f"{key} = {fmt(v)}: {what}")
            return None
        return v
    if kind == "str" and not isinstance(v, str):
        probs.add(key, f"{key} = {fmt(v)}: must be a string")
        return None
    return v


def _check_step(i: int, st, probs: Problems) -> bool:
    p = f"push.steps[{i}]"
    if not isinstance(st, dict):
        probs.add(p, f"{p} = {fmt(st)}: must be a table like {{ ramp_to = 0.1, duration = 1.0 }}")
        return False
    n0 = len(probs)
    for k in st:
        if k not in STEP_KEYS:
            probs.add(
                f"{p}.{k}",
                f"{p}.{k}: unknown key{suggest(k, STEP_KEYS)}; "
                "a step has ramp_to + duration, or hold",
            )
    if "hold" in st:
        if "ramp_to" in st or "duration" in st:
            probs.add(p, f"{p}: a step is either a ramp (ramp_to, duration) or a hold, not both")
        else:
            check_value(f"{p}.hold", st["hold"], "num", STEP_CHECKS["hold"], probs)
    elif "ramp_to" in st or "duration" in st:
        for k in ("ramp_to", "duration"):
            if k not in st:
                probs.add(f"{p}.{k}", f"{p}: missing key '{k}' (a ramp needs ramp_to and duration)")
            else:
                check_value(f"{p}.{k}", st[k], "num", STEP_CHECKS[k], probs)
    elif all(k in STEP_KEYS for k in st):
        probs.add(p, f"{p}: empty step; use {{ ramp_to = T, duration = s }} or {{ hold = s }}")
    return len(probs) == n0


def check_steps(steps, probs: Problems):
    """The list of push steps if every step is well formed, else None (problems added)."""
    if not isinstance(steps, list):
        probs.add(
            "push.steps",
            f"push.steps = {fmt(steps)}: must be a list of steps like "
            "{ ramp_to = 0.1, duration = 1.0 } or { hold = 0.5 }",
        )
        return None
    if not steps:
        probs.add("push.steps", "push.steps = []: needs at least one step")
        return None
    if len(steps) > MAX_PUSH_STEPS:
        probs.add("push.steps", f"push.steps: {len(steps)} steps, at most {MAX_PUSH_STEPS}")
        return None
    ok = [_check_step(i, st, probs) for i, st in enumerate(steps)]
    return steps if all(ok) else None


def walk_tables(raw: dict, probs: Problems, schema: dict, required, needs: str, read, extra):
    """Every table and key of a file against ``schema``; returns the values that pass.

    Parameters
    ----------
    raw : dict
        The file's tables.
    probs : Problems
        Collects one line per problem.
    schema : dict
        ``table -> key -> (kind, required, check)``.
    required : sequence of str
        Tables the file must have; ``needs`` says which, for the message
        (``"a scene needs [sheet], [friction] and [push]"``).
    needs : str
        The missing-table message's end.
    read : callable
        ``read(key, value, kind, check)``: the checked value, or None (problem added).
    extra : callable
        ``extra(table, key, value)``: for a key ``schema`` does not name, ``(True, v)``
        to keep ``v`` (None: a problem it added itself), ``(False, None)`` for "unknown key".

    Returns
    -------
    dict
        ``table -> key -> value`` for what passed.
    """
    vals: dict[str, dict] = {}
    for t, body in raw.items():
        if t not in schema:
            probs.add(
                f"[{t}]", f"[{t}]: unknown table{suggest(t, schema)}; allowed: {', '.join(schema)}"
            )
            continue
        if not isinstance(body, dict):
            probs.add(t, f"{t} = {fmt(body)}: must be a table [{t}]")
            continue
        vals[t] = {}
        for k, v in body.items():
            key = f"{t}.{k}"
            if k in schema[t]:
                got = read(key, v, *(schema[t][k][0], schema[t][k][2]))
            else:
                known, got = extra(t, k, v)
                if not known:
                    probs.add(
                        key,
                        f"{key}: unknown key{suggest(k, schema[t])}; "
                        f"allowed: {', '.join(schema[t])}",
                    )
            if got is not None:
                vals[t][k] = got
        for k, (_, req, _) in schema[t].items():
            if req and k not in body:
                probs.add(f"{t}.{k}", f"{t}.{k}: missing (required in [{t}])")
    for t in required:
        if t not in raw:
            probs.add(f"[{t}]", f"[{t}]: missing table ({needs})")
    return vals


def check_tables(raw: dict, probs: Problems) -> dict[str, dict]:
    """Every table and key of a scene against :data:`SCHEMA`; returns the values that pass.

    The keys of ``[material]`` other than ``model`` are the chosen model's parameters:
    they pass here and the model checks them (:func:`ctrt_sim.sim.scene._material`).
    """

    def read(key, v, kind, check):
        if kind == "steps":
            return check_steps(v, probs)
        return check_value(key, v, kind, check, probs)

    def extra(t, k, v):
        return (True, v) if t == MODEL_TABLE else (False, None)

    needs = "a scene needs [sheet], [friction] and [push]"
    return walk_tables(raw, probs, SCHEMA, REQUIRED_TABLES, needs, read, extra)


def kind_of(raw: dict) -> str | None:
    """``"design"``, ``"sweep"`` or ``"scene"`` by the tables a file has (None if none)."""
    if any(t in raw for t in DESIGN_TABLES):
        return "design"
    if any(t in raw for t in SWEEP_TABLES):
        return "sweep"
    if any(t in raw for t in REQUIRED_TABLES):
        return "scene"
    return None


def check_kind(raw: dict, path, want: str) -> None:
    """A one-line :class:`SceneError` when a file of the other kind is given."""
    got = kind_of(raw)
    if got is not None and got != want and isinstance(raw, dict):
        known = DESIGN_TABLES if got == "design" else SWEEP_TABLES + REQUIRED_TABLES
        tables = ", ".join(f"[{t}]" for t in raw if t in known)
        cmd = COMMANDS[got]
        raise SceneError(
            f"{path}: is a {got} file (it has {tables}), not a {want} file: use `{cmd} {path}`",
            source=str(path),
        )


def read_toml(path, what: str = "scene") -> dict:
    """Read a TOML file as data; any problem is a one-line :class:`SceneError`."""
    path = Path(path)
    if not path.exists():
        raise SceneError(f"{path}: no such file", source=str(path))
    if path.is_dir():
        raise SceneError(f"{path}: is a folder, not a {what} file", source=str(path))
    try:
        data = path.read_bytes()
    except OSError as e:
        raise SceneError(f"{path}: cannot be read ({e.strerror or e})", source=str(path)) from None
    if not data.strip():
        hint = "; a scene needs [sheet], [friction] and [push]" if what == "scene" else ""
        raise SceneError(f"{path}: the file is empty{hint}", source=str(path))
    if b"\x00" in data:
        raise SceneError(f"{path}: is a binary file, not a TOML {what} file", source=str(path))
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise SceneError(
            f"{path}: is not UTF-8 text, not a TOML {what} file", source=str(path)
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(f"{path}: not valid TOML: {e}", source=str(path)) from None
