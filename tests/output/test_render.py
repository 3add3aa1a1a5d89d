"""The animation: it draws only solved states (marks where the material mapping
puts them, no solve in the renderer), keeps an honest clock, holds the end,
decodes as GIF and MP4, keeps its text apart, and costs nothing without
``[output]``."""

import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT, base_scene

from ctrt_sim import load_scene, scene_from_dict, simulate
from ctrt_sim.output import _render_geometry as geo
from ctrt_sim.output._render_schedule import END_HOLD_MS, schedule
from ctrt_sim.output.render import make_plan, render_animation

PUSH = {"dt": 0.05, "steps": [{"ramp_to": 0.16, "duration": 1.6}]}


@pytest.fixture(scope="module")
def result():
    """A small quasi-static run that slips and ejects (the classic sheet, coarse output)."""
    return simulate(scene_from_dict(base_scene(push=PUSH)), n_sub=12)


def _gif_frames(path):
    from PIL import Image

    im, out = Image.open(path), []
    for k in range(im.n_frames):
        im.seek(k)
        out.append((np.asarray(im.convert("RGB")), im.info["duration"]))
    return out


# -- geometry: the marks follow the material mapping ---------------------------------
def _world(e, prof, units=None):
    return geo.make_world(units, [float(prof.R[-1])], [e.R_h], e.r_m)


def test_marks_sit_where_the_state_maps_the_material(result):
    e = next(s for s, r in zip(result.states, result.rows, strict=True) if r["phase"] == "slip")
    prof = e.profile(30)
    w = _world(e, prof)
    r, R = np.asarray(prof.r), np.asarray(prof.R)
    x, z, reg = geo.marks_xz(r, e, prof, w)
    top, under, out = prof.region == 1, prof.region == 2, prof.region == 3
    zc = geo.coin_z(e.R_h, R[-1], w)
    z1, z2, z3 = geo.layer_z(zc, w)
    # on top: R = r / r_c exactly; under the coin: R(r) of the state
    assert np.allclose(x[top], r[top] / e.r_c, atol=1e-12) and np.allclose(z[top], z1)
    inner = under & (r > e.r_c)
    assert np.allclose(x[inner], R[inner], atol=1e-12) and np.allclose(z[inner], z2)
    # region 3: the developed length from the hole along the drawn path is R(r) - R_h
    sn, xn, zn = geo.region3_nodes(e.R_h, zc, w)
    s_drawn = np.interp(x[out], xn[:2], sn[:2])  # flat part
    flat = out & (R <= w.R_bend)
    assert np.allclose(s_drawn[flat[out]], R[flat] - e.R_h, atol=1e-12)
    cone = out & (R > w.R_bend)
    d = np.hypot(x[cone] - xn[1], z[cone] - zn[1]) + sn[1]
    assert np.allclose(d, R[cone] - e.R_h, atol=1e-9)
    # the path reaches the fixed rim exactly when the developed length runs out
    assert sn[-1] == pytest.approx(R[-1] - e.R_h, rel=1e-12)
    assert list(reg) == list(np.where(r <= e.r_c, 1, np.where(r <= e.r_h, 2, 3)))


