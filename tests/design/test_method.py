"""The design's numbers: the splined tables against every sample solved directly, p_hold
against its exact value, a fixed mu_s against release_tension times the scales, the
ejection rule against the simulator's, determinism and independence of the workers."""

import math

import numpy as np
import pytest
from test_design_file import small

import ctrt_sim as cs
from ctrt_sim.design import compute, design_from_dict
from ctrt_sim.design.values import draw_all
from ctrt_sim.model import capstan
from ctrt_sim.model.batch import release_tension_batch, rim_radius_batch


def _uncertain(**over):
    d = small(
        coin={"diameter_mm": {"normal": [24.26, 0.05]}},
        sheet={
            "model": "neo-hookean",
            "shear_modulus_MPa": {"uniform": [0.3, 0.5]},
            "thickness_mm": {"normal": [0.2, 0.02]},
        },
        friction={"static": {"uniform": [0.35, 1.1]}, "kinetic_ratio": {"uniform": [0.7, 0.9]}},
        goal={"max_pull_N": 4.0, "min_pull_N": 0.5},
        search={"r_c": [0.3, 0.45, 0.6], "samples": 2000, "seed": 7},
    )
    d.update(over)
    return design_from_dict(d)


def _brute(d, r_c):
    """Every sample solved directly with the batch solver: pull (nan: no hold) per sample."""
    smp = draw_all(d.values, d.samples, d.seed)
    mu = smp["friction.static"]
    b = release_tension_batch(np.full(mu.size, r_c), mu, material=d.material, r_m=d.r_m)
    rim = rim_radius_batch(b["r_h"], b["R_h"], material=d.material, r_m=d.r_m)
    T0 = capstan.T0_N_per_m(smp["sheet.shear_modulus_MPa"], smp["sheet.thickness_mm"])
    pull = capstan.edge_force_N(b["T_release"], T0, rim, 0.5 * smp["coin.diameter_mm"])
    return b["holds"], pull


def test_the_fast_method_agrees_with_every_sample_solved_directly():
    d = _uncertain()
    res = cs.design(d)
    for row in res.stretches:
        holds, pull = _brute(d, row["r_c"])
        n = d.samples
        assert row["p_hold"] == pytest.approx(holds.mean(), abs=2 / n)
        ok = holds & (pull <= d.max_pull_N) & (pull >= d.min_pull_N)
        under = holds & (pull <= d.max_pull_N)
        # the same samples: only those within the interpolation error of a limit may differ
        assert row["p_ok"] == pytest.approx(ok.mean(), abs=3 / n)
        assert row["p_release"] == pytest.approx(under.sum() / holds.sum(), abs=3 / n)
        q = np.quantile(pull[holds], [0.05, 0.5, 0.95])
        got = [row["pull_N"][k] for k in ("p05", "p50", "p95")]
        assert got == pytest.approx(q, rel=1e-3)
        assert row["interp_rel_error"] < 1e-4
    assert 0 < res.stretches[1]["p_ok"] < 1  # the test has teeth: limits inside the band


def test_p_hold_for_a_uniform_mu_s_is_its_exact_value():
    lo, hi = 0.35, 1.1
    d = _uncertain()
    res = cs.design(d)
    n = d.samples
    for row in res.stretches:
        mu_rest = cs.rest_friction(row["r_c"], material=d.material, r_m=d.r_m)
        exact = min(max((hi - mu_rest) / (hi - lo), 0.0), 1.0)
        sd = math.sqrt(max(exact * (1 - exact), 1 / n) / n)
        assert abs(row["p_hold"] - exact) < 4 * sd
    assert min(r["p_hold"] for r in res.stretches) < 0.9  # not trivially 1


def test_a_fixed_mu_s_gives_release_tension_times_the_scales():
    d = design_from_dict(
        small(friction={"static": 0.8}, search={"r_c": [0.3, 0.5], "samples": 100})
    )
    res = cs.design(d)
    for row in res.stretches:
        st = cs.release_state(row["r_c"], 0.8, material="neo-hookean")
        T0 = capstan.T0_N_per_m(0.4, 0.2)
        want = st.T_ext * T0 * 2 * math.pi * st.rim_radius() * 12.13e-3
        for k in ("p05", "p50", "p95"):
            assert row["pull_N"][k] == pytest.approx(want, rel=1e-7)
        assert row["T_release_N_per_m"]["p50"] == pytest.approx(st.T_ext * T0, rel=1e-7)
        assert row["p_hold"] == 1.0 and row["variance_share"] is None


def test_variance_share_names_the_input_that_drives_the_spread():
    d = _uncertain(friction={"static": 0.9, "kinetic_ratio": 0.8})
    row = cs.design(d).stretches[1]
    sh = row["variance_share"]
    assert sum(sh.values()) == pytest.approx(1.0)
    assert sh["friction.static"] == 0.0 and sh["friction.kinetic_ratio"] == 0.0
    # log G uniform on [0.3, 0.5] (var ~0.0216) against log h0 with sd 0.1 (var 0.01)
    assert sh["sheet.shear_modulus_MPa"] > sh["sheet.thickness_mm"] > sh["coin.diameter_mm"]


def test_same_seed_same_numbers_and_another_seed_others():
    d = _uncertain()
    a, b = cs.design(d).to_dict(), cs.design(d).to_dict()
    assert a == b
    other = design_from_dict({**d.inputs(), "search": {**d.inputs()["search"], "seed": 8}})
    assert cs.design(other).to_dict()["stretches"] != a["stretches"]


@pytest.mark.slow
def test_the_numbers_do_not_depend_on_the_workers(monkeypatch):
    monkeypatch.setattr(compute, "BLOCK", 1)  # three blocks for three stretches
    d = _uncertain()
    one = cs.design(d)
    two = cs.design(d, workers=2)
    assert two.workers == 2 and one.stretches == two.stretches


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_numbers(monkeypatch):
    distributed = pytest.importorskip("distributed")
    monkeypatch.setattr(compute, "BLOCK", 2)
    d = _uncertain()
    local = cs.design(d)
    with (
        distributed.LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        res = cs.design(d, executor="dask", client=client)
    assert res.stretches == local.stretches


def test_bad_workers_and_executor_are_one_line():
    d = _uncertain()
    with pytest.raises(cs.CtrtError, match="--workers"):
        cs.design(d, workers=0)
    with pytest.raises(cs.CtrtError, match="--executor"):
        cs.design(d, executor="slurm")
