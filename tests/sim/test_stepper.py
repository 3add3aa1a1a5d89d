"""The push simulator: exact onset, the subcritical cascade, rate-dependent
stick-slip, a pocket that cannot hold, results and laziness."""

import math
import subprocess
import sys

import pytest
from conftest import ROOT, base_scene
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ctrt_sim as cs
from ctrt_sim import load_scene, scene_from_dict, simulate


def run(**over):
    return simulate(scene_from_dict(base_scene(**over)))


def kinds(res):
    return [e.kind for e in res.events]


@pytest.mark.parametrize("dt", [0.1, 0.013, 0.002])
def test_slip_onset_is_exact_and_independent_of_dt(dt):
    res = run(push={"dt": dt, "steps": [{"ramp_to": 0.16, "duration": 1.6}]})
    T_rel = cs.release_tension(0.4, 0.6)
    ev = res.first("slip_start")
    assert ev.T_ext == pytest.approx(T_rel, abs=1e-12)
    assert ev.t == pytest.approx(T_rel / 0.1, abs=1e-10)  # ramp rate 0.1 T0/s
    assert ev.r_c == 0.4


def test_release_matches_across_grids_to_1e_8():
    a = run(push={"dt": 0.05, "steps": [{"ramp_to": 0.16, "duration": 1.6}]}).first("slip_start")
    b = run(push={"dt": 0.0031, "steps": [{"ramp_to": 0.16, "duration": 1.6}]}).first("slip_start")
    assert abs(a.T_ext - b.T_ext) < 1e-8 and abs(a.t - b.t) < 1e-8


def test_classic_scene_ejects_through_the_cascade(scenarios):
    res = simulate(load_scene(scenarios / "classic_quarter.toml"))
    assert kinds(res) == ["slip_start", "ejection"]
    assert res.ejected and res.stop_reason == "ejection"
    slip = [r for r in res.rows if r["phase"] == "slip"]
    assert len(slip) > 20  # the cascade is kept, not one jump
    mus = [r["mu_c"] for r in slip]
    rcs = [r["r_c"] for r in slip]
    assert all(b > a for a, b in zip(mus, mus[1:], strict=False))
    assert all(b > a for a, b in zip(rcs, rcs[1:], strict=False))
    ej = res.first("ejection")
    # ejection where no fold is left: T_ext = T_max(r_c)
    assert cs.T_max(ej.r_c) == pytest.approx(ej.T_ext, rel=1e-8)
    assert res.rows[-1]["phase"] == "ejected" and res.rows[-1]["mu_c"] is None


def test_push_below_release_never_slips(scenarios):
    res = simulate(load_scene(scenarios / "below_release.toml"))
    assert res.events == [] and not res.ejected
    assert max(r["mu_c"] for r in res.rows) < 0.6
    assert all(r["phase"] == "stick" for r in res.rows)


def test_pocket_that_cannot_hold_at_rest_ejects_at_once():
    mu_rest = cs.equilibrium(0.4, 0.0).mu_c
    res = run(friction={"static": 0.9 * mu_rest})
    assert kinds(res) == ["slip_start", "ejection"]
    assert res.events[0].t == 0.0 and "at rest" in res.events[0].note


def test_no_kinetic_drop_still_ejects(scenarios):
    res = simulate(load_scene(scenarios / "no_kinetic_drop.toml"))
    assert res.scene.mu_k == res.scene.mu_s
    assert kinds(res) == ["slip_start", "ejection"]


MR = {"model": "mooney-rivlin", "C01_over_C10": 0.1}
GENT = {"model": "gent", "J_m": 30.0}
RISING = {  # r_c where mu_c(r_c) rises at fixed T_ext (measured: see the runaway figure)
    "hookean": ({"model": "hookean"}, 0.2, 0.6),
    "neo-hookean": ({"model": "neo-hookean"}, 0.2, 0.6),
    "mooney-rivlin": (MR, 0.32, 0.6),
    "gent": (GENT, 0.42, 0.6),
}
FALLING = {"mooney-rivlin": (MR, 0.08, 0.2), "gent": (GENT, 0.27, 0.31)}


