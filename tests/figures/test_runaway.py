"""The runaway figure: the sign of d mu_c / d r_c at fixed T_ext is the model's, its
boundary is a root (checked against an independent scalar root), the caption's rule is
the simulator's, and the Hookean folds that are not realizable are drawn where they are."""

import numpy as np
import pytest
from matplotlib.colors import to_rgba
from scipy.optimize import brentq

import ctrt_sim as cs
from ctrt_sim.figures.runaway import BLUE, build_runaway, runaway_data, slope_map
from ctrt_sim.model.catalog import shipped
from ctrt_sim.sim.kinds import EventKind

MR = {"model": "mooney-rivlin", "C01_over_C10": 0.1}


@pytest.fixture(scope="module")
def data():
    return runaway_data(n_r=40)


@pytest.fixture(scope="module")
def fig(data):
    f = build_runaway(data)
    f.canvas.draw()
    return f


def _slope(mat, r, T, h=1e-5):
    """The test's own slope: central differences of scalar solves at a tight tolerance."""
    mu = [cs.equilibrium(x, T, material=mat, rtol=1e-11).mu_c for x in (r - h, r + h)]
    return (mu[1] - mu[0]) / (2 * h)


def _panel(data, fig, model):
    k = next(i for i, p in enumerate(data["panels"]) if p["model"] == model)
    return data["panels"][k], fig.axes[k]


def test_the_claim_holds_for_hookean_and_neo_hookean_sheets(data):
    for p in data["panels"][:2]:
        assert p["boundary_at_rest"] is None
        assert np.nanmin(p["slope"]) > 0  # mu_c rises with r_c everywhere
        assert np.isnan(p["falling"]["lo"]).all()


@pytest.mark.parametrize(
    "model, params, T, lo, hi",
    [
        ("mooney-rivlin", {"C01_over_C10": 0.1}, 0.0, 0.25, 0.32),
        ("gent", {"J_m": 30}, 0.2, 0.27, 0.32),
    ],
)
def test_the_boundary_is_the_root_of_the_slope(data, fig, model, params, T, lo, hi):
    mat = cs.get_material(model, **params)
    truth = brentq(lambda r: _slope(mat, r, T), lo, hi, xtol=1e-9)
    p, ax = _panel(data, fig, model)
    (line,) = [ln for ln in ax.lines if ln.get_gid() == "boundary"]
    r, t = line.get_data()
    assert np.interp(T, t[np.isfinite(r)], r[np.isfinite(r)]) == pytest.approx(truth, abs=2e-4)
    if T == 0.0:  # Mooney-Rivlin 0.1 at rest: 0.286 (a grid once read 0.28)
        (txt,) = [t for t in ax.texts if t.get_gid() == "boundary_at_rest"]
        assert txt.get_text().endswith(f"{truth:.3f}") and f"{truth:.3f}" == "0.286"
    else:  # Gent J_m = 30 at T_ext = 0.2: 0.297 (a contour once read 0.286)
        assert round(truth, 3) == 0.297


def test_the_blue_fill_and_the_line_agree(data, fig):
    p, ax = _panel(data, fig, "mooney-rivlin")
    (fill,) = [c for c in ax.collections if c.get_gid() == "falling"]
    to_px = ax.transData.transform
    r_b = np.interp(0.1, p["falling"]["T"], p["falling"]["boundary"])
    path = fill.get_paths()[0]
    assert path.contains_point(to_px((r_b - 0.003, 0.1)), transform=None) or path.contains_point(
        (r_b - 0.003, 0.1)
    )
    assert not path.contains_point((r_b + 0.003, 0.1))
    assert fill.get_facecolor()[0] == pytest.approx(to_rgba(BLUE))


def test_the_map_sign_agrees_with_scalar_solves():
    mat = cs.get_material("mooney-rivlin", C01_over_C10=0.1)
    r_c = np.linspace(0.1, 0.6, 26)
    T = np.array([0.0, 0.1, 0.2])
    d = slope_map("mooney-rivlin", {"C01_over_C10": 0.1}, r_c, T)
    for i, j in [(0, 3), (0, 20), (1, 5), (1, 18), (2, 2), (2, 8)]:
        assert np.sign(d["slope"][i, j]) == np.sign(_slope(mat, r_c[j], T[i])), (i, j)


