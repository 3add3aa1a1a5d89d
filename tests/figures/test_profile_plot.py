"""``ctrt-sim solve R_C T_EXT --out DIR``: the profile plot uses the figures' symbols, has
one legend, and marks the pocket mouth (the hole) where the solver puts it."""

import numpy as np
import pytest

import ctrt_sim as cs
from ctrt_sim.output.plots import material_label, plot_profile, profile_figure


@pytest.fixture(scope="module")
def state():
    return cs.equilibrium(0.4, 0.1)


def test_symbols_units_and_one_legend(state):
    fig = profile_figure(state)
    axes = fig.axes
    assert len(axes) == 3
    assert [ax.get_xlabel() for ax in axes] == [r"$r/R_c$ (undeformed radius)"] * 3
    assert axes[0].get_ylabel().startswith("$R/R_c$")
    assert "$/\\,T_0$" in axes[1].get_ylabel() and "4 G h_0" in axes[1].get_ylabel()
    assert axes[2].get_ylabel().startswith("$h/h_0$")
    legends = [ax.get_legend() for ax in axes if ax.get_legend()] + list(fig.legends)
    assert len(legends) == 1
    labels = [t.get_text() for t in legends[0].texts]
    assert any("pocket mouth" in t for t in labels)
    assert any("|T_r|" in t for t in labels) and any("|T_\\phi|" in t for t in labels)
    assert "neo-Hookean" in fig._suptitle.get_text() and "$r_c$ = 0.4" in fig._suptitle.get_text()


def test_the_pocket_mouth_is_marked_at_the_hole(state):
    fig = profile_figure(state)
    ax_R = fig.axes[0]
    marks = [ln for ln in ax_R.lines if ln.get_marker() == "o" and len(ln.get_xdata()) == 1]
    assert len(marks) == 1
    x, y = marks[0].get_xdata()[0], marks[0].get_ydata()[0]
    assert x == pytest.approx(state.r_h, rel=1e-9) and y == pytest.approx(state.R_h, rel=1e-6)
    # and on the tensions: T_r = 0 there, inside the axes
    ax_T = fig.axes[1]
    ys = sorted(ln.get_ydata()[0] for ln in ax_T.lines if ln.get_marker() == "o")
    assert ys[0] == pytest.approx(0.0, abs=1e-9) and ax_T.get_ylim()[0] < 0
    # the coin edge is drawn at r_c
    assert any(
        np.allclose(ln.get_xdata(), state.r_c) for ln in ax_R.lines if len(ln.get_xdata()) == 2
    )


def test_material_labels():
    assert material_label(cs.get_material("neo-hookean")) == "neo-Hookean"
    assert material_label(cs.get_material("gent", J_m=30)) == "Gent ($J_m$ = 30)"


def test_an_invalid_state_says_so_and_the_title_fits(tmp_path):
    e = cs.equilibrium(0.2, 0.9 * cs.T_max(0.2, material="hookean"), material="hookean")
    assert not e.valid
    fig = profile_figure(e)
    fig.canvas.draw()
    t = fig._suptitle
    assert "NOT VALID" in t.get_text()
    box = t.get_window_extent(fig.canvas.get_renderer())
    assert box.x0 >= 0 and box.x1 <= fig.bbox.x1 and box.y1 <= fig.bbox.y1
    p = plot_profile(e, tmp_path / "profile.png")
    assert p.read_bytes()[:4] == b"\x89PNG"