def _mat(table):
    return cs.get_material(table["model"], **{k: v for k, v in table.items() if k != "model"})


def _ramp_scene(material, r_c, mu_s, mu_k, top, dt=0.05, duration=1.0):
    return scene_from_dict(
        base_scene(
            sheet={"r_c": r_c},
            material=material,
            friction={"static": mu_s, "kinetic": mu_k},
            push={"dt": dt, "steps": [{"ramp_to": top, "duration": duration}]},
        )
    )


@settings(max_examples=16, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    which=st.sampled_from(sorted(RISING)),
    u=st.floats(0.0, 1.0),
    margin=st.floats(0.05, 0.8),
    drop=st.floats(0.0, 1.0),
)
def test_where_mu_c_rises_slip_feeds_itself_to_ejection(which, u, margin, drop):
    """Paper Sect. 2.1.2, where it holds: under a monotone push the slip feeds itself
    (mu_c only grows), also with mu_k = mu_s, and the next event is the ejection."""
    material, lo, hi = RISING[which]
    r_c = lo + u * (hi - lo)
    mat = _mat(material)
    mu_rest = cs.rest_friction(r_c, material=mat)
    mu_s = mu_rest + margin
    mu_k = mu_s - drop * margin  # mu_k in [mu_rest, mu_s]: includes mu_k = mu_s
    try:
        T_rel = cs.release_tension(r_c, mu_s, material=mat)
    except cs.NoEquilibriumError:  # Hookean fold not realizable at release (r_c < 1/3)
        return
    res = simulate(
        _ramp_scene(material, r_c, mu_s, mu_k, 0.999 * cs.T_max(r_c, material=mat)), n_sub=15
    )
    assert res.error is None
    assert kinds(res) == ["slip_start", "ejection"]
    assert res.events[0].T_ext == pytest.approx(T_rel, rel=1e-9)
    mus = [r["mu_c"] for r in res.rows if r["phase"] == "slip"]
    assert all(b > a for a, b in zip(mus, mus[1:], strict=False))


@pytest.mark.slow
@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(which=st.sampled_from(sorted(FALLING)), u=st.floats(0.0, 1.0), creep=st.booleans())
def test_where_mu_c_falls_the_rubber_resticks_or_creeps(which, u, creep):
    """Where the paper's claim fails (strain-stiffening sheets at strong stretch): a slip
    lowers the friction it needs, so kinetic friction holds again (re-stick at mu_c = mu_k,
    every state on the way above mu_k) or, with mu_k = mu_s, the rubber creeps."""
    material, lo, hi = FALLING[which]
    r_c = lo + u * (hi - lo)
    mat = _mat(material)
    mu_s = cs.rest_friction(r_c, material=mat) + 0.05
    T_rel = cs.release_tension(r_c, mu_s, material=mat)
    # the least mu_c on the way, on an independent dense grid of scalar solves
    r_end = 0.98 * r_c + 0.02 * 0.6
    grid = [r_c + (r_end - r_c) * k / 200 for k in range(201)]
    least = min(cs.equilibrium(x, T_rel, material=mat).mu_c for x in grid)
    mu_k = mu_s if creep else least - 0.3 * (mu_s - least)
    res = simulate(
        _ramp_scene(material, r_c, mu_s, mu_k, 0.99 * cs.T_max(r_c, material=mat)), n_sub=8
    )
    assert res.error is None
    first = res.events[0]
    assert first.T_ext == pytest.approx(T_rel, rel=1e-9) and first.r_c == r_c
    if creep:
        assert first.kind == "creep_start"
        creeping = [r for r in res.rows if r["phase"] == "creep"]
        assert all(r["mu_c"] == pytest.approx(mu_s, abs=1e-6) for r in creeping)
    else:
        assert kinds(res)[:2] == ["slip_start", "restick"]
        stop = res.events[1]
        assert cs.equilibrium(stop.r_c, T_rel, material=mat).mu_c == pytest.approx(mu_k, abs=1e-7)
        between = [x for x in grid if x < stop.r_c - 1e-9]
        assert all(cs.equilibrium(x, T_rel, material=mat).mu_c > mu_k for x in between)


