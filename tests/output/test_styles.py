"""Every event kind and row phase looks the same in every picture: the timeline and the
animation take their colour, marker and words from ``ctrt_sim.sim.kinds``."""

from dataclasses import replace

import pytest
from conftest import base_scene
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from ctrt_sim import scene_from_dict, simulate
from ctrt_sim.output import render
from ctrt_sim.output._render_panels import Panels
from ctrt_sim.output._render_schedule import Frame, event_rows, schedule
from ctrt_sim.output._render_text import END_BANNER, banner
from ctrt_sim.output.timeline import build_timeline, timeline_data
from ctrt_sim.sim.kinds import EventKind, Phase, StopReason
from ctrt_sim.sim.result import Event

ORANGE = to_rgba("tab:orange")


@pytest.fixture(scope="module")
def creep_run():
    """A run that creeps, then slips and ejects (creep_then_runaway's sheet, a short ramp)."""
    d = base_scene(
        sheet={"r_c": 0.15},
        material={"model": "mooney-rivlin", "C01_over_C10": 0.1},
        friction={"static": 0.6},
        push={"dt": 0.02, "steps": [{"ramp_to": 0.27, "duration": 2.7}]},
    )
    res = simulate(scene_from_dict(d))
    assert {EventKind.CREEP_START, EventKind.CREEP_END} <= {e.kind for e in res.events}
    return res


@pytest.fixture(scope="module")
def every_kind(creep_run):
    """The run with one more event of every kind, each at a row of its own before the slip."""
    rows = [r for r in creep_run.rows if r["phase"] == Phase.STICK]
    step = len(rows) // (len(EventKind) + 1)
    extra = [
        Event(k, rows[j]["t_s"], rows[j]["T_ext_T0"], rows[j]["r_c"], "test")
        for k, j in zip(EventKind, range(step, len(rows), step), strict=False)
    ]
    assert len(extra) == len(EventKind)
    return replace(creep_run, events=sorted(creep_run.events + extra, key=lambda e: e.t))


def _timeline_axes(res):
    fig = build_timeline(timeline_data(res))
    push = next(ax for ax in fig.axes if "T_{ext}" in ax.get_ylabel())
    slip = next(ax for ax in fig.axes if "sliding" in ax.get_title())
    return push, slip


def _panels(res):
    fig = Figure(figsize=render.SIZE)
    return Panels(
        fig, (render.RECTS["push"], render.RECTS["mu"]), res, event_rows(res.rows, res.events)
    )


def test_every_event_kind_has_one_style_in_the_timeline_and_the_animation(every_kind):
    push, _ = _timeline_axes(every_kind)
    numbers = {}  # event number -> colour of its label; events at one instant share one
    for t in push.texts:
        if t.get_gid() == "event-number":
            a, _, b = t.get_text().partition("\u2013")
            for j in range(int(a), int(b or a) + 1):
                numbers[str(j)] = t.get_color() if j == int(b or a) else None
    vlines = {to_rgba(ln.get_color()) for ln in push.lines if ln.get_linestyle() == "--"}
    panels = _panels(every_kind)
    for i, ev in enumerate(every_kind.events):
        want = to_rgba(ev.kind.color)
        if numbers[str(i + 1)] is not None:  # the timeline's number (the last of a group)
            assert to_rgba(numbers[str(i + 1)]) == want, ev.kind
        assert to_rgba(panels.ev_marks[i].get_color()) == want, ev.kind  # the animation's mark
        assert panels.ev_marks[i].get_marker() == ev.kind.marker, ev.kind
        assert to_rgba(panels.ev_lines[i].get_color()) == want, ev.kind
    assert vlines == {to_rgba(k.color) for k in EventKind}
    panels.update(len(every_kind.rows) - 1)
    shown = " + ".join(lab.get_text() for lab in panels.ev_labels)
    assert all(k.label in shown for k in EventKind), shown


def test_creep_is_orange_in_the_timeline_and_the_animation(creep_run):
    push, slip = _timeline_axes(creep_run)
    creep = [i for i, e in enumerate(creep_run.events) if e.kind == EventKind.CREEP_START]
    numbers = {}  # event number -> colour of its label; events at one instant share one
    for t in push.texts:
        if t.get_gid() == "event-number":
            a, _, b = t.get_text().partition("\u2013")
            for j in range(int(a), int(b or a) + 1):
                numbers[str(j)] = t.get_color() if j == int(b or a) else None
    panels = _panels(creep_run)
    for i in creep:
        assert to_rgba(numbers[str(i + 1)]) == ORANGE  # grey before kinds.py
        assert to_rgba(panels.ev_marks[i].get_color()) == ORANGE
    points = {ln.get_label(): to_rgba(ln.get_color()) for ln in slip.lines}
    assert points[r"$\mu_c$ while creeping"] == ORANGE == to_rgba(panels.mu_cr.get_color())
    assert points[r"$\mu_c$ while slipping"] == to_rgba(panels.mu_sl.get_color())
    assert to_rgba(panels.mu_st.get_color()) == to_rgba(Phase.STICK.color)
    frames = [f for f in schedule(creep_run.rows, 20) if f.kind == "creep"]
    assert frames and all(to_rgba(banner(f, creep_run, False, False)[1]) == ORANGE for f in frames)


def test_the_last_frame_says_why_the_run_stopped(creep_run):
    """Each stop reason has a banner of its own, read from the member (never from its text)."""
    end = Frame(None, "end", 1.0, None)
    seen = set()
    for stop in StopReason:
        held = replace(creep_run, events=[], stop_reason=stop.value)  # plain text, as written
        txt, _ = banner(end, held, False, False)
        if stop.push_ended:
            assert txt == END_BANNER[stop], stop
        else:
            assert txt == f"RUN STOPPED ({stop.label}): the last state solved", stop
        seen.add(txt)
    assert len(seen) == len(StopReason)  # creeping and slipping used to share one banner
