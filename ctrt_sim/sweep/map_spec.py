"""The ``[map]`` table of a sweep file: what it may contain, validated into a :class:`MapSpec`.

::

    [map]
    r_c = { from = 0.1, to = 0.7, num = 100 }    # or a list of values
    mu_s = { from = 0.2, to = 1.4, num = 100 }
    materials = ["hookean", "gent(J_m=20)", { model = "mooney-rivlin", C01_over_C10 = 0.1 }]
                   # names, spec strings or tables; default: every shipped model
    r_m = 1.2      # material radius of the held edge (default 1.2)
    rtol = 1e-8    # solver tolerance (default 1e-8)
    mark = [0.4, 0.6]   # optional: an (r_c, mu_s) to star and quote on every panel
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._checks import RTOL_RANGE, fmt
from ..errors import CtrtError
from ..model import capstan
from ..model.catalog import get_material, shipped
from ._values import range_values

# every shipped model with its default parameters, in catalogue order
DEFAULT_MATERIALS = tuple((m.name, m.params()) for m in shipped())
MAP_KEYS = ("r_c", "mu_s", "materials", "r_m", "rtol", "mark")
MAX_MAP_POINTS = 1_000_000


@dataclass(frozen=True)
class MapSpec:
    """A validated ``[map]`` table (plus the sweep's ``[units]``, if any)."""

    r_c: tuple[float, ...]
    mu_s: tuple[float, ...]
    materials: tuple[tuple[str, dict], ...] = DEFAULT_MATERIALS
    r_m: float = 1.2
    rtol: float = 1e-8
    units: dict | None = None
    mark: tuple[float, float] | None = None  # (r_c, mu_s) to star and quote on every panel

    @property
    def T0_N_per_m(self) -> float | None:
        u = self.units
        return None if not u else capstan.T0_N_per_m(u["shear_modulus_MPa"], u["thickness_mm"])


def material_label(model: str, params: dict) -> str:
    """How a material is named in the map (``repr`` of the material object).

    Parameters
    ----------
    model : str
        A catalogue name.
    params : dict
        Its parameters.

    Returns
    -------
    str
    """
    return repr(get_material(model, **params))


def parse_values(where: str, spec, errs: list, *, positive=False, lo=None, hi=None):
    """A list of numbers, or ``{from, to, num[, scale]}``; appends problems to ``errs``.

    Parameters
    ----------
    where : str
        The key, for messages.
    spec : list or dict
        The values or a range.
    errs : Problems
        Problems are added here.
    positive : bool
        Values must be >= 0.
    lo, hi : float, optional
        Values must lie in ``(lo, hi)``.

    Returns
    -------
    tuple of float or None
    """
    vals = range_values(where, spec, errs) if isinstance(spec, dict) else spec
    if vals is None:
        return None
    if not isinstance(vals, list) or not vals:
        errs.append(f"{where} = {fmt(spec)}: must be a non-empty list or {{ from, to, num }}")
        return None
    out = []
    for v in vals:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            errs.append(f"{where} = {fmt(spec)}: every value must be a finite number")
            return None
        if (lo is not None and v <= lo) or (hi is not None and v >= hi) or (positive and v < 0):
            rng = f"in ({lo:g}, {hi:g})" if hi is not None else ">= 0"
            errs.append(f"{where}: value {v!r} must be {rng}")
            return None
        out.append(float(v))
    if len(set(out)) != len(out):
        errs.append(f"{where}: repeats a value")
        return None
    return tuple(sorted(out))


def parse_map(table, errs: list, units: dict | None) -> MapSpec | None:
    """Validate the ``[map]`` table; problems go to ``errs`` as ``map.key ...`` lines.

    Parameters
    ----------
    table : dict
        The ``[map]`` table.
    errs : Problems
        Problems are added here.
    units : dict or None
        The sweep's (or base scene's) ``[units]``.

    Returns
    -------
    MapSpec or None
    """
    import difflib

    if not isinstance(table, dict):
        errs.append(f"map = {fmt(table)}: must be a table [map]")
        return None
    n0 = len(errs)
    for k in table:
        if k not in MAP_KEYS:
            m = difflib.get_close_matches(k, MAP_KEYS, n=1, cutoff=0.6)
            hint = f" (did you mean '{m[0]}'?)" if m else ""
            errs.append(f"map.{k}: unknown key{hint}; allowed: {', '.join(MAP_KEYS)}")
    rc = mu = None
    for k in ("r_c", "mu_s"):
        if k not in table:
            errs.append(f"map.{k}: missing (e.g. {k} = {{ from = 0.2, to = 0.5, num = 100 }})")
    if "r_c" in table:
        rc = parse_values("map.r_c", table["r_c"], errs, lo=0.0, hi=1.0)
    if "mu_s" in table:
        mu = parse_values("map.mu_s", table["mu_s"], errs, positive=True)
    mats = DEFAULT_MATERIALS
    if "materials" in table:
        mats = _parse_materials(table["materials"], errs)
    r_m = table.get("r_m", 1.2)
    rc_max = max(rc) if rc else 0.0
    if isinstance(r_m, bool) or not isinstance(r_m, (int, float)) or not math.isfinite(r_m):
        errs.append(f"map.r_m = {fmt(r_m)}: must be a finite number (coin radii)")
    elif not r_m > rc_max:
        errs.append(f"map.r_m = {fmt(r_m)}: must be > the largest r_c = {rc_max:g}")
    rtol = table.get("rtol", 1e-8)
    lo, hi = RTOL_RANGE
    if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) or not lo <= rtol <= hi:
        errs.append(f"map.rtol = {fmt(rtol)}: must be a number in [{lo:g}, {hi:g}]")
    if rc and mu and len(rc) * len(mu) * max(1, len(mats or ())) > MAX_MAP_POINTS:
        errs.append(
            f"map: {len(rc)} x {len(mu)} x {len(mats or ())} points; at most {MAX_MAP_POINTS}"
        )
    mark = table.get("mark")
    if mark is not None:
        ok = (
            isinstance(mark, list)
            and len(mark) == 2
            and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in mark)
            and 0 < mark[0] < 1
            and mark[1] >= 0
        )
        if not ok:
            errs.append(f"map.mark = {fmt(mark)}: must be [r_c, mu_s] with 0 < r_c < 1")
        else:
            mark = (float(mark[0]), float(mark[1]))
    if len(errs) > n0:
        return None
    return MapSpec(rc, mu, mats, float(r_m), float(rtol), units, mark)


def _parse_materials(v, errs):
    """``map.materials`` as ``((name, params), ...)`` with every parameter filled in; each
    entry a name, a spec string (``"gent(J_m=20)"``) or a ``{ model = ..., ... }`` table."""
    if not isinstance(v, list) or not v:
        errs.append(
            f"map.materials = {fmt(v)}: must be a non-empty list of names or "
            '{ model = "gent", J_m = 30 } tables'
        )
        return None
    out = []
    for i, m in enumerate(v):
        where = f"map.materials[{i}]"
        if isinstance(m, str):
            model, params = m, {}
        elif isinstance(m, dict):
            model = m.get("model")
            params = {k: x for k, x in m.items() if k != "model"}
            if not isinstance(model, str):
                errs.append(f"{where} = {fmt(m)}: needs model = a material name")
                continue
        else:
            errs.append(f"{where} = {fmt(m)}: must be a material name or a table")
            continue
        try:
            mat = get_material(model, **params)
        except CtrtError as e:
            errs.append(f"{where}: {e}")
            continue
        out.append((mat.name, mat.params()))
    labels = [material_label(*m) for m in out]
    if len(set(labels)) != len(labels):
        errs.append("map.materials: lists the same material twice")
    return tuple(out)