def test_mooney_rivlin_stick_slip_reference():
    """An independent reference implementation's numbers (issue report): Mooney-Rivlin
    C01/C10 = 0.1, r_c = 0.12, mu_s = 0.7, mu_k = 0.665 under a steady push."""
    res = simulate(_ramp_scene(MR, 0.12, 0.7, 0.665, 0.3, dt=0.02))
    assert kinds(res) == ["slip_start", "restick", "slip_start", "ejection"]
    s1, rs, s2, ej = res.events
    assert s1.T_ext == pytest.approx(0.21589, abs=5e-6)
    assert rs.r_c == pytest.approx(0.14781, abs=5e-6)
    assert s2.T_ext == pytest.approx(0.22916, abs=5e-6)
    assert ej.r_c == pytest.approx(0.28868, abs=5e-6)
    assert cs.T_max(ej.r_c, material=cs.get_material("mooney-rivlin", C01_over_C10=0.1)) == (
        pytest.approx(ej.T_ext, rel=1e-8)
    )


def test_rate_dependent_pulse_arrests_the_slip(scenarios):
    res = simulate(load_scene(scenarios / "pulse_arrest.toml"))
    assert kinds(res) == ["slip_start", "restick"]
    assert not res.ejected
    rs = res.first("restick")
    assert rs.r_c > 0.41  # the sheet slid over the edge, then held again
    start = res.first("slip_start")
    assert start.T_ext == pytest.approx(cs.release_tension(0.4, 0.6), abs=1e-12)
    # re-stick means the kinetic limit: mu_c = mu_k there
    e = cs.equilibrium(rs.r_c, rs.T_ext)
    assert e.mu_c == pytest.approx(0.45, abs=2e-3)
    # after re-stick the coin sits with the larger r_c until the end
    after = [r for r in res.rows if r["t_s"] > rs.t]
    assert after and all(r["phase"] == "stick" and r["r_c"] == rs.r_c for r in after)


def test_rate_dependent_slow_release_ejects(scenarios):
    res = simulate(load_scene(scenarios / "slow_release_ejects.toml"))
    assert kinds(res) == ["slip_start", "ejection"]
    slip = [r for r in res.rows if r["phase"] == "slip"]
    ts = [r["t_s"] for r in slip]
    assert len(slip) > 5 and all(b > a for a, b in zip(ts, ts[1:], strict=False))
    # the push kept evolving during the slip (it is dropping)
    assert slip[-1]["T_ext_T0"] < slip[0]["T_ext_T0"]


def test_rate_dependent_agrees_with_quasi_static_as_drag_vanishes():
    steps = [{"ramp_to": 0.16, "duration": 1.6}]
    qs = run(push={"dt": 0.01, "steps": steps}).first("ejection")
    fast = run(push={"dt": 0.01, "steps": steps}, slip={"drag": 1e-3}).first("ejection")
    assert fast.t == pytest.approx(qs.t, abs=5e-3)


def test_units_columns_only_with_units(scenarios):
    res = simulate(load_scene(scenarios / "physical_units.toml"))
    assert "T_ext_N_per_m" in res.columns and "edge_force_N" in res.columns
    T0 = 4 * 0.35e6 * 0.3e-3  # 4 G h0 in N/m
    r = res.rows[10]
    assert r["T_ext_N_per_m"] == pytest.approx(r["T_ext_T0"] * T0)
    u = res.summary()["units"]
    assert u["T0_N_per_m"] == pytest.approx(T0)
    rel = res.first("slip_start")
    at_rel = next(r for r in res.rows if (r["t_s"], r["r_c"]) == (rel.t, rel.r_c))
    assert u["release_edge_force_N"] == at_rel["edge_force_N"] > 0
    pulls = [r["edge_force_N"] for r in res.rows if r["edge_force_N"] is not None]
    assert u["max_edge_force_N"] == max(pulls) > u["release_edge_force_N"]  # grows in the slip
    assert "edge_force_N" not in run().columns and "units" not in run().summary()


