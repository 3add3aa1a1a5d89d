"""Limit points: a material of the user's whose edge tension peaks before the fold
vanishes is refused at those stretches (a typed error, a flag in the batches, a
``beyond_limit`` map column), never solved against a ``T_max`` that understates it; the
shipped models have none within their parameter ranges.

The check (one probe near the fold's end) is tested against an independent view of the
same physics: the whole fold family, ``T_ext`` along ``R_h / r_h`` from rest to the end,
whose largest value lies above its end exactly where a limit point is."""

import math

import numpy as np
import pytest
from softening_materials import DESIGN, Ogden1, SoftLog

import ctrt_sim as cs
from ctrt_sim.model import catalog
from ctrt_sim.model import limit_point as lp
from ctrt_sim.model import shooting as sh
from ctrt_sim.model.materials import SHIPPED


@pytest.fixture
def users(monkeypatch):
    monkeypatch.setattr(catalog, "MATERIALS", dict(catalog.MATERIALS))  # undone after
    cs.register_material(SoftLog)
    cs.register_material(Ogden1)
    lp.clear_cache()
    yield
    lp.clear_cache()


def family_peaks(mat, r_c, r_m=1.2):
    """Independent of the probe: does ``T_ext`` along the fold family rise above its value
    at the fold's end (by more than 1e-5 relative)?"""
    f = cs.fold_family(r_c, material=mat, r_m=r_m, n=400)
    L = 1.0 / r_c
    a, b, _ = sh.region3(mat, L, math.log(r_m / r_c), 1e-10)
    T_end = mat.T_radial(a, b)
    return bool(np.nanmax(f["T_ext"]) > T_end * (1.0 + 1e-5))


CASES = [  # (material, r_c, limit point?) away from the onset, which the test does not probe
    ("softlog-test(A=1)", 0.48, True),
    ("softlog-test(A=1)", 0.50, True),
    ("softlog-test(A=1)", 0.60, False),
    ("softlog-test(A=1)", 0.80, False),
    ("ogden-any-test(alpha=1.5)", 0.10, True),
    ("ogden-any-test(alpha=1.5)", 0.20, True),
    ("ogden-any-test(alpha=1.5)", 0.50, False),
    ("ogden-any-test(alpha=1.9)", 0.10, True),
    ("ogden-any-test(alpha=2.5)", 0.15, False),
]


@pytest.mark.parametrize("spec, r_c, peaks", CASES)
def test_the_probe_finds_the_limit_points_the_whole_family_shows(users, spec, r_c, peaks):
    mat = cs.get_material(spec)
    assert family_peaks(mat, r_c) is peaks
    assert bool(lp.peaks_early(mat, [r_c], 1.2)[0]) is peaks


def test_what_depends_on_the_peak_is_refused_with_the_key(users):
    mat = cs.get_material("softlog-test(A=1)")
    T_end = float(lp.tensions(mat, [0.48], 1.2)[1][0])  # the fold end's tension
    for call in (
        lambda: cs.T_max(0.48, material=mat),
        lambda: cs.equilibrium(0.48, T_end * 1.00001, material=mat),  # a fold may hold there
        lambda: cs.release_tension(0.48, 0.8, material=mat),
        lambda: cs.equilibrium_at_hole(0.48, 0.6, material=mat),
    ):
        with pytest.raises(cs.LimitPointError) as e:
            call()
        assert e.value.key == "r_c"
        assert isinstance(e.value, cs.BeyondLimitError)


def test_a_state_below_the_fold_end_s_tension_is_solved_as_usual(users):
    """It lies on the rising branch, the only one at that tension: the same state as the
    fold family's there (interpolated), and no check is paid for it."""
    mat = cs.get_material("softlog-test(A=1)")
    T_end = float(lp.tensions(mat, [0.48], 1.2)[1][0])
    e = cs.equilibrium(0.48, 0.5 * T_end, material=mat)
    assert e.valid
    f = cs.fold_family(0.48, material=mat, n=400)  # ordered by r_h: fold end, peak, rest
    k = int(np.nanargmax(f["T_ext"]))
    rising_T, rising_rh = f["T_ext"][k:][::-1], f["r_h"][k:][::-1]  # rest -> peak
    assert e.r_h == pytest.approx(np.interp(0.5 * T_end, rising_T, rising_rh), rel=1e-4)
    assert lp._verdict.cache_info().currsize == 0  # not probed
    assert cs.rest_friction(0.48, material=mat) > 0


def test_without_a_limit_point_t_max_is_the_family_s_largest_tension(users):
    mat = cs.get_material("softlog-test(A=1)")
    f = cs.fold_family(0.7, material=mat, n=400)
    tm = cs.T_max(0.7, material=mat)
    assert np.nanmax(f["T_ext"]) <= tm * (1 + 1e-9)
    assert np.nanmax(f["T_ext"]) > tm * (1 - 1e-5)


