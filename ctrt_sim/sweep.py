"""Parameter sweeps over a base scene, on every local core or on a Dask cluster, and the
"will the trick work?" map (:mod:`ctrt_sim.sweepmap`).

A sweep file is plain TOML data, validated fully before anything runs or is written::

    [sweep]
    name = "quarter: stretch x friction"   # optional (default: the file name)
    base = "classic_quarter.toml"          # the base scene, relative to this file
    description = "..."                    # optional

    [grid]                                 # every combination of these values is one point
    "sheet.r_c" = { from = 0.2, to = 0.5, num = 4 }      # num evenly spaced values
    "friction.static" = [0.6, 0.8, 1.1]                   # or a list
    "slip.drag" = { from = 0.01, to = 1.0, num = 5, scale = "log" }
    "material.model" = ["neo-hookean", "gent"]
    "push.steps[0].ramp_to" = 0.3                         # a single value: set for every point
    "push.speed" = [0.5, 1, 2]          # the whole push runs this many times faster

    [units]        # optional: physical units for every point (replaces the base's) and the map
    coin_radius_mm = 12.13
    shear_modulus_MPa = 0.4
    thickness_mm = 0.2

    [map]          # optional: the (r_c, mu_s) map per material; see ctrt_sim.sweepmap
    r_c = { from = 0.1, to = 0.7, num = 100 }
    mu_s = { from = 0.2, to = 1.4, num = 100 }

A grid key is ``table.key`` for any key a scene accepts (``sheet.r_c``, ``sheet.r_m``,
``friction.static``, ``friction.kinetic``, ``material.model``, ``material.J_m``,
``material.C01_over_C10``, ``slip.drag``, ``push.dt``, ``push.start``, ``solver.rtol``,
``units.*``), ``push.steps[i].ramp_to|duration|hold`` for one step of the base push, or
``push.speed`` (every duration, hold and ``push.dt`` divided by it). Naming a table the
base lacks adds it (``slip.drag`` turns on rate-dependent slip). When a point changes
``material.model``, base material parameters the new model does not take are dropped.

Each point is the base scene with its values substituted and ``[output]`` removed (no
animation), validated by :func:`ctrt_sim.scene.scene_from_dict` and run by
:func:`ctrt_sim.simulate.simulate`. A point that is invalid or fails is recorded with its
error; the sweep goes on. Every finished point is appended (and flushed) to
``OUT/sweep.csv`` at once; re-running with the same ``--out`` skips the points already
there (keyed by their parameter values) and does the rest. Delete rows to recompute them.

Executors: ``local`` (default) runs the points on a ``ProcessPoolExecutor`` with one
process per core (``--workers N`` to change); ``dask`` runs them on an existing
``dask.distributed`` cluster (``--address tcp://host:8786``; the optional extra
``ctrt-sim[cluster]``; every worker needs ctrt-sim installed; start workers with one
thread each, ``dask worker ADDRESS --nthreads 1``, since a point is pure Python). A script
that calls :func:`run_sweep` itself needs the usual ``if __name__ == "__main__":`` guard
(worker processes are started with ``forkserver`` or ``spawn``).
"""

from __future__ import annotations

import copy
import csv
import difflib
import io
import itertools
import json
import math
import os
import re
import sys
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

from .errors import CtrtError, SceneError
from .scene import read_toml

SWEEP_CSV = "sweep.csv"
SWEEP_PNG = "sweep.png"
SUMMARY_JSON = "sweep_summary.json"
MAP_CSV = "map.csv"
MAP_PNG = "map.png"
MAX_POINTS = 100_000
MAX_VALUES = 10_000

RESULT_COLUMNS = [
    "status",  # ok | invalid (scene rejected) | error (solver failed) | crashed (worker died)
    "holds_at_rest",  # mu_c(r_c, T_ext = 0) <= mu_s
    "release_tension_T0",  # release_tension(r_c, mu_s), whether or not the push reaches it
    "push_peak_T0",
    "released",  # the push reached the release tension (a slip_start event)
    "release_t_s",
    "release_T_ext_T0",
    "ejected",
    "ejection_t_s",
    "ejection_r_c",
    "n_events",
    "stop_reason",
    "release_tension_N_per_m",  # with [units]
    "run_time_s",
    "error",
]
_TOP_KEYS = {"sweep": None, "grid": None, "units": None, "map": None}
_SWEEP_KEYS = ("name", "base", "description")
_RANGE_KEYS = ("from", "to", "num", "scale")
_STEP_FIELDS = ("ramp_to", "duration", "hold")
_SKIP_TABLES = ("scene", "output")  # not sweepable: the name is set per point, no animation
_STEP_RE = re.compile(r"^push\.steps\[(\d+)\]\.(\w+)$")


@dataclass(frozen=True)
class Sweep:
    """A validated sweep file."""

    path: Path
    name: str
    base_path: Path | None = None
    base: dict | None = None
    keys: tuple[str, ...] = ()
    values: tuple[tuple, ...] = ()
    units: dict | None = None
    map: object = None  # sweepmap.MapSpec or None
    description: str = ""
    log_keys: tuple[str, ...] = ()  # keys given as log ranges (plotted on log axes)

    @property
    def columns(self) -> list[str]:
        return list(self.keys) + RESULT_COLUMNS

    def points(self) -> list[tuple]:
        """Every combination of the grid values, in file order (last key fastest)."""
        return list(itertools.product(*self.values)) if self.keys else []

    def point_scene(self, values) -> dict:
        """The scene dict of one point (what ``tomllib`` would return for it)."""
        return point_scene(self.base, self.keys, values, self.units)

    def label(self, values) -> str:
        return ", ".join(f"{k}={cell(v)}" for k, v in zip(self.keys, values, strict=True))


