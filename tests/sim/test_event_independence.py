"""Events do not depend on the solver's tolerance or the output step.

Over ``rtol`` in {1e-6, 1e-8, 1e-10} and ``dt`` in {0.01, 0.001}: the same event
kinds in the same order, and event times, tensions and ``r_c`` within a tolerance
scaled by ``rtol``. With the regressions found by an independent re-implementation:
a rate-dependent hold with ``mu_k = mu_s`` (it re-sticked at a time set by solver
error, and at rtol 1e-6 it chattered for ever) and a shallow falling branch of
``mu_c(r_c)`` (missed at rtol 1e-6: no creep, an ejection 2e-5 T0 early).
"""

import json
import subprocess
import sys

import pytest
from conftest import ROOT
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ctrt_sim as cs
from ctrt_sim import load_scene, scene_from_dict, simulate
from ctrt_sim.errors import SolverError
from ctrt_sim.sim import stepper
from ctrt_sim.sim.result import Event

RTOLS = (1e-6, 1e-8, 1e-10)
DTS = (0.01, 0.001)
K_RTOL = 2e3  # events agree to K_RTOL x the looser rtol (times relative to the duration)
K_DT = 10.0  # the same rtol on another output grid: to K_DT x rtol
GENT30 = "gent(J_m=30)"


def hold_scene(drag=1e-4, rtol=1e-8, dt=0.01):
    """Gent sheet at r_c 0.3, mu_s = mu_k = 0.6, rate-dependent slip: pushed to 1.001x its
    release tension over 0.5 s and held 1 s (the drive only tends to zero)."""
    T_rel = cs.release_tension(0.3, 0.6, material=GENT30)
    return {
        "scene": {"name": "hold at mu_k = mu_s"},
        "sheet": {"r_c": 0.3},
        "material": {"model": GENT30},
        "friction": {"static": 0.6},
        "slip": {"drag": drag},
        "push": {"dt": dt, "steps": [{"ramp_to": 1.001 * T_rel, "duration": 0.5}, {"hold": 1.0}]},
        "solver": {"rtol": rtol},
    }


def dip_scene(rtol=1e-8, dt=0.01):
    """Gent J_m = 12.6 at r_c 0.4, mu_s = mu_k = 1.063: at the release tension mu_c(r_c)
    dips 1.6e-4 below mu_s over about 0.0025 in r_c (creep, then the runaway)."""
    return {
        "scene": {"name": "shallow dip"},
        "sheet": {"r_c": 0.4},
        "material": {"model": "gent", "J_m": 12.6},
        "friction": {"static": 1.063},
        "push": {"dt": dt, "start": 0.16, "steps": [{"ramp_to": 0.2, "duration": 4.0}]},
        "solver": {"rtol": rtol},
    }


def shipped(name, rtol=1e-8, dt=0.01):
    d = load_scene(ROOT / "scenarios" / f"{name}.toml").inputs()
    d["solver"] = {"rtol": rtol}
    d["push"]["dt"] = dt
    return d


def events(d):
    res = simulate(scene_from_dict(d))
    assert res.error is None, res.error
    return res, [(e.kind, e.t, e.T_ext, e.r_c) for e in res.events]


def assert_same(ref, got, tol, duration):
    """Same kinds in the same order; t within ``tol * duration``, T_ext and r_c ``tol``."""
    assert [e[0] for e in got] == [e[0] for e in ref]
    for a, b in zip(ref, got, strict=True):
        assert abs(a[1] - b[1]) <= tol * duration, (a, b)
        assert abs(a[2] - b[2]) <= tol * max(1.0, abs(a[2])), (a, b)
        assert abs(a[3] - b[3]) <= tol, (a, b)


def check_independent(make, duration, kinds=None):
    """``make(rtol=, dt=)`` gives the same events at every rtol and dt."""
    ref = events(make(rtol=1e-10, dt=0.01))[1]
    if kinds is not None:
        assert [e[0] for e in ref] == kinds
    for rtol in RTOLS:
        at = {dt: events(make(rtol=rtol, dt=dt))[1] for dt in DTS}
        assert_same(at[0.01], at[0.001], K_DT * rtol, duration)
        assert_same(ref, at[0.01], K_RTOL * rtol, duration)
    return ref


# -- the rate-dependent hold with mu_k = mu_s -------------------------------------------------
def test_hold_at_mu_k_equal_mu_s_resticks_at_one_time_at_every_rtol_and_dt():
    ref = check_independent(hold_scene, 1.5, ["slip_start", "restick"])
    # the re-stick is in the hold, next to the fixed point mu_c(r*, T_hold) = mu_k
    T_hold = 1.001 * cs.release_tension(0.3, 0.6, material=GENT30)
    assert ref[1][1] >= 0.5 and ref[1][2] == pytest.approx(T_hold, rel=1e-12)
    r_star = ref[1][3]  # reported at the fixed point itself
    e = cs.equilibrium(r_star, T_hold, material=GENT30, rtol=1e-10)
    assert e.mu_c == pytest.approx(0.6, abs=1e-8)


@pytest.mark.parametrize("drag", [1e-2, 1e-3])
def test_hold_restick_at_larger_drag_is_independent_too(drag):
    def make(rtol, dt):
        return hold_scene(drag=drag, rtol=rtol, dt=dt)

    check_independent(make, 1.5, ["slip_start", "restick"])