def test_the_batches_flag_what_depends_on_the_peak_and_solve_the_rest(users):
    mat = cs.get_material("softlog-test(A=1)")
    T_end = float(lp.tensions(mat, [0.48], 1.2)[1][0])
    e = cs.equilibrium_batch([0.48, 0.48, 0.7], [0.02, T_end * 1.00001, 0.02], material=mat)
    assert e["valid"].tolist() == [True, False, True]
    assert np.isnan(e["T_max"][:2]).all() and e["T_max"][2] == pytest.approx(
        cs.T_max(0.7, material=mat), rel=1e-6
    )
    for k, r in ((0, 0.48), (2, 0.7)):
        assert e["mu_c"][k] == pytest.approx(cs.equilibrium(r, 0.02, material=mat).mu_c, rel=1e-6)
    big = cs.equilibrium_batch(np.linspace(0.48, 0.8, 12), 0.02, material=mat)  # the batch probe
    assert np.isnan(big["T_max"][0]) and np.isfinite(big["T_max"][-1])
    r = cs.release_tension_batch([0.45, 0.7], 0.8, material=mat)
    assert r["holds"].tolist() == [False, True]
    assert math.isnan(r["mu_rest"][0]) and math.isnan(r["T_release"][0])
    assert r["T_release"][1] == pytest.approx(cs.release_tension(0.7, 0.8, material=mat), rel=1e-6)


def test_a_map_marks_the_limit_point_columns_beyond_limit(users):
    from ctrt_sim.sweep.map import release_map

    d = release_map([0.45, 0.7], [0.8, 1.2], material="softlog-test(A=1)")
    assert d["outcome"][:, 0].tolist() == ["beyond_limit", "beyond_limit"]
    assert d["outcome"][:, 1].tolist() == ["holds", "holds"]


def test_a_scene_at_a_limit_point_is_a_scene_error_naming_r_c(users):
    with pytest.raises(cs.SceneError) as e:
        cs.scene_from_dict(
            {
                "scene": {"name": "soft"},
                "sheet": {"r_c": 0.48},
                "material": {"model": "softlog-test", "A": 1.0},
                "friction": {"static": 0.8, "kinetic": 0.6},
                "push": {"dt": 0.01, "steps": [{"ramp_to": 0.05, "duration": 1.0}]},
            }
        )
    assert e.value.key == "sheet.r_c"
    assert len(e.value.problems) == 1


def shipped_at_their_ends():
    """Every shipped shooting model at its default and at the ends of its ranges."""
    out = []
    for cls in SHIPPED:
        if cls.solver != "shooting":
            continue
        out.append(cls())
        for p in cls.parameters:
            for v in (p.low, p.high):
                if v is not None and math.isfinite(v) and not (v == p.low and p.low_open):
                    out.append(cls(**{p.name: v}))
            if p.high is None or not math.isfinite(p.high):
                out.append(cls(**{p.name: 10.0 * max(p.default, 1.0)}))
    return out


@pytest.mark.parametrize("mat", shipped_at_their_ends(), ids=repr)
def test_the_shipped_models_have_no_limit_point_in_their_ranges(mat):
    r_c = np.linspace(0.1, 0.9, 17)
    r_c = r_c[mat.top_within_limit(r_c)]
    assert lp.checked(mat) is False  # so they are never probed...
    T_probe, T_end = lp.tensions(mat, r_c, 1.2)  # ...which is safe: the probe says so
    assert np.all(T_probe < T_end)
    for x in r_c[::4]:  # and the whole family agrees
        assert not family_peaks(mat, float(x))


def test_map_png_draws_the_limit_point_columns_and_says_what_they_are(users):
    from matplotlib.patches import Rectangle

    from ctrt_sim.sweep.map import MapSpec, compute_map
    from ctrt_sim.sweep.map_plot import map_figure

    spec = MapSpec(
        tuple(np.linspace(0.45, 0.8, 8)),
        tuple(np.linspace(0.4, 1.2, 5)),
        materials=(("softlog-test", {"A": 1.0}), ("neo-hookean", {})),
    )
    fig = map_figure(compute_map(spec))
    legend = [t.get_text() for lg in fig.legends for t in lg.get_texts()]
    assert any(t.startswith("beyond the model: the edge tension peaks") for t in legend)
    soft, neo = (ax for ax in fig.axes if ax.get_title().startswith(("softlog", "neo")))
    dark = [
        p
        for p in soft.patches
        if isinstance(p, Rectangle) and p.get_facecolor()[:3] == (1 / 3, 1 / 3, 1 / 3)
    ]
    assert dark  # the strip, from the first column up to the first that holds
    x0, x1 = sorted(dark[0].get_x() + np.array([0.0, dark[0].get_width()]))
    assert x0 == pytest.approx(0.45) and x1 == pytest.approx(spec.r_c[2])
    assert not [p for p in neo.patches if p.get_facecolor()[:3] == (1 / 3, 1 / 3, 1 / 3)]


def test_a_design_says_which_stretches_are_beyond_the_model(users, tmp_path):
    p = tmp_path / "soft_design.toml"
    p.write_text(DESIGN)
    st = {s["r_c"]: s for s in cs.design(p).to_dict()["stretches"]}
    assert st[0.45]["beyond_model"] and st[0.45]["p_hold"] == 0.0
    assert "limit point" in st[0.45]["note"]
    assert not st[0.7]["beyond_model"] and st[0.7]["p_hold"] == 1.0 and st[0.7]["note"] == ""
