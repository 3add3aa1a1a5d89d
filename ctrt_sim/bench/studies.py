"""The studies of ``ctrt-sim bench``: what accuracy costs in time, measured side by side.

1. ``equilibrium``: one neo-Hookean equilibrium at several states (one near
   ``T_max``): ctrt-sim's phase-plane shooting (nothing cached; and from a guess), its
   batch form, the peers a user would write instead (the paper's nested
   shooting over ``solve_ivp`` RK45/DOP853/LSODA and over CVODE Adams/BDF, a
   ``solve_bvp`` formulation; :mod:`ctrt_sim.bench.peers`) and the Hookean
   closed form as the speed floor; tolerances 1e-3 to 1e-11.
2. ``integrators``: the region-2 ODE alone, with each integrator considered
   (ctrt-sim's float DOP853, scikit-sundae CVODE Adams/BDF, ``odeint``/LSODA,
   ``solve_ivp`` DOP853).
3. ``stepping``: error in the release and ejection times against ``push.dt``
   and the solver tolerance, quasi-static and rate-dependent (IDA).
4. ``scenes``: the classic scene end to end for every material.

Errors are relative, against a reference computed once at ``rtol = 1e-12``
(itself checked against an independent energy minimisation in the tests, to
~1e-11). Times are medians over repeats after a warm-up. Every study returns
a list of row dicts; :mod:`ctrt_sim.bench` writes them.
"""

from __future__ import annotations

import math
import os
import platform
import statistics
import sys
import time

from .._resources import scenario_path
from ..errors import CtrtError
from ..model import _dop853, _general
from ..model import shooting as sh
from ..model.batch import equilibrium_batch
from ..model.catalog import shipped
from ..model.equilibrium import T_max, equilibrium
from ..model.materials import NeoHookean
from ..sim._schema import read_toml
from ..sim.scene import scene_from_dict
from ..sim.stepper import simulate
from . import peers

STATES = [(0.5, 0.1), (0.2, 0.1), ("hard", 0.4)]  # ("hard", r_c): T_ext = 0.999 T_max
RTOLS_FULL = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
RTOLS_QUICK = [1e-4, 1e-6, 1e-8, 1e-10]


BLOCK_S = 0.01  # a timed block lasts about this long (short calls are repeated within it)
PEER_REPEATS = 5  # the peers (0.01-1 s a solve) are timed over repeats / PEER_REPEATS blocks


def _median_time(fn, repeats, first=None):
    """Median seconds per call over ``repeats`` blocks, after a warm-up call (unless the
    caller has just made one and says how long it took: ``first``, s)."""
    if first is None:
        t = time.perf_counter()
        fn()  # warm-up
        first = time.perf_counter() - t
    inner = max(1, int(BLOCK_S / max(first, 1e-7)))
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(inner):
            fn()
        ts.append((time.perf_counter() - t) / inner)
    return statistics.median(ts)


def _rel_err(got, ref):
    return max(abs(got[k] / ref[k] - 1.0) for k in ("r_h", "R_h", "mu_c"))


def machine_info(repeats: int) -> dict:
    """The machine, the library versions and the repeat count (the header of every table)."""
    import numpy
    import scipy

    try:
        from importlib.metadata import version

        sund = version("scikit-sundae")
    except Exception:  # noqa: BLE001
        sund = "?"
    return {
        "machine": platform.machine(),
        "processor": _cpu_model(),
        "cpus": os.cpu_count(),
        "load_avg_1min": f"{os.getloadavg()[0]:.2f}" if hasattr(os, "getloadavg") else "?",
        "python": sys.version.split()[0],
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "scikit-sundae": sund,
        "repeats": repeats,
        "date": time.strftime("%Y-%m-%d %H:%M"),
    }


def _cpu_model() -> str:
    """The processor's name (Linux: /proc/cpuinfo), else what platform says."""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip().replace(",", " ")
    except OSError:
        pass
    return platform.processor() or "?"


def _states():
    out = []
    for a, b in STATES:
        if a == "hard":
            out.append((b, 0.999 * T_max(b, rtol=1e-12), "near T_max"))
        else:
            out.append((a, b, ""))
    return out


def _keys(e):
    return {"r_h": e.r_h, "R_h": e.R_h, "mu_c": e.mu_c}


