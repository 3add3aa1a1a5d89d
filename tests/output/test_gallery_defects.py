"""The defects a new user's trial found in the pictures the documentation's gallery shows:
each test looks at the drawn figure (boxes after a draw, axis limits, the words)."""

import itertools

import matplotlib
import numpy as np
import pytest
from conftest import base_scene

from ctrt_sim import load_scene, scene_from_dict, simulate
from ctrt_sim.output import render, timeline
from ctrt_sim.sim.kinds import EventKind


@pytest.fixture(scope="module")
def runs():
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = simulate(load_scene(name) if isinstance(name, str) else name)
        return cache[name]

    return get


def _cannot_hold():
    return scene_from_dict(
        base_scene(
            friction={"static": 0.2},
            push={"dt": 0.05, "steps": [{"ramp_to": 0.2, "duration": 1.0}]},
        )
    )


def _timeline(res):
    d = timeline.timeline_data(res)
    fig = timeline.build_timeline(d)
    fig.canvas.draw()
    return d, fig


def _disjoint(boxes):
    return [
        (i, j)
        for (i, a), (j, b) in itertools.combinations(enumerate(boxes), 2)
        if a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1
    ]


def _axes(fig):
    by_label = {ax.get_ylabel(): ax for ax in fig.axes}
    return [
        next(ax for k, ax in by_label.items() if word in k) for word in ("T_{ext}", "r_c", "mu_c")
    ]


# ------------------------------------------------------------------------- timeline.png


@pytest.mark.parametrize("name", ["classic_quarter", "creep_then_runaway"])
def test_timeline_y_labels_do_not_run_into_each_other(name, runs):
    _, fig = _timeline(runs(name))
    r = fig.canvas.get_renderer()
    for ax in _axes(fig):  # each label within its own panel's height: a gap between them
        lab, box = ax.yaxis.label.get_window_extent(r), ax.get_window_extent(r)
        assert box.y0 - 2 <= lab.y0 and lab.y1 <= box.y1 + 2, ax.get_ylabel()


def test_timeline_slip_panel_title_gives_the_creep_s_tensions(runs):
    d, fig = _timeline(runs("creep_then_runaway"))
    title = next(ax.get_title() for ax in fig.axes if "sliding" in ax.get_title())
    creep = d["phase"] == "creep"
    lo, hi = d["T_ext"][creep].min(), d["T_ext"][creep].max()
    assert hi - lo > 0.005  # the creep ran over a range of edge tensions
    assert f"{lo:.4f}" in title and f"{hi:.4f}" in title and "creep" in title


@pytest.mark.parametrize("name", ["creep_then_runaway", "restick_staircase"])
def test_timeline_event_numbers_do_not_overprint(name, runs):
    _, fig = _timeline(runs(name))
    r = fig.canvas.get_renderer()
    nums = [t for t in fig.findobj(matplotlib.text.Text) if t.get_gid() == "event-number"]
    assert nums
    assert not _disjoint([t.get_window_extent(r) for t in nums]), [t.get_text() for t in nums]
    if name == "creep_then_runaway":  # 4, 5, 6 at one instant: one label, 3 beside it
        assert sorted(t.get_text() for t in nums) == ["1", "2", "3", "4\u20136"]


def test_timeline_of_a_pocket_that_cannot_hold(runs):
    d, fig = _timeline(simulate(_cannot_hold()))
    assert timeline.no_pocket(d)
    words = timeline.outcome_words(d)
    assert "no pocket formed" in words and "ejected" not in words
    ax = next(a for a in fig.axes if "sliding" in a.get_title())
    moving = (d["phase"] == "slip") & np.isfinite(d["mu_c"])
    r, mu = d["r_c"][moving], d["mu_c"][moving]
    in_view = r[mu <= ax.get_ylim()[1]]
    assert in_view.max() - r.min() >= 0.95 * (r.max() - r.min())  # the slip is not cut off
    texts = " ".join(t.get_text() for t in fig.findobj(matplotlib.text.Text))
    assert "coin ejected" not in texts.replace("coin ejected  ", "")  # the event list's own


def test_a_pocket_that_holds_is_not_called_no_pocket(runs):
    d = timeline.timeline_data(runs("classic_quarter"))
    assert not timeline.no_pocket(d)
    assert timeline.outcome_words(d) == "the coin was ejected"


# ------------------------------------------------------------------ the animation's panels


def _movie_at_end(res):
    plan = render.make_plan(res, 20)
    with matplotlib.rc_context(render.RC):
        m = render.Movie(res, plan, 100)
        m.render(plan.frames[-1])
    return m


