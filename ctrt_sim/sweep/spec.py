"""Parameter sweeps over a base scene, on every local core or on a Dask cluster, and the
"will the trick work?" map (:mod:`ctrt_sim.sweep.map`).

A sweep file is plain TOML data, validated fully before anything runs or is written; it
needs a ``[grid]``, a ``[map]``, or both::

    [sweep]
    name = "quarter: stretch x friction"   # optional (default: the file name)
    base = "classic_quarter.toml"          # the base scene, relative to this file (with [grid])
    description = "..."                    # optional

    [grid]                                 # every combination of these values is one point
    "sheet.r_c" = { from = 0.2, to = 0.5, num = 4 }      # num evenly spaced values
    "friction.static" = [0.6, 0.8, 1.1]                   # or a list
    "slip.drag" = { from = 0.01, to = 1.0, num = 5, scale = "log" }   # geometric spacing
    "material.model" = ["neo-hookean", "gent"]
    "push.steps[0].ramp_to" = 0.3                         # a single value: set for every point
    "push.speed" = [0.5, 1, 2]          # the whole push runs this many times faster

    [units]        # optional: physical units for every point (replaces the base's) and the map
    coin_radius_mm = 12.13
    shear_modulus_MPa = 0.4
    thickness_mm = 0.2

    [map]          # optional: the (r_c, mu_s) map per material; see ctrt_sim.sweep.map
    r_c = { from = 0.1, to = 0.7, num = 100 }
    mu_s = { from = 0.2, to = 1.4, num = 100 }

Values: a list, a single value, or a range ``{ from, to, num }`` (``num`` values from
``from`` to ``to``, both included; ``scale = "log"`` spaces them geometrically and the
plot draws that parameter on a log axis). At most 10,000 values per key and 100,000
points per grid; a value may not repeat.

A grid key is ``table.key`` for any key a scene accepts (``sheet.r_c``, ``sheet.r_m``,
``friction.static``, ``friction.kinetic``, ``material.model``, any model's parameter
(``material.J_m``, ``material.C01_over_C10``, ...), ``slip.drag``, ``push.dt``,
``push.start``, ``solver.rtol``, ``units.*``), ``push.steps[i].ramp_to|duration|hold``
for one step of the base push, or ``push.speed`` (every duration, hold and ``push.dt``
divided by it). Naming a table the base lacks adds it (``slip.drag`` turns on
rate-dependent slip). When a point changes ``material.model``, base material parameters
the new model does not take are dropped.
``[scene]`` and ``[output]`` cannot be swept.

Each point is the base scene with its values substituted and ``[output]`` removed (no
animation), validated by :func:`ctrt_sim.scene_from_dict` and run by
:func:`ctrt_sim.simulate`. A point that is invalid or fails is recorded with its
error; the sweep goes on.

What is written into ``--out``:

- ``sweep.csv`` (only with a ``[grid]``): one row per point, in grid order: the swept
  keys (as written in the file), then ``status`` (``ok``, ``invalid``: the scene was
  rejected, ``error``: the solver failed, ``crashed``: the worker died),
  ``holds_at_rest`` (``mu_c(r_c, T_ext = 0) <= mu_s``), ``release_tension_T0``
  (the edge tension at which the sheet slips, whether or not the push reaches it),
  ``push_peak_T0``, ``released`` (the push reached it: a ``slip_start``),
  ``release_t_s``, ``release_T_ext_T0``, ``ejected``, ``ejection_t_s``,
  ``ejection_r_c``, ``n_events``, ``stop_reason``, ``release_tension_N_per_m`` (with
  ``[units]``), ``run_time_s``, ``error`` and ``input_sha256`` (the digest of the
  point's whole normalised input, see :mod:`ctrt_sim.sweep.reuse`). Every finished point
  is appended (and flushed) as one whole line at once. Re-running with the same
  ``--out`` reuses a row only when its point's input digest is the same; changed points
  are recomputed, and rows of points no longer in the grid (or changed) are moved to
  ``sweep.stale.csv``. Delete rows to recompute them.
- ``sweep.png`` (with a ``[grid]``): the release tension and the event times against
  each swept number, one line per combination of the other parameters, and the outcome
  of each push over the plane when exactly two numbers vary; a panel whose values are
  the same at every point (or event times that follow from the release tension alone)
  is not drawn but stated in the title.
- ``map.csv`` and ``map.png`` (with a ``[map]``): see :mod:`ctrt_sim.sweep.map`.
- ``sweep_summary.json``: the grid, the rows of ``sweep.csv`` by status, what was
  reused and recomputed and why, whether the sweep was interrupted, timings.

A file with only a ``[map]`` runs no scene and writes no ``sweep.csv`` or ``sweep.png``.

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
import itertools
from dataclasses import dataclass
from pathlib import Path

from .._checks import fmt as _fmt
from .._checks import suggest as _suggest
from ..errors import SceneError
from ..sim._schema import (
    SCHEMA,
    Problems,
    check_kind,
    check_value,
    model_params,
    read_toml,
)
from ..sim.scene import scene_from_dict
from .grid import STEP_RE, cell, parse_grid
from .map_spec import parse_map

SWEEP_CSV = "sweep.csv"
SWEEP_PNG = "sweep.png"
SUMMARY_JSON = "sweep_summary.json"
MAP_CSV = "map.csv"
MAP_PNG = "map.png"
STALE_CSV = "sweep.stale.csv"  # rows set aside: changed input, or no longer in the grid
DIGEST_COLUMN = "input_sha256"  # the last column of sweep.csv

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
        return list(self.keys) + RESULT_COLUMNS + [DIGEST_COLUMN]

    def points(self) -> list[tuple]:
        """Every combination of the grid values, in file order (last key fastest)."""
        return list(itertools.product(*self.values)) if self.keys else []

    def point_scene(self, values) -> dict:
        """The scene dict of one point (what ``tomllib`` would return for it)."""
        return point_scene(self.base, self.keys, values, self.units)

    def label(self, values) -> str:
        return ", ".join(f"{k}={cell(v)}" for k, v in zip(self.keys, values, strict=True))


def load_sweep(path) -> Sweep:
    """Read and validate a sweep file.

    Parameters
    ----------
    path : str or Path
        A TOML sweep file (see the module docstring for its format).

    Returns
    -------
    Sweep

    Raises
    ------
    SceneError
        One line naming the file and every problem found.
    """
    path = Path(path)
    raw = read_toml(path, "sweep")
    check_kind(raw, path, "sweep")
    errs = Problems()
    _check_tables(raw, errs)
    errs.raise_if_any(str(path))
    sw = raw.get("sweep", {})
    units = _units(raw["units"], errs) if "units" in raw else None
    base = base_path = None
    keys, values, log_keys = [], [], []
    if "grid" in raw:
        base_path, base = _base(path, sw, errs)
        keys, values, log_keys = parse_grid(raw["grid"], base, errs)
    map_spec = None
    if "map" in raw:
        map_units = units  # the sweep's [units], else the (validated) base scene's
        if map_units is None and base is not None and isinstance(base.get("units"), dict):
            map_units = base["units"]
        map_spec = parse_map(raw["map"], errs, map_units)
    errs.raise_if_any(str(path))
    return Sweep(
        path,
        sw.get("name") or path.stem,
        base_path,
        base,
        tuple(keys),
        tuple(values),
        units,
        map_spec,
        sw.get("description", ""),
        tuple(log_keys),
    )


def _check_tables(raw, errs):
    for t, body in raw.items():
        if t not in _TOP_KEYS:
            errs.append(
                f"[{t}]: unknown table{_suggest(t, _TOP_KEYS)}; allowed: {', '.join(_TOP_KEYS)}"
            )
        elif not isinstance(body, dict):
            errs.append(f"{t} = {_fmt(body)}: must be a table [{t}]")
    if not errs and "grid" not in raw and "map" not in raw:
        errs.append("needs a [grid] (parameters of a base scene to sweep) or a [map] table")
    for k, v in raw.get("sweep", {}).items() if isinstance(raw.get("sweep"), dict) else ():
        if k not in _SWEEP_KEYS:
            errs.append(
                f"sweep.{k}: unknown key{_suggest(k, _SWEEP_KEYS)}; allowed: "
                f"{', '.join(_SWEEP_KEYS)}"
            )
        elif not isinstance(v, str):
            errs.append(f"sweep.{k} = {_fmt(v)}: must be a string")
    if not errs and "grid" in raw and "base" not in raw.get("sweep", {}):
        errs.append('sweep.base: missing; a [grid] sweeps a base scene: base = "scene.toml"')


def _units(table, errs):
    """``[units]`` checked against the scene's own schema."""
    units = {}
    for k, v in table.items():
        if k not in SCHEMA["units"]:
            errs.append(
                f"units.{k}: unknown key{_suggest(k, SCHEMA['units'])}; allowed: "
                f"{', '.join(SCHEMA['units'])}"
            )
            continue
        kind, _, chk = SCHEMA["units"][k]
        got = check_value(f"units.{k}", v, kind, chk, errs)
        if got is not None:
            units[k] = got
    for k, (_, req, _) in SCHEMA["units"].items():
        if req and k not in table:
            errs.append(f"units.{k}: missing (required in [units])")
    return units


