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


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    r_c=st.floats(0.2, 0.6),
    margin=st.floats(0.05, 0.8),
    drop=st.floats(0.0, 1.0),
    model=st.sampled_from(["neo-hookean", "hookean"]),
)
def test_subcritical_once_slip_starts_the_next_event_is_ejection(r_c, margin, drop, model):
    """Paper Sect. 2.1.2: under a monotone push, slip feeds itself; mu_c only grows."""
    mu_rest = cs.equilibrium(r_c, 0.0, material=model).mu_c
    mu_s = mu_rest + margin
    mu_k = mu_s - drop * margin  # mu_k in [mu_rest, mu_s]: includes mu_k = mu_s
    try:
        st_rel = cs.release_state(r_c, mu_s, material=model)
    except cs.NoEquilibriumError:  # Hookean fold not realizable at release (r_c < 1/3)
        return
    tmax = cs.T_max(r_c, material=model)
    d = base_scene(
        sheet={"r_c": r_c},
        material={"model": model},
        friction={"static": mu_s, "kinetic": mu_k},
        push={"dt": 0.05, "steps": [{"ramp_to": 0.999 * tmax, "duration": 1.0}]},
    )
    res = simulate(scene_from_dict(d), n_sub=15)
    assert res.error is None
    assert kinds(res) == ["slip_start", "ejection"]
    assert res.events[0].T_ext == pytest.approx(st_rel.T_ext, rel=1e-9)
    mus = [r["mu_c"] for r in res.rows if r["phase"] == "slip"]
    assert all(b > a for a, b in zip(mus, mus[1:], strict=False))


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
    assert res.summary()["units"]["T0_N_per_m"] == pytest.approx(T0)
    assert "edge_force_N" not in run().columns


def test_plain_scene_imports_no_renderer_and_no_dae_solver():
    code = (
        "import sys; from ctrt_sim import load_scene, simulate;"
        f"simulate(load_scene(r'{ROOT / 'scenarios' / 'below_release.toml'}'));"
        "bad = [m for m in ('matplotlib', 'sksundae', 'imageio', 'ctrt_sim.render',"
        " 'ctrt_sim.slip') if m in sys.modules]; print(bad); assert not bad, bad"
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
