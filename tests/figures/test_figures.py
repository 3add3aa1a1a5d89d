"""The figure set: every figure is produced, and what is plotted is the model's answer
(paper values, closed forms, independent solver paths), with invalid states dashed
or left out, never drawn as valid."""

import math
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT

import ctrt_sim as cs
from ctrt_sim import figures as F
from ctrt_sim.model import hookean as hk

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _curve(data, T):
    return next(c for c in data["curves"] if c["T_ext"] == T)


# ------------------------------------------------------------------ data vs model


@pytest.fixture(scope="module")
def fig06():
    return F.fig06_data()


def test_fig06_rest_curve_passes_through_the_papers_value(fig06):
    c = _curve(fig06, 0.0)
    assert np.interp(0.5, c["r_c"], c["R_h"]) == pytest.approx(0.7727, abs=5e-4)
    # and is the Hookean rest hole everywhere (T_ext = 0: R_h = r_h)
    for i in range(0, c["r_c"].size, 17):
        assert c["R_h"][i] == pytest.approx(hk.rest_hole(c["r_c"][i]), rel=1e-9)


def test_fig06_curves_end_where_R_h_reaches_one(fig06):
    for c in fig06["curves"]:
        assert math.isfinite(c["r_c_end"])
        assert 1 - c["R_h"][-1] < 1e-6 and c["r_c_end"] - c["r_c"][-1] < 1e-6
        assert np.all(np.diff(c["R_h"]) > 0)  # the hole widens as the top stretch drops
        if c["T_ext"] > 0:
            assert hk.T_max(c["r_c_end"], 1.2) == pytest.approx(c["T_ext"], rel=1e-9)
            assert c["r_c"][-1] < c["r_c_end"]
        else:
            assert c["r_c_end"] == 1.0
    # more tension, larger hole at the same r_c
    Rh = [np.interp(0.3, c["r_c"], c["R_h"]) for c in fig06["curves"]]
    assert np.all(np.diff(Rh) > 0)


@pytest.fixture(scope="module")
def fig12():
    return F.fig12_data()


def test_fig12_dashed_only_for_large_stretch(fig12):
    for c in fig12["curves"]:
        if c["r_c"] < 1 / 3:
            assert not c["valid"].all(), c["r_c"]
            assert c["valid"][-1]  # the rest state is realizable
            # the invalid part is the one near r_h -> r_c (large T_ext)
            assert not c["valid"][0]
        else:
            assert c["valid"].all(), c["r_c"]
    # the flag agrees with the fold slope of the closed form, point by point
    c = next(c for c in fig12["curves"] if c["r_c"] == 0.2)
    for x, ok in zip(c["r_h"][:-1:7], c["valid"][:-1:7], strict=True):
        assert ok == (hk.min_fold_slope(0.2, float(x)) > 0)


def test_fig12_paper_values(fig12):
    c = next(c for c in fig12["curves"] if c["r_c"] == 0.5)
    assert c["r_h_rest"] == pytest.approx(0.7727, abs=5e-5)
    assert c["mu_rest"] == pytest.approx(0.6508, abs=5e-5)
    assert np.interp(0.6, c["r_h"], c["mu_c"]) == pytest.approx(0.804, abs=1e-3)
    assert np.all(np.diff(c["mu_c"]) < 0)  # mu_c rises as r_h falls (T_ext rises)


def test_fig12_draws_the_invalid_parts_dashed(fig12):
    fig = F.build_fig12(fig12)
    ax = fig.axes[0]
    dashed = [ln for ln in ax.lines if ln.get_linestyle() == "--" and len(ln.get_xdata())]
    assert dashed
    xs = np.concatenate([ln.get_xdata() for ln in dashed])
    assert xs.max() < 1 / 3 + 0.05  # dashes only near r_h -> r_c for r_c < 1/3


def test_plot_validity_splits_solid_and_dashed_and_skips_nan():
    fig, axs = F.figure()
    ax = axs[0, 0]
    x = np.arange(7.0)
    y = np.array([0, 1, 2, np.nan, 4, 5, 6.0])
    valid = np.array([1, 1, 0, 0, 0, 1, 1], bool)
    F.plot_validity(ax, x, y, valid, label="c")
    styles = [ln.get_linestyle() for ln in ax.lines]
    assert styles == ["-", "--", "-"]
    for ln in ax.lines:
        assert np.all(np.isfinite(ln.get_ydata()))
    # joined: the dashed run starts at the last solid point, the solid resumes at the last dash
    assert ax.lines[1].get_xdata()[0] == 1 and ax.lines[2].get_xdata()[0] == 4
    assert [ln.get_label() for ln in ax.lines][0] == "c"