def _methods(r_c, T, q_ref, quick, nb=1000):
    """``[(name, fn(rtol) -> {r_h, R_h, mu_c}, states per call)]`` for one state."""
    import numpy as np

    def batch(rt):
        o = equilibrium_batch(np.full(nb, r_c), np.full(nb, T), rtol=rt)
        return {k: float(o[k][0]) for k in ("r_h", "R_h", "mu_c")}

    def cold(rt, **kw):  # a single call: nothing cached from the previous repeat
        _general.clear_caches()
        return _keys(equilibrium(r_c, T, rtol=rt, **kw))

    out = [
        ("ctrt-sim shooting", cold, 1),
        ("ctrt-sim, guess 1e-4 off", lambda rt: cold(rt, q_guess=q_ref * (1 + 1e-4)), 1),
        (f"ctrt-sim batch (per state, {nb} at once)", batch, nb),
        (
            "paper: solve_ivp DOP853",
            lambda rt: peers.paper_shooting(r_c, T, rtol=rt, method="DOP853"),
            1,
        ),
        ("solve_bvp", lambda rt: peers.solve_bvp_formulation(r_c, T, tol=rt), 1),
    ]
    if not quick:
        for name, m in (("RK45", "RK45"), ("LSODA", "LSODA")):
            out.append(
                (
                    f"paper: solve_ivp {name}",
                    lambda rt, m=m: peers.paper_shooting(r_c, T, rtol=rt, method=m),
                    1,
                )
            )
        for m in ("Adams", "BDF"):
            out.append(
                (
                    f"paper: CVODE {m}",
                    lambda rt, m=m: peers.cvode_shooting(r_c, T, rtol=rt, method=m),
                    1,
                )
            )
    return out


def _row(label, name, rt, err, t, note=""):
    return dict(
        study="equilibrium", state=label, method=name, tol=rt, error=err, time_s=t, note=note
    )


