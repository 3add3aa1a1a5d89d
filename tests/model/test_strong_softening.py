"""A strongly softening material of the user's at strong stretch: the tension under the
coin's edge can exceed the one on top at rest (``mu_c < 0``). Friction holds either way
round the edge, so the pocket holds at rest only while ``|mu_c| <= mu_s`` (else the
rubber slides off the top into the pocket: a back-slip, which a run follows); and where
the sheet's equations cannot be integrated the error says where and what may help.

The material is the one-term Ogden energy with ``alpha = 1.2`` (the shipped ``ogden``
keeps ``alpha >= 2``); at ``r_c = 0.19`` its rest state has ``mu_c ~ -0.028``."""

import math
import tomllib

import numpy as np
import pytest
from softening_materials import DESIGN, Ogden1

import ctrt_sim as cs
from ctrt_sim._resources import scenario_path
from ctrt_sim.model import catalog
from ctrt_sim.model import limit_point as lp

R_C = 0.19


@pytest.fixture
def soft(monkeypatch):
    monkeypatch.setattr(catalog, "MATERIALS", dict(catalog.MATERIALS))  # undone after
    cs.register_material(Ogden1)
    lp.clear_cache()
    yield cs.get_material("ogden-any-test(alpha=1.2)")
    lp.clear_cache()


def ogden_run(mu_s, mu_k, gif=False):
    """The classic push on the Ogden alpha = 1.2 sheet at r_c = R_C (the scene's GIF kept
    with ``gif``)."""
    d = tomllib.loads(scenario_path("classic_quarter.toml").read_text())
    if not gif:
        d.pop("output", None)
    d["sheet"]["r_c"] = R_C
    d["material"] = {"model": "ogden-any-test", "alpha": 1.2}
    d["friction"] = {"static": mu_s, "kinetic": mu_k}
    return cs.simulate(cs.scene_from_dict(d))


def ogden_design(tmp_path, alpha, r_cs):
    """The small design file with the one-term Ogden sheet: its stretches by ``r_c``."""
    text = DESIGN.replace(
        'model = "softlog-test"\nA = 1.0', f'model = "ogden-any-test"\nalpha = {alpha}'
    )
    p = tmp_path / "ogden_design.toml"
    p.write_text(text.replace("r_c = [0.45, 0.7]", f"r_c = {r_cs}"))
    return {s["r_c"]: s for s in cs.design(p).to_dict()["stretches"]}


def test_the_rest_state_needs_friction_the_other_way_round(soft):
    e = cs.equilibrium(R_C, 0.0, material=soft)
    assert e.valid and e.T_bottom > e.T_top  # an equilibrium, pulled harder from below
    mu0 = cs.rest_friction(R_C, material=soft)
    assert mu0 == pytest.approx(math.log(e.T_top / e.T_bottom) / math.pi, rel=1e-9)
    assert -0.05 < mu0 < -0.01


def test_it_holds_at_rest_only_while_friction_exceeds_minus_mu_c(soft):
    mu0 = cs.rest_friction(R_C, material=soft)
    with pytest.raises(cs.CannotHoldError) as e:
        cs.release_tension(R_C, 0.5 * abs(mu0), material=soft)
    assert e.value.mu_rest == pytest.approx(mu0) and e.value.key == "mu_s"
    st = cs.release_state(R_C, 2.0 * abs(mu0), material=soft)
    assert st.T_ext > 0 and st.mu_c == pytest.approx(2.0 * abs(mu0), rel=1e-6)
    b = cs.release_tension_batch(R_C, [0.0, 0.5 * abs(mu0), 2.0 * abs(mu0)], material=soft)
    assert b["holds"].tolist() == [False, False, True]
    assert np.isnan(b["T_release"][:2]).all()
    assert b["T_release"][2] == pytest.approx(st.T_ext, rel=1e-6)


def test_a_map_calls_it_cannot_hold_and_draws_the_rest_curve_at_minus_mu_c(soft):
    from ctrt_sim.sweep.map import MapSpec, compute_map
    from ctrt_sim.sweep.map_plot import map_figure

    mu0 = cs.rest_friction(R_C, material=soft)
    spec = MapSpec(
        (R_C, 0.3), (0.5 * abs(mu0), 2.0 * abs(mu0)), materials=((soft.name, {"alpha": 1.2}),)
    )
    res = compute_map(spec)
    oc = res.data[res.labels[0]]["outcome"]
    assert oc[:, 0].tolist() == ["cannot_hold", "holds"]
    legend = [t.get_text() for lg in map_figure(res).legends for t in lg.get_texts()]
    assert "$\\mu_s = |\\mu_c|$ at rest" in legend


def test_a_run_there_back_slips_and_says_it_does_not_stop(soft):
    """The simulator follows a back-slip (r_c falling until mu_c = -mu_k); here mu_c at rest
    only falls with r_c, so the rubber slides off the coin's top: the run stops, saying so."""
    res = ogden_run(0.01, 0.008)
    assert [e.kind.value for e in res.events] == ["back_slip"]
    assert res.stop_reason == "not realizable"
    assert "the back-slip from r_c = 0.19 at T_ext = 0 T0 does not stop" in res.error
    assert "limits of" not in res.error  # the material declares none