@pytest.mark.parametrize("name", ["creep_then_runaway", "restick_staircase"])
def test_gif_event_labels_fit_the_push_panel_and_do_not_overlap(name, runs):
    m = _movie_at_end(runs(name))
    p = m.panels
    box = p.axT.get_window_extent()
    labels = [t for t in p.ev_labels if t.get_text()]
    boxes = [t.get_window_extent() for t in labels]
    assert labels
    for t, b in zip(labels, boxes, strict=True):
        assert box.x0 - 1 <= b.x0 and b.x1 <= box.x1 + 1, t.get_text()
        assert box.y0 - 1 <= b.y0 and b.y1 <= box.y1 + 1, t.get_text()
    assert not _disjoint(boxes), [t.get_text() for t in labels]
    peak = np.nanmax(p.T)  # the labels clear the simulated push
    y_peak = p.axT.transData.transform((0, peak))[1]
    assert min(b.y0 for b in boxes) >= y_peak - 1


def test_gif_restick_has_its_line_and_its_own_label(runs):
    res = runs("restick_staircase")
    m = _movie_at_end(res)
    p = m.panels
    k = next(i for i, e in enumerate(res.events) if e.kind == EventKind.RESTICK)
    line = p.ev_lines_T[k]  # the push panel's line of the re-stick
    assert line.axes is p.axT and line.get_visible() and line.get_xdata()[0] == res.events[k].t
    g = next(j for j, grp in enumerate(p.groups) if k in grp)
    label = p.ev_labels[g]
    later = [e.t for e in res.events if e.t > res.events[k].t + 1e-9]
    x_lab = label.get_window_extent()
    x_later = p.axT.transData.transform((later[0], 0))[0]
    assert "re-stick" in label.get_text()
    assert not (x_lab.x0 < x_later < x_lab.x1)  # not on the later slip's line


def test_gif_shows_the_gap_between_mu_s_and_mu_k(runs):
    res = runs("restick_staircase")
    m = _movie_at_end(res)
    p = m.panels
    assert p.zoom is not None
    ax = p.zoom_ax
    y = ax.transData.transform([(0, res.scene.mu_k), (0, res.scene.mu_s)])[:, 1]
    lo, hi = ax.get_ylim()
    assert lo < res.scene.mu_k < res.scene.mu_s < hi and y[1] - y[0] >= 8


def test_gif_without_a_small_gap_has_no_zoom(runs):
    assert _movie_at_end(runs("classic_quarter")).panels.zoom is None  # 0.6 / 0.45


@pytest.mark.slow
def test_strong_stretch_colour_bar_and_friction_read_well():
    sc = scene_from_dict(
        base_scene(
            sheet={"r_c": 1e-4},
            push={"dt": 0.05, "steps": [{"ramp_to": 0.25, "duration": 2.0}]},
        )
    )
    res = simulate(sc)
    plan = render.make_plan(res, 20)
    with matplotlib.rc_context(render.RC):
        m = render.Movie(res, plan, 100)
        m.render(plan.frames[len(plan.frames) // 3])
        cb = next(ax for ax in m.fig.axes if "thickness" in ax.get_xlabel())
        r = m.fig.canvas.get_renderer()
        ticks = [t for t in cb.xaxis.get_ticklabels() if t.get_text()]
        assert len(ticks) >= 3
        assert not _disjoint([t.get_window_extent(r) for t in ticks])
    mu = next(s for s in m.state.get_text().split("\n") if s.startswith("μ_c"))
    assert "0.000" not in mu and float(mu.split()[1]) > 0


# ------------------------------------------------------------------------ sweep.png


def test_sweep_plot_names_only_drags_that_eject_and_prints_them_as_the_axis(scenarios):
    from ctrt_sim.sweep.plot import sweep_figure
    from ctrt_sim.sweep.spec import load_sweep

    sw = load_sweep(scenarios / "stick_slip_sweep.toml")
    rows = []
    for drag in sw.values[sw.keys.index("slip.drag")]:
        for speed in (0.5, 1.0, 2.0):
            ej = drag < 0.15 and speed < 1.5
            rows.append(
                {
                    "slip.drag": repr(drag),
                    "push.speed": repr(speed),
                    "status": "ok",
                    "release_tension_T0": "0.1418",
                    "push_peak_T0": "0.15",
                    "released": "True",
                    "release_t_s": repr(0.47 / speed),
                    "ejected": str(ej),
                    "ejection_t_s": repr(0.47 / speed + drag) if ej else "",
                    "release_T_ext_T0": "0.1418",
                }
            )
    fig = sweep_figure(sw, rows)
    fig.canvas.draw()
    ax = next(a for a in fig.axes if "speed" in a.get_xlabel() and a.get_legend())
    leg = ax.get_legend()
    names = [t.get_text() for t in leg.get_texts()]
    assert names == ["$\\eta$ = 0.02", "$\\eta$ = 0.0447", "$\\eta$ = 0.1"]
    assert "never ejected" in leg.get_title().get_text() and "0.224" in leg.get_title().get_text()
    ax_eta = next(a for a in fig.axes if "drag" in a.get_xlabel())
    ticks = [t.get_text() for t in ax_eta.get_xticklabels()]
    assert "0.0447" in ticks
    widths = [line.get_linewidth() for line in ax.get_lines() if line.get_label() in names]
    assert max(widths) <= 2.0  # curves that do not coincide are not drawn nested