@dataclass
class SweepRun:
    """What :func:`run_sweep` did: ``rows`` (key -> CSV row dict, as strings), the keys
    computed now and those found already done in the CSV."""

    sweep: Sweep
    out: Path
    rows: dict = field(default_factory=dict)
    computed: list = field(default_factory=list)
    skipped: list = field(default_factory=list)
    wall_s: float = 0.0
    written: list = field(default_factory=list)
    map_seconds: dict = field(default_factory=dict)


def cell(v) -> str:
    """How a value is written in the CSV (and keyed for resuming)."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "True" if v else "False"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    return str(v)


def _fmt(v) -> str:
    s = repr(v)
    return s if len(s) <= 60 else s[:57] + "..."


def _suggest(key, allowed) -> str:
    m = difflib.get_close_matches(key, list(allowed), n=1, cutoff=0.6)
    return f" (did you mean '{m[0]}'?)" if m else ""


# ----------------------------------------------------------------------------- the file


def range_values(where: str, spec: dict, errs: list):
    """``{from, to, num[, scale = "linear" | "log"]}`` -> list of floats (12 digits)."""
    bad = [k for k in spec if k not in _RANGE_KEYS]
    for k in bad:
        errs.append(
            f"{where}.{k}: unknown key{_suggest(k, _RANGE_KEYS)}; a range has from, to, num"
            " and optionally scale"
        )
    missing = [k for k in ("from", "to", "num") if k not in spec]
    if missing:
        errs.append(f"{where}: missing {', '.join(missing)} (a range is {{ from, to, num }})")
    if bad or missing:
        return None
    a, b, n = spec["from"], spec["to"], spec["num"]
    scale = spec.get("scale", "linear")
    for k, v in (("from", a), ("to", b)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            errs.append(f"{where}.{k} = {_fmt(v)}: must be a finite number")
            return None
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_VALUES:
        errs.append(f"{where}.num = {_fmt(n)}: must be a whole number in [1, {MAX_VALUES}]")
        return None
    if scale not in ("linear", "log"):
        errs.append(f"{where}.scale = {_fmt(scale)}: must be 'linear' or 'log'")
        return None
    if scale == "log" and not (a > 0 and b > 0):
        errs.append(f"{where}: a log range needs from > 0 and to > 0")
        return None
    if n == 1:
        return [float(a)]
    if scale == "log":
        la, lb = math.log(a), math.log(b)
        vals = [math.exp(la + (lb - la) * i / (n - 1)) for i in range(n)]
    else:
        vals = [a + (b - a) * i / (n - 1) for i in range(n)]
    vals[0], vals[-1] = float(a), float(b)
    return [float(f"{v:.12g}") for v in vals]


def _key_kind(key: str, base: dict, errs: list):
    """The value kind ("num" | "str") of a grid key, or None (problem appended)."""
    from .scene import _SCHEMA

    where = f'grid."{key}"'
    if key == "push.speed":
        return "num"
    m = _STEP_RE.match(key)
    if m:
        i, f = int(m.group(1)), m.group(2)
        steps = base.get("push", {}).get("steps", [])
        if f not in _STEP_FIELDS:
            errs.append(
                f"{where}: unknown step field{_suggest(f, _STEP_FIELDS)}; a step has "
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
    known = [f"{t}.{k}" for t, body in _SCHEMA.items() if t not in _SKIP_TABLES for k in body] + [
        "push.speed",
        "push.steps[0].ramp_to",
    ]
    t, _, k = key.partition(".")
    if t in _SKIP_TABLES:
        errs.append(
            f"{where}: [{t}] cannot be swept (each point is named after its values and"
            " runs without animation)"
        )
        return None
    if t not in _SCHEMA or not k or k not in _SCHEMA[t] or k == "steps":
        if t == "push" and k == "steps":
            hint = " (sweep one field of a step, e.g. 'push.steps[0].ramp_to')"
        else:
            hint = _suggest(key, known)
        errs.append(
            f"{where}: not a scene parameter{hint}; a grid key is table.key, e.g. "
            "'sheet.r_c', 'friction.static', 'push.steps[0].duration', 'push.speed'"
        )
        return None
    return {"int": "num"}.get(_SCHEMA[t][k][0], _SCHEMA[t][k][0])


def _grid_values(key: str, spec, kind: str, errs: list):
    from .materials import MATERIALS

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
        elif key == "material.model" and v not in MATERIALS:
            errs.append(
                f"{where}: value {v!r} must be one of {', '.join(MATERIALS)}"
                f"{_suggest(v, MATERIALS)}"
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
    from .scene import _MODEL_PARAMS

    if "material.model" in keys:
        models = set(values[keys.index("material.model")])
    else:
        models = {base.get("material", {}).get("model", "neo-hookean")}
    for k in keys:
        t, _, p = k.partition(".")
        if t == "material" and p != "model":
            if not any(p in _MODEL_PARAMS.get(m, ()) for m in models):
                errs.append(
                    f'grid."{k}": not a parameter of {" or ".join(sorted(models))}; '
                    "sweep material.model too, or change the base scene's model"
                )


def load_sweep(path) -> Sweep:
    """Read and validate a sweep file; raises :class:`SceneError` (one line) on any problem."""
    from .scene import _SCHEMA, _check_value, scene_from_dict

    path = Path(path)
    raw = read_toml(path, "sweep")
    errs: list[str] = []

    def fail():
        raise SceneError(f"{path}: " + "; ".join(errs))

    for t, body in raw.items():
        if t not in _TOP_KEYS:
            errs.append(
                f"[{t}]: unknown table{_suggest(t, _TOP_KEYS)}; allowed: {', '.join(_TOP_KEYS)}"
            )
        elif not isinstance(body, dict):
            errs.append(f"{t} = {_fmt(body)}: must be a table [{t}]")
    if errs:
        fail()
    if "grid" not in raw and "map" not in raw:
        errs.append("needs a [grid] (parameters of a base scene to sweep) or a [map] table")
        fail()
    sw = raw.get("sweep", {})
    for k, v in sw.items():
        if k not in _SWEEP_KEYS:
            errs.append(
                f"sweep.{k}: unknown key{_suggest(k, _SWEEP_KEYS)}; allowed: "
                f"{', '.join(_SWEEP_KEYS)}"
            )
        elif not isinstance(v, str):
            errs.append(f"sweep.{k} = {_fmt(v)}: must be a string")
    if errs:
        fail()
    name = sw.get("name") or path.stem
    # [units]: the scene's own schema
    units = None
    if "units" in raw:
        units = {}
        for k, v in raw["units"].items():
            if k not in _SCHEMA["units"]:
                errs.append(
                    f"units.{k}: unknown key{_suggest(k, _SCHEMA['units'])}; allowed: "
                    f"{', '.join(_SCHEMA['units'])}"
                )
                continue
            kind, _, chk = _SCHEMA["units"][k]
            got = _check_value(f"units.{k}", v, kind, chk, errs)
            if got is not None:
                units[k] = got
        for k, (_, req, _) in _SCHEMA["units"].items():
            if req and k not in raw["units"]:
                errs.append(f"units.{k}: missing (required in [units])")
    base = base_path = None
    keys: list[str] = []
    values: list[tuple] = []
    log_keys: list[str] = []
    if "grid" in raw:
        if "base" not in sw:
            errs.append('sweep.base: missing; a [grid] sweeps a base scene: base = "scene.toml"')
            fail()
        base_path = Path(sw["base"])
        if not base_path.is_absolute():
            base_path = path.parent / base_path
        try:
            base = read_toml(base_path, "scene")
            scene_from_dict(_without_output(base), source=str(base_path))
        except SceneError as e:
            errs.append(f"sweep.base = {sw['base']!r}: the base scene is not valid: {e}")
            fail()
        if not raw["grid"]:
            errs.append('[grid]: empty; name at least one parameter, e.g. "sheet.r_c" = [0.3]')
        for key, spec in raw["grid"].items():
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
        n = math.prod(len(v) for v in values) if values else 0
        if n > MAX_POINTS:
            errs.append(f"[grid]: {n} points; at most {MAX_POINTS} in one sweep")
    map_spec = None
    if "map" in raw:
        from .sweepmap import parse_map

        map_units = units  # the sweep's [units], else the (validated) base scene's
        if map_units is None and base is not None and isinstance(base.get("units"), dict):
            map_units = base["units"]
        map_spec = parse_map(raw["map"], errs, map_units)
    if errs:
        fail()
    return Sweep(
        path,
        name,
        base_path,
        base,
        tuple(keys),
        tuple(values),
        units,
        map_spec,
        sw.get("description", ""),
        tuple(log_keys),
    )


def _without_output(d: dict) -> dict:
    return {k: v for k, v in d.items() if k != "output"}


def _set(d: dict, key: str, v) -> None:
    m = _STEP_RE.match(key)
    if m:
        d["push"]["steps"][int(m.group(1))][m.group(2)] = v
        return
    t, _, k = key.partition(".")
    tbl = d.setdefault(t, {})
    tbl[k] = v


def point_scene(base: dict, keys, values, units: dict | None = None) -> dict:
    """The base scene with the values of one point substituted (see module doc)."""
    from .scene import _MODEL_PARAMS

    d = copy.deepcopy(_without_output(base))
    if units is not None:
        d["units"] = dict(units)
    speed = None
    for k, v in zip(keys, values, strict=True):
        if k == "push.speed":
            speed = v
        else:
            _set(d, k, v)
    if "material.model" in keys and isinstance(d.get("material"), dict):
        model = d["material"]["model"]
        mine = {k.partition(".")[2] for k in keys if k.startswith("material.")}
        for p in list(d["material"]):
            if p != "model" and p not in mine and p not in _MODEL_PARAMS.get(model, ()):
                del d["material"][p]
    if speed is not None:
        pu = d["push"]
        pu["dt"] = pu["dt"] / speed
        for st in pu["steps"]:
            for f in ("duration", "hold"):
                if f in st:
                    st[f] = st[f] / speed
    lab = ", ".join(f"{k}={cell(v)}" for k, v in zip(keys, values, strict=True))
    d.setdefault("scene", {})
    d["scene"]["name"] = f"{d['scene'].get('name', 'sweep point')} [{lab}]"
    return d


# ----------------------------------------------------------------------------- one point


def run_point(scene_dict: dict, source: str) -> dict:
    """Validate and simulate one point; never raises. Returns the result columns."""
    t0 = time.perf_counter()
    row = dict.fromkeys(RESULT_COLUMNS)
    try:
        _simulate_point(scene_dict, source, row)
    except Exception as e:  # a bug or a solver failure must not stop the sweep
        row.update(status="error", error=f"{type(e).__name__}: {e}")
    row["run_time_s"] = time.perf_counter() - t0
    if row["error"]:
        row["error"] = " ".join(str(row["error"]).split())  # one line: one CSV line per row
    return row


def _simulate_point(scene_dict, source, row):
    from .equilibrium import release_tension
    from .errors import NoEquilibriumError
    from .scene import scene_from_dict
    from .simulate import simulate

    try:
        sc = scene_from_dict(scene_dict, source=source)
    except SceneError as e:
        row.update(status="invalid", error=str(e))
        return
    row["push_peak_T0"] = sc.push.peak
    try:
        T_rel = release_tension(sc.r_c, sc.mu_s, material=sc.material, r_m=sc.r_m, rtol=sc.rtol)
        row["holds_at_rest"] = True
        row["release_tension_T0"] = T_rel
        if sc.units:
            row["release_tension_N_per_m"] = T_rel * sc.units.T0_N_per_m
    except NoEquilibriumError as e:  # cannot hold at rest, or release not realizable
        row["holds_at_rest"] = "at rest" not in str(e)
    res = simulate(sc)
    rel, ej = res.first("slip_start"), res.first("ejection")
    row.update(
        released=rel is not None,
        release_t_s=None if rel is None else rel.t,
        release_T_ext_T0=None if rel is None else rel.T_ext,
        ejected=res.ejected,
        ejection_t_s=None if ej is None else ej.t,
        ejection_r_c=None if ej is None else ej.r_c,
        n_events=len(res.events),
        stop_reason=res.stop_reason,
    )
    if res.error:
        row.update(status="error", error=res.error)
    else:
        row["status"] = "ok"


# ----------------------------------------------------------------------------- the CSV


class _Table:
    """The sweep CSV: read what is done, append each finished point as one write(2) of one
    line, synced to disk. Values never contain a newline, so one line is one row and a
    line torn by a crash damages only itself (it is ignored and the point recomputed)."""

    def __init__(self, path: Path, columns: list[str]):
        self.path = path
        self.columns = columns
        self.n_keys = len(columns) - len(RESULT_COLUMNS)
        self.rows: dict[tuple, dict] = {}
        self.damaged = 0
        self.fd = None

    @staticmethod
    def line(fields) -> bytes:
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(fields)
        return buf.getvalue().encode("utf-8")

    def read(self) -> None:
        if not self.path.exists() or self.path.stat().st_size == 0:
            return
        lines = self.path.read_bytes().decode("utf-8", errors="replace").split("\n")
        header = _parse_line(lines[0])
        if header != self.columns:
            raise CtrtError(
                f"{self.path}: was written by a different sweep (columns "
                f"{', '.join(header or [])[:200]}); use another --out or remove the file"
            )
        for ln in lines[1:]:
            fields = _parse_line(ln)
            if fields is None or len(fields) != len(self.columns) or not fields[self.n_keys]:
                self.damaged += int(bool(ln.strip()))
                continue
            row = dict(zip(self.columns, fields, strict=True))
            self.rows[tuple(fields[: self.n_keys])] = row  # the last row of a key wins

    def open(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        new = not self.path.exists() or self.path.stat().st_size == 0
        torn = False
        if not new:
            with open(self.path, "rb") as fh:
                fh.seek(-1, os.SEEK_END)
                torn = fh.read(1) != b"\n"
        self.fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        if new:
            self._write(self.line(self.columns))
        elif torn:  # end the torn line; it is ignored as damaged
            self._write(b"\n")

    def append(self, key: tuple, result: dict) -> dict:
        row = dict(zip(self.columns[: self.n_keys], key, strict=True))
        row.update({c: cell(result.get(c)) for c in RESULT_COLUMNS})
        self._write(self.line([row[c] for c in self.columns]))
        self.rows[key] = row
        return row

    def _write(self, data: bytes) -> None:
        n = os.write(self.fd, data)
        while n < len(data):  # only on a full disk or the like
            n += os.write(self.fd, data[n:])
        os.fsync(self.fd)

    def close(self):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

    def rewrite(self, order: list[tuple]) -> None:
        """Atomically rewrite in grid order, one row per key (rows of other grids kept last)."""
        from .outputs import _atomic

        inorder = set(order)
        keys = [k for k in order if k in self.rows] + [k for k in self.rows if k not in inorder]
        data = self.line(self.columns) + b"".join(
            self.line([self.rows[k][c] for c in self.columns]) for k in keys
        )
        _atomic(self.path, lambda p: p.write_bytes(data))


def _parse_line(ln: str):
    ln = ln.rstrip("\r")
    if not ln:
        return None
    try:
        rows = list(csv.reader([ln], strict=True))
    except csv.Error:
        return None
    return rows[0] if len(rows) == 1 else None


# ----------------------------------------------------------------------------- executors


class _Progress:
    """A one-line progress bar on stderr, drawn only when stderr is a terminal."""

    def __init__(self, name, total, enabled, stream=None):
        self.name, self.total, self.enabled = name, total, enabled and total > 0
        self.stream = stream or sys.stderr
        self.t0 = time.monotonic()
        self.last = 0.0
        self.done = self.failed = 0

    def update(self, failed: bool) -> None:
        self.done += 1
        self.failed += int(failed)
        now = time.monotonic()
        if not self.enabled or (now - self.last < 0.1 and self.done < self.total):
            return
        self.last = now
        frac = self.done / self.total
        bar = "#" * int(28 * frac)
        el = now - self.t0
        eta = el / frac - el if frac > 0 else 0.0
        self.stream.write(
            f"\r{self.name}: [{bar:<28}] {self.done}/{self.total} points"
            f"{f', {self.failed} failed' if self.failed else ''}, {_hms(el)} elapsed, "
            f"~{_hms(eta)} left "
        )
        self.stream.flush()

    def close(self) -> None:
        if self.enabled and self.done:
            self.stream.write("\n")
            self.stream.flush()


def _hms(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


def _worker_init():
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle


def _crashed(msg):
    row = dict.fromkeys(RESULT_COLUMNS)
    row.update(status="crashed", error=msg)
    return row


def _run_local(tasks, workers, run, record):
    """Run ``tasks`` (list of (key, scene dict, source)) on a process pool.

    At most ``workers`` points are in flight, so when a worker process dies (the pool
    breaks) the suspects are known: they are re-run one at a time in a fresh pool, and a
    point that kills its worker alone is recorded as ``crashed``.
    """
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    methods = mp.get_all_start_methods()
    ctx = mp.get_context("forkserver" if "forkserver" in methods else "spawn")
    pending = deque(tasks)
    suspects: set = set()

    def new_pool():
        return ProcessPoolExecutor(workers, mp_context=ctx, initializer=_worker_init)

    pool = new_pool()
    running: dict = {}
    try:
        while pending or running:
            isolate = bool(suspects)
            if isolate and not running:  # suspects first, alone
                i = next(i for i, t in enumerate(pending) if t[0] in suspects)
                pending.rotate(-i)
                task = pending.popleft()
                running[pool.submit(run, task[1], task[2])] = task
            while not isolate and pending and len(running) < workers:
                task = pending.popleft()
                running[pool.submit(run, task[1], task[2])] = task
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            broken = []
            for f in done:
                task = running.pop(f)
                try:
                    res = f.result()
                except BrokenProcessPool:
                    broken.append(task)
                    continue
                except Exception as e:  # pickling problems and the like
                    res = dict.fromkeys(RESULT_COLUMNS)
                    res.update(status="error", error=f"{type(e).__name__}: {e}")
                suspects.discard(task[0])
                record(task[0], res)
            if broken:
                broken += list(running.values())
                running.clear()
                pool.shutdown(wait=True, cancel_futures=True)
                pool = new_pool()
                if isolate and len(broken) == 1:
                    suspects.discard(broken[0][0])
                    record(broken[0][0], _crashed("the worker process died running this point"))
                else:
                    suspects.update(t[0] for t in broken)
                    pending.extendleft(reversed(broken))
    finally:
        pool.shutdown(wait=not running, cancel_futures=True)


def _dask_client(address: str | None):
    try:
        import distributed
    except ImportError:
        raise CtrtError(
            "--executor dask needs the optional 'cluster' extra, which is not installed: "
            "pip install 'ctrt-sim[cluster]' (or dask[distributed])"
        ) from None
    if not address:
        raise CtrtError(
            "--executor dask needs --address, the scheduler of a running cluster "
            "(e.g. tcp://10.0.0.5:8786)"
        )
    try:
        client = distributed.Client(address, timeout="20s", set_as_default=False)
    except Exception as e:
        msg = " ".join(str(e).split()) or type(e).__name__
        raise CtrtError(
            f"--address {address}: cannot connect to a Dask scheduler ({msg})"
        ) from None
    return client


def _probe():
    import ctrt_sim

    return ctrt_sim.__version__


def _check_workers(client, address):
    from . import __version__

    try:
        client.wait_for_workers(1, timeout=60)
    except Exception:
        client.close()
        raise CtrtError(f"--address {address}: the cluster has no workers (waited 60 s)") from None
    got = client.run(_probe, on_error="return")
    for w, v in got.items():
        if isinstance(v, BaseException):
            client.close()
            raise CtrtError(
                f"--address {address}: worker {w} cannot import ctrt_sim ({type(v).__name__}: "
                f"{v}); install ctrt-sim on every worker"
            )
        if v != __version__:
            print(
                f"ctrt-sim: warning: worker {w} runs ctrt_sim {v}, this is {__version__}",
                file=sys.stderr,
            )


def _run_dask(tasks, client, limit, run, record):
    """Run ``tasks`` on a Dask cluster, keeping about two points per worker thread queued."""
    from distributed import as_completed

    pending = deque(tasks)
    ac = as_completed(loop=client.loop)
    meta = {}  # future key -> (point key, future)

    def window():
        n = sum(client.nthreads().values()) or 1
        return min(limit, 2 * n) if limit else 2 * n

    def submit():
        key, scene, source = pending.popleft()
        f = client.submit(run, scene, source, pure=False)
        meta[f.key] = (key, f)
        ac.add(f)

    try:
        for _ in range(min(window(), len(pending))):
            submit()
        for f in ac:
            key = meta.pop(f.key)[0]
            try:
                res = f.result()
            except Exception as e:  # KilledWorker: it took its worker down, more than once
                kind = type(e).__name__
                res = (
                    _crashed(f"the worker process died running this point ({kind})")
                    if kind == "KilledWorker"
                    else {
                        **dict.fromkeys(RESULT_COLUMNS),
                        "status": "error",
                        "error": f"{kind}: {e}",
                    }
                )
            f.release()
            record(key, res)
            while pending and len(meta) < window():
                submit()
    finally:
        for _, f in meta.values():  # interrupted: drop what is still queued on the cluster
            f.cancel()


# ----------------------------------------------------------------------------- a sweep


def run_sweep(
    sweep: Sweep,
    out,
    *,
    executor: str = "local",
    workers: int | None = None,
    address: str | None = None,
    client=None,
    progress: bool = False,
    plots: bool = True,
    run=run_point,
) -> SweepRun:
    """Run the grid of ``sweep`` into ``out`` (resuming from ``out/sweep.csv``) and, with a
    ``[map]``, the map. ``client``: an existing ``distributed.Client`` (executor dask)."""
    out = Path(out)
    t0 = time.perf_counter()
    res = SweepRun(sweep, out)
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise CtrtError(f"--workers = {workers!r}: must be a whole number >= 1")
    if executor not in ("local", "dask"):
        raise CtrtError(f"--executor {executor!r}: must be local or dask")
    table = None
    if sweep.keys:
        table = _Table(out / SWEEP_CSV, sweep.columns)
        table.read()  # a CSV of another sweep stops here, before anything is written
        points = sweep.points()
        keys = [tuple(cell(v) for v in p) for p in points]
        todo = [
            (k, sweep.point_scene(p), f"{sweep.path} [{sweep.label(p)}]")
            for k, p in zip(keys, points, strict=True)
            if k not in table.rows
        ]
        res.skipped = [k for k in keys if k in table.rows]
        own_client = False
        if todo and executor == "dask" and client is None:
            client = _dask_client(address)
            own_client = True
        bar = _Progress(sweep.name, len(todo), progress)

        def record(key, r):
            res.computed.append(key)
            table.append(key, r)
            bar.update(r.get("status") != "ok")

        try:
            if todo:
                if executor == "dask":
                    if own_client:
                        _check_workers(client, address)
                    table.open()
                    _run_dask(todo, client, workers, run, record)
                else:
                    table.open()
                    n = min(workers or os.cpu_count() or 1, len(todo))
                    _run_local(todo, n, run, record)
        finally:
            bar.close()
            table.close()
            if own_client:
                client.close()
        table.rewrite(keys)
        res.rows = {k: table.rows[k] for k in keys}
        res.written.append(table.path)
        if plots:
            from .outputs import _atomic

            res.written.append(
                _atomic(out / SWEEP_PNG, lambda p: plot_sweep(sweep, list(res.rows.values()), p))
            )
    if sweep.map is not None:
        from .outputs import _atomic
        from .sweepmap import compute_map, plot_map, write_map_csv

        m = compute_map(sweep.map)
        res.map_seconds = dict(m.seconds)
        res.written.append(_atomic(out / MAP_CSV, lambda p: write_map_csv(m, p)))
        res.written.append(_atomic(out / MAP_PNG, lambda p: plot_map(m, p)))
    res.wall_s = time.perf_counter() - t0
    from .outputs import _atomic

    res.written.append(
        _atomic(out / SUMMARY_JSON, lambda p: p.write_text(json.dumps(_summary(res), indent=2)))
    )
    return res


def _summary(res: SweepRun) -> dict:
    sw = res.sweep
    status: dict[str, int] = {}
    for r in res.rows.values():
        status[r["status"]] = status.get(r["status"], 0) + 1
    return {
        "sweep": sw.name,
        "file": str(sw.path),
        "base": None if sw.base_path is None else str(sw.base_path),
        "grid": {k: [cell(v) for v in vals] for k, vals in zip(sw.keys, sw.values, strict=True)},
        "n_points": len(res.rows),
        "status": status,
        "computed_now": len(res.computed),
        "already_done": len(res.skipped),
        "map_seconds": res.map_seconds,
        "wall_time_s": res.wall_s,
    }


# ----------------------------------------------------------------------------- plots

_LABELS = {
    "sheet.r_c": "$r_c$: material radius on the coin's edge (coin radii)",
    "sheet.r_m": "$r_m$: material radius of the held edge (coin radii)",
    "friction.static": "static friction $\\mu_s$",
    "friction.kinetic": "kinetic friction $\\mu_k$",
    "slip.drag": "slip drag $\\eta$ ($T_0$ s per unit $r_c$)",
    "push.speed": "push speed (x the base scene's)",
    "push.dt": "output step dt (s)",
    "push.start": "initial edge tension ($T_0$)",
    "material.J_m": "Gent $J_m$",
    "material.C01_over_C10": "Mooney-Rivlin $C_{01}/C_{10}$",
    "material.model": "material",
    "solver.rtol": "solver rtol",
}
_SHORT = {
    "sheet.r_c": "$r_c$",
    "sheet.r_m": "$r_m$",
    "friction.static": "$\\mu_s$",
    "friction.kinetic": "$\\mu_k$",
    "slip.drag": "$\\eta$",
    "push.speed": "speed",
    "material.model": "",
}


def _short(key: str, v: str) -> str:
    name = _SHORT.get(key, key if key.startswith("push.steps") else key.split(".")[-1])
    x = _num(v)
    if math.isfinite(x):
        v = f"{x:.4g}"
    return f"{name} = {v}" if name else v


_OUTCOMES = (  # (name, marker, face, edge)
    ("coin ejected", "o", "#d62728", "#d62728"),
    ("slipped, re-stuck (arrested)", "s", "#ff7f0e", "#ff7f0e"),
    ("held: push below the release tension", "o", "white", "#2ca02c"),
    ("invalid or failed", "X", "black", "black"),
)


def _outcome(r) -> int:
    if r["status"] != "ok":
        return 3
    if r["ejected"] == "True":
        return 0
    return 1 if r["released"] == "True" else 2


def _label(key: str) -> str:
    if key in _LABELS:
        return _LABELS[key]
    m = _STEP_RE.match(key)
    if m:
        unit = {"ramp_to": "T0", "duration": "s", "hold": "s"}[m.group(2)]
        return f"push step {m.group(1)}: {m.group(2)} ({unit})"
    if key.startswith("units."):
        return key[6:].replace("_mm", " (mm)").replace("_MPa", " (MPa)")
    return key


def _num(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return math.nan
    return v


def _position(x, cats):
    if cats is None:
        return lambda r: _num(r[x])
    return lambda r: cats.index(r[x])


def _log_axis(ax, which, vals):
    """A log axis ticked at the swept values themselves."""
    from matplotlib.ticker import FixedLocator, NullLocator

    getattr(ax, f"set_{which}scale")("log")
    axis = ax.xaxis if which == "x" else ax.yaxis
    axis.set_major_locator(FixedLocator(list(vals)))
    axis.set_minor_locator(NullLocator())
    getattr(ax, f"set_{which}ticks")(list(vals), [f"{v:.3g}" for v in vals])


def _outcome_panel(ax, sweep, rows, xy):
    seen = set()
    for r in rows:
        k = _outcome(r)
        name, m, fc, ec = _OUTCOMES[k]
        ax.plot(
            _num(r[xy[0]]),
            _num(r[xy[1]]),
            m,
            mfc=fc,
            mec=ec,
            ms=11,
            mew=1.5,
            ls="",
            label=None if k in seen else name,
        )
        seen.add(k)
        dt = _num(r["ejection_t_s"]) - _num(r["release_t_s"])
        if k == 0 and dt > 0:
            ax.annotate(
                f"{dt:.3g} s",
                (_num(r[xy[0]]), _num(r[xy[1]])),
                textcoords="offset points",
                xytext=(0, 8),
                ha="center",
                fontsize=7,
            )
    for which, key in (("x", xy[0]), ("y", xy[1])):
        getattr(ax, f"set_{which}label")(_label(key))
        if key in sweep.log_keys:
            _log_axis(ax, which, sweep.values[sweep.keys.index(key)])
    ax.margins(0.12)
    ax.grid(alpha=0.3)
    ax.set_title(
        "outcome of each push\n(label: time from slip onset to ejection; none: instantaneous)",
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="best")


def plot_sweep(sweep: Sweep, rows: list[dict], path: Path) -> None:
    """Release tension and ejection time against each swept numeric parameter; one line
    per combination of the other parameters."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = list(sweep.keys)
    varied = [k for k, v in zip(keys, sweep.values, strict=True) if len(v) > 1]
    numeric = [
        k for k in varied if all(not isinstance(x, str) for x in sweep.values[keys.index(k)])
    ]
    xs = numeric[:4] or varied[:1] or keys[:1]
    ncol = len(xs)
    plane = len(varied) == 2 and len(numeric) == 2  # an outcome panel over the two keys
    fig = plt.figure(figsize=(5.2 * (ncol + plane) + 0.8, 7.4), layout="constrained")
    gs = fig.add_gridspec(2, ncol + plane)
    axs = [[fig.add_subplot(gs[i, j]) for j in range(ncol)] for i in (0, 1)]
    if plane:
        _outcome_panel(fig.add_subplot(gs[:, ncol]), sweep, rows, numeric)
    units = sweep.units or (sweep.base or {}).get("units")
    T0 = None
    if isinstance(units, dict) and "shear_modulus_MPa" in units and "thickness_mm" in units:
        T0 = 4.0 * units["shear_modulus_MPa"] * 1e6 * units["thickness_mm"] * 1e-3
    n_bad = sum(1 for r in rows if r["status"] != "ok")
    for j, x in enumerate(xs):
        others = [k for k in varied if k != x]
        groups: dict[tuple, list] = {}
        for r in rows:
            groups.setdefault(tuple(r[k] for k in others), []).append(r)
        cat = x not in numeric
        cats = [cell(v) for v in sweep.values[keys.index(x)]]
        many = len(groups) > 10
        cmap = plt.get_cmap("tab10")
        for g, (gk, rs) in enumerate(sorted(groups.items())):
            pos = _position(x, cats if cat else None)
            rs = sorted(rs, key=pos)
            ok = [r for r in rs if r["status"] == "ok"]
            color = "0.55" if many else cmap(g % 10)
            lab = (
                None
                if many or not others
                else ", ".join(_short(k, v) for k, v in zip(others, gk, strict=True))
            )
            px = [pos(r) for r in ok]
            axs[0][j].plot(
                px,
                [_num(r["release_tension_T0"]) for r in ok],
                "-",
                color=color,
                lw=0.8 if many else 1.4,
                label=lab,
            )
            for r in ok:
                filled = r["ejected"] == "True"
                held_after_slip = r["released"] == "True" and not filled
                axs[0][j].plot(
                    pos(r),
                    _num(r["release_tension_T0"]),
                    "o" if filled or not held_after_slip else "s",
                    mfc=color if filled else "white",
                    mec=color,
                    ms=6,
                )
            ej = [r for r in ok if r["ejected"] == "True"]
            axs[1][j].plot(
                [pos(r) for r in ej],
                [_num(r["ejection_t_s"]) for r in ej],
                "o-",
                color=color,
                lw=0.8 if many else 1.4,
                ms=5,
            )
            rel = [r for r in ok if r["released"] == "True"]
            axs[1][j].plot(
                [pos(r) for r in rel],
                [_num(r["release_t_s"]) for r in rel],
                "x--",
                color=color,
                lw=0.6,
                ms=5,
            )
        peak = [_num(r["push_peak_T0"]) for r in rows if r["status"] == "ok"]
        if peak and max(peak) == min(peak):
            axs[0][j].axhline(peak[0], color="k", ls=":", lw=1, label="push peak")
        axs[0][j].set_ylabel("release tension $T_{ext}/T_0$   ($T_0 = 4 G h_0$)")
        axs[1][j].set_ylabel("time (s):  x slip starts,  o coin ejected")
        for i in (0, 1):
            axs[i][j].set_xlabel(_label(x))
            axs[i][j].grid(alpha=0.3)
            if x in sweep.log_keys:
                _log_axis(axs[i][j], "x", sweep.values[keys.index(x)])
            if cat:
                axs[i][j].set_xticks(range(len(cats)), cats)
        if T0 is not None:
            sec = axs[0][j].secondary_yaxis("right", functions=(lambda t: t * T0, lambda s: s / T0))
            sec.set_ylabel("N/m")
        if (others and not many) or (peak and max(peak) == min(peak)):
            axs[0][j].legend(fontsize=7.5, loc="best")
    fixed = [_short(k, cell(v[0])) for k, v in zip(keys, sweep.values, strict=True) if len(v) == 1]
    fig.suptitle(
        f"{sweep.name}: {len(rows)} points"
        + (f" ({n_bad} invalid or failed, not drawn)" if n_bad else "")
        + (f"; fixed {', '.join(fixed)}" if fixed else "")
        + "\ntop: filled o coin ejected, open o the push never reached the release tension,"
        " open square slipped but re-stuck (arrested)",
        fontsize=10,
    )
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------- entry points


