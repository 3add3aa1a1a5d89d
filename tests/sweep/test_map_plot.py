"""map.png: every contour label sits inside its panel, clear of the other labels, the
panel's notes and the star; outcomes are drawn as the map computes them."""

import itertools

import pytest

from ctrt_sim.sweep import load_sweep
from ctrt_sim.sweep.map import compute_map
from ctrt_sim.sweep.map_plot import map_figure, plot_map

MAP = """\
[sweep]
name = "plot map"
[map]
r_c = { from = 0.1, to = 0.7, num = 36 }
mu_s = { from = 0.2, to = 1.4, num = 30 }
mark = [0.4, 0.6]
[units]
coin_radius_mm = 12.13
shear_modulus_MPa = 0.4
thickness_mm = 0.2
"""


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    p = tmp_path_factory.mktemp("map") / "m_sweep.toml"
    p.write_text(MAP)
    return compute_map(load_sweep(p).map)


def _labels(ax):
    from matplotlib.contour import ContourSet

    return [t for c in ax.collections if isinstance(c, ContourSet) for t in c.labelTexts]


@pytest.mark.slow
def test_contour_labels_are_inside_and_apart(result):
    fig = map_figure(result)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    panels = [ax for ax in fig.axes if ax.get_title()]
    assert len(panels) == len(result.spec.materials)
    for ax in panels:
        labels = _labels(ax)
        assert labels, ax.get_title()
        box = ax.get_window_extent(r)
        boxes = [t.get_window_extent(r) for t in labels]
        for t, b in zip(labels, boxes, strict=True):
            assert box.x0 <= b.x0 and b.x1 <= box.x1, (ax.get_title(), t.get_text())
            assert box.y0 <= b.y0 and b.y1 <= box.y1, (ax.get_title(), t.get_text())
        for a, b in itertools.combinations(boxes, 2):
            assert not a.overlaps(b), ax.get_title()
        notes = [t.get_window_extent(r) for t in ax.texts if t not in labels and t.get_text()]
        for b in boxes:
            assert not any(b.overlaps(n) for n in notes), ax.get_title()
        star = [ln for ln in ax.lines if ln.get_marker() == "*"]
        for s in star:
            x, y = ax.transData.transform((s.get_xdata()[0], s.get_ydata()[0]))
            assert not any(b.x0 - 6 < x < b.x1 + 6 and b.y0 - 6 < y < b.y1 + 6 for b in boxes)


def test_neo_hookean_panel_states_its_tension_limit(result):
    fig = map_figure(result)
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    neo = next(t for t in titles if t.startswith("neo-Hookean"))
    assert "below $T_0/4$" in neo
    assert not any("T_0/4" in t for t in titles if not t.startswith("neo-Hookean"))
    T = result.data["neo-hookean"]["T_release"]
    assert float(T[T == T].max()) < 0.25  # what the title says


@pytest.mark.slow
def test_plot_map_writes_a_png(result, tmp_path):
    plot_map(result, tmp_path / "map.png")
    assert (tmp_path / "map.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    "lo, hi, spot",
    [
        (0.1, 0.9, (0.35, "center")),  # the whole range in view
        (0.35, 0.9, (0.3555, "left")),  # cut by the axis's start, too narrow to centre
        (0.1, 0.3, (0.25, "center")),  # half the axis: centred on what shows
        (0.6, 0.9, None),  # none of it shows
    ],
)
def test_the_paper_s_range_label_stays_inside_the_axes(lo, hi, spot):
    from ctrt_sim.sweep.map_regions import range_label_spot

    got = range_label_spot(lo, hi)
    if spot is None:
        assert got is None
    else:
        assert got[0] == pytest.approx(spot[0]) and got[1] == spot[1]
