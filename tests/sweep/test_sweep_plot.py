"""sweep.png shows only panels that carry information: no panel of a constant, no time
panel that merely repeats the tension one (t = T_release / rate), no outcome map of one
outcome; coinciding groups stay visible; a one-parameter sweep's title is not cut."""

import numpy as np
import pytest

from ctrt_sim.sweep import load_sweep
from ctrt_sim.sweep.plot import plot_sweep, sweep_figure
from ctrt_sim.sweep.spec import RESULT_COLUMNS, cell

BASE = """\
[scene]
name = "base"
[sheet]
r_c = 0.4
[material]
model = "neo-hookean"
[friction]
static = 0.6
kinetic = 0.45
[push]
dt = 0.05
steps = [{ ramp_to = 0.3, duration = 1.6 }]
"""
RATE = 0.3 / 1.6


def _sweep(tmp_path, grid, name="plot test"):
    (tmp_path / "base.toml").write_text(BASE)
    p = tmp_path / "s_sweep.toml"
    p.write_text(f'[sweep]\nname = "{name}"\nbase = "base.toml"\n[grid]\n{grid}')
    return load_sweep(p)


def _rows(sw, result):
    """One CSV-like row per point; ``result(point) -> dict`` of result columns."""
    rows = []
    for p in sw.points():
        r = {k: cell(v) for k, v in zip(sw.keys, p, strict=True)}
        r.update(dict.fromkeys(RESULT_COLUMNS, ""))
        r.update(status="ok", holds_at_rest="True", push_peak_T0="0.3", n_events="2")
        r.update({k: cell(v) for k, v in result(dict(zip(sw.keys, p, strict=True))).items()})
        rows.append(r)
    return rows


def _ejected(T, t_release, delay=0.0):
    return dict(
        release_tension_T0=T,
        released=True,
        release_t_s=t_release,
        release_T_ext_T0=T,
        ejected=True,
        ejection_t_s=t_release + delay,
    )


def _panels(fig):
    return [ax for ax in fig.axes if ax.get_visible() and ax.axison and ax.get_ylabel()]


def _kind(ax):
    y = ax.get_ylabel()
    return "tension" if "release tension" in y else "time" if y == "time (s)" else "outcome"


def _data_lines(ax):
    return [
        ln
        for ln in ax.lines
        if len(ln.get_xdata()) and ln.get_label() != "push peak" and ln.get_visible()
    ]


def _no_constant_panel(fig):
    for ax in _panels(fig):
        if _kind(ax) == "outcome":
            continue
        y = np.concatenate([np.asarray(ln.get_ydata(), float) for ln in _data_lines(ax)])
        y = y[np.isfinite(y)]
        assert y.size and np.ptp(y) > 1e-6 * max(1.0, np.abs(y).max()), ax.get_ylabel()


def _inside(fig, artist):
    fig.canvas.draw()
    e = artist.get_window_extent(fig.canvas.get_renderer())
    b = fig.bbox
    return e.x0 >= b.x0 - 1 and e.x1 <= b.x1 + 1 and e.y0 >= b.y0 - 1 and e.y1 <= b.y1 + 1


def test_steady_ramp_draws_no_time_panels_and_no_one_outcome_map(tmp_path):
    sw = _sweep(tmp_path, '"sheet.r_c" = [0.2, 0.3, 0.4, 0.5]\n"friction.static" = [0.6, 0.8]\n')

    def res(p):
        T = 0.3 - 0.4 * p["sheet.r_c"] + 0.05 * p["friction.static"]
        return _ejected(T, T / RATE)

    fig = sweep_figure(sw, _rows(sw, res))
    kinds = [_kind(ax) for ax in _panels(fig)]
    assert kinds == ["tension", "tension"]  # times = T / rate; every point ejected
    _no_constant_panel(fig)
    title = fig._suptitle.get_text()
    assert "every slip starts at t = $T_{release}$ / (0.1875 $T_0$/s)" in title
    assert "every point: coin ejected" in title
    assert _inside(fig, fig._suptitle)


def test_constant_tension_is_stated_not_plotted(tmp_path):
    sw = _sweep(
        tmp_path,
        '"slip.drag" = { from = 0.02, to = 0.5, num = 4, scale = "log" }\n'
        '"push.speed" = [0.5, 1, 2]\n',
    )

    def res(p):
        t = 0.1418 / (RATE * p["push.speed"])
        if p["slip.drag"] > 0.1:
            return dict(_ejected(0.1418, t), ejected=False, ejection_t_s=None)  # arrested
        return _ejected(0.1418, t, delay=0.1 * p["slip.drag"])

    fig = sweep_figure(sw, _rows(sw, res))
    kinds = sorted(_kind(ax) for ax in _panels(fig))
    assert kinds == ["outcome", "time", "time"]
    _no_constant_panel(fig)
    assert "release tension 0.1418 $T_0$ at every point" in fig._suptitle.get_text()