def main(args) -> int:
    """``ctrt-sim sweep SWEEP.toml [--out DIR] [--executor local|dask] [--address A]
    [--workers N]``. A bad sweep file raises :class:`SceneError` before anything is written."""
    sweep = load_sweep(args.sweep)
    out = Path(args.out) if args.out else Path("outputs") / Path(args.sweep).stem
    executor = getattr(args, "executor", "local") or "local"
    res = run_sweep(
        sweep,
        out,
        executor=executor,
        workers=getattr(args, "workers", None),
        address=getattr(args, "address", None),
        progress=sys.stderr.isatty(),
    )
    if sweep.keys:
        st: dict[str, int] = {}
        for r in res.rows.values():
            st[r["status"]] = st.get(r["status"], 0) + 1
        where = "on Dask" if executor == "dask" else "locally"
        print(
            f"{sweep.name}: {len(res.rows)} points ({len(res.computed)} computed {where}, "
            f"{len(res.skipped)} already in {SWEEP_CSV}): "
            + ", ".join(f"{n} {s}" for s, n in sorted(st.items()))
        )
    if res.map_seconds:
        print(
            "map: "
            + ", ".join(f"{m} {s:.2f} s" for m, s in res.map_seconds.items())
            + f" ({len(sweep.map.r_c)} x {len(sweep.map.mu_s)} points each)"
        )
    for p in res.written:
        print(f"wrote {p}")
    return 0


