"""What a reader sees: caption numbers come from the plotted data, legend markers are on
the plot, colours and line styles can be told apart, nothing is hidden, cut or sampled
so coarsely that it kinks."""

import itertools
import re

import numpy as np
import pytest
from scipy.optimize import brentq

import ctrt_sim as cs
from ctrt_sim import figures as F
from ctrt_sim.figures import data as D
from ctrt_sim.figures import paper as P
from ctrt_sim.model.batch import equilibrium_batch, release_tension_batch


def _rgb(c):
    from matplotlib.colors import to_rgb

    return np.array(to_rgb(c))


def _dist(a, b):
    return float(np.linalg.norm(_rgb(a) - _rgb(b)))


def _drawn(fig):
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _marker_box_ok(ax, ln, r):
    """Every marker of ``ln`` is inside its axes (whole, unless it is not clipped)."""
    box = ax.get_window_extent(r)
    xy = ax.transData.transform(np.column_stack([ln.get_xdata(), ln.get_ydata()]))
    rad = 0.0 if not ln.get_clip_on() else 0.5 * ln.get_markersize() * ln.figure.dpi / 72
    return bool(
        np.all(xy[:, 0] - rad >= box.x0 - 0.5)
        and np.all(xy[:, 0] + rad <= box.x1 + 0.5)
        and np.all(xy[:, 1] - rad >= box.y0 - 0.5)
        and np.all(xy[:, 1] + rad <= box.y1 + 0.5)
    )


def _open(face):
    """An open marker (white or no face) or a filled one: the legend's grey stands for
    any colour."""
    from matplotlib.colors import to_rgba

    if isinstance(face, str) and face.lower() == "none":
        return True
    c = to_rgba(face)
    return c[3] == 0 or c[:3] == (1.0, 1.0, 1.0)


def legend_markers_are_plotted(fig):
    """Each marker a legend shows appears on its axes, whole and inside the view."""
    r = _drawn(fig)
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is None:
            continue
        for h in leg.legend_handles:
            m = getattr(h, "get_marker", lambda: "None")()
            if m in ("None", "", None, " "):
                continue
            same = [
                ln
                for ln in ax.lines
                if len(ln.get_xdata())
                and ln.get_marker() == m
                and _open(ln.get_markerfacecolor()) == _open(h.get_markerfacecolor())
            ]
            assert same, f"{ax.get_title()!r}: legend marker {m!r} is not plotted"
            assert any(_marker_box_ok(ax, ln, r) for ln in same), (ax.get_title(), m)


def texts_inside_figure(fig):
    """No text sticks out of the figure, and the caption overlaps no axes."""
    r = _drawn(fig)
    fb = fig.bbox
    texts = list(fig.texts) + [fig._suptitle] if fig._suptitle else list(fig.texts)
    for ax in fig.axes:
        texts += [ax.title, ax.xaxis.label, ax.yaxis.label]
        if ax.get_legend():
            texts.append(ax.get_legend())
    for t in texts:
        if t is None or not t.get_visible() or (hasattr(t, "get_text") and not t.get_text()):
            continue
        e = t.get_window_extent(r)
        assert e.x0 >= fb.x0 - 1 and e.x1 <= fb.x1 + 1, t
        assert e.y0 >= fb.y0 - 1 and e.y1 <= fb.y1 + 1, t
    for cap in fig.texts:
        e = cap.get_window_extent(r)
        for ax in fig.axes:
            assert not e.overlaps(ax.get_tightbbox(r)), (cap.get_text(), ax.get_title())


# ------------------------------------------------------------------------- Fig. 15


@pytest.fixture(scope="module")
def fig15():
    return D.fig15_data()


def _scalar_rel(r_c):
    hk = cs.equilibrium(r_c, 0.0, material="hookean").R_h
    return cs.equilibrium(r_c, 0.0, material="neo-hookean").R_h / hk - 1.0