HEAVY = ("matplotlib", "sksundae", "imageio", "ctrt_sim.output.render", "ctrt_sim.sim.slip")


def test_plain_scene_imports_no_renderer_and_no_dae_solver():
    import importlib.util

    assert all(importlib.util.find_spec(m) for m in HEAVY)  # each name is a real module
    code = (
        "import sys; from ctrt_sim import load_scene, simulate;"
        f"simulate(load_scene(r'{ROOT / 'scenarios' / 'below_release.toml'}'));"
        f"bad = [m for m in {HEAVY!r} if m in sys.modules]; print(bad); assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


def test_slip_scene_uses_the_dae_solver():
    code = (
        "import sys; from ctrt_sim import load_scene, simulate;"
        f"simulate(load_scene(r'{ROOT / 'scenarios' / 'pulse_arrest.toml'}'));"
        "assert 'sksundae' in sys.modules and 'matplotlib' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


def test_summary_contract():
    s = run().summary()
    for k in ("ejected", "release", "ejection", "events"):
        assert k in s
    assert s["ejected"] is True
    assert set(s["release"]) == {"t", "T_ext", "r_c"}
    assert [e["kind"] for e in s["events"]] == ["slip_start", "ejection"]
    s2 = run(push={"dt": 0.02, "steps": [{"ramp_to": 0.1, "duration": 1.0}]}).summary()
    assert s2["release"] is None and s2["ejection"] is None and not s2["ejected"]


def test_hookean_scene_runs(scenarios):
    res = simulate(load_scene(scenarios / "hookean_quarter.toml"))
    assert kinds(res) == ["slip_start", "ejection"]
    assert res.first("slip_start").T_ext == pytest.approx(
        cs.release_tension(0.4, 0.6, material="hookean"), abs=1e-12
    )
    assert all(math.isfinite(r["mu_c"]) for r in res.rows if r["phase"] != "ejected")


def test_no_kinetic_drop_on_a_falling_branch_creeps_then_runs_away(tmp_path):
    """Mooney-Rivlin r_c = 0.15, mu_s = 0.6, no friction.kinetic, ramp to 0.27 T0 (it
    used to crash): the rubber creeps with mu_c = mu_s, then the creep runs away."""
    res = simulate(_ramp_scene(MR, 0.15, 0.6, 0.6, 0.27, dt=0.02, duration=2.7))
    assert res.error is None
    assert kinds(res) == ["creep_start", "creep_end", "slip_start", "ejection"]
    start, end, slip, ej = res.events
    creeping = [r for r in res.rows if r["phase"] == "creep"]
    rcs = [r["r_c"] for r in creeping]
    assert len(creeping) > 5 and all(b > a for a, b in zip(rcs, rcs[1:], strict=False))
    assert all(r["mu_c"] == pytest.approx(0.6, abs=1e-6) for r in creeping)
    assert end.t == slip.t and end.r_c == slip.r_c
    # the runaway: along r_c beyond the creep, mu_c no longer dips below mu_s
    mat = _mat(MR)
    r_end = cs.T_max(0.3, material=mat)  # any r_c short of the fold's end will do below
    assert r_end > 0
    after = [slip.r_c + (ej.r_c - slip.r_c) * k / 50 for k in range(1, 50)]
    assert min(cs.equilibrium(x, slip.T_ext, material=mat).mu_c for x in after) >= 0.6 - 1e-6
    cs_main_out = tmp_path / "out"
    from ctrt_sim.output.writers import write_run

    write_run(res, cs_main_out)
    assert (cs_main_out / "summary.json").exists()


@pytest.mark.parametrize("gap", [1e-4, 1e-5, 1e-9])
def test_kinetic_friction_just_below_static_gives_few_events(gap):
    """As mu_k -> mu_s the stick-slip staircase converges to creep: slips shorter than
    DR_MERGE in r_c are merged into creep, so the event count stays bounded."""
    from ctrt_sim.sim.stepper import DR_MERGE

    res = simulate(_ramp_scene(MR, 0.15, 0.6, 0.6 - gap, 0.27, dt=0.02))
    assert res.error is None and res.ejected
    assert len(res.events) <= 6
    creep_like = simulate(_ramp_scene(MR, 0.15, 0.6, 0.6, 0.27, dt=0.02))
    assert res.first("ejection").T_ext == pytest.approx(
        creep_like.first("ejection").T_ext, abs=1e-3
    )
    assert DR_MERGE <= 1e-3


@pytest.mark.parametrize("dt", [0.1, 0.01, 0.001])
def test_a_push_that_peaks_between_output_times_still_slips(dt):
    steps = [{"ramp_to": 0.1425, "duration": 0.505}, {"ramp_to": 0.0, "duration": 0.5}]
    res = run(push={"dt": dt, "steps": steps})
    assert kinds(res) == ["slip_start", "ejection"]
    assert res.first("slip_start").t == pytest.approx(0.50261, abs=5e-6)


def test_a_push_that_starts_above_the_release_tension_slips_at_once_there():
    res = run(push={"dt": 0.01, "start": 0.15, "steps": [{"hold": 0.5}]})
    slip, ej = res.events
    assert (slip.kind, slip.t, slip.T_ext) == ("slip_start", 0.0, 0.15)
    assert ej.kind == "ejection" and ej.T_ext == 0.15
    assert cs.T_max(ej.r_c) == pytest.approx(0.15, rel=1e-8)  # ~0.468, not 0.488
    assert ej.r_c == pytest.approx(0.4677, abs=1e-3)


def test_a_pocket_that_reaches_T_max_first_reports_the_fold_vanishing():
    res = run(
        friction={"static": 5.0}, push={"dt": 0.01, "steps": [{"ramp_to": 0.2, "duration": 2}]}
    )
    assert kinds(res) == ["ejection"]  # no slip: the fold vanished under the push
    ej = res.events[0]
    assert "fold vanished" in ej.note and ej.r_c == pytest.approx(0.4, abs=1e-6)
    assert ej.T_ext == pytest.approx(cs.T_max(0.4), rel=1e-6)
    assert res.summary()["release"] is None and res.summary()["ejection"] is not None


@pytest.mark.parametrize("mu_s", [0.6, 1.0])
def test_hookean_beyond_its_validity_stops_and_says_what_to_use(mu_s):
    res = simulate(_ramp_scene({"model": "hookean"}, 0.2, mu_s, mu_s, 0.5, dt=0.01))
    assert res.stop_reason == "not realizable" and res.events == []
    assert "neo-hookean" in res.error and "\n" not in res.error
    assert res.rows and all(r["phase"] == "stick" for r in res.rows)
    last = res.rows[-1]["T_ext_T0"]
    assert cs.equilibrium(0.2, last, material="hookean").valid
    assert not cs.equilibrium(0.2, last + 0.01, material="hookean").valid


def _profiles():
    step = st.one_of(
        st.builds(
            lambda T, d: {"ramp_to": T, "duration": d}, st.floats(0.0, 0.2), st.floats(0.05, 0.7)
        ),
        st.builds(lambda d: {"hold": d}, st.floats(0.05, 0.5)),
    )
    return st.lists(step, min_size=1, max_size=4)


@pytest.mark.slow
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(steps=_profiles(), start=st.floats(0.0, 0.15))
def test_events_do_not_depend_on_the_output_step(steps, start):
    """Random push profiles give the same events for dt = 0.1, 0.01 and 0.001."""
    runs = [run(push={"dt": dt, "start": start, "steps": steps}) for dt in (0.1, 0.01, 0.001)]
    ref = runs[0].events
    for r in runs[1:]:
        assert [e.kind for e in r.events] == [e.kind for e in ref]
        for a, b in zip(r.events, ref, strict=True):
            assert a.t == pytest.approx(b.t, abs=1e-9)
            assert a.T_ext == pytest.approx(b.T_ext, abs=1e-9)
            assert a.r_c == pytest.approx(b.r_c, abs=1e-9)


@pytest.mark.slow
def test_creep_events_do_not_depend_on_the_output_step():
    steps = [{"ramp_to": 0.19, "duration": 1.9}, {"hold": 0.3}, {"ramp_to": 0.27, "duration": 0.8}]
    a, b = (
        simulate(
            scene_from_dict(
                base_scene(
                    sheet={"r_c": 0.15},
                    material=MR,
                    friction={"static": 0.6},
                    push={"dt": dt, "steps": steps},
                )
            )
        )
        for dt in (0.1, 0.007)
    )
    assert (
        kinds(a)
        == kinds(b)
        == ["creep_start", "creep_end", "creep_start", "creep_end", "slip_start", "ejection"]
    )
    for x, y in zip(a.events, b.events, strict=True):
        assert x.t == pytest.approx(y.t, abs=1e-9) and x.T_ext == pytest.approx(y.T_ext, abs=1e-9)
        # where the creep runs away the state sits on the flat minimum of mu_c: r_c is
        # fixed only to about sqrt(solver tolerance) there
        assert x.r_c == pytest.approx(y.r_c, abs=1e-9 if x.kind == "creep_start" else 1e-5)


@pytest.mark.slow
def test_rate_dependent_slip_converges_to_creep_as_drag_vanishes():
    """With drag the same push slides slowly (slip_start .. restick); as drag -> 0 it
    follows the quasi-static creep, and the ejection time converges to its runaway."""
    steps = [{"ramp_to": 0.19, "duration": 1.9}, {"hold": 0.3}, {"ramp_to": 0.27, "duration": 0.8}]

    def scene(drag):
        d = base_scene(
            sheet={"r_c": 0.15},
            material=MR,
            friction={"static": 0.6},
            push={"dt": 0.01, "steps": steps},
        )
        if drag:
            d["slip"] = {"drag": drag}
        return scene_from_dict(d)

    qs = simulate(scene(None))
    held = next(e for e in qs.events if e.kind == "creep_end")  # r_c when the push holds
    errs = []
    for drag in (1e-2, 1e-3, 1e-4):
        r = simulate(scene(drag))
        # during the hold the slip force decays towards zero: whether it is reported as
        # a re-stick is numerical, what r_c it holds is not
        assert kinds(r)[0] == "slip_start" and kinds(r)[-1] == "ejection"
        in_hold = [x for x in r.rows if 2.0 <= x["t_s"] <= 2.2]
        assert in_hold and all(x["r_c"] == pytest.approx(held.r_c, abs=1e-6) for x in in_hold)
        errs.append(r.first("ejection").t - qs.first("ejection").t)
    assert all(e > 0 for e in errs) and errs[0] > errs[1] > errs[2]
    assert errs[2] < 5e-3


def test_a_long_stick_phase_solved_as_one_batch_matches_the_step_by_step_one(monkeypatch):
    import ctrt_sim.sim.stepper as stepper

    d = base_scene(
        push={"dt": 0.01, "steps": [{"ramp_to": 0.16, "duration": 1.6}]},
        units={"coin_radius_mm": 12.13, "shear_modulus_MPa": 0.4, "thickness_mm": 0.2},
    )
    batched = simulate(scene_from_dict(d))
    monkeypatch.setattr(stepper, "N_BATCH", 10**9)
    one_by_one = simulate(scene_from_dict(d))
    assert [e.as_dict() for e in batched.events] == [e.as_dict() for e in one_by_one.events]
    assert len(batched.rows) == len(one_by_one.rows)
    for a, b in zip(batched.rows, one_by_one.rows, strict=True):
        assert a["phase"] == b["phase"] and a["t_s"] == b["t_s"]
        for k in ("r_h", "R_h", "mu_c", "edge_force_N"):
            if a[k] is not None:
                assert a[k] == pytest.approx(b[k], rel=1e-7), k