def test_a_design_marks_those_stretches_beyond_the_model(soft, tmp_path):
    st = ogden_design(tmp_path, 1.2, "[0.19, 0.3]")
    assert st[0.19]["beyond_model"] and "mu_c at rest is negative" in st[0.19]["note"]
    assert not st[0.3]["beyond_model"]


def test_a_solve_that_cannot_be_integrated_says_where_and_what_may_help(soft):
    stiff = cs.get_material("ogden-any-test(alpha=1.0)")
    for call in (
        lambda: cs.equilibrium(0.2, 0.0, material=stiff),
        lambda: cs.fold_family(0.2, material=stiff),
    ):
        with pytest.raises(cs.SolverError) as e:
            call()
        assert e.value.key == "r_c"
        assert str(e.value).startswith("r_c = 0.2, ogden-any-test(alpha=1)")
        assert "a larger r_c" in str(e.value)


def test_a_batch_solves_the_rest_where_some_stretches_cannot_be_integrated(soft, tmp_path):
    """Ogden alpha = 1 cannot be integrated at rest for r_c <~ 0.22: those elements come
    back ``failed`` (nan, not valid, not holding), the others as the scalar solver gives
    them; a design marks the failed stretches beyond the model."""
    stiff = cs.get_material("ogden-any-test(alpha=1.0)")
    r_c = np.array([0.15, 0.2, 0.4, 0.6])
    e = cs.equilibrium_batch(r_c, 0.0, material=stiff)
    assert e["failed"].tolist() == [True, True, False, False]
    assert not e["valid"][:2].any() and np.isnan(e["mu_c"][:2]).all()
    for k in (2, 3):
        ref = cs.equilibrium(float(r_c[k]), 0.0, material=stiff)
        assert e["mu_c"][k] == pytest.approx(ref.mu_c, rel=1e-6)
    b = cs.release_tension_batch(r_c, 0.8, material=stiff)
    assert b["failed"].tolist() == [True, True, False, False]
    assert not b["holds"][:2].any()
    assert b["T_release"][2] == pytest.approx(
        cs.release_tension(0.4, 0.8, material=stiff), rel=1e-6
    )
    st = ogden_design(tmp_path, 1.0, "[0.2, 0.4]")
    assert st[0.2]["beyond_model"] and "could not be integrated" in st[0.2]["note"]
    assert not st[0.4]["beyond_model"]


def test_a_run_stopped_before_its_first_row_still_writes_its_folder(soft, tmp_path):
    from ctrt_sim.output.writers import write_run

    res = ogden_run(0.01, 0.008, gif=True)
    assert not res.rows and res.stop_reason == "not realizable"
    names = sorted(p.name for p in write_run(res, tmp_path, plot=True))
    assert names == ["summary.json", "timeline.png", "timeseries.csv"]


def test_the_timeline_shows_friction_needed_the_other_way(soft):
    from ctrt_sim.output.timeline import build_timeline, timeline_data

    res = ogden_run(0.04, 0.03)
    data = timeline_data(res)
    assert np.nanmin(data["mu_c"]) < 0  # the rest state, pulled harder from below
    fig = build_timeline(data)
    am = next(ax for ax in fig.axes if ax.get_ylabel() == r"$\mu_c$ (needed)")
    assert am.get_ylim()[0] < np.nanmin(data["mu_c"])
    d = tomllib.loads(scenario_path("classic_quarter.toml").read_text())
    d.pop("output", None)
    d["sheet"]["r_c"] = 0.1  # neo-Hookean: mu_c at rest 0.055, small but positive
    shipped = timeline_data(cs.simulate(cs.scene_from_dict(d)))
    assert 0 < np.nanmin(shipped["mu_c"]) < 0.1
    am = next(ax for ax in build_timeline(shipped).axes if ax.get_ylabel() == am.get_ylabel())
    assert am.get_ylim()[0] == 0.0  # mu_c > 0 throughout: the axis starts at 0, as before


def test_the_map_leaves_the_grey_blank_where_mu_c_at_rest_is_negative():
    """Below |mu_c| at rest the release tension does not go to 0 when mu_c < 0: no colour
    (nor contour) is drawn under the grey there; where mu_c > 0 it does go to 0."""
    from ctrt_sim.sweep.map_plot import _fill_for_contours

    T = np.array([[np.nan, np.nan], [0.11, 0.02], [0.12, 0.05]])
    oc = np.array([["cannot_hold"] * 2, ["holds"] * 2, ["holds"] * 2], dtype=object)
    mu_rest = np.array([[-0.03, 0.1]] * 3)
    got = _fill_for_contours(T, oc, mu_rest)
    assert np.isnan(got[0, 0]) and got[0, 1] == 0.0
    assert got[1:].tolist() == T[1:].tolist()