def test_fig15_numbers_are_the_models(fig15):
    # the largest difference on the trick's range, against the scalar solver
    band = np.linspace(0.2, 0.5, 13)
    true_max = max(abs(_scalar_rel(float(x))) for x in band)
    assert fig15["max_diff_band"] == pytest.approx(true_max, abs=2e-5)
    assert fig15["max_diff_band"] == pytest.approx(0.1182, abs=1e-4)
    # where the difference crosses the paper's 20 %
    cross = brentq(lambda x: _scalar_rel(x) + 0.2, 0.05, 0.2, xtol=1e-10)
    assert fig15["r_c_cross"] == pytest.approx(cross, abs=2e-4)
    assert round(fig15["r_c_cross"], 3) == round(cross, 3) == 0.105


def test_fig15_caption_states_the_plotted_numbers(fig15):
    fig = F.build_fig15(fig15)
    cap = " ".join(t.get_text().replace("\n", " ") for t in fig.texts)
    assert cap == P.fig15_caption(fig15).replace("\n", " ")
    m = re.search(r"at most ([\d.]+) % on 0\.2 <= r_c <= 0\.5", cap)
    assert m and float(m.group(1)) == round(100 * fig15["max_diff_band"], 1)
    m = re.search(r"only for r_c < ([\d.]+)", cap)
    assert m and float(m.group(1)) == round(fig15["r_c_cross"], 3)
    # the plotted difference is the data the numbers come from
    ax2 = fig.axes[1]
    red = next(ln for ln in ax2.lines if ln.get_label() == "neo-Hookean vs Hookean")
    y = np.asarray(red.get_ydata())
    x = np.asarray(red.get_xdata())
    band = (x >= 0.2) & (x <= 0.5)
    assert np.max(np.abs(y[band])) == pytest.approx(100 * fig15["max_diff_band"], rel=1e-12)
    texts_inside_figure(fig)


def test_fig15_is_smooth_at_small_r_c(fig15):
    """Sampled finely below r_c = 0.05: the polygon is within 0.002 of the curve there."""
    for key, model in (("hookean", "hookean"), ("neo", "neo-hookean")):
        c = fig15[key]
        x, y = c["r_c"], c["R_h"]
        small = np.flatnonzero(x[1:] < 0.05)
        assert small.size >= 40, key
        mid = 0.5 * (x[small] + x[small + 1])
        true = equilibrium_batch(mid, 0.0, material=model)["R_h"]
        assert np.max(np.abs(0.5 * (y[small] + y[small + 1]) - true)) < 2e-3, key
        assert x[0] <= 1e-3


# ------------------------------------------------------------------- Figs. 8, 12, 17


@pytest.fixture(scope="module")
def profiles():
    return D.profiles_data()


@pytest.mark.parametrize("build", [P.build_fig07, P.build_fig08, P.build_fig09])
def test_profile_legend_markers_appear_on_the_plot(profiles, build):
    fig = build(profiles)
    legend_markers_are_plotted(fig)
    texts_inside_figure(fig)


def test_fig08_marks_the_hole_on_both_tensions(profiles):
    fig = P.build_fig08(profiles)
    for ax, pan in zip(fig.axes, profiles["panels"], strict=True):
        holes = [ln for ln in ax.lines if ln.get_marker() == "o" and len(ln.get_xdata())]
        assert len(holes) == 2 * len(pan["states"])  # |T_r| (= 0 there) and |T_phi|
        assert any(ln.get_ydata()[0] == pytest.approx(0.0, abs=1e-9) for ln in holes)
        assert ax.get_ylim()[0] < 0  # room for the markers at T_r = 0


def test_fig12_neighbouring_r_c_have_distinct_colours():
    d = D.fig12_data()
    fig = P.build_fig12(d)
    ax = fig.axes[0]
    col = {}
    for ln in ax.lines:
        m = re.fullmatch(r"\$r_c = ([\d.]+)\$", ln.get_label())
        if m:
            col[float(m.group(1))] = ln.get_color()
    assert sorted(col) == sorted(c["r_c"] for c in d["curves"])
    ordered = [col[k] for k in sorted(col)]
    assert min(_dist(a, b) for a, b in itertools.pairwise(ordered)) >= 0.3
    legend_markers_are_plotted(fig)


@pytest.fixture(scope="module")
def fig17():
    return D.fig17_data()