def scaling_benchmark(
    workers=(1, 2),
    n_points: int = 12,
    *,
    executor: str = "local",
    address: str | None = None,
    base=None,
) -> dict:
    """How a small sweep scales with the number of workers.

    Runs the same ``n_points`` sweep (the classic quarter push over ``friction.static``,
    no animation) once per entry of ``workers`` in a fresh temporary folder. Returns
    ``{"n_points", "cpu_count", "runs": [{"workers", "wall_s", "point_s" (mean time of
    one point in its worker), "speedup", "efficiency", "load_avg_before"}]}``; speedup is
    against the first entry. Other work on the machine shows up as ``point_s`` growing with
    the number of workers (and in the load average). 10 to 20 s with the defaults on two
    cores.
    """
    import tempfile

    base = Path(base) if base else Path(__file__).resolve().parents[1] / "scenarios"
    base = base / "classic_quarter.toml" if base.is_dir() else base
    mus = [round(0.55 + 0.6 * i / max(n_points - 1, 1), 6) for i in range(n_points)]
    runs = []
    with tempfile.TemporaryDirectory(prefix="ctrt-scaling-") as tmp:
        sf = Path(tmp) / "scaling_sweep.toml"
        sf.write_text(
            f'[sweep]\nname = "scaling benchmark"\nbase = {json.dumps(str(base))}\n'
            f'[grid]\n"friction.static" = {json.dumps(mus)}\n"friction.kinetic" = [0.45]\n'
        )
        sweep = load_sweep(sf)
        for w in workers:
            out = Path(tmp) / f"w{w}"
            load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
            t = time.perf_counter()
            r = run_sweep(sweep, out, executor=executor, workers=w, address=address, plots=False)
            wall = time.perf_counter() - t
            per = [_num(x["run_time_s"]) for x in r.rows.values()]
            runs.append(
                {
                    "workers": w,
                    "wall_s": wall,
                    "point_s": sum(per) / len(per),
                    "load_avg_before": load,
                }
            )
    for x in runs:
        x["speedup"] = runs[0]["wall_s"] / x["wall_s"]
        x["efficiency"] = x["speedup"] * runs[0]["workers"] / x["workers"]
    return {"n_points": n_points, "cpu_count": os.cpu_count(), "executor": executor, "runs": runs}
