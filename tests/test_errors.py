"""Honest failure: a matrix of hard states never gives NaN, a hang, a raw traceback
or a warning flood; a mid-run solver failure stops with a message and keeps the
time series; results agree across methods."""

import math
import warnings

import pytest
from conftest import base_scene

import ctrt_sim as cs
from ctrt_sim import scene_from_dict, simulate
from ctrt_sim.model import materials as mm
from ctrt_sim.output.writers import write_run

MATERIALS = ["hookean", "neo-hookean", mm.MooneyRivlin(0.2), mm.Gent(30.0)]


@pytest.mark.slow
@pytest.mark.parametrize("mat", MATERIALS, ids=repr)
def test_state_matrix(mat):
    n_ok = n_flag = n_err = 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any numpy/scipy warning fails the test
        for r_c in (0.03, 0.1, 0.2, 1 / 3, 0.5, 0.8, 0.97):
            for frac in (0.0, 1e-9, 0.3, 0.9, 0.999999, 1.0, 1.5, 10.0):
                for rtol in (1e-3, 1e-8, 1e-12):
                    try:
                        tmax = cs.T_max(r_c, material=mat)
                        e = cs.equilibrium(r_c, frac * tmax, material=mat, rtol=rtol)
                    except cs.CtrtError as err:  # typed, with a message
                        assert str(err)
                        n_err += 1
                        continue
                    vals = (e.r_h, e.R_h, e.T_top, e.T_bottom, e.mu_c, e.T_ext)
                    if e.valid:
                        assert all(math.isfinite(v) for v in vals), e
                        assert r_c < e.r_h < 1.2 and 0 < e.R_h <= 1 + 1e-9 and e.mu_c > 0
                        n_ok += 1
                    else:
                        assert e.reason
                        n_flag += 1
    assert n_ok > 50 and n_err > 0  # both outcomes are exercised


def test_nan_and_inf_arguments_are_typed_errors():
    for bad in (math.nan, math.inf, -math.inf):
        for kw in (
            dict(r_c=bad),
            dict(r_c=0.5, T_ext=bad),
            dict(r_c=0.5, r_m=bad),
            dict(r_c=0.5, rtol=bad),
        ):
            with pytest.raises(cs.InputError):
                cs.equilibrium(**kw)
    with pytest.raises(cs.InputError, match="mu_s"):
        cs.release_tension(0.5, math.nan)
    with pytest.raises(cs.InputError, match="mu_s"):
        cs.release_tension(0.5, -1.0)


def test_error_hierarchy():
    for cls in (cs.InputError, cs.NoEquilibriumError, cs.SolverError, cs.SceneError):
        assert issubclass(cls, cs.CtrtError) and issubclass(cls, ValueError)


def test_mid_run_failure_stops_with_a_message_and_keeps_the_series(monkeypatch, tmp_path):
    import importlib

    simmod = importlib.import_module("ctrt_sim.sim._sheet")  # where the stepper solves

    real = simmod.equilibrium
    calls = {"n": 0}

    def flaky(*a, **k):
        calls["n"] += 1
        if calls["n"] == 30:
            raise cs.SolverError("integrator: step size underflow (injected)")
        return real(*a, **k)

    monkeypatch.setattr(simmod, "equilibrium", flaky)
    monkeypatch.setattr(importlib.import_module("ctrt_sim.sim.stepper"), "N_BATCH", 10**9)
    res = simulate(scene_from_dict(base_scene()))
    assert res.stop_reason == "error"
    assert "t = " in res.error and "r_c = " in res.error and "output row" in res.error
    assert "injected" in res.error
    assert len(res.rows) == 29  # everything up to the failure is kept
    write_run(res, tmp_path)
    lines = (tmp_path / "timeseries.csv").read_text().splitlines()
    assert len(lines) == 30
    assert '"stop_reason": "error"' in (tmp_path / "summary.json").read_text()


def test_scene_results_agree_across_tolerances():
    a = simulate(scene_from_dict(base_scene(solver={"rtol": 1e-6})))
    b = simulate(scene_from_dict(base_scene(solver={"rtol": 1e-11})))
    for ea, eb in zip(a.events, b.events, strict=True):
        assert ea.kind == eb.kind
        assert ea.T_ext == pytest.approx(eb.T_ext, rel=1e-5)
        assert ea.r_c == pytest.approx(eb.r_c, rel=1e-5)


def test_hookean_beyond_validity_is_flagged_not_returned_as_valid():
    e = cs.equilibrium(0.2, 0.99 * cs.T_max(0.2, material="hookean"), material="hookean")
    assert not e.valid and "not realizable" in e.reason
    with pytest.raises(cs.NoEquilibriumError, match="not realizable"):
        cs.release_tension(0.2, 3.0, material="hookean")


@pytest.mark.parametrize("key", ["\n", "a\tb", "\x1b[31mred", "line\u2028sep"])
def test_a_key_that_does_not_print_is_named_in_one_line(key):
    """A scene key holding a line break, a tab or a terminal escape is named in the
    error as its escape: the message (and each problem) stays one line."""
    from ctrt_sim.errors import SceneError

    d = base_scene()
    d["friction"][key] = 0.0
    with pytest.raises(SceneError) as e:
        scene_from_dict(d)
    msg = str(e.value)
    assert msg.isprintable() and "unknown key" in msg
    assert repr(key)[1:-1] in msg
    assert all(p.isprintable() for p in e.value.problems)