def test_fig17_zoom_panel_holds_every_release_point(fig17):
    fig = P.build_fig17(fig17)
    full, zoom = fig.axes[0], fig.axes[1]
    pts = [c["point"] for c in fig17["crossings"] if c["point"]]
    assert len(pts) >= 10
    (x0, x1), (y0, y1) = zoom.get_xlim(), zoom.get_ylim()
    for x, y in pts:
        assert x0 < x < x1 and y0 < y < y1
    assert y1 - y0 <= 0.3 * (full.get_ylim()[1] - full.get_ylim()[0])
    assert x1 - x0 < full.get_xlim()[1] - full.get_xlim()[0]
    # every stability limit and its ends are inside the zoom too
    for lo in fig17["loci"]:
        for e in lo["ends"]:
            assert x0 < e < x1
    legend_markers_are_plotted(fig)
    texts_inside_figure(fig)


def test_fig17_limits_can_be_told_apart(fig17):
    fig = P.build_fig17(fig17)
    loci = [ln for ln in fig.axes[1].lines if ln.get_label().startswith("stability limit")]
    assert len(loci) == len(fig17["loci"]) == 3
    for a, b in itertools.combinations(loci, 2):
        assert _dist(a.get_color(), b.get_color()) >= 0.4
        assert a._unscaled_dash_pattern != b._unscaled_dash_pattern  # own dashes each
    # and from the tension curves (viridis)
    curves = [ln for ln in fig.axes[1].lines if ln.get_label().startswith("$T_{ext}")]
    for a in loci:
        assert min(_dist(a.get_color(), c.get_color()) for c in curves) >= 0.3
    # release points carry the colour of their limit
    crosses = [ln for ln in fig.axes[1].lines if ln.get_marker() == "x" and len(ln.get_xdata())]
    assert {ln.get_color() for ln in crosses} == {ln.get_color() for ln in loci}


# ------------------------------------------------------------------------- extras


def _line(ax, label):
    return next(ln for ln in ax.lines if ln.get_label() == label)


@pytest.mark.slow
def test_materials_gent_line_shows_over_the_neo_hookean_one():
    d = D.materials_rh_data()
    fig = F.FIGURES["extra_materials_Rh_vs_rc"][1](d)
    for ax in fig.axes:
        gent, neo = _line(ax, r"Gent ($J_m$ = 30)"), _line(ax, "neo-Hookean")
        assert gent.get_zorder() > neo.get_zorder()
        assert neo.get_alpha() is not None and neo.get_alpha() <= 0.5  # a band seen through
        assert gent.get_linewidth() < neo.get_linewidth()
        assert _dist(gent.get_color(), neo.get_color()) >= 0.4
    texts_inside_figure(fig)


@pytest.fixture(scope="module")
def release():
    return D.materials_release_data()


@pytest.mark.slow
def test_materials_release_T_max_lines_are_on_top(release):
    fig = F.FIGURES["extra_materials_release"][1](release)
    for ax in fig.axes:
        dotted = [ln for ln in ax.lines if ln.get_linestyle() == ":" and len(ln.get_xdata())]
        solid = [ln for ln in ax.lines if ln.get_linestyle() == "-" and len(ln.get_xdata())]
        n = len(cs.model.catalog.shipped())
        assert len(dotted) == n and len(solid) == n
        assert min(ln.get_zorder() for ln in dotted) > max(ln.get_zorder() for ln in solid)
    texts_inside_figure(fig)


@pytest.mark.slow
@pytest.mark.parametrize("key", ["gent", "mooney-rivlin", "neo-hookean"])
def test_materials_release_curves_are_sampled_where_they_bend(release, key):
    """The drawn polygon stays within 0.003 T0 of the curve (a line width), also at the
    sharp peak of the Gent curve."""
    mat = dict(D.materials())[key]
    for k, mu in enumerate(release["mus"]):
        lo = release["release"][key][k]
        x, T = lo["r_c"], lo["T_release"]
        mid = 0.5 * (x[1:] + x[:-1])
        d = release_tension_batch(mid, mu, material=mat)
        ok = d["holds"] & np.isfinite(d["T_release"])
        assert ok.mean() > 0.95
        err = np.abs(0.5 * (T[1:] + T[:-1]) - d["T_release"])[ok]
        assert err.max() < 3e-3, (key, mu, float(err.max()), float(mid[ok][np.argmax(err)]))
