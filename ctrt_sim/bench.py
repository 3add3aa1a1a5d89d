"""What accuracy costs in time: the work-precision study behind ``ctrt-sim bench``.

Five studies, each written as a CSV table and a log-log plot under the output folder:

1. ``equilibrium``: one neo-Hookean equilibrium at several states (one near
   ``T_max``): ctrt-sim's phase-plane shooting (cold and warm-started), its
   batch form, the peers a user would write instead (the paper's nested
   shooting over ``solve_ivp`` RK45/DOP853/LSODA and over CVODE Adams/BDF, a
   ``solve_bvp`` formulation; :mod:`ctrt_sim.peers`) and the Hookean closed
   form as the speed floor; tolerances 1e-3 to 1e-11.
2. ``integrators``: the region-2 ODE alone, with each integrator considered
   (ctrt-sim's float DOP853, scikit-sundae CVODE Adams/BDF, ``odeint``/LSODA,
   ``solve_ivp`` DOP853).
3. ``stepping``: error in the release and ejection times against ``push.dt``
   and the solver tolerance, quasi-static and rate-dependent (IDA).
4. ``scenes``: the classic scene end to end for every material.
5. ``sweep_scaling``: a small sweep of full pushes on one worker and on two.

Errors are relative, against a reference computed once at ``rtol = 1e-12``
(itself checked against an independent energy minimisation in the tests, to
~1e-11). Times are medians over repeats after a warm-up.
"""

from __future__ import annotations

import csv
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

STATES = [(0.5, 0.1), (0.2, 0.1), ("hard", 0.4)]  # ("hard", r_c): T_ext = 0.999 T_max
RTOLS_FULL = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
RTOLS_QUICK = [1e-4, 1e-6, 1e-8, 1e-10]


def _median_time(fn, repeats):
    fn()  # warm-up
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def _rel_err(got, ref):
    return max(abs(got[k] / ref[k] - 1.0) for k in ("r_h", "R_h", "mu_c"))


def machine_info(repeats: int) -> dict:
    import numpy
    import scipy

    try:
        from importlib.metadata import version

        sund = version("scikit-sundae")
    except Exception:  # noqa: BLE001
        sund = "?"
    return {
        "machine": platform.machine(),
        "processor": platform.processor() or "?",
        "cpus": os.cpu_count(),
        "python": sys.version.split()[0],
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "scikit-sundae": sund,
        "repeats": repeats,
    }


def _states():
    import ctrt_sim as cs

    out = []
    for a, b in STATES:
        if a == "hard":
            out.append((b, 0.999 * cs.T_max(b, rtol=1e-12), "near T_max"))
        else:
            out.append((a, b, ""))
    return out


