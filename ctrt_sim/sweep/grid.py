"""The ``[grid]`` table of a sweep file: its keys (scene parameters), their values, and
the checks each value passes on its own (as it would in a scene), before anything runs.

A key is ``table.key`` (``sheet.r_c``, ``friction.static``, a material parameter),
``push.steps[i].ramp_to|duration|hold`` or ``push.speed``; a value is a list, a single
value or a range ``{ from, to, num }``. Problems are one line each, naming the key.
"""

from __future__ import annotations

import math
import re

from .._checks import fmt as _fmt
from .._checks import suggest as _suggest
from ..errors import CtrtError, InputError
from ..model.catalog import material_class
from ..model.catalog import names as material_names
from ..sim._schema import SCHEMA, STEP_CHECKS, STEP_KEYS, limit_problem, model_params
from ._values import MAX_VALUES, range_values

MAX_POINTS = 100_000
_SKIP_TABLES = ("scene", "output")  # not sweepable: the name is set per point, no animation
STEP_RE = re.compile(r"^push\.steps\[(\d+)\]\.(\w+)$")


def cell(v) -> str:
    """How a value is written in the CSV (and keyed for resuming)."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "True" if v else "False"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    return str(v)


def parse_grid(grid, base, errs):
    """The ``[grid]`` table read and checked: every key a scene parameter of ``base``,
    every value of the right kind and right on its own.

    Parameters
    ----------
    grid : dict
        The table, as read from TOML.
    base : dict
        The base scene (read from TOML, already valid).
    errs : Problems
        Where each problem goes (one line, naming its key).

    Returns
    -------
    tuple
        ``(keys, values, log_keys)``: the keys in file order, a tuple of values per key,
        and the keys given as log ranges.
    """
    keys, values, log_keys = [], [], []
    if not grid:
        errs.append('[grid]: empty; name at least one parameter, e.g. "sheet.r_c" = [0.3]')
    for key, spec in grid.items():
        kind = _key_kind(key, base, errs)
        if kind is None:
            continue
        vals = _grid_values(key, spec, kind, errs)
        if vals is not None:
            keys.append(key)
            values.append(vals)
            if isinstance(spec, dict) and spec.get("scale") == "log":
                log_keys.append(key)
    _check_model_params(base, keys, values, errs)
    _check_each_value(base, keys, values, errs)
    n = math.prod(len(v) for v in values) if values else 0
    if n > MAX_POINTS:
        errs.append(f"[grid]: {n} points; at most {MAX_POINTS} in one sweep")
    return keys, values, log_keys


def _key_kind(key: str, base: dict, errs: list):
    """The value kind ("num" | "str") of a grid key, or None (problem appended)."""
    where = f'grid."{key}"'
    if key == "push.speed":
        return "num"
    m = STEP_RE.match(key)
    if m:
        i, f = int(m.group(1)), m.group(2)
        steps = base.get("push", {}).get("steps", [])
        if f not in STEP_KEYS:
            errs.append(
                f"{where}: unknown step field{_suggest(f, STEP_KEYS)}; a step has "
                "ramp_to, duration or hold"
            )
            return None
        if not isinstance(steps, list) or i >= len(steps):
            n = len(steps) if isinstance(steps, list) else 0
            errs.append(f"{where}: the base scene's push has {n} steps (push.steps[0..{n - 1}])")
            return None
        st = steps[i] if isinstance(steps[i], dict) else {}
        is_hold = "hold" in st
        if is_hold != (f == "hold"):
            kind = "a hold" if is_hold else "a ramp"
            use = "hold" if is_hold else "ramp_to or duration"
            errs.append(f"{where}: step {i} of the base push is {kind} step; sweep its {use}")
            return None
        return "num"
    known = [f"{t}.{k}" for t, body in SCHEMA.items() if t not in _SKIP_TABLES for k in body] + [
        "push.speed",
        "push.steps[0].ramp_to",
    ]
    t, _, k = key.partition(".")
    if t == "material" and k in {p for m in material_names() for p in model_params(m)}:
        return "num"  # a model's parameter (checked against the model at each point)
    known += [f"material.{p}" for m in material_names() for p in model_params(m)]
    if t in _SKIP_TABLES:
        errs.append(
            f"{where}: [{t}] cannot be swept (each point is named after its values and"
            " runs without animation)"
        )
        return None
    if t not in SCHEMA or not k or k not in SCHEMA[t] or k == "steps":
        if t == "push" and k == "steps":
            hint = " (sweep one field of a step, e.g. 'push.steps[0].ramp_to')"
        else:
            hint = _suggest(key, known)
        errs.append(
            f"{where}: not a scene parameter{hint}; a grid key is table.key, e.g. "
            "'sheet.r_c', 'friction.static', 'push.steps[0].duration', 'push.speed'"
        )
        return None
    return {"int": "num"}.get(SCHEMA[t][k][0], SCHEMA[t][k][0])


def _grid_values(key: str, spec, kind: str, errs: list):
    where = f'grid."{key}"'
    if isinstance(spec, dict):
        if kind != "num":
            errs.append(f"{where}: a range {{ from, to, num }} needs a numeric parameter")
            return None
        vals = range_values(where, spec, errs)
        if vals is None:
            return None
    elif isinstance(spec, list):
        vals = spec
    else:
        vals = [spec]
    if not vals:
        errs.append(f"{where} = []: needs at least one value")
        return None
    if len(vals) > MAX_VALUES:
        errs.append(f"{where}: {len(vals)} values, at most {MAX_VALUES}")
        return None
    for v in vals:
        if kind == "num":
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                errs.append(f"{where} = {_fmt(spec)}: every value must be a finite number")
                return None
            if key == "push.speed" and not v > 0:
                errs.append(f"{where}: value {v!r} must be > 0 (a factor on the push rate)")
                return None
        elif not isinstance(v, str):
            errs.append(f"{where} = {_fmt(spec)}: every value must be a string")
            return None
        elif key == "material.model" and v.strip().lower() not in material_names():
            errs.append(
                f"{where}: value {v!r} must be one of {', '.join(material_names())}"
                f"{_suggest(v, material_names())}"
            )
            return None
    if kind == "num":  # 1 and 1.0 are the same point
        vals = [float(v) for v in vals]
    cells = [cell(v) for v in vals]
    if len(set(cells)) != len(cells):
        errs.append(f"{where} = {_fmt(spec)}: repeats a value")
        return None
    return tuple(vals)


def _check_model_params(base, keys, values, errs):
    """A swept material parameter must belong to some model of the sweep."""
    models = _models(base, keys, values)
    for k in keys:
        t, _, p = k.partition(".")
        if t == "material" and p != "model":
            if not any(p in model_params(m) for m in models):
                errs.append(
                    f'grid."{k}": not a parameter of {" or ".join(sorted(models))}; '
                    "sweep material.model too, or change the base scene's model"
                )


def _models(base, keys, values) -> set:
    """The material models the sweep's points use."""
    if "material.model" in keys:
        return set(values[keys.index("material.model")])
    return {base.get("material", {}).get("model", "neo-hookean")}


