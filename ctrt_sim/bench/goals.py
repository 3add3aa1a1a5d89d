"""The speed goals, each measured side by side in one run and reported as a ratio.

Every function returns rows ``{goal, measure, value, unit, target, better, met, lo, hi,
repeats, note}``: ``value`` is the median over repeats, ``lo``/``hi`` the smallest and
largest repeat (the spread), and a ratio is taken repeat by repeat from runs
interleaved in time (A, B, A, B, ...), so load from other work on the machine hits
both sides alike. ``met`` is ``yes``/``no`` against ``target`` (``n/a`` where a
goal is only reported).

1. ``solve``: ``ctrt-sim solve 0.4 0.1`` as a process against ``python -c "import numpy"``.
2. ``equilibrium``: one neo-Hookean state at rtol 1e-8 against the paper's method (nested
   ``brentq`` over ``solve_ivp`` RK45) on the same states, requested and matched accuracy;
   rtol 1e-3 against 1e-8; the achieved errors.
3. ``warm start``: integrations and time per stick step of the classic push, as
   ``simulate`` does it against each state solved alone.
4. ``output steps``: the same push at 100 x the output steps.
5. ``animation``: the classic run written with its GIF against without.
6. ``map``: the default map (every shipped material), on one and on two workers.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time

from .._resources import scenario_path
from ..model import _dop853, _general
from ..model.equilibrium import T_max, equilibrium
from ..output.render import make_plan
from ..output.writers import write_run
from ..sim._schema import read_toml
from ..sim.scene import scene_from_dict
from ..sim.stepper import simulate
from . import peers

STATES = [(0.5, 0.1, ""), (0.2, 0.1, ""), (0.4, None, "0.999 T_max")]
PAPER_TARGET = 250.0  # the equilibrium is at least this many times faster than the paper's
LOOSE_TARGET = 0.5  # rtol 1e-3 costs at most this fraction of rtol 1e-8
SOLVE_TARGET = 2.5  # `ctrt-sim solve` costs at most this many bare numpy imports
STEPS_TARGET = 8.0  # 100 x the output steps cost at most this many times the time
MAP_TARGET_S = 15.0  # the 300 x 300 x 4 map, seconds
DESIGN_TARGET_S = 10.0  # the shipped 2-euro design, 61 stretches x 20,000 samples, one core
GIF_TARGET = 4.0  # a run with its GIF costs at most this many times the run without
MATCH_RTOLS = (1e-8, 1e-9, 1e-10, 1e-11)  # the paper's method, tightened to match accuracy


def _row(goal, measure, vals, unit="", target=None, better="low", note=""):
    """A table row from repeat values (the median is the value, min/max the spread)."""
    v = statistics.median(vals)
    met = "n/a"
    if target is not None:
        met = "yes" if (v <= target if better == "low" else v >= target) else "no"
    return dict(
        goal=goal,
        measure=measure,
        value=v,
        unit=unit,
        target="" if target is None else target,
        better=better if target is not None else "",
        met=met,
        lo=min(vals),
        hi=max(vals),
        repeats=len(vals),
        note=note,
    )


def _clock(fn, inner=1):
    """Seconds per call of ``fn`` over ``inner`` calls."""
    t = time.perf_counter()
    for _ in range(inner):
        fn()
    return (time.perf_counter() - t) / inner


def paired(fa, fb, repeats, inner_a=1, inner_b=1):
    """Interleaved timings of ``fa`` and ``fb`` after a warm-up: ``(a, b)`` lists (s/call).

    Parameters
    ----------
    fa, fb : callable
        The two things timed.
    repeats : int
        Interleaved repeats.
    inner_a, inner_b : int
        Calls per timing.

    Returns
    -------
    tuple of list
    """
    fa(), fb()
    a, b = [], []
    for _ in range(repeats):
        a.append(_clock(fa, inner_a))
        b.append(_clock(fb, inner_b))
    return a, b


def goal_solve(repeats: int) -> list[dict]:
    """`ctrt-sim solve 0.4 0.1` against a bare `python -c "import numpy"` (processes)."""

    def proc(args):
        return lambda: subprocess.run([sys.executable, *args], capture_output=True, check=True)

    solve = proc(["-m", "ctrt_sim", "solve", "0.4", "0.1"])
    bare = proc(["-c", "import numpy"])
    a, b = paired(solve, bare, repeats)
    return [
        _row("1 solve", "ctrt-sim solve 0.4 0.1, process", a, "s"),
        _row("1 solve", 'python -c "import numpy", process', b, "s"),
        _row(
            "1 solve",
            "solve / bare numpy import",
            _ratios(a, b),
            "x",
            SOLVE_TARGET,
        ),
    ]


def _cold(r_c, T, rtol):
    """One equilibrium as a single call would cost it: nothing cached."""

    def fn():
        _general.clear_caches()
        return equilibrium(r_c, T, rtol=rtol)

    return fn


def _err(got, ref):
    return max(abs(got[k] / getattr(ref, k) - 1.0) for k in ("r_h", "R_h", "mu_c"))


def _keys(e):
    return {"r_h": e.r_h, "R_h": e.R_h, "mu_c": e.mu_c}


def goal_equilibrium(repeats: int, quick: bool) -> list[dict]:
    """Against the paper's method; rtol 1e-3 against 1e-8; achieved errors.

    Parameters
    ----------
    repeats : int
        Repeats of each timing.
    quick : bool
        Fewer repeats of the paper's method.

    Returns
    -------
    list of dict
    """
    rows = []
    for r_c, T, tag in STATES:
        T = 0.999 * T_max(r_c, rtol=1e-12) if T is None else T
        rows += _equilibrium_state(r_c, T, tag, repeats, quick)
    return rows


def _equilibrium_state(r_c, T, tag, repeats, quick):
    state = f"r_c={r_c:g}, T_ext={T:.4g}" + (f" ({tag})" if tag else "")
    ref = equilibrium(r_c, T, rtol=1e-12)
    ours, loose = _cold(r_c, T, 1e-8), _cold(r_c, T, 1e-3)
    e8, e3 = _err(_keys(ours()), ref), _err(_keys(loose()), ref)
    paper = peers.paper_shooting(r_c, T, rtol=1e-8)
    reps = max(2, repeats // 4)
    a, b = paired(lambda: peers.paper_shooting(r_c, T, rtol=1e-8), ours, reps, 1, 20)
    rows = [
        _row(
            "2 equilibrium",
            f"paper's method (RK45, rtol 1e-8) / ctrt-sim (rtol 1e-8), {state}",
            _ratios(a, b),
            "x",
            PAPER_TARGET,
            "high",
            f"ctrt-sim {statistics.median(b) * 1e3:.3f} ms, error {e8:.1e}; paper "
            f"{statistics.median(a) * 1e3:.1f} ms, error {_err(paper, ref):.1e}",
        )
    ]
    rows += _matched(r_c, T, state, ref, e8, statistics.median(b), reps, quick)
    c, d = paired(loose, ours, repeats, 20, 20)
    rows.append(
        _row(
            "2 equilibrium",
            f"rtol 1e-3 / rtol 1e-8 time, {state}",
            _ratios(c, d),
            "x",
            LOOSE_TARGET,
            note=f"errors {e3:.1e} (rtol 1e-3) and {e8:.1e} (rtol 1e-8)",
        )
    )
    return rows


def _matched(r_c, T, state, ref, e8, t8, reps, quick):
    """The paper's method at the loosest rtol that reaches ctrt-sim's achieved error at
    rtol 1e-8 (or 1e-8, whichever is larger)."""
    want = max(e8, 1e-8)
    for rt in MATCH_RTOLS[:2] if quick else MATCH_RTOLS:
        got = peers.paper_shooting(r_c, T, rtol=rt)
        if _err(got, ref) <= want:
            ts = [_clock(lambda rt=rt: peers.paper_shooting(r_c, T, rtol=rt)) for _ in range(reps)]
            return [
                _row(
                    "2 equilibrium",
                    f"paper's method at matched accuracy / ctrt-sim (rtol 1e-8), {state}",
                    [t / t8 for t in ts],
                    "x",
                    PAPER_TARGET,
                    "high",
                    f"the paper's method needs rtol {rt:g} (error {_err(got, ref):.1e})",
                )
            ]
    return []


def _classic(dt=None, gif=False, fps=None):
    """The classic quarter push as a scene dict (no units; animation only if asked)."""
    raw = read_toml(scenario_path("classic_quarter"))
    raw.pop("units", None)
    out = raw.pop("output", {}) or {}
    if dt is not None:
        raw["push"] = dict(raw["push"], dt=dt)
    if gif:
        raw["output"] = {"animation": "a.gif", "fps": fps or out.get("fps", 20)}
    return scene_from_dict(raw)


def _counted(fn):
    """``(result, seconds, count differences)`` of one call."""
    c0 = _dop853.counts()
    t = time.perf_counter()
    r = fn()
    sec = time.perf_counter() - t
    c1 = _dop853.counts()
    return r, sec, {k: c1[k] - c0[k] for k in c1}


def goal_warm(repeats: int) -> list[dict]:
    """Integrations and time per output step of the classic push: ``simulate`` against
    the same states (stick and cascade rows) each solved alone, from nothing cached."""
    sc = _classic()
    res = simulate(sc)
    states = [(r["r_c"], r["T_ext_T0"]) for r in res.rows if r["r_h"] is not None]
    n = max(1, len(states))
    kw = dict(material=sc.material, r_m=sc.r_m, rtol=sc.rtol)

    def alone():
        for r_c, T in states:
            _general.clear_caches()
            equilibrium(r_c, T, **kw)

    warm_t, cold_t, warm_i, cold_i, batch = [], [], [], [], 0
    for _ in range(repeats):
        _, s, c = _counted(lambda: simulate(sc))
        warm_t.append(s / n), warm_i.append(c["integrations"] / n)
        batch = c["batch_integrations"]
        _, s, c = _counted(alone)
        cold_t.append(s / n), cold_i.append(c["integrations"] / n)
    note = (
        f"classic push: {n} solved rows, {len(res.rows)} rows; simulate also made "
        f"{batch} batch integrations (counted apart)"
    )
    goal = "3 warm start"
    return [
        _row(goal, "scalar integrations per row, simulate", warm_i, note=note),
        _row(goal, "scalar integrations per row, each state alone", cold_i),
        _row(goal, "time per row, simulate (the whole run)", warm_t, "s"),
        _row(goal, "time per row, each state alone", cold_t, "s"),
        _row(goal, "simulate / each state alone, time", _ratios(warm_t, cold_t), "x"),
    ]


def _ratios(a, b):
    """Repeat-by-repeat ratios of two interleaved timing lists."""
    return [x / y for x, y in zip(a, b, strict=True)]


def goal_steps(repeats: int, quick: bool) -> list[dict]:
    """The classic push at 100 x the output steps (quick: 10 x).

    Parameters
    ----------
    repeats : int
        Repeats of each timing.
    quick : bool
        10 x instead of 100 x.

    Returns
    -------
    list of dict
    """
    big = 10 if quick else 100
    base, fine = _classic(), _classic(dt=_classic().dt / big)
    a, b = paired(lambda: simulate(fine), lambda: simulate(base), repeats)
    rows_f, rows_b = len(simulate(fine).rows), len(simulate(base).rows)
    return [
        _row(
            "4 output steps",
            f"{big} x the output steps / the classic push, time",
            _ratios(a, b),
            "x",
            STEPS_TARGET if not quick else None,
            note=f"{rows_f} vs {rows_b} rows written (the push ends at the ejection); "
            f"{statistics.median(a):.2f} s vs {statistics.median(b):.3f} s",
        )
    ]


def goal_animation(repeats: int, quick: bool) -> list[dict]:
    """The classic run written with its GIF against without (quick: at 4 frames/s).

    Parameters
    ----------
    repeats : int
        Repeats of each timing.
    quick : bool
        At 4 frames/s.

    Returns
    -------
    list of dict
    """
    fps = 4 if quick else None
    plain, anim = _classic(), _classic(gif=True, fps=fps)

    def run(sc):
        def fn():
            with tempfile.TemporaryDirectory(prefix="ctrt-bench-") as tmp:
                write_run(simulate(sc), tmp)

        return fn

    a, b = paired(run(anim), run(plain), repeats)
    fps = fps or anim.output.fps
    frames = len(make_plan(simulate(anim), fps).frames)
    return [
        _row("5 animation", "run with GIF", a, "s", note=f"{frames} frames at {fps} fps"),
        _row("5 animation", "run without animation", b, "s"),
        _row(
            "5 animation",
            "drawing and encoding alone, per frame",
            [(x - y) / frames for x, y in zip(a, b, strict=True)],
            "s",
        ),
        _row(
            "5 animation",
            "with / without",
            _ratios(a, b),
            "x",
            GIF_TARGET if not quick else None,
        ),
    ]


def goal_map(quick: bool) -> list[dict]:
    """The default map, every shipped material (quick: 100 x 100), on 1 and 2 workers."""
    import numpy as np

    from ..sweep.map import MapSpec, compute_map

    n = 100 if quick else 300
    spec = MapSpec(tuple(np.linspace(0.1, 0.7, n)), tuple(np.linspace(0.2, 1.4, n)))
    rows = []
    for w in (1, 2):
        m = compute_map(spec, workers=w)
        rows.append(
            _row(
                "6 map",
                f"{n} x {n} x {len(spec.materials)} materials, {w} worker{'s' if w > 1 else ''}",
                [m.wall_s],
                "s",
                MAP_TARGET_S if n == 300 else None,
                note=", ".join(f"{k} {v:.2f} s" for k, v in m.seconds.items()),
            )
        )
    return rows


def goal_design(quick: bool) -> list[dict]:
    """The shipped 2-euro design (61 stretches x 20,000 samples) in this process (one core);
    the full study repeats it three times."""
    from .._resources import scenario_path
    from ..design import design, load_design

    d = load_design(scenario_path("design_2euro_balloon"))
    vals = [design(d).wall_s for _ in range(1 if quick else 3)]
    return [
        _row(
            "11 design",
            f"{len(d.r_c)} stretches x {d.samples} samples ({d.material.spec()}), one core",
            vals,
            "s",
            DESIGN_TARGET_S,
        )
    ]