def test_hold_at_loose_rtol_does_not_chatter():
    """At rtol 1e-6 this scene once ran thousands of slip_start/restick cycles at one r_c
    and never finished: run in a child process with a time limit, so it fails, not hangs."""
    code = (
        "import json, sys; sys.path[:0] = ['tests', 'tests/sim']; "
        "from test_event_independence import hold_scene, events; "
        "print(json.dumps([e[0] for e in events(hold_scene(rtol=1e-6))[1]]))"
    )
    try:
        out = subprocess.run(
            [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60
        )
    except subprocess.TimeoutExpired:
        pytest.fail("the hold at rtol 1e-6 did not finish in 60 s (chatter)")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == ["slip_start", "restick"]


# -- the shallow falling branch ---------------------------------------------------------------
def test_dip_far_above_the_solve_error_is_found_at_every_rtol():
    ref = check_independent(dip_scene, 4.0)
    assert [e[0] for e in ref] == ["creep_start", "creep_end", "slip_start", "ejection"]
    # the dip is real: 1.6e-4 below mu_s, 100x the error of a solve at rtol 1e-6
    T = ref[0][2]
    mus = [cs.equilibrium(x, T, material="gent(J_m=12.6)", rtol=1e-10).mu_c for x in (0.401,)]
    assert 1.063 - mus[0] > 1e-4


# -- the shipped stick-slip scenes ------------------------------------------------------------
def test_restick_staircase_is_independent_of_rtol_and_dt():
    ref = check_independent(lambda **kw: shipped("restick_staircase", **kw), 3.0)
    assert [e[0] for e in ref] == ["slip_start", "restick", "slip_start", "ejection"]


@pytest.mark.slow
def test_creep_then_runaway_is_independent_of_rtol_and_dt():
    ref = check_independent(lambda **kw: shipped("creep_then_runaway", **kw), 3.0)
    assert [e[0] for e in ref][-2:] == ["slip_start", "ejection"]


def test_creep_then_runaway_at_loose_and_tight_rtol():
    a = events(shipped("creep_then_runaway", rtol=1e-6))[1]
    b = events(shipped("creep_then_runaway", rtol=1e-10))[1]
    assert_same(b, a, K_RTOL * 1e-6, 3.0)


# -- run-owned state --------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["restick_staircase", "creep_then_runaway"])
def test_two_runs_in_one_process_and_a_fresh_one_are_identical(name):
    sc = load_scene(ROOT / "scenarios" / f"{name}.toml")
    a, b = simulate(sc), simulate(sc)
    assert a.rows == b.rows and a.events == b.events
    code = (
        "import json, ctrt_sim as cs; "
        f"r = cs.simulate(cs.load_scene('scenarios/{name}.toml')); "
        "print(json.dumps([r.rows, [e.as_dict() for e in r.events]]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    fresh = json.loads(out.stdout)
    assert json.dumps(a.rows) == json.dumps(fresh[0])
    assert [e.as_dict() for e in a.events] == fresh[1]


# -- the Zeno guard ---------------------------------------------------------------------------
def test_a_zeno_sequence_is_a_solver_error_not_a_hang():
    st_ = stepper.Stepper(scene_from_dict(hold_scene()))
    for k in range(stepper.ZENO_EVENTS - 1):
        st_.res.events.append(Event("restick", 0.5 + k * 1e-9, 0.15, 0.3, ""))
    st_._zeno()  # one short of the guard: fine
    st_.res.events.append(Event("slip_start", 0.5 + 1e-6, 0.15, 0.3, ""))
    with pytest.raises(SolverError, match="Zeno"):
        st_._zeno()
    st_.res.events[-1] = Event("slip_start", 0.5 + 1e-6, 0.15, 0.31, "")  # r_c moved on
    st_._zeno()


# -- properties -------------------------------------------------------------------------------
def _random_scene(r_c, mu_s, drop, drag, over, material):
    T_rel = cs.release_tension(r_c, mu_s, material=material)
    d = {
        "scene": {"name": "random"},
        "sheet": {"r_c": r_c},
        "material": {"model": material},
        "friction": {"static": mu_s, "kinetic": mu_s - drop},
        "push": {
            "steps": [
                {"ramp_to": over * T_rel, "duration": 1.0},
                {"hold": 0.3},
                {"ramp_to": 0.5 * T_rel, "duration": 0.2},
            ]
        },
    }
    if drag is not None:
        d["slip"] = {"drag": drag}
    return d


def _maker(d):
    def make(rtol, dt):
        return d | {"solver": {"rtol": rtol}, "push": d["push"] | {"dt": dt}}

    return make


SCENES = st.builds(
    _random_scene,
    r_c=st.floats(0.3, 0.42),
    mu_s=st.floats(0.6, 0.9),
    drop=st.sampled_from([0.0, 0.0, 0.02]),
    drag=st.sampled_from([None, 1e-2, 1e-3]),
    over=st.floats(1.0005, 1.05),
    material=st.sampled_from(["neo-hookean", GENT30, "mooney-rivlin"]),
)


def _property(d):
    make = _maker(d)
    ref = events(make(rtol=1e-10, dt=0.01))[1]
    for rtol in (1e-6, 1e-8):
        assert_same(ref, events(make(rtol=rtol, dt=0.01))[1], K_RTOL * rtol, 1.5)
    assert_same(ref, events(make(rtol=1e-10, dt=0.001))[1], K_DT * 1e-10 * 1e3, 1.5)


@settings(max_examples=4, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(SCENES)
def test_random_pushes_give_the_same_events_at_every_rtol_and_dt(d):
    _property(d)


@pytest.mark.slow
@settings(max_examples=15, deadline=None, suppress_health_check=list(HealthCheck))
@given(SCENES)
def test_random_pushes_give_the_same_events_at_every_rtol_and_dt_many(d):
    _property(d)