def _check_each_value(base, keys, values, errs):
    """A grid value that is wrong on its own (``friction.static`` below 0, ``sheet.r_c``
    outside (0, 1), a step's duration of 0, a material parameter out of its model's
    range) is an error in the file, as it would be in a scene: one problem per key, for
    its first such value. Values wrong only in combination (static friction below
    kinetic) are left to each point, which is then recorded as ``invalid``."""
    models = _models(base, keys, values)
    for key, vals in zip(keys, values, strict=True):
        for v in vals:
            why = _wrong_alone(key, v, models)
            if why is not None:
                errs.append(f'grid."{key}": value {_fmt(v)} {why}')
                break


def _wrong_alone(key, v, models):
    """What is wrong with the value ``v`` of the grid key ``key`` at any point, or None."""
    m = STEP_RE.match(key)
    t, _, k = key.partition(".")
    if m:
        check = STEP_CHECKS[m.group(2)]
    elif t == "material" and k != "model":
        for model in sorted(models):
            try:
                par = {p.name: p for p in material_class(model).parameters}.get(k)
                if par is not None:
                    par.check(v, model)
            except InputError:
                return f"must be {par.allowed()} ({model})"
            except CtrtError:  # an unknown model: reported with the base scene
                continue
        return None
    elif t in SCHEMA and k in SCHEMA[t]:
        check = SCHEMA[t][k][2]
    else:
        return None
    # (a value here is already of its key's kind: a finite number, or a string)
    return limit_problem(v, check) if isinstance(v, float) else None