def _scene(mu_k):
    return cs.scene_from_dict(
        {
            "sheet": {"r_c": 0.15},
            "material": dict(MR),
            "friction": {"static": 0.6, "kinetic": mu_k},
            "push": {"dt": 0.01, "steps": [{"ramp_to": 0.27, "duration": 2.7}]},
        }
    )


def test_a_slip_in_the_blue_region_runs_away_at_once_with_a_large_kinetic_drop(data):
    """The caption's rule: a slip where mu_c falls runs away at once when mu_k is below
    the least mu_c ahead (Mooney-Rivlin 0.1, r_c 0.15, mu_s 0.6, mu_k 0.45) and creeps
    when mu_k = mu_s."""
    fast = cs.simulate(_scene(0.45)).events
    slip = fast[0]
    assert slip.kind == EventKind.SLIP_START
    p = next(p for p in data["panels"] if p["model"] == "mooney-rivlin")
    r_b = np.interp(slip.T_ext, p["falling"]["T"], p["falling"]["boundary"])
    assert slip.r_c < r_b  # the slip starts in the blue region
    assert fast[1].kind == EventKind.EJECTION and fast[1].t == slip.t  # at once
    slow = cs.simulate(_scene(0.6)).events
    assert slow[1].kind != EventKind.EJECTION  # creep first: no runaway at the slip
    assert slow[-1].kind == EventKind.EJECTION and slow[-1].t > slow[0].t
    cap = " ".join(t.get_text() for t in build_runaway(data).texts).replace("\n", " ")
    assert "runs away at once" in cap and "not the ejection" not in cap


def test_the_hookean_folds_that_are_not_realizable_are_hatched_where_they_are(data, fig):
    p, ax = _panel(data, fig, "hookean")
    mat = cs.get_material("hookean")
    t_max = cs.equilibrium_batch(0.2, 0.0, material=mat)["T_max"]
    assert not cs.equilibrium_batch(0.2, 0.98 * t_max, material=mat)["valid"]  # the premise
    (hatch,) = [a for a in ax.patches if a.get_gid() == "unrealizable"]
    assert hatch.get_hatch() and hatch.contains_point(ax.transData.transform((0.2, 0.98 * t_max)))
    assert ax.get_ylim()[1] > 0.98 * t_max  # visible on the axes
    (fold,) = [a for a in ax.patches if a.get_gid() == "fold"]
    for xy in [(0.2, 0.3), (0.3, 0.42), (0.1, 0.42)]:  # valid folds: red, not grey
        assert cs.equilibrium_batch(*xy, material=mat)["valid"]
        assert fold.contains_point(ax.transData.transform(xy))
        assert not hatch.contains_point(ax.transData.transform(xy))
    labels = [t.get_text() for t in fig.axes[-1].get_legend().get_texts()]
    assert any("not realizable" in s for s in labels)


def test_the_not_realizable_legend_entry_only_where_the_region_shows(data):
    d = dict(data, panels=[p for p in data["panels"] if p["model"] != "hookean"])
    f = build_runaway(d)
    leg = next(ax.get_legend() for ax in f.axes if ax.get_legend())
    assert not any("not realizable" in t.get_text() for t in leg.get_texts())


def test_the_figure_draws(data, fig):
    n = len(data["panels"])
    assert n == len(shipped()) and len(fig.axes) == n + n % 2  # a spare panel: the legend
    assert all(
        ax.get_xlabel() or ax.get_ylabel() or ax.get_title() or ax.get_legend() for ax in fig.axes
    )


def test_the_release_lines_are_the_materials_release_loci(data):
    """The runaway figure draws the loci of the materials' release figure (one solve for
    both in a run): the same points, closed at T_ext = 0 where the pocket stops holding."""
    from ctrt_sim.figures.data import RELEASE_MU, release_lines

    p = next(p for p in data["panels"] if p["model"] == "neo-hookean")
    for mu, locus in zip(RELEASE_MU, release_lines(cs.get_material("neo-hookean")), strict=True):
        r, t = p["release"][mu]
        assert np.array_equal(r, locus["r_c"]) and np.array_equal(t, locus["T_release"])
        assert locus["ends"] and t[np.argmin(np.abs(r - locus["ends"][0]))] == 0.0