def study_equilibrium(quick: bool, repeats: int) -> list[dict]:
    """Rows: method, state, tolerance, error, median time (s).

    Parameters
    ----------
    quick : bool
        Fewer states and tolerances.
    repeats : int
        Repeats of each timing.

    Returns
    -------
    list of dict
    """
    rtols = RTOLS_QUICK if quick else RTOLS_FULL
    states = _states() if not quick else [_states()[0], _states()[2]]
    rows = []
    for r_c, T, tag in states:
        e = equilibrium(r_c, T, rtol=1e-12)
        ref = _keys(e)
        label = f"r_c={r_c:g}, T_ext={T:.4g}" + (f" ({tag})" if tag else "")
        for name, fn, per in _methods(r_c, T, e.q, quick):
            peer = name.startswith(("paper", "solve_bvp"))
            for rt in rtols:
                if quick and name.startswith("paper") and rt < 1e-9:
                    continue
                try:
                    t0 = time.perf_counter()
                    got = fn(rt)
                    first = time.perf_counter() - t0
                    reps = max(1, repeats // PEER_REPEATS) if peer else repeats
                    t = _median_time(lambda fn=fn, rt=rt: fn(rt), reps, first) / per
                except CtrtError as ex:
                    rows.append(_row(label, name, rt, math.nan, math.nan, str(ex)[:80]))
                    continue
                rows.append(_row(label, name, rt, _rel_err(got, ref), t))
        # the Hookean closed form: the speed floor (a different model, so no error)
        t = _median_time(
            lambda r_c=r_c, T=T: equilibrium(r_c, min(T, 0.1), material="hookean"), repeats
        )
        rows.append(
            _row(label, "Hookean closed form (floor)", math.nan, math.nan, t, "speed floor")
        )
    return rows


def study_integrators(quick: bool, repeats: int) -> list[dict]:
    """The region-2 ODE (neo-Hookean, r_c = 0.3, q = 2) with each integrator.

    Parameters
    ----------
    quick : bool
        Fewer tolerances.
    repeats : int
        Repeats of each timing.

    Returns
    -------
    list of dict
    """
    import numpy as np
    from scipy.integrate import odeint, solve_ivp

    f = sh._rhs2(NeoHookean())
    q, b1 = 2.0, 1 / 0.3
    y0 = (q**-0.5, 0.0, 0.0)
    ref = _dop853.solve(f, q, b1, y0, rtol=1e-13, atol=1e-16).y

    def err(y):
        return max(abs(a / b - 1) for a, b in zip(y, ref, strict=True))

    def cvode(method, rt):
        from sksundae.cvode import CVODE

        def rhs(t, y, yp):
            yp[:] = f(t, y)

        s = CVODE(rhs, method=method, rtol=rt, atol=rt * 1e-6)
        return s.solve(np.array([q, b1]), np.array(y0)).y[-1]

    cands = {
        "ctrt-sim DOP853 (floats)": lambda rt: _dop853.solve(f, q, b1, y0, rt, rt * 1e-6).y,
        "CVODE Adams": lambda rt: cvode("Adams", rt),
        "CVODE BDF": lambda rt: cvode("BDF", rt),
        "odeint (LSODA)": lambda rt: odeint(
            lambda y, t: f(t, y), y0, [q, b1], rtol=rt, atol=rt * 1e-6
        )[-1],
        "solve_ivp DOP853": lambda rt: solve_ivp(
            f, (q, b1), y0, method="DOP853", rtol=rt, atol=rt * 1e-6
        ).y[:, -1],
    }
    rows = []
    for name, fn in cands.items():
        for rt in RTOLS_QUICK if quick else RTOLS_FULL:
            t = _median_time(lambda fn=fn, rt=rt: fn(rt), repeats)
            rows.append(
                dict(
                    study="integrators",
                    state="region 2, r_c=0.3, q=2",
                    method=name,
                    tol=rt,
                    error=err(fn(rt)),
                    time_s=t,
                    note="",
                )
            )
    return rows


def study_stepping(quick: bool) -> list[dict]:
    """Release and ejection times against dt and rtol, quasi-static and with IDA."""

    def scene(dt, rtol, drag):
        d = {
            "sheet": {"r_c": 0.4},
            "friction": {"static": 0.6, "kinetic": 0.45},
            "push": {"dt": dt, "steps": [{"ramp_to": 0.16, "duration": 1.6}]},
            "solver": {"rtol": rtol},
        }
        if drag:
            d["slip"] = {"drag": drag}
        return scene_from_dict(d)

    rows = []
    for model, drag in (("quasi-static", None), ("rate-dependent (IDA)", 0.2)):
        ref = simulate(scene(0.01, 1e-11, drag))
        t_rel, t_ej = ref.first("slip_start").t, ref.first("ejection").t
        dts = [0.1, 0.03, 0.01] if quick else [0.2, 0.1, 0.05, 0.02, 0.01, 0.005]
        rts = [1e-4, 1e-6, 1e-8] if quick else [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9]
        for dt in dts:
            for rt in (1e-8,):
                t0 = time.perf_counter()
                r = simulate(scene(dt, rt, drag))
                el = time.perf_counter() - t0
                rows.append(
                    dict(
                        study="stepping",
                        model=model,
                        dt=dt,
                        rtol=rt,
                        release_err_s=abs(r.first("slip_start").t - t_rel),
                        ejection_err_s=abs(r.first("ejection").t - t_ej),
                        time_s=el,
                    )
                )
        for rt in rts:
            t0 = time.perf_counter()
            r = simulate(scene(0.02, rt, drag))
            el = time.perf_counter() - t0
            rows.append(
                dict(
                    study="stepping",
                    model=model,
                    dt=0.02,
                    rtol=rt,
                    release_err_s=abs(r.first("slip_start").t - t_rel),
                    ejection_err_s=abs(r.first("ejection").t - t_ej),
                    time_s=el,
                )
            )
    return rows


def study_scenes(repeats: int) -> list[dict]:
    """The classic scene (500 output steps, its cascade, no rendering) per material."""
    raw = read_toml(scenario_path("classic_quarter"))
    raw.pop("output", None)
    raw.pop("units", None)
    rows = []
    for mat in shipped():
        model = mat.name
        d = dict(raw)
        d["material"] = {"model": model, **mat.params()}
        d["friction"] = {"static": 0.6, "kinetic": 0.45}
        sc = scene_from_dict(d)
        t = _median_time(lambda sc=sc: simulate(sc), repeats)
        r = simulate(sc)
        rows.append(
            dict(
                study="scenes",
                material=model,
                output_steps=len(r.rows),
                events=" ".join(e.kind for e in r.events),
                time_s=t,
            )
        )
    base = rows[0]["time_s"]
    for r in rows:
        r["ratio_to_hookean"] = r["time_s"] / base
    return rows