def test_profiles_follow_table_1():
    d = F.profiles_data(r_cs=(0.5,), tensions=(0.0, 0.1))
    rest, pushed = d["panels"][0]["states"]
    for s in (rest, pushed):
        m1 = s["region"] == 1
        assert np.allclose(s["R"][m1], s["r"][m1] / 0.5)
        assert np.allclose(s["thickness"][m1], 0.25)  # h/h0 = r_c^2 on the coin
        m3 = s["region"] == 3
        assert s["T_r"][m3][-1] == pytest.approx(s["T_ext"], abs=1e-9)  # T_r = T_ext at rim
        assert s["T_r"][m3][0] == pytest.approx(0.0, abs=1e-9)  # free at the hole
    m3 = rest["region"] == 3
    assert np.allclose(rest["R"][m3], rest["r"][m3])  # undeformed without tension
    assert np.allclose(rest["thickness"][m3], 1.0)
    assert rest["r_h"] == pytest.approx(0.7727, abs=5e-5)


def test_fig13_neo_hookean_state_is_the_solvers():
    d = F.fig13_data()
    s = d["panels"][1]["states"]["neo-hookean"]
    e = cs.equilibrium(0.5, 0.10, material="neo-hookean")
    assert s["valid"] and s["R_h"] == pytest.approx(e.R_h, rel=1e-9)
    m3 = s["region"] == 3
    assert s["R"][m3][0] == pytest.approx(e.R_h, rel=1e-6)


def test_fig15_models_within_20_percent_in_the_ctrt_range():
    d = F.fig15_data()
    ctrt = d["r_c"] >= 0.2
    assert ctrt.sum() > 20
    assert np.max(np.abs(d["rel_diff"][ctrt])) < 0.2
    nh = d["neo"]
    e = cs.equilibrium(0.4, 0.0, material="neo-hookean")
    assert np.interp(0.4, nh["r_c"], nh["R_h"]) == pytest.approx(e.R_h, abs=1e-3)


def test_fig16_neo_hookean_curve_agrees_with_the_at_hole_solver():
    c = F.mu_vs_rh("neo-hookean", 0.3)
    assert c["valid"].all() and np.all(np.diff(c["r_h"]) > 0)
    for i in (5, 40, 80, c["r_h"].size - 1):
        e = cs.equilibrium_at_hole(0.3, float(c["r_h"][i]), material="neo-hookean")
        assert e.mu_c == pytest.approx(c["mu_c"][i], rel=1e-5)
    e0 = cs.equilibrium(0.3, 0.0, material="neo-hookean")
    assert c["r_h_rest"] == pytest.approx(e0.r_h, rel=1e-7)  # batch vs scalar, rtol 1e-8
    assert c["mu_rest"] == pytest.approx(e0.mu_c, rel=1e-7)


@pytest.fixture(scope="module")
def fig17():
    return F.fig17_data()


def test_fig17_curves_end_at_R_h_one(fig17):
    for c in fig17["curves"]:
        assert math.isfinite(c["r_c_end"])
        assert 1 - c["R_h"][-1] < 1e-6 and c["r_c_end"] - c["r_c"][-1] < 1e-6
        if c["T_ext"] > 0:
            tm = cs.T_max(c["r_c_end"], material="neo-hookean")
            assert tm == pytest.approx(c["T_ext"], rel=1e-6)


def test_fig17_release_points_lie_on_both_curves(fig17):
    n = 0
    for x in fig17["crossings"]:
        if x["point"] is None:
            continue
        n += 1
        r_c, R_h = x["point"]
        solid = _curve(fig17, x["T_ext"])
        assert np.interp(r_c, solid["r_c"], solid["R_h"]) == pytest.approx(R_h, abs=2e-3)
        e = cs.equilibrium(r_c, x["T_ext"], material="neo-hookean")
        assert e.mu_c == pytest.approx(x["mu"], abs=0.02)
    assert n >= 10


def test_fig17_stability_limits_close_on_the_rest_curve(fig17):
    rest = _curve(fig17, 0.0)
    for lo in fig17["loci"]:
        assert len(lo["ends"]) == 1
        x = lo["ends"][0]
        assert lo["T_release"][-1] == 0.0 and lo["r_c"][-1] == x
        assert lo["R_h"][-1] == pytest.approx(np.interp(x, rest["r_c"], rest["R_h"]), abs=1e-3)
        assert cs.equilibrium(x, 0.0).mu_c == pytest.approx(lo["mu"], abs=1e-6)
        # a larger friction coefficient holds up to a smaller stretch (larger r_c)
    ends = [lo["ends"][0] for lo in fig17["loci"]]
    assert np.all(np.diff(ends) > 0)


def test_gent_is_left_out_beyond_its_locking_stretch():
    c = F.rh_vs_rc(cs.get_material("gent", J_m=30), 0.0)
    assert c["r_c"].min() > 0.24  # 1/r_c within the locking limit (I1 - 3 < J_m)
    assert np.all(np.isfinite(c["R_h"]))
    lo = F.release_locus(cs.get_material("gent", J_m=30), 0.6, n=40)
    assert lo["r_c"].min() > 0.24 and np.all(np.isfinite(lo["T_release"]))