def _base(path, sw, errs):
    """The base scene (path and dict), which must itself be a valid scene."""
    base_path = Path(sw["base"])
    if not base_path.is_absolute():
        base_path = path.parent / base_path
    try:
        base = read_toml(base_path, "scene")
        scene_from_dict(_without_output(base), source=str(base_path))
    except SceneError as e:
        errs.append(f"sweep.base = {sw['base']!r}: the base scene is not valid: {e}")
        errs.raise_if_any(str(path))
    return base_path, base


def _without_output(d: dict) -> dict:
    return {k: v for k, v in d.items() if k != "output"}


def _set(d: dict, key: str, v) -> None:
    m = STEP_RE.match(key)
    if m:
        d["push"]["steps"][int(m.group(1))][m.group(2)] = v
        return
    t, _, k = key.partition(".")
    tbl = d.setdefault(t, {})
    tbl[k] = v


def point_scene(base: dict, keys, values, units: dict | None = None) -> dict:
    """The base scene with the values of one point substituted (see module doc).

    Parameters
    ----------
    base : dict
        The base scene.
    keys, values : sequence
        The grid keys and this point's values.
    units : dict, optional
        The sweep's ``[units]`` (replaces the base's).

    Returns
    -------
    dict
    """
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
            if p != "model" and p not in mine and p not in model_params(model):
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