def study_equilibrium(quick: bool, repeats: int) -> list[dict]:
    """Rows: method, state, tolerance, error, median time (s)."""
    import numpy as np

    import ctrt_sim as cs
    from ctrt_sim import peers
    from ctrt_sim.batch import equilibrium_batch

    rtols = RTOLS_QUICK if quick else RTOLS_FULL
    states = _states()[:2] + _states()[2:] if not quick else [_states()[0], _states()[2]]
    rows = []
    for r_c, T, tag in states:
        e = cs.equilibrium(r_c, T, rtol=1e-12)
        ref = {"r_h": e.r_h, "R_h": e.R_h, "mu_c": e.mu_c}
        label = f"r_c={r_c:g}, T_ext={T:.4g}" + (f" ({tag})" if tag else "")

        def ours(rt, r_c=r_c, T=T):
            e = cs.equilibrium(r_c, T, rtol=rt)
            return {"r_h": e.r_h, "R_h": e.R_h, "mu_c": e.mu_c}

        def warm(rt, r_c=r_c, T=T, q=e.q):
            e = cs.equilibrium(r_c, T, rtol=rt, q_guess=q * (1 + 1e-4))
            return {"r_h": e.r_h, "R_h": e.R_h, "mu_c": e.mu_c}

        nb = 1000

        def batch(rt, r_c=r_c, T=T, nb=nb):
            o = equilibrium_batch(np.full(nb, r_c), np.full(nb, T), rtol=rt)
            return {k: float(o[k][0]) for k in ("r_h", "R_h", "mu_c")}

        methods = [
            ("ctrt-sim shooting", ours, 1),
            ("ctrt-sim warm-started", warm, 1),
            (f"ctrt-sim batch (per state, {nb} at once)", batch, nb),
        ]
        peer_list = [
            (
                "paper: solve_ivp DOP853",
                lambda rt, r_c=r_c, T=T: peers.paper_shooting(r_c, T, rtol=rt, method="DOP853"),
            ),
            ("solve_bvp", lambda rt, r_c=r_c, T=T: peers.solve_bvp_formulation(r_c, T, tol=rt)),
        ]
        if not quick:
            peer_list += [
                (
                    "paper: solve_ivp RK45",
                    lambda rt, r_c=r_c, T=T: peers.paper_shooting(r_c, T, rtol=rt, method="RK45"),
                ),
                (
                    "paper: solve_ivp LSODA",
                    lambda rt, r_c=r_c, T=T: peers.paper_shooting(r_c, T, rtol=rt, method="LSODA"),
                ),
                (
                    "paper: CVODE Adams",
                    lambda rt, r_c=r_c, T=T: peers.cvode_shooting(r_c, T, rtol=rt, method="Adams"),
                ),
                (
                    "paper: CVODE BDF",
                    lambda rt, r_c=r_c, T=T: peers.cvode_shooting(r_c, T, rtol=rt, method="BDF"),
                ),
            ]
        methods += [(n, f, 1) for n, f in peer_list]
        for name, fn, per in methods:
            for rt in rtols:
                slow_peer = name.startswith("paper") and rt < 1e-9 and quick
                if slow_peer:
                    continue
                try:
                    got = fn(rt)
                    reps = (
                        repeats
                        if not name.startswith(("paper", "solve_bvp"))
                        else max(1, repeats // 3)
                    )
                    t = _median_time(lambda fn=fn, rt=rt: fn(rt), reps) / per
                    err = _rel_err(got, ref)
                except cs.CtrtError as ex:
                    rows.append(
                        dict(
                            study="equilibrium",
                            state=label,
                            method=name,
                            tol=rt,
                            error=math.nan,
                            time_s=math.nan,
                            note=str(ex)[:80],
                        )
                    )
                    continue
                rows.append(
                    dict(
                        study="equilibrium",
                        state=label,
                        method=name,
                        tol=rt,
                        error=err,
                        time_s=t,
                        note="",
                    )
                )
        # the Hookean closed form: the speed floor (a different model, so no error)
        t = _median_time(
            lambda r_c=r_c, T=T: cs.equilibrium(r_c, min(T, 0.1), material="hookean"), repeats
        )
        rows.append(
            dict(
                study="equilibrium",
                state=label,
                method="Hookean closed form (floor)",
                tol=math.nan,
                error=math.nan,
                time_s=t,
                note="speed floor",
            )
        )
    return rows


def study_integrators(quick: bool, repeats: int) -> list[dict]:
    """The region-2 ODE (neo-Hookean, r_c = 0.3, q = 2) with each integrator."""
    import numpy as np
    from scipy.integrate import odeint, solve_ivp

    from ctrt_sim import integrate
    from ctrt_sim.materials import NeoHookean
    from ctrt_sim.shooting import _rhs2

    f = _rhs2(NeoHookean())
    q, b1 = 2.0, 1 / 0.3
    y0 = (q**-0.5, 0.0, 0.0)
    ref = integrate.solve(f, q, b1, y0, rtol=1e-13, atol=1e-16).y

    def err(y):
        return max(abs(a / b - 1) for a, b in zip(y, ref, strict=True))

    def cvode(method, rt):
        from sksundae.cvode import CVODE

        def rhs(t, y, yp):
            yp[:] = f(t, y)

        s = CVODE(rhs, method=method, rtol=rt, atol=rt * 1e-6)
        return s.solve(np.array([q, b1]), np.array(y0)).y[-1]

    cands = {
        "ctrt-sim DOP853 (floats)": lambda rt: integrate.solve(f, q, b1, y0, rt, rt * 1e-6).y,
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
    from ctrt_sim.scene import scene_from_dict
    from ctrt_sim.simulate import simulate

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
    import tomllib

    from ctrt_sim.scene import scene_from_dict
    from ctrt_sim.simulate import simulate

    root = Path(__file__).resolve().parents[1] / "scenarios" / "classic_quarter.toml"
    raw = tomllib.loads(root.read_text()) if root.exists() else None
    if raw is None:
        raw = {
            "sheet": {"r_c": 0.4},
            "friction": {"static": 0.6, "kinetic": 0.45},
            "push": {
                "dt": 0.005,
                "steps": [
                    {"ramp_to": 0.16, "duration": 1.6},
                    {"hold": 0.5},
                    {"ramp_to": 0.0, "duration": 0.4},
                ],
            },
        }
    raw.pop("output", None)
    raw.pop("units", None)
    rows = []
    for model, params, mu in (
        ("hookean", {}, (0.6, 0.45)),
        ("neo-hookean", {}, (0.6, 0.45)),
        ("mooney-rivlin", {"C01_over_C10": 0.1}, (0.6, 0.45)),
        ("gent", {"J_m": 30.0}, (0.6, 0.45)),
    ):
        d = dict(raw)
        d["material"] = {"model": model, **params}
        d["friction"] = {"static": mu[0], "kinetic": mu[1]}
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


def _write_csv(path: Path, rows: list[dict], info: dict) -> None:
    keys = list(dict.fromkeys(k for r in rows for k in r))
    tmp = path.with_name("." + path.name + ".part")
    with open(tmp, "w", newline="") as fh:
        fh.write("# " + ", ".join(f"{k}={v}" for k, v in info.items()) + "\n")
        w = csv.DictWriter(fh, keys)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)


def _save(fig, path: Path) -> None:
    """Lay out, write under a temporary name, move into place, and free the figure."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    tmp = path.with_name("." + path.stem + ".part.png")
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, path)


def _plot_wp(
    path: Path,
    rows: list[dict],
    title: str,
    info: dict,
    xlabel: str = "achieved relative error (max over r_h, R_h, mu_c)",
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    states = list(dict.fromkeys(r["state"] for r in rows))
    fig, axs = plt.subplots(1, len(states), figsize=(6.5 * len(states), 5.5), squeeze=False)
    for ax, stt in zip(axs[0], states, strict=True):
        sub = [r for r in rows if r["state"] == stt]
        for m in dict.fromkeys(r["method"] for r in sub):
            pts = [r for r in sub if r["method"] == m and math.isfinite(r["time_s"])]
            if m.startswith("Hookean"):
                if pts:
                    ax.axhline(
                        pts[0]["time_s"],
                        color="k",
                        ls=":",
                        lw=1,
                        label=f"{m}: {pts[0]['time_s'] * 1e6:.0f} us",
                    )
                continue
            pts = [r for r in pts if math.isfinite(r["error"])]
            if not pts:
                continue
            err = [max(r["error"], 1e-16) for r in pts]
            (ln,) = ax.loglog(err, [r["time_s"] for r in pts], "o-", ms=4, label=m)
            for r, e in zip(pts, err, strict=True):
                ax.annotate(
                    f"{r['tol']:.0e}",
                    (e, r["time_s"]),
                    fontsize=6,
                    color=ln.get_color(),
                    xytext=(3, 3),
                    textcoords="offset points",
                )
        ax.set(
            xlabel=xlabel,
            ylabel="median wall time per solve (s)",
            title=stt,
        )
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(
        f"{title}  (labels: requested tolerance; {info['cpus']} cpus, "
        f"python {info['python']}, {info['repeats']} repeats)",
        fontsize=10,
    )
    _save(fig, path)


def _plot_stepping(path: Path, rows: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.8))
    styles = {
        ("quasi-static", "release_err_s"): ("o", "-", 9, "none"),
        ("quasi-static", "ejection_err_s"): ("s", "--", 6, "none"),
        ("rate-dependent (IDA)", "release_err_s"): ("^", "-", 5, None),
        ("rate-dependent (IDA)", "ejection_err_s"): ("v", "--", 5, None),
    }
    for model in dict.fromkeys(r["model"] for r in rows):
        by_dt = {r["dt"]: r for r in rows if r["model"] == model and r["rtol"] == 1e-8}
        by_rt = {r["rtol"]: r for r in rows if r["model"] == model and r["dt"] == 0.02}
        for key in ("release_err_s", "ejection_err_s"):
            mk, ls, ms, fc = styles[(model, key)]
            lab = f"{model}: {key.split('_')[0]} time"
            for ax, series in ((a, by_dt), (b, by_rt)):
                xs = sorted(series)
                ax.loglog(
                    xs,
                    [max(series[x][key], 1e-16) for x in xs],
                    marker=mk,
                    ls=ls,
                    ms=ms,
                    mfc=fc,
                    label=lab,
                )
    a.set(
        xlabel="output step push.dt (s)",
        ylabel="|error| in event time (s)",
        title="event times vs output step (solver.rtol = 1e-8)",
    )
    b.set(
        xlabel="solver.rtol",
        ylabel="|error| in event time (s)",
        title="event times vs tolerance (push.dt = 0.02 s)",
    )
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(
        "classic push (r_c = 0.4, mu_s 0.6 / mu_k 0.45); reference: rtol = 1e-11. "
        "Quasi-static: ejection at the release instant, so both errors coincide",
        fontsize=9,
    )
    _save(fig, path)


def run(out: Path, quick: bool = False, log=print) -> list[Path]:
    """Run every study; returns the files written."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    repeats = 5 if quick else 15
    info = machine_info(repeats)
    written = []
    t0 = time.perf_counter()
    log("study 1/5: single equilibrium, all methods ...")
    eq = study_equilibrium(quick, repeats)
    _write_csv(out / "equilibrium.csv", eq, info)
    _plot_wp(out / "equilibrium.png", eq, "neo-Hookean equilibrium: work vs precision", info)
    written += [out / "equilibrium.csv", out / "equilibrium.png"]
    log(f"  done in {time.perf_counter() - t0:.0f} s; study 2/5: integrators ...")
    it = study_integrators(quick, repeats)
    _write_csv(out / "integrators.csv", it, info)
    _plot_wp(
        out / "integrators.png",
        it,
        "region-2 ODE: integrators",
        info,
        xlabel="achieved relative error of the end state (l1, ln(r_h/r), W_1)",
    )
    written += [out / "integrators.csv", out / "integrators.png"]
    log(f"  done in {time.perf_counter() - t0:.0f} s; study 3/5: time stepping ...")
    st = study_stepping(quick)
    _write_csv(out / "stepping.csv", st, info)
    _plot_stepping(out / "stepping.png", st)
    written += [out / "stepping.csv", out / "stepping.png"]
    log(f"  done in {time.perf_counter() - t0:.0f} s; study 4/5: scenes per material ...")
    sc = study_scenes(3 if quick else 5)
    _write_csv(out / "scenes.csv", sc, info)
    written.append(out / "scenes.csv")
    log(
        f"  done in {time.perf_counter() - t0:.0f} s; study 5/5: sweep scaling, 1 and 2 workers ..."
    )
    from .sweep import scaling_benchmark

    sb = scaling_benchmark(workers=(1, 2), n_points=8 if quick else 12)
    rows = [dict(study="sweep scaling", n_points=sb["n_points"], **r) for r in sb["runs"]]
    _write_csv(out / "sweep_scaling.csv", rows, info)
    written.append(out / "sweep_scaling.csv")
    log(f"  done in {time.perf_counter() - t0:.0f} s")
    return written


def main(args) -> int:
    for p in run(Path(args.out), quick=args.quick, log=lambda s: print(s, file=sys.stderr)):
        print(f"wrote {p}")
    return 0