def test_marks_between_profile_points_match_a_finer_profile(result):
    e = result.states[len(result.states) // 3]
    coarse, fine = e.profile(30), e.profile(400)
    r = geo.marks(0.01, e.r_m)
    w = _world(e, coarse)
    x, _, reg = geo.marks_xz(r, e, coarse, w)
    under = reg == 2
    R_fine = np.interp(r[under], fine.r[fine.region == 2], fine.R[fine.region == 2])
    assert np.allclose(x[under], R_fine, atol=2e-4)


def test_the_cup_is_fixed_and_the_coin_sinks_as_the_sheet_stretches(result):
    states = [s for s in result.states if s is not None]
    profs = [s.profile(20) for s in states]
    rims = [float(p.R[-1]) for p in profs]
    w = geo.make_world(None, rims, [s.R_h for s in states], states[0].r_m)
    assert w.R_cup == pytest.approx(min(rims))
    zs = [geo.coin_z(s.R_h, rim, w) for s, rim in zip(states, rims, strict=True)]
    stick = [z for z, r in zip(zs, result.rows, strict=False) if r["phase"] == "stick"]
    assert all(b <= a + 1e-12 for a, b in zip(stick, stick[1:], strict=False))  # push rises
    assert zs[0] > 0 > zs[-1] > -w.depth  # rests on the flat sheet, then goes down


def test_relaxed_sheet_is_flat_at_the_rim_with_marks_at_rest():
    w = geo.World(R_cup=1.2, depth=2, tc=0.14, gap=0.04, R_bend=1.13)
    (x, z, h), (xm, zm) = geo.relaxed([0.0, 0.4, 1.2], 1.2, w)
    assert np.all(z == 0) and np.allclose(h, 1) and np.allclose(xm, [0.0, 0.4, 1.2])


def test_free_fall_time_from_the_cup_depth_in_mm():
    from ctrt_sim.sim.scene import Units

    u = Units(coin_radius_mm=10.0, shear_modulus_MPa=0.4, thickness_mm=0.2)
    assert geo.fall_time_s(2.0, u) == pytest.approx(np.sqrt(2 * 0.020 / 9.81))
    assert geo.fall_time_s(2.0, None) is None


# -- the clock --------------------------------------------------------------------
def test_schedule_is_honest_about_time(result):
    frames = schedule(result.rows, fps=20, fall_s=0.05)
    rows = result.rows
    cascade = [f for f in frames if f.kind == "cascade"]
    assert cascade and all(f.slow == 0 for f in cascade)
    assert {rows[f.row]["t_s"] for f in cascade} == {result.first("slip_start").t}
    assert [f.sub[0] for f in cascade] == sorted(f.sub[0] for f in cascade)
    stick = [f for f in frames if f.kind == "stick"]
    for a, b in zip(stick[1:-1], stick[2:], strict=False):  # real time: shown as long as it lasts
        assert a.ms == pytest.approx(1000 * (rows[b.row]["t_s"] - rows[a.row]["t_s"]))
    fall = [f for f in frames if f.kind == "fall"]
    assert sum(f.ms for f in fall) + 1e-6 >= 0.9 * 1000 * 0.05 * fall[0].slow
    assert frames[-1].kind == "end" and frames[-1].ms >= 1500


def test_rate_dependent_slip_is_slowed_down_by_a_round_factor(scenarios):
    res = simulate(load_scene(scenarios / "pulse_arrest.toml"))
    frames = schedule(res.rows, fps=20)
    slip = [f for f in frames if f.kind == "slip"]
    assert slip and len({f.slow for f in slip}) == 1
    s = slip[0].slow
    assert s > 1 and float(str(s)[0] + "0" * (len(str(int(s))) - 1)) == s
    ts = [res.rows[f.row]["t_s"] for f in slip]
    assert all(b > a for a, b in zip(ts, ts[1:], strict=False))  # the clock runs
    assert frames[-1].kind == "end" and frames[-1].row == len(res.rows) - 1  # no ejection


def test_every_drawn_frame_shows_a_solved_state(result):
    plan = make_plan(result, 20)
    for f in plan.frames:
        assert f.row is None or result.states[f.row] is not None
        assert f.row is None or f.row in plan.drawn


# -- the renderer -------------------------------------------------------------------
def _forbid_solves(monkeypatch):
    from ctrt_sim.model import _closed_form, _general, equilibrium

    def boom(*a, **k):
        raise AssertionError("the renderer solved a state")

    for name in ("equilibrium", "equilibrium_at_hole", "release_tension", "release_state"):
        monkeypatch.setattr(equilibrium, name, boom)
    monkeypatch.setattr(equilibrium, "T_max", boom)
    for cls in (_general.Shooting, _closed_form.ClosedForm):
        for name in ("state", "at_tension", "at_hole", "at_release", "T_max", "mu_rest"):
            if hasattr(cls, name):
                monkeypatch.setattr(cls, name, boom)


def test_gif_never_solves_and_holds_the_end(result, tmp_path, monkeypatch):
    _forbid_solves(monkeypatch)
    path = tmp_path / "a.gif"
    render_animation(result, path, fps=20, dpi=60)
    frames = _gif_frames(path)
    plan = make_plan(result, 20)
    assert len(frames) == len(plan.frames)
    assert frames[0][0].shape == (345, 624, 3)  # 10.4 x 5.76 in at 60 dpi
    # the end is held at least 1.5 s (identical frames) before the loop starts again
    held, last = 0, frames[-1][0]
    for img, ms in reversed(frames):
        if not np.array_equal(img, last):
            break
        held += ms
    assert held >= 1500 and frames[-1][1] >= END_HOLD_MS - 10
    total = sum(ms for _, ms in frames)
    assert abs(total - sum(f.ms for f in plan.frames)) <= 10 * len(frames)
    # the cascade is seen step by step, and the coin falls
    kinds = [f.kind for f in plan.frames]
    k0, k1 = kinds.index("cascade"), len(kinds) - 1 - kinds[::-1].index("cascade")

    def change(a, b):
        return np.abs(frames[a][0].astype(np.int16) - frames[b][0]).mean()

    assert all(change(k, k + 1) > 0.01 for k in range(k0, k1))
    assert change(-1, kinds.index("fall")) > 0.3


@pytest.mark.slow
def test_mp4_decodes_with_the_scheduled_length(result, tmp_path):
    import imageio.v3 as iio

    from ctrt_sim.output._render_encode import mp4_repeats

    path = tmp_path / "a.mp4"
    render_animation(result, path, fps=20, dpi=60)
    fr = iio.imread(path, index=None)
    plan = make_plan(result, 20)
    assert fr.shape[0] == sum(mp4_repeats([f.ms for f in plan.frames], 20))
    assert fr.shape[1:3] == (352, 624)  # ffmpeg's 16-pixel blocks


def test_one_palette_keeps_the_colours(result):
    import matplotlib

    from ctrt_sim.output import render
    from ctrt_sim.output._render_encode import palette, palette_error

    plan = make_plan(result, 20)
    with matplotlib.rc_context(render.RC):
        m = render.Movie(result, plan, 60)
        pal = palette([m.render(plan.frames[k]) for k in render.palette_samples(plan.frames)])
        errs = [palette_error(m.render(f), pal) for f in plan.frames[::5]]
    assert max(errs) < 2.0  # mean error per channel, of 255


def test_gif_delays_do_not_drift():
    from ctrt_sim.output._render_encode import gif_delays, mp4_repeats

    ms = [33.3] * 30 + [2000]
    d = gif_delays(ms)
    assert all(x % 10 == 0 and x >= 20 for x in d)
    assert abs(sum(d) - sum(ms)) < 10
    assert sum(mp4_repeats(ms, 20)) == round(sum(ms) * 20 / 1000)


def test_animation_is_skipped_without_output_table():
    code = (
        "import sys; from ctrt_sim import scene_from_dict, simulate; "
        "from ctrt_sim.output.writers import write_run; import tempfile, conftest;"
        "r = simulate(scene_from_dict(conftest.base_scene()));"
        "write_run(r, tempfile.mkdtemp());"
        "assert 'matplotlib' not in sys.modules and 'imageio' not in sys.modules;"
        "assert 'PIL' not in sys.modules"
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), str(ROOT / "tests")]))
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, env=env)
