"""The "will the trick work?" map: over ``(r_c, mu_s)``, for each material, whether the
pocket can hold the coin at rest and, where it can, the edge tension that releases it.

Requested by a ``[map]`` table in a sweep file (see :mod:`ctrt_sim.sweep`)::

    [map]
    r_c = { from = 0.1, to = 0.7, num = 100 }    # or a list of values
    mu_s = { from = 0.2, to = 1.4, num = 100 }
    materials = ["hookean", "neo-hookean", { model = "mooney-rivlin", C01_over_C10 = 0.1 },
                 { model = "gent", J_m = 30 }]  # default: these four
    r_m = 1.2      # material radius of the held edge (default 1.2)
    rtol = 1e-8    # solver tolerance (default 1e-8)

Every point is solved with the vectorised :func:`ctrt_sim.batch.release_tension_batch`
(region 2 alone decides ``mu_c``), not one scene run per point. A point is one of

- ``holds``: ``mu_c(r_c, T_ext = 0) <= mu_s``; ``T_release`` is where ``mu_c = mu_s``;
- ``cannot_hold``: ``mu_c`` at rest already exceeds ``mu_s``: the rubber slips at once;
- ``beyond_limit``: the stretch on the coin ``1/r_c`` is past the material's locking
  stretch (Gent): no such sheet exists;
- ``not_realizable``: the pocket holds at rest but the state at release is not physical
  (Hookean fold with ``R' >= 0`` in region 2, paper Sect. 2.1.3);
- ``failed``: the solver gave up (reported, never silently dropped).

Units: ``T0 = 4 G h0``. With ``[units]`` the tension is also given in N/m and as the
total pull on the held edge, ``F = T_ext * T0 * 2 pi R(r_m)``, where ``R(r_m)`` is the
deformed radius of the held edge taken from the region-3 solution at release (the same
definition as the ``edge_force_N`` column of a scene run). The cruder estimate
``R(r_m) ~ r_m R_c`` would undercount ``F`` by a factor 1.2 to 2.3 over the paper's range
because region 3 is strongly stretched near release.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import CtrtError, SolverError
from .materials import MATERIALS, Material, get_material

PAPER_RC_RANGE = (0.2, 0.5)  # paper Sect. 2.1.2: "the range of stretches is 0.2 < r_c < 0.5"
PAPER_MU_LATEX_AL = 1.1  # ... "latex on aluminum ... as high as 1.1" (paper ref. 16)

DEFAULT_MATERIALS = (
    ("hookean", {}),
    ("neo-hookean", {}),
    ("mooney-rivlin", {"C01_over_C10": 0.1}),
    ("gent", {"J_m": 30.0}),
)
MAP_KEYS = ("r_c", "mu_s", "materials", "r_m", "rtol", "mark")
MAX_MAP_POINTS = 1_000_000
OUTCOMES = ("holds", "cannot_hold", "beyond_limit", "not_realizable", "failed")
MAP_COLUMNS = [
    "material",
    "r_c",
    "mu_s",
    "outcome",
    "mu_rest",
    "T_release_T0",
    "r_h",
    "R_h",
    "R_rim",
    "T_release_N_per_m",
    "edge_force_N",
]
_MODEL_PARAMS = {"mooney-rivlin": ("C01_over_C10",), "gent": ("J_m",)}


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
        return None if not u else 4.0 * u["shear_modulus_MPa"] * 1e6 * u["thickness_mm"] * 1e-3


@dataclass
class MapResult:
    """Arrays of shape ``(len(mu_s), len(r_c))`` per material label."""

    spec: MapSpec
    labels: list[str]
    data: dict[str, dict] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)
    marks: dict[str, dict] = field(default_factory=dict)  # values at spec.mark


def material_label(model: str, params: dict) -> str:
    return repr(get_material(model, **params))


# ----------------------------------------------------------------------------- parsing


def parse_values(where: str, spec, errs: list, *, positive=False, lo=None, hi=None):
    """A list of numbers, or ``{from, to, num[, scale]}``; appends problems to ``errs``."""
    from .sweep import range_values  # one grammar for [grid] and [map]

    vals = range_values(where, spec, errs) if isinstance(spec, dict) else spec
    if vals is None:
        return None
    if not isinstance(vals, list) or not vals:
        errs.append(f"{where} = {_fmt(spec)}: must be a non-empty list or {{ from, to, num }}")
        return None
    out = []
    for v in vals:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            errs.append(f"{where} = {_fmt(spec)}: every value must be a finite number")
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


def _fmt(v) -> str:
    s = repr(v)
    return s if len(s) <= 60 else s[:57] + "..."


def parse_map(table, errs: list, units: dict | None) -> MapSpec | None:
    """Validate the ``[map]`` table; problems go to ``errs`` as ``map.key ...`` lines."""
    import difflib

    if not isinstance(table, dict):
        errs.append(f"map = {_fmt(table)}: must be a table [map]")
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
    if isinstance(r_m, bool) or not isinstance(r_m, (int, float)) or not r_m > 1.0:
        errs.append(f"map.r_m = {_fmt(r_m)}: must be a number > 1 (coin radii)")
    elif not math.isfinite(r_m):
        errs.append(f"map.r_m = {_fmt(r_m)}: must be finite")
    rtol = table.get("rtol", 1e-8)
    if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) or not 1e-12 <= rtol <= 1e-3:
        errs.append(f"map.rtol = {_fmt(rtol)}: must be a number in [1e-12, 1e-3]")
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
            errs.append(f"map.mark = {_fmt(mark)}: must be [r_c, mu_s] with 0 < r_c < 1")
        else:
            mark = (float(mark[0]), float(mark[1]))
    if len(errs) > n0:
        return None
    return MapSpec(rc, mu, mats, float(r_m), float(rtol), units, mark)


def _parse_materials(v, errs):
    import difflib

    if not isinstance(v, list) or not v:
        errs.append(
            f"map.materials = {_fmt(v)}: must be a non-empty list of names or "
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
                errs.append(f"{where} = {_fmt(m)}: needs model = one of {', '.join(MATERIALS)}")
                continue
        else:
            errs.append(f"{where} = {_fmt(m)}: must be a material name or a table")
            continue
        if model not in MATERIALS:
            s = difflib.get_close_matches(model, list(MATERIALS), n=1, cutoff=0.6)
            hint = f" (did you mean '{s[0]}'?)" if s else ""
            errs.append(f"{where} = {model!r}: must be one of {', '.join(MATERIALS)}{hint}")
            continue
        for k, x in params.items():
            if k not in _MODEL_PARAMS.get(model, ()):
                allowed = ", ".join(_MODEL_PARAMS.get(model, ())) or "none"
                errs.append(f"{where}.{k}: not a parameter of {model!r} (allowed: {allowed})")
                break
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                errs.append(f"{where}.{k} = {_fmt(x)}: must be a number")
                break
        else:
            try:
                get_material(model, **params)
            except CtrtError as e:
                errs.append(f"{where}: {e}")
                continue
            if model == "mooney-rivlin" and not params:
                params = {"C01_over_C10": 0.1}
            if model == "gent" and not params:
                params = {"J_m": 30.0}
            out.append((model, {k: float(x) for k, x in params.items()}))
    labels = [material_label(*m) for m in out]
    if len(set(labels)) != len(labels):
        errs.append("map.materials: lists the same material twice")
    return tuple(out)


# ----------------------------------------------------------------------------- solving


def _batch(rc, mu, mat, r_m, rtol):
    """release_tension_batch, splitting the batch when the shared-step integrator gives up
    (it can, for elements next to a locking stretch); single points fall back to the
    scalar solver. Adds ``failed`` (bool array)."""
    from .batch import release_tension_batch

    try:
        out = release_tension_batch(rc, mu, material=mat, r_m=r_m, rtol=rtol)
        out["failed"] = np.zeros(rc.shape, bool)
        return out
    except SolverError:
        if rc.size > 1:
            cols = np.unique(rc)
            if cols.size > 1:
                cut = rc < cols[cols.size // 2]
            else:
                cut = np.arange(rc.size) < rc.size // 2
            a = _batch(rc[cut], mu[cut], mat, r_m, rtol)
            b = _batch(rc[~cut], mu[~cut], mat, r_m, rtol)
            out = {}
            for k in a:
                v = np.empty(rc.shape, dtype=a[k].dtype)
                v[cut], v[~cut] = a[k], b[k]
                out[k] = v
            return out
    return _scalar_point(float(rc[0]), float(mu[0]), mat, r_m, rtol)


def _scalar_point(rc, mu, mat, r_m, rtol):
    from .equilibrium import equilibrium, release_state
    from .errors import NoEquilibriumError

    one = {k: np.array([np.nan]) for k in ("T_release", "mu_rest", "r_h", "R_h")}
    one.update(r_c=np.array([rc]), mu_s=np.array([mu]))
    one["holds"], one["failed"] = np.array([False]), np.array([False])
    try:
        one["mu_rest"][0] = equilibrium(rc, 0.0, material=mat, r_m=r_m, rtol=rtol).mu_c
        s = release_state(rc, mu, material=mat, r_m=r_m, rtol=rtol)
        one["T_release"][0], one["r_h"][0], one["R_h"][0] = s.T_ext, s.r_h, s.R_h
        one["holds"][0] = True
    except NoEquilibriumError:
        one["holds"][0] = bool(one["mu_rest"][0] <= mu)
    except CtrtError:
        one["failed"][0] = True
    return one


def rim_radius(mat: Material, r_h, R_h, r_m: float, rtol: float = 1e-8):
    """Deformed radius ``R(r_m)`` of the held edge (coin radii) for states with hole
    ``(r_h, R_h)``: region 3 integrated from the hole, vectorised (nan stays nan)."""
    from . import integrate

    r_h = np.asarray(r_h, dtype=float)
    R_h = np.asarray(R_h, dtype=float)
    out = np.full(r_h.shape, np.nan)
    ok = np.isfinite(r_h) & np.isfinite(R_h) & (r_h > 0) & (r_h < r_m)
    if not ok.any():
        return out
    rh, Rh = r_h[ok], R_h[ok]
    if mat.name == "hookean":
        from . import hookean as hk

        A3, B3 = hk.region3_coeffs(rh, Rh)
        out[ok] = A3 * r_m + B3 / r_m
        return out
    q = Rh / rh
    t_end = np.log(r_m / rh)

    def f(s, y):
        a, b = y
        W1, W2, W11, W12 = mat.derivs(a, b)
        return (t_end * (W2 - W1 - W12 * (a - b)) / W11, t_end * (a - b))

    _, b = integrate.solve_batch(f, (mat.l1_free_vec(q), q.copy()), rtol, 1e-6 * rtol)
    out[ok] = b * r_m
    return out


def release_map(r_c, mu_s, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8):
    """The map for one material on the grid ``r_c`` (columns) x ``mu_s`` (rows).

    Returns a dict of ``(len(mu_s), len(r_c))`` arrays: ``r_c, mu_s, T_release`` (T0, nan
    unless ``outcome == "holds"``), ``mu_rest`` (``mu_c`` at rest), ``r_h, R_h, R_rim``
    (coin radii, at release) and ``outcome`` (strings, see :data:`OUTCOMES`).
    """
    mat = get_material(material)
    R, M = np.meshgrid(np.asarray(r_c, float), np.asarray(mu_s, float))
    L = 1.0 / R
    with np.errstate(all="ignore"):
        top = np.asarray(mat.derivs(L, L)[0], dtype=float) * np.ones_like(L)
    locked = ~np.isfinite(top)
    shape = R.shape
    res = {k: np.full(shape, np.nan) for k in ("T_release", "mu_rest", "r_h", "R_h", "R_rim")}
    outcome = np.full(shape, "beyond_limit", dtype=object)
    free = ~locked
    if free.any():
        b = _batch(R[free], M[free], mat, r_m, rtol)
        for k in ("T_release", "mu_rest", "r_h", "R_h"):
            res[k][free] = b[k]
        T = b["T_release"]
        holds_at_rest = b["mu_rest"] <= b["mu_s"]
        oc = np.where(
            b["failed"],
            "failed",
            np.where(
                ~holds_at_rest,
                "cannot_hold",
                np.where(np.isfinite(T), "holds", "not_realizable"),
            ),
        )
        outcome[free] = oc
        res["R_rim"][free] = rim_radius(mat, b["r_h"], b["R_h"], r_m, rtol)
    res["T_release"] = np.where(outcome == "holds", res["T_release"], np.nan)
    res.update(r_c=R, mu_s=M, outcome=outcome)
    return res


def compute_map(spec: MapSpec) -> MapResult:
    """Solve the map for every material of ``spec``; timings in ``MapResult.seconds``."""
    res = MapResult(spec, [])
    for model, params in spec.materials:
        mat = get_material(model, **params)
        label = repr(mat)
        t = time.perf_counter()
        d = release_map(spec.r_c, spec.mu_s, material=mat, r_m=spec.r_m, rtol=spec.rtol)
        res.seconds[label] = time.perf_counter() - t
        T0 = spec.T0_N_per_m
        if T0 is not None:
            d["T_release_N_per_m"] = d["T_release"] * T0
            d["edge_force_N"] = (
                d["T_release"]
                * T0
                * 2.0
                * math.pi
                * d["R_rim"]
                * spec.units["coin_radius_mm"]
                * 1e-3
            )
        res.labels.append(label)
        res.data[label] = d
        if spec.mark is not None:
            m = release_map(
                [spec.mark[0]], [spec.mark[1]], material=mat, r_m=spec.r_m, rtol=spec.rtol
            )
            m = {k: v[0, 0] for k, v in m.items()}
            if T0 is not None:
                m["edge_force_N"] = (
                    m["T_release"]
                    * T0
                    * 2
                    * math.pi
                    * m["R_rim"]
                    * spec.units["coin_radius_mm"]
                    * 1e-3
                )
            res.marks[label] = m
    return res


# ----------------------------------------------------------------------------- writing


def _cell(v) -> str:
    if isinstance(v, str):
        return v
    v = float(v)
    return "" if not math.isfinite(v) else repr(v)


def write_map_csv(res: MapResult, path: Path) -> None:
    """One row per (material, r_c, mu_s); empty cells where a quantity is undefined."""
    import csv

    keys = [{"T_release_T0": "T_release"}.get(c, c) for c in MAP_COLUMNS[1:]]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(MAP_COLUMNS)
        for label in res.labels:
            d = res.data[label]
            n_mu, n_rc = d["r_c"].shape
            for i in range(n_mu):
                for j in range(n_rc):
                    w.writerow([label] + [_cell(d[k][i, j]) if k in d else "" for k in keys])


_TITLES = {
    "hookean": "Hookean (paper Eq. 5)",
    "neo-hookean": "neo-Hookean (paper Eq. 21)",
    "mooney-rivlin": "Mooney-Rivlin, $C_{{01}}/C_{{10}}$ = {C01_over_C10:g}",
    "gent": "Gent, $J_m$ = {J_m:g}",
}


def _title(model: str, params: dict) -> str:
    return _TITLES.get(model, model).format(**params)


def lock_radius(mat: Material) -> float | None:
    """Smallest ``r_c`` whose stretch on the coin the material can take (None: no limit)."""
    with np.errstate(all="ignore"):
        ok = [math.isfinite(mat.W1(1.0 / r, 1.0 / r)) for r in (1e-3, 0.999)]
    if ok[0] or not ok[1]:
        return None
    lo, hi = 1e-3, 0.999  # W1 not finite at lo, finite at hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        with np.errstate(all="ignore"):
            fin = math.isfinite(mat.W1(1.0 / mid, 1.0 / mid))
        lo, hi = (lo, mid) if fin else (mid, hi)
    return hi


def plot_map(res: MapResult, path: Path) -> None:
    """Filled contours of the release tension, one panel per material."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    spec = res.spec
    n = len(res.labels)
    ncol = 1 if n == 1 else 2
    nrow = math.ceil(n / ncol)
    fig, axs = plt.subplots(
        nrow,
        ncol,
        figsize=(6.0 * ncol + 1.6, 4.6 * nrow + 1.6),
        squeeze=False,
        sharex=True,
        sharey=True,
        layout="constrained",
    )
    finite = [d["T_release"] for d in res.data.values() if np.isfinite(d["T_release"]).any()]
    tmax = max((float(np.nanmax(t)) for t in finite), default=0.1)
    step = 0.025 if tmax <= 0.3 else 0.05
    top = step * math.ceil(tmax / step - 1e-9)
    levels = np.linspace(0.0, top, int(round(top / step)) * 2 + 1)
    line_levels = levels[::2][1:]
    rc = np.asarray(spec.r_c)
    mus = np.asarray(spec.mu_s)
    mu_lo, mu_hi = float(mus.min()), float(mus.max())
    cmap = plt.get_cmap("viridis")
    cf = None
    grey, orange, dark = "#bdbdbd", "#f6c9a3", "#555555"
    T0 = spec.T0_N_per_m
    for k, label in enumerate(res.labels):
        ax = axs[k // ncol][k % ncol]
        model, params = spec.materials[k]
        mat = get_material(model, **params)
        d = res.data[label]
        oc = d["outcome"]
        T = _fill_for_contours(d["T_release"], oc)
        if np.isfinite(T).any() and len(rc) > 1 and len(mus) > 1:
            cf = ax.contourf(rc, mus, T, levels=levels, cmap=cmap)
            cs = ax.contour(rc, mus, T, levels=line_levels, colors="white", linewidths=0.6)
            ax.clabel(cs, fmt="%.3g", fontsize=7, inline_spacing=2)
        _mask_fill(ax, rc, mus, oc == "not_realizable", orange, "xx")
        _mask_fill(ax, rc, mus, oc == "failed", "#ff4d4d", "..")
        # cannot hold at rest: below the curve mu_s = mu_c(r_c, T_ext = 0)
        mu_rest = _column_value(np.where(oc == "beyond_limit", np.nan, d["mu_rest"]))
        has = np.isfinite(mu_rest)
        x, y = rc[has], np.clip(mu_rest[has], mu_lo, mu_hi)
        r_lock = lock_radius(mat)
        if r_lock is not None and r_lock > rc.min():  # mu_rest -> infinity at the lock
            x, y = np.r_[r_lock, x], np.r_[mu_hi, y]
            ax.axvspan(rc.min(), r_lock, facecolor=dark, edgecolor="#2b2b2b", hatch="\\\\")
            ax.text(
                0.5 * (rc.min() + r_lock),
                0.5 * (mu_lo + mu_hi),
                f"no such sheet: stretch $1/r_c$ > {1 / r_lock:.3g}\n"
                "beyond the locking limit of the rubber",
                rotation=90,
                ha="center",
                va="center",
                color="white",
                fontsize=8,
            )
        ax.fill_between(x, mu_lo, y, facecolor=grey, edgecolor="#7a7a7a", hatch="///", lw=0)
        ax.plot(x, np.where(y > mu_lo, y, np.nan), color="black", lw=1.3)
        # the paper's practical range of stretches and the friction of latex on aluminium
        ax.axvspan(*PAPER_RC_RANGE, facecolor="none", edgecolor="#d62728", lw=1.4, ls="--")
        ax.text(
            0.5 * sum(PAPER_RC_RANGE),
            0.975,
            "paper's range $0.2 < r_c < 0.5$",
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="top",
            fontsize=8,
            color="#d62728",
            bbox=dict(facecolor="white", alpha=0.8, edgecolor="none", pad=1.0),
        )
        if mu_lo <= PAPER_MU_LATEX_AL <= mu_hi:
            ax.axhline(PAPER_MU_LATEX_AL, color="#ff7f0e", ls="-.", lw=1.6)
            ax.text(
                rc.max() - 0.01 * (rc.max() - rc.min()),
                PAPER_MU_LATEX_AL + 0.01 * (mu_hi - mu_lo),
                "latex on aluminium: $\\mu$ up to 1.1",
                ha="right",
                va="bottom",
                fontsize=8,
                color="#c55a00",
                bbox=dict(facecolor="white", alpha=0.8, edgecolor="none", pad=1.0),
            )
        title = _title(model, params)
        if spec.mark is not None:
            mr, mm = spec.mark
            ax.plot(mr, mm, marker="*", ms=13, mfc="#ff2fb0", mec="white", mew=0.8, zorder=5)
            title += "\n" + _mark_text(res.marks.get(label), T0)
        ax.set_title(title, fontsize=9.5)
        ax.set_xlim(rc.min(), rc.max())
        ax.set_ylim(mu_lo, mu_hi)
        if k + ncol >= n:
            ax.set_xlabel("$r_c$: material radius on the coin's edge (coin radii)")
            ax.tick_params(labelbottom=True)
        if k % ncol == 0:
            ax.set_ylabel("static friction of rubber on coin $\\mu_s$")
        with np.errstate(divide="ignore"):
            sec = ax.secondary_xaxis("top", functions=(_inv, _inv))
        sec.set_xticks([t for t in (1.5, 2, 2.5, 3, 4, 5, 7, 10) if rc.min() <= 1 / t <= rc.max()])
        sec.tick_params(labelsize=8)
        if k < ncol:
            sec.set_xlabel("stretch on top of the coin $1/r_c$", fontsize=9)
    for k in range(n, nrow * ncol):
        axs[k // ncol][k % ncol].set_visible(False)
    if cf is not None:
        cb = fig.colorbar(cf, ax=axs, shrink=0.85, pad=0.01, aspect=30)
        cb.set_label("edge tension that releases the coin, $T_{ext}/T_0$   ($T_0 = 4 G h_0$)")
        if T0 is not None:
            sec = cb.ax.secondary_yaxis("left", functions=(lambda t: t * T0, lambda s: s / T0))
            sec.set_ylabel(f"in N/m  ($T_0$ = {T0:.4g} N/m)", labelpad=2)
    handles = [
        Patch(facecolor=grey, edgecolor="#7a7a7a", hatch="///", label="cannot hold at rest"),
        Line2D([], [], color="black", lw=1.3, label="$\\mu_s = \\mu_c$ at rest"),
    ]
    if any((d["outcome"] == "not_realizable").any() for d in res.data.values()):
        handles.append(
            Patch(
                facecolor=orange,
                hatch="xx",
                label="holds, but the release state is not "
                "realizable (Hookean fold with $R' \\geq 0$)",
            )
        )
    if any((d["outcome"] == "failed").any() for d in res.data.values()):
        handles.append(Patch(facecolor="#ff4d4d", hatch="..", label="solver failed"))
    if spec.mark is not None:
        handles.append(
            Line2D(
                [],
                [],
                marker="*",
                ls="",
                ms=12,
                mfc="#ff2fb0",
                mec="white",
                label=f"$r_c$ = {spec.mark[0]:g}, $\\mu_s$ = {spec.mark[1]:g}",
            )
        )
    fig.legend(
        handles=handles, loc="outside lower center", ncol=len(handles), fontsize=8.5, frameon=False
    )
    sub = f"Held edge at material radius $r_m$ = {spec.r_m:g} coin radii"
    if spec.units:
        u = spec.units
        sub += (
            f";  $G$ = {u['shear_modulus_MPa']:g} MPa, $h_0$ = {u['thickness_mm']:g} mm, "
            f"coin radius {u['coin_radius_mm']:g} mm; the pull on the held edge (N) is in map.csv"
        )
    fig.suptitle(
        "Will the trick work?   Colour: the pocket holds the coin, and pushing until the edge"
        " tension reaches the colour releases it.\nGrey: the friction is too low, the rubber"
        " slips over the coin's edge at once and no pocket forms.\n" + sub + ".",
        fontsize=10,
    )
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _inv(x):
    x = np.asarray(x, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(x > 1e-6, 1.0 / np.maximum(x, 1e-6), 1e6)


def _mark_text(m, T0) -> str:
    if m is None or m["outcome"] != "holds":
        what = {"cannot_hold": "cannot hold", "beyond_limit": "no such sheet"}
        return "at the star: " + what.get(m["outcome"] if m else "", "no release state")
    t = f"at the star: release at {m['T_release']:.3g} $T_0$"
    if T0 is not None:
        t += f" = {m['T_release'] * T0:.3g} N/m, edge pull {m['edge_force_N']:.3g} N"
    return t


def _fill_for_contours(T, oc):
    """``T_release`` ready for contourf: 0 where the pocket cannot hold (it goes to 0 at
    that boundary), and the nearest value along ``mu_s`` under a hatched region, so that
    colour and hatching meet without a gap; the hatching is drawn on top."""
    T = np.where(oc == "cannot_hold", 0.0, T)
    for j in range(T.shape[1]):
        col = T[:, j]
        fin = np.flatnonzero(np.isfinite(col))
        if fin.size and fin.size < col.size:
            near = fin[np.abs(np.arange(col.size)[:, None] - fin[None, :]).argmin(axis=1)]
            keep = (oc[:, j] == "not_realizable") | (oc[:, j] == "failed")
            T[:, j] = np.where(keep, col[near], col)
    return T


def _column_value(a):
    """The first finite value in each column (``mu_rest`` depends on ``r_c`` alone)."""
    fin = np.isfinite(a)
    first = np.argmax(fin, axis=0)
    v = a[first, np.arange(a.shape[1])]
    return np.where(fin.any(axis=0), v, np.nan)


def _mask_fill(ax, rc, mus, mask, color, hatch):
    if not mask.any() or min(mask.shape) < 2:
        return
    from matplotlib.colors import ListedColormap

    ax.contourf(
        rc,
        mus,
        mask.astype(float),
        levels=[0.5, 1.5],
        cmap=ListedColormap([color]),
        hatches=[hatch],
    )
