"""The figure set on a process pool: the same files, byte for byte, as in one process;
groups that keep every shared data set in one process; refinement with look-ahead
giving the same curves in fewer solver calls."""

import numpy as np
import pytest

from ctrt_sim import figures as F
from ctrt_sim.figures import curves as C
from ctrt_sim.figures import refine as RF


def test_a_pool_writes_the_same_bytes_as_one_process(tmp_path):
    names = ["fig12_mu_vs_rh_hookean", "fig07_R_profiles", "fig08_tensions", "fig06_Rh_vs_rc"]
    one = F.make_figures(tmp_path / "one", names=names, workers=1)
    seen = []
    two = F.make_figures(tmp_path / "two", names=names, workers=2, log=seen.append)
    assert [p.name for p in two] == [p.name for p in one] == [f"{n}.png" for n in names]
    assert seen == two  # logged in the order asked
    for a, b in zip(one, two, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name
    assert sorted(p.name for p in (tmp_path / "two").iterdir()) == sorted(p.name for p in two)


def test_groups_cover_every_figure_once_slowest_first():
    groups = F.figure_groups()
    flat = [n for g in groups for n in g]
    assert sorted(flat) == sorted(F.FIGURES) and len(flat) == len(set(flat))
    for g, fn in zip(groups, F.SLOW_FIRST, strict=False):  # (a group's first figure may be
        assert fn in {F.FIGURES[n][0] for n in g}  # of another data function of TOGETHER)
    for g in groups:  # the figures of one data function are in one group
        fns = {F.FIGURES[n][0] for n in g}
        assert all(F.FIGURES[n][0] not in fns for h in groups if h is not g for n in h)
    assert F.figure_groups(["fig08_tensions", "fig07_R_profiles"]) == [
        ["fig08_tensions", "fig07_R_profiles"]
    ]


@pytest.mark.slow
def test_no_curve_is_solved_in_two_groups(monkeypatch):
    """Each group's data functions run alone, recording the shared curves they make: no
    curve is made by two groups (a group missing from TOGETHER would solve it twice)."""
    made: dict = {}
    for g in F.figure_groups():
        memo: dict = {}
        monkeypatch.setattr(C, "_SHARED", memo)
        for fn in dict.fromkeys(F.FIGURES[n][0] for n in g):
            fn()
        for key in memo:
            assert key not in made, f"{key[0][:2]} solved for {g[0]} and for {made[key]}"
            made[key] = g[0]


def test_look_ahead_gives_the_same_curves_in_fewer_calls():
    """A curve with a kink and a steep end, refined one round per call and two rounds per
    call: the same points, exactly; the points where f is undefined are left out alike."""
    calls = {1: 0, 2: 0}

    def f_for(ahead):
        def f(xms):
            calls[ahead] += 1
            out = []
            for xm in xms:
                y = np.where(xm < 0.9, np.abs(xm - 0.3) + np.sqrt(np.abs(0.9 - xm)), np.nan)
                out.append(([y, np.sin(9 * xm)], np.isfinite(y)))
            return out

        return f

    x = np.linspace(0.0, 1.0, 9)
    ys = [np.where(x < 0.9, np.abs(x - 0.3) + np.sqrt(np.abs(0.9 - x)), np.nan), np.sin(9 * x)]
    got = {
        a: RF.refine_many([(x, ys), (x, ys)], f_for(a), scales=[1.0, 1.0], tol=1e-4, ahead=a)
        for a in (1, 2)
    }
    for (x1, y1), (x2, y2) in zip(got[1], got[2], strict=True):
        assert np.array_equal(x1, x2)
        for a, b in zip(y1, y2, strict=True):
            assert np.array_equal(a, b, equal_nan=True)
    assert got[1][0][0].size > 40  # it did refine
    assert calls[2] <= (calls[1] + 1) // 2 + 1