@pytest.mark.parametrize("model, params", [("neo-hookean", {}), ("gent", {"J_m": 30})])
def test_the_release_loci_are_the_scalar_solvers_to_a_tenth_of_a_pixel(model, params):
    """The loci are solved at the figures' looser tolerance: at every fifth point they are
    within 1e-4 of their range of the scalar release solve at 1e-8."""
    mat = cs.get_material(model, **params)
    lo = F.release_locus(mat, 0.8, n=40)
    span = np.ptp(lo["T_release"])
    for x, T in list(zip(lo["r_c"], lo["T_release"], strict=True))[1:-1:5]:
        assert T == pytest.approx(cs.release_tension(x, 0.8, material=mat), abs=1e-4 * span)


def test_timeline_data_matches_the_simulation():
    d = F.timeline_data()
    kinds = [e["kind"] for e in d["events"]]
    assert kinds[0] == "slip_start" and "ejection" in kinds
    on = d["events"][0]
    assert on["T_ext"] == pytest.approx(cs.release_tension(0.4, 0.6), rel=1e-6)
    stick = d["phase"] == "stick"
    assert np.nanmax(d["mu_c"][stick]) <= d["mu_s"] + 1e-9
    assert np.isnan(d["mu_c"][d["phase"] == "ejected"]).all()


# ------------------------------------------------------------------ the pictures


def _check_figure(fig, name):
    """Every panel has data, axis labels and a legend; nothing non-finite is drawn."""
    axes = [ax for ax in fig.axes if ax.get_visible() and ax.axison]
    assert axes, name
    for ax in axes:
        lines = [ln for ln in ax.lines if len(ln.get_xdata())]
        assert lines, f"{name}: empty panel {ax.get_title()!r}"
        for ln in lines:
            assert np.all(np.isfinite(np.asarray(ln.get_xydata(), float))), name
        assert ax.get_ylabel(), f"{name}: no y label"
        if ax.get_legend() is None:  # a panel may share the legend of its neighbour
            own = {ln.get_label() for ln in lines if not ln.get_label().startswith("_")}
            shown = {t.get_text() for a in fig.axes if a.get_legend() for t in a.get_legend().texts}
            assert own and own <= shown, f"{name}: no legend for {ax.get_title()!r}"
    assert any(ax.get_xlabel() for ax in axes), f"{name}: no x label"
    captions = [t.get_text() for t in fig.texts]
    assert any("paper Fig." in c or c.startswith("extra") for c in captions), name
    if name.startswith("fig"):
        num = str(int(name[3:5]))
        assert any(f"paper Fig. {num}" in c for c in captions), name


def test_one_figure_is_written_atomically(tmp_path, fig06):
    paths = F.make_figures(tmp_path, names=["fig06_Rh_vs_rc"])
    assert [p.name for p in paths] == ["fig06_Rh_vs_rc.png"]
    assert paths[0].read_bytes()[:8] == PNG_MAGIC
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig06_Rh_vs_rc.png"]
    _check_figure(F.build_fig06(fig06), "fig06_Rh_vs_rc")


def test_a_failing_figure_does_not_stop_the_others(tmp_path, monkeypatch):
    def boom():
        raise cs.SolverError("no convergence")

    monkeypatch.setitem(F.FIGURES, "fig12_mu_vs_rh_hookean", (boom, F.build_fig12))
    errs = []
    paths = F.make_figures(
        tmp_path,
        names=["fig12_mu_vs_rh_hookean", "fig07_R_profiles"],
        on_error=lambda n, e: errs.append(n),
    )
    assert errs == ["fig12_mu_vs_rh_hookean"]
    assert [p.name for p in paths] == ["fig07_R_profiles.png"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig07_R_profiles.png"]


def test_importing_figures_does_not_import_matplotlib():
    code = "import sys, ctrt_sim.figures; assert 'matplotlib' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


@pytest.mark.slow
def test_whole_set_from_a_plain_install(installed_copy):
    run, work = installed_copy  # the push timeline needs the shipped scene: package data
    done = run("figures", "--out", "figs")
    assert done.returncode == 0, done.stderr
    out = work / "figs"
    printed = [str(work / p) for p in done.stdout.split()]
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(f"{n}.png" for n in F.FIGURES)  # no temporary files left
    assert sorted(printed) == sorted(str(out / n) for n in names)
    for n in names:
        b = (out / n).read_bytes()
        assert b[:8] == PNG_MAGIC and len(b) > 20_000, n


@pytest.mark.slow
def test_every_figure_is_labelled_and_draws_only_finite_data():
    from test_pictures import legend_markers_are_plotted, texts_inside_figure

    cache = {}
    for name, (data_fn, build_fn) in F.FIGURES.items():
        if data_fn not in cache:
            cache[data_fn] = data_fn()
        fig = build_fn(cache[data_fn])
        _check_figure(fig, name)
        texts_inside_figure(fig)  # nothing cut at the figure's edge, captions clear of axes
        legend_markers_are_plotted(fig)  # a marker in a legend is on the plot, whole
