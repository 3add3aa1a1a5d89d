"""The animation's words: no two texts overlap on any kind of frame, for the
shipped scenes and the extremes of stretch (r_c = 0.05 and 0.95), and the
frames say what is to scale and how time runs."""

import itertools

import matplotlib
import pytest
from conftest import base_scene

from ctrt_sim import load_scene, scene_from_dict, simulate
from ctrt_sim.output import render
from ctrt_sim.output._render_sprites import SpriteText


def _synthetic(r_c, mu_s, T, units=False):
    d = base_scene(
        sheet={"r_c": r_c},
        friction={"static": mu_s, "kinetic": round(0.8 * mu_s, 6)},
        push={"dt": 0.04, "steps": [{"ramp_to": T, "duration": 2.0}]},
    )
    if units:
        d["units"] = {
            "coin_radius_mm": 12.13,
            "shear_modulus_MPa": 0.4,
            "thickness_mm": 0.2,
            "cup_depth_mm": 40.0,
        }
    return scene_from_dict(d)


def _tick_map(fig):
    """id of every tick label -> (its axis, whether the tick is inside the view)."""
    out = {}
    for ax in [a for p in fig.axes for a in (p, *p.child_axes)]:  # secondary axes too
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                inside = lo - 1e-9 <= tick.get_loc() <= hi + 1e-9
                for lab in (tick.label1, tick.label2):
                    out[id(lab)] = (id(axis), inside)
    return out


def _texts(fig, renderer):
    """(group, text, box) of every drawn, non-empty text; the tick labels of one axis
    form one group (matplotlib spaces them)."""
    from matplotlib.text import Text

    ticks = _tick_map(fig)
    out = []
    for a in fig.findobj(lambda o: isinstance(o, Text | SpriteText)):
        if not a.get_visible() or not a.get_text().strip():
            continue
        if id(a) in ticks:
            axis, inside = ticks[id(a)]
            if not inside:
                continue
            group = ("ticks", axis)
        else:
            group = ("text", id(a))
        out.append((group, a.get_text(), a.get_window_extent(renderer)))
    return out


def _overlaps(fig):
    renderer = fig.canvas.get_renderer()
    boxes = _texts(fig, renderer)
    bad = []
    for (g1, t1, b1), (g2, t2, b2) in itertools.combinations(boxes, 2):
        if g1 == g2:
            continue
        if b1.x0 + 1 < b2.x1 and b2.x0 + 1 < b1.x1 and b1.y0 + 1 < b2.y1 and b2.y0 + 1 < b1.y1:
            bad.append((t1, t2))
    inside = [t for _, t, b in boxes if b.x0 < -1 or b.y0 < -1 or b.x1 > fig.bbox.x1 + 1]
    return bad, inside


def _check(res, every_frame=False):
    plan = render.make_plan(res, 20)
    kinds = [f.kind for f in plan.frames]
    picks = sorted({kinds.index(k) for k in set(kinds)} | {len(kinds) // 2, len(kinds) - 1})
    picks = range(len(kinds)) if every_frame else picks
    with matplotlib.rc_context(render.RC):
        m = render.Movie(res, plan, 100)
        for k in picks:
            m.render(plan.frames[k])
            bad, outside = _overlaps(m.fig)
            assert not bad, (plan.frames[k].kind, bad)
            assert not outside, (plan.frames[k].kind, outside)
    return m


@pytest.mark.parametrize("name", ["classic_quarter", "pulse_arrest"])
def test_no_text_overlaps_on_shipped_scenes(name, scenarios):
    _check(simulate(load_scene(scenarios / f"{name}.toml")))


@pytest.mark.slow
@pytest.mark.parametrize(
    "name",
    [
        "slow_release_ejects",
        "below_release",
        "physical_units",
        "gent_sheet",
        "hookean_quarter",
        "no_kinetic_drop",
    ],
)
def test_no_text_overlaps_on_more_shipped_scenes(name, scenarios):
    _check(simulate(load_scene(scenarios / f"{name}.toml")))


@pytest.mark.slow
@pytest.mark.parametrize(
    "args",
    [(0.05, 0.6, 0.25), (0.05, 0.05, 0.25), (0.95, 2.0, 0.007), (0.05, 0.6, 0.25, True)],
)
def test_no_text_overlaps_at_extreme_stretch(args):
    m = _check(simulate(_synthetic(*args)))
    z0, z1 = m.scene.ax.get_ylim()  # a deep push: the fixed view holds the whole pocket
    assert all(z0 <= d.z.min() and d.z.max() <= z1 for d in m.plan.drawn.values())


@pytest.mark.slow
@pytest.mark.parametrize("name", ["classic_quarter", "pulse_arrest"])
def test_no_text_overlaps_on_any_frame(name, scenarios):
    _check(simulate(load_scene(scenarios / f"{name}.toml")), every_frame=True)


def test_frames_say_what_is_to_scale_and_how_time_runs(scenarios):
    res = simulate(load_scene(scenarios / "classic_quarter.toml"))
    plan = render.make_plan(res, 20)
    cap = render.caption_text(res, plan)
    assert "To scale" in cap and "Drawing choices" in cap and "cone" in cap
    with matplotlib.rc_context(render.RC):
        m = render.Movie(res, plan, 60)
        seen = {}
        for f in plan.frames:
            m.update(f)
            seen.setdefault(f.kind, m.clock.get_text())
    assert "real time" in seen["stick"]
    assert "slowed down: sub-state 1 of" in seen["cascade"]
    assert "free fall" in seen["fall"] and "slowed down" in seen["fall"]
