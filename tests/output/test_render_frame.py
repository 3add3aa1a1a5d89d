"""The animation keeps the scene's geometry: one fixed view for the whole run, the cup
as deep as the scene gives it (to scale), a note exactly when something is not drawn
as the scene gives it, and a fall time that is the free fall over the drawn drop."""

import math
import re

import matplotlib
import numpy as np
import pytest
from conftest import base_scene

from ctrt_sim import scene_from_dict, simulate
from ctrt_sim.output import render
from ctrt_sim.output._render_scene import box_aspect

G = 9.81
UNITS = {"coin_radius_mm": 12.13, "shear_modulus_MPa": 0.4, "thickness_mm": 0.2}


def _scene(r_c, mu_s, T, **units):
    d = base_scene(
        sheet={"r_c": r_c},
        friction={"static": mu_s, "kinetic": round(0.8 * mu_s, 6)},
        push={"dt": 0.04, "steps": [{"ramp_to": T, "duration": 2.0}]},
    )
    if units:
        d["units"] = {**UNITS, **units}
    return scene_from_dict(d)


@pytest.fixture(scope="module")
def deep():
    """Strong stretch (r_c = 0.05) under a 45 mm cup: the pocket goes far deeper."""
    return simulate(_scene(0.05, 1.0, 0.252, cup_depth_mm=45.0), n_sub=8)


@pytest.fixture(scope="module")
def normal():
    """The classic sheet under a 45 mm cup with a 1.75 mm coin: everything fits."""
    return simulate(_scene(0.4, 0.6, 0.16, cup_depth_mm=45.0, coin_thickness_mm=1.75), n_sub=8)


def _movie(res):
    plan = render.make_plan(res, 20)
    with matplotlib.rc_context(render.RC):
        return render.Movie(res, plan, 40), plan


def _cup_bottom(ax):
    """Depth (coin radii) of the cup's bottom line as drawn: the horizontal glass line."""
    ys = [
        ln.get_ydata()[0]
        for ln in ax.lines
        if len(ln.get_ydata()) == 2 and ln.get_ydata()[0] == ln.get_ydata()[1] < 0
    ]
    assert len(ys) == 1
    return -ys[0]


@pytest.mark.parametrize("which", ["deep", "normal"])
def test_one_view_for_every_frame_holds_the_cup_the_sheet_and_the_coin(which, request):
    res = request.getfixturevalue(which)
    m, plan = _movie(res)
    ax, views = m.scene.ax, set()
    for f in plan.frames:
        m.update(f)
        views.add((ax.get_xlim(), ax.get_ylim()))
    assert len(views) == 1  # the axes limits never change between frames
    (x0, x1), (z0, z1) = views.pop()
    assert (z1 - z0) == pytest.approx((x1 - x0) * box_aspect(ax), rel=1e-9)  # equal scales
    for d in plan.drawn.values():  # every drawn sheet, whole
        assert z0 <= d.z.min() and d.z.max() <= z1 and x0 <= -d.x.max() and d.x.max() <= x1
    w = plan.world
    assert z0 <= -w.depth and z0 <= plan.z_floor - w.tc / 2 and z1 >= 0  # the cup, the coin


@pytest.mark.parametrize("which", ["deep", "normal"])
def test_the_cup_is_drawn_as_deep_as_the_scene_gives_it(which, request):
    res = request.getfixturevalue(which)
    m, _ = _movie(res)
    assert _cup_bottom(m.scene.ax) * 12.13 == pytest.approx(45.0, rel=1e-12)


def _pocket_mm(plan):
    return -min(d.z.min() for d in plan.drawn.values()) * 12.13


def test_a_pocket_deeper_than_the_cup_is_said_with_its_numbers(deep):
    _, plan = _movie(deep)
    assert _pocket_mm(plan) > 100  # the situation: the pocket goes about 125 mm down
    d_last = plan.drawn[max(plan.drawn)]
    below = 45.0 - (-(d_last.zc - plan.world.tc / 2)) * 12.13  # coin's bottom at the ejection
    assert plan.notes == [
        "not to scale: the coin's thickness (no coin_thickness_mm: drawn 0.14 R_c = 1.7 mm)",
        f"cup 45 mm as given; the pocket reaches {_pocket_mm(plan):.0f} mm: drawn below the "
        f"cup's bottom; the coin is let go {-below:.0f} mm below it: no fall",
    ]
    cap = render.caption_text(deep, plan).replace("\n", " ")
    assert all(n in cap for n in plan.notes)  # on every frame


def test_no_note_when_everything_is_drawn_as_given(normal):
    _, plan = _movie(normal)
    assert plan.notes == [] and _pocket_mm(plan) < 45.0
    assert "Note" not in render.caption_text(normal, plan)


def test_an_illustrated_cup_and_coin_are_notes(normal):
    bare = simulate(_scene(0.4, 0.6, 0.16), n_sub=8)  # no [units]: nothing in mm
    plan = render.make_plan(bare, 20)
    d = plan.world.depth
    assert plan.notes == [
        "not to scale: the coin's thickness (no [units]: drawn 0.14 R_c)",
        f"not to scale: the cup's depth (no [units]: drawn {d:.2g} R_c)",
    ]


def _fall_ms(m, plan):
    """The fall time (ms) the last frame states, or None."""
    m.update(plan.frames[-1])
    txt = m.clock.get_text()
    hit = re.search(r"(\d+) ms", txt)
    return txt, None if hit is None else float(hit.group(1))


@pytest.mark.parametrize("which", ["deep", "normal"])
def test_the_fall_time_is_the_free_fall_over_the_drawn_drop(which, request):
    res = request.getfixturevalue(which)
    m, plan = _movie(res)
    w, d_last = plan.world, plan.drawn[max(plan.drawn)]
    cup_m = res.scene.units.cup_depth_mm * 1e-3  # the scene's cup, not the drawing's
    drop_m = cup_m + (d_last.zc - w.tc / 2) * 12.13e-3  # the coin's bottom to the cup's
    txt, ms = _fall_ms(m, plan)
    if drop_m > 0:
        assert ms == pytest.approx(1000 * math.sqrt(2 * drop_m / G), abs=0.5), txt
        assert f"{drop_m * 1000:.1f} mm" in txt
        falls = [f for f in plan.frames if f.kind == "fall"]
        assert falls and all(np.diff([f.fall_t for f in falls]) > 0)
    else:  # let go below the cup's bottom: no fall, and no fall time
        assert ms is None and "no fall" in txt, txt
        assert not [f for f in plan.frames if f.kind == "fall"]


def test_render_animation_returns_the_notes(deep, tmp_path):
    notes = render.render_animation(deep, tmp_path / "a.gif", fps=20, dpi=30)
    assert notes == render.animation_notes(deep) and len(notes) == 2