def test_times_that_do_not_follow_the_tension_are_drawn(tmp_path):
    sw = _sweep(tmp_path, '"sheet.r_c" = [0.2, 0.3, 0.4]\n"push.speed" = [1, 2]\n')

    def res(p):
        T = 0.3 - 0.4 * p["sheet.r_c"]
        return _ejected(T, T / (RATE * p["push.speed"]))

    fig = sweep_figure(sw, _rows(sw, res))
    kinds = [_kind(ax) for ax in _panels(fig)]
    assert kinds.count("tension") == 2 and kinds.count("time") == 2
    _no_constant_panel(fig)


def test_coinciding_groups_stay_visible(tmp_path):
    """mu_k changes nothing here: the three groups' curves coincide, so each is drawn
    with its own line width and marker size (nested, the later on top)."""
    sw = _sweep(tmp_path, '"sheet.r_c" = [0.2, 0.3, 0.4]\n"friction.kinetic" = [0.3, 0.4, 0.45]\n')

    def res(p):
        T = 0.3 - 0.4 * p["sheet.r_c"]
        return _ejected(T, T / RATE)

    fig = sweep_figure(sw, _rows(sw, res))
    ax = next(ax for ax in _panels(fig) if ax.get_xlabel().startswith("$r_c$"))
    at = {}
    for ln in _data_lines(ax):
        for x, y in zip(ln.get_xdata(), ln.get_ydata(), strict=True):
            key = (round(float(x), 9), round(float(y), 9))
            at.setdefault(key, []).append(ln)
    shared = [lns for lns in at.values() if len({str(ln.get_color()) for ln in lns}) > 1]
    assert shared
    for lns in shared:
        marks = [ln for ln in lns if ln.get_marker() not in ("None", "", None)]
        sizes = sorted(ln.get_markersize() for ln in marks)
        assert all(b - a >= 1.0 for a, b in zip(sizes, sizes[1:], strict=False)), sizes
        # the larger marker lies under the smaller one
        by_size = sorted(marks, key=lambda ln: ln.get_markersize())
        zs = [ln.get_zorder() for ln in by_size]
        assert zs == sorted(zs, reverse=True)
    widths = {ln.get_linewidth() for ln in _data_lines(ax) if ln.get_linestyle() == "-"}
    assert len(widths) == 3


def test_one_parameter_header_is_not_cut(tmp_path):
    sw = _sweep(
        tmp_path,
        '"friction.static" = [0.6, 0.7, 0.8, 1.1]\n"push.steps[0].duration" = 1.6\n',
        name="quarter: friction only, with a long enough name to need two lines",
    )

    def res(p):
        T = 0.1 + 0.05 * p["friction.static"]
        return _ejected(T, T / RATE)

    fig = sweep_figure(sw, _rows(sw, res))
    assert fig.get_figwidth() < 7  # one column
    assert _inside(fig, fig._suptitle)
    for leg in fig.legends:
        assert _inside(fig, leg)
    for ax in _panels(fig):
        assert _inside(fig, ax.xaxis.label) and _inside(fig, ax.yaxis.label)


def test_plot_sweep_writes_a_png(tmp_path):
    sw = _sweep(tmp_path, '"sheet.r_c" = [0.3, 0.4]\n')
    rows = _rows(sw, lambda p: _ejected(0.2 - 0.2 * p["sheet.r_c"], 0.5))
    rows[1].update(status="error", error="boom")
    plot_sweep(sw, rows, tmp_path / "sweep.png")
    assert (tmp_path / "sweep.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("outcome", ["held", "arrested"])
def test_marker_legend_lists_only_markers_that_appear(tmp_path, outcome):
    sw = _sweep(tmp_path, '"sheet.r_c" = [0.2, 0.3, 0.4]\n')

    def res(p):
        T = 0.3 - 0.4 * p["sheet.r_c"]
        if outcome == "held":
            return dict(release_tension_T0=T, released=False)
        return dict(_ejected(T, T / RATE), ejected=False, ejection_t_s=None)

    fig = sweep_figure(sw, _rows(sw, res))
    labels = [t.get_text() for leg in fig.legends for t in leg.texts]
    want = {"held": "the push never reached it", "arrested": "slipped, re-stuck (arrested)"}
    assert labels and all(want[outcome] in t for t in labels if t.startswith("release tension"))
    assert not any("ejected" in t for t in labels)
