"""The "will the trick work?" map: release tensions against the scalar solver, outcomes,
robustness of the batch, the rim radius, the sweep file's [map] and the shipped map."""

import csv
import math
import time

import numpy as np
import pytest
from conftest import SCENARIOS

from ctrt_sim import equilibrium, release_tension
from ctrt_sim.cli import main as cli_main
from ctrt_sim.model.batch import rim_radius_batch
from ctrt_sim.sweep import load_sweep, map_cells, map_pool
from ctrt_sim.sweep.map import compute_map, release_map


def write(tmp_path, text, name="s_sweep.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_map_release_tension_matches_the_scalar_solver():
    rc = np.linspace(0.15, 0.6, 100)
    mu = np.linspace(0.2, 1.4, 100)
    t = time.perf_counter()
    m = release_map(rc, mu, material="neo-hookean")
    seconds = time.perf_counter() - t
    assert seconds < 10.0, seconds  # the speed goal: 100 x 100 in under 10 s
    assert m["T_release"].shape == (100, 100)
    for i, j in [(0, 0), (33, 10), (50, 50), (80, 20), (99, 99), (60, 85)]:
        r, s = rc[j], mu[i]
        mu_rest = equilibrium(r, 0.0).mu_c
        assert m["mu_rest"][i, j] == pytest.approx(mu_rest, abs=1e-7)
        if mu_rest > s:
            assert m["outcome"][i, j] == "cannot_hold" and math.isnan(m["T_release"][i, j])
        else:
            ref = release_tension(r, s, rtol=1e-11)
            assert m["outcome"][i, j] == "holds"
            assert abs(m["T_release"][i, j] - ref) <= 1e-6 * ref, (r, s)
    assert (m["outcome"] == "cannot_hold").sum() > 100 and (m["outcome"] == "holds").sum() > 5000


def test_map_outcomes_of_every_material():
    rc = np.array([0.2, 0.3, 0.4])
    mu = np.array([0.3, 0.6, 1.3])
    hk = release_map(rc, mu, material="hookean")
    assert hk["outcome"][2, 0] == "not_realizable"  # R' >= 0 in the fold (Sect. 2.1.3)
    assert hk["outcome"][0, 2] == "cannot_hold"
    assert hk["T_release"][1, 2] == pytest.approx(
        release_tension(0.4, 0.6, material="hookean"), rel=1e-12
    )
    g = release_map(rc, mu, material="gent")  # J_m = 30 locks at 1/r_c ~ 4.06
    assert list(g["outcome"][:, 0]) == ["beyond_limit"] * 3
    assert g["T_release"][1, 2] == pytest.approx(
        release_tension(0.4, 0.6, material="gent"), rel=1e-6
    )
    # the shared-step batch integrator can give up (it does on a batch that includes
    # locked stretches): the map then splits the batch, down to the scalar solver


def test_map_survives_a_failing_batch_solver(monkeypatch):
    from ctrt_sim.errors import SolverError
    from ctrt_sim.model._general import Shooting

    rc, mu = np.linspace(0.26, 0.5, 6), np.array([0.5, 0.9, 1.2])
    ref = release_map(rc, mu, material="gent")
    real = Shooting.batch_release
    calls, scalar = [], []

    def flaky(mat, r_c, mu_s, r_m, rtol):
        calls.append(np.size(r_c))
        if np.min(r_c) < 0.3:  # every batch that holds r_c = 0.26 fails
            raise SolverError("batch integrator: step size underflow")
        return real(mat, r_c, mu_s, r_m, rtol)

    real_point = map_cells._scalar_point
    monkeypatch.setattr(Shooting, "batch_release", staticmethod(flaky))
    monkeypatch.setattr(map_cells, "_scalar_point", lambda *a: scalar.append(a) or real_point(*a))
    got = release_map(rc, mu, material="gent")
    assert len(calls) > 3 and 1 in calls  # split down to single points...
    assert {a[0] for a in scalar} == {0.26}  # ...which went to the scalar solver
    assert (got["outcome"] == ref["outcome"]).all()
    ok = ref["outcome"] == "holds"
    assert np.allclose(got["T_release"][ok], ref["T_release"][ok], rtol=1e-6, atol=0)


def test_rim_radius_matches_the_equilibrium_object():
    for mat in ("neo-hookean", "mooney-rivlin", "hookean"):
        m = release_map([0.3, 0.45], [0.9], material=mat)
        R = rim_radius_batch(m["r_h"], m["R_h"], material=mat, r_m=1.2)
        for j, r in enumerate((0.3, 0.45)):
            e = equilibrium(r, float(m["T_release"][0, j]), material=mat)
            assert R[0, j] == pytest.approx(e.rim_radius(), rel=1e-6)
            assert m["R_rim"][0, j] == pytest.approx(R[0, j], rel=1e-12)


@pytest.mark.slow
def test_map_from_a_sweep_file_writes_png_and_csv(tmp_path, capsys):
    p = write(
        tmp_path,
        '[sweep]\nname = "small map"\n[map]\n'
        "r_c = { from = 0.2, to = 0.6, num = 12 }\nmu_s = { from = 0.3, to = 1.2, num = 10 }\n"
        'materials = ["neo-hookean", { model = "gent", J_m = 30 }]\nmark = [0.4, 0.6]\n'
        "[units]\ncoin_radius_mm = 12.13\nshear_modulus_MPa = 0.4\nthickness_mm = 0.2\n",
    )
    out = tmp_path / "out"
    assert cli_main(["sweep", str(p), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "map: 12 x 10 points per material" in printed and "neo-hookean" in printed
    rows = read_csv(out / "map.csv")
    assert len(rows) == 2 * 12 * 10
    nh = [r for r in rows if r["material"] == "neo-hookean" and r["outcome"] == "holds"]
    r = min(nh, key=lambda r: abs(float(r["r_c"]) - 0.4) + abs(float(r["mu_s"]) - 0.6))
    T = float(r["T_release_T0"])
    assert float(r["T_release_N_per_m"]) == pytest.approx(T * 320.0)
    e = equilibrium(float(r["r_c"]), T)
    F = T * 320.0 * 2 * math.pi * e.rim_radius() * 12.13e-3
    assert float(r["edge_force_N"]) == pytest.approx(F, rel=1e-6)
    assert {x["outcome"] for x in rows if x["material"].startswith("gent")} >= {
        "beyond_limit",
        "holds",
        "cannot_hold",
    }
    assert (out / "map.png").stat().st_size > 20_000
    assert not (out / "sweep.csv").exists()


@pytest.mark.slow
def test_full_map_of_the_shipped_file():
    sw = load_sweep(SCENARIOS / "will_it_work_sweep.toml")
    m = compute_map(sw.map)
    assert m.seconds["neo-hookean"] < 10.0
    assert m.marks["neo-hookean"]["T_release"] == pytest.approx(0.14182691568, rel=1e-8)


def test_the_map_on_two_workers_equals_the_serial_map(monkeypatch):
    import ctrt_sim.sweep.map as mapmod
    from ctrt_sim.sweep.map import MapSpec

    spec = MapSpec(
        tuple(np.linspace(0.15, 0.6, 9)),
        tuple(np.linspace(0.3, 1.2, 5)),
        materials=(("hookean", {}), ("neo-hookean", {}), ("gent", {"J_m": 30.0})),
        mark=(0.4, 0.6),
    )
    serial = compute_map(spec)
    monkeypatch.setattr(mapmod, "PARALLEL_MIN_POINTS", 0)  # small map, pool anyway
    monkeypatch.setattr(map_pool, "LOCAL_CHUNK_POINTS", 12)  # and several blocks a material
    calls = []
    par = compute_map(spec, workers=2, meanwhile=lambda: calls.append(1))
    assert par.workers == 2 and serial.workers == 1 and par.wall_s > 0 and calls == [1]
    assert par.labels == serial.labels and par.marks == serial.marks
    for label in serial.labels:
        for k, v in serial.data[label].items():
            w = par.data[label][k]
            if v.dtype == object:
                assert (v == w).all(), k
            else:
                assert np.array_equal(v, w, equal_nan=True), k  # the same numbers exactly


@pytest.fixture
def watched_pool(monkeypatch):
    """A two-point map that goes to a pool, and the ``now`` of each close of its pool
    (which also checks that the workers are stopped when it returns)."""
    import ctrt_sim._pool as pools
    import ctrt_sim.sweep.map as mapmod
    from ctrt_sim.sweep.map import MapSpec

    close = pools.close
    monkeypatch.setattr(mapmod, "PARALLEL_MIN_POINTS", 0)
    closed = []

    def watched(pool, now=False):
        closed.append(now)
        close(pool, now)
        assert all(not p.is_alive() for p in (pool._processes or {}).values())

    monkeypatch.setattr(pools, "close", watched)
    return MapSpec((0.3, 0.4), (0.6, 0.9), materials=(("hookean", {}),)), closed


def test_what_fails_meanwhile_is_raised_once_the_pool_has_started(watched_pool):
    """The work done while the pool starts (on a thread: the first submissions wait for
    the workers) is not lost when it fails: its error comes out, and the pool's workers
    are stopped at once (they are the fork server's children, not this process's)."""
    spec, closed = watched_pool

    def fails():
        raise OSError("no matplotlib here")

    with pytest.raises(OSError, match="no matplotlib here"):
        compute_map(spec, workers=2, meanwhile=fails)
    assert closed == [True]  # the tasks abandoned: the workers stopped, not awaited


@pytest.mark.parametrize("workers", [1, 2])
def test_then_sees_every_cell_solved_while_the_pool_formats_the_rows(monkeypatch, workers):
    """``then`` runs once, here, with the whole map (data and marks; on a pool its
    map.csv rows are not in yet: the pool formats them meanwhile), and the rows come in
    after it: the same rows as the serial map's."""
    import ctrt_sim.sweep.map as mapmod
    from ctrt_sim.sweep.map import MapSpec
    from ctrt_sim.sweep.map_csv import map_csv_text

    spec = MapSpec(
        tuple(np.linspace(0.15, 0.6, 7)),
        tuple(np.linspace(0.3, 1.2, 4)),
        materials=(("hookean", {}), ("neo-hookean", {})),
        mark=(0.4, 0.6),
    )
    serial = compute_map(spec)
    monkeypatch.setattr(mapmod, "PARALLEL_MIN_POINTS", 0)
    monkeypatch.setattr(map_pool, "LOCAL_CHUNK_POINTS", 8)
    seen = []

    def then(m):
        seen.append((list(m.labels), dict(m.csv_rows), m.marks == serial.marks))
        for label in serial.labels:
            assert set(np.unique(m.data[label]["outcome"])) <= set(mapmod.OUTCOMES)

    res = compute_map(spec, workers=workers, then=then)
    assert seen == [(serial.labels, {}, True)]
    assert set(res.csv_rows) == (set(serial.labels) if workers == 2 else set())
    assert map_csv_text(res) == map_csv_text(serial)


@pytest.mark.skipif(not hasattr(__import__("os"), "nice"), reason="no process priorities")
def test_a_worker_that_formats_rows_yields_the_processor_to_the_parent():
    """A pool's worker solves at the parent's priority; once it formats map.csv rows
    (while the parent draws map.png) its priority is lower, by NICE once, not once a
    block; the rows are those of the serial formatter. Called in the parent itself, it
    leaves the parent's priority alone."""
    import os
    from concurrent.futures import ProcessPoolExecutor

    from ctrt_sim._pool import context
    from ctrt_sim.sweep.map_csv import _csv_row_texts

    d = {k: np.full((2, 3), 0.5) for k in ("r_c", "mu_s", "mu_rest", "T_release")}
    d["outcome"] = np.full((2, 3), "holds", dtype=object)
    mine = os.nice(0)
    with ProcessPoolExecutor(1, mp_context=context()) as pool:
        before = pool.submit(os.nice, 0).result()
        rows = [pool.submit(map_pool._rows_yielding, "m", d).result() for _ in range(2)]
        after = pool.submit(os.nice, 0).result()
    assert before == mine and after == min(mine + map_pool.NICE, 19)
    assert rows == [_csv_row_texts("m", d)] * 2
    assert map_pool._rows_yielding("m", d) == rows[0] and os.nice(0) == mine  # not here


def test_what_fails_in_then_is_raised_and_stops_the_pool_at_once(watched_pool):
    """An error of ``then`` (drawing the map while the pool formats its rows) comes out,
    and the formatting is abandoned: the workers stopped at once."""
    spec, closed = watched_pool

    def fails(m):
        raise MemoryError("no room to draw")

    with pytest.raises(MemoryError, match="no room to draw"):
        compute_map(spec, workers=2, then=fails)
    assert closed == [True]


@pytest.mark.parametrize(
    "n, n_mu, workers", [(100, 100, 2), (300, 300, 2), (23, 5, 7), (1000, 1000, 2)]
)
def test_a_local_pool_s_tasks_cover_every_column_once(n, n_mu, workers):
    from ctrt_sim.sweep.map import LOCAL_CHUNK_POINTS, MapSpec, local_chunks

    materials = (("neo-hookean", {}), ("hookean", {}), ("gent", {"J_m": 30.0}))
    spec = MapSpec(tuple(np.linspace(0.1, 0.7, n)), tuple(np.linspace(0.2, 1.4, n_mu)), materials)
    chunks = local_chunks(spec, workers)
    for i in range(len(materials)):
        cols = [c for m, block in chunks if m == i for c in block]
        assert cols == list(range(n))  # contiguous blocks in order, none twice
    blocks = len(chunks) // len(materials)
    assert blocks == 1 or n * n_mu / blocks >= LOCAL_CHUNK_POINTS  # a small map: whole materials
    assert [m for m, _ in chunks[: len(materials)]] == [0, 2, 1]  # the closed-form one last
