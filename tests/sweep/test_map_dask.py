"""The map on a Dask cluster: its chunks cover every cell once, the map.csv it writes is
byte for byte the local one (through the command line with --address too), a lost
worker's chunk is recomputed, and a chunk that fails for good is one line naming it
(material and r_c range) with no map.csv written, never a hole of NaNs.

The clusters are ``distributed.LocalCluster`` on 127.0.0.1, closed by their fixtures
even when a test fails."""

import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT

import ctrt_sim.sweep.map as mapmod
from ctrt_sim.cli import main as cli_main
from ctrt_sim.sweep import load_sweep
from ctrt_sim.sweep.map import MapChunkError, MapSpec, compute_map, dask_chunks, map_csv_text

MAP = """\
[sweep]
name = "dask map"
[map]
r_c = { from = 0.12, to = 0.65, num = 12 }
mu_s = { from = 0.25, to = 1.3, num = 10 }
materials = ["hookean", { model = "gent", J_m = 30 }]
mark = [0.4, 0.6]
[units]
coin_radius_mm = 12.13
shear_modulus_MPa = 0.4
thickness_mm = 0.2
"""


def _cluster(n_workers=2):
    distributed = pytest.importorskip("distributed")
    return distributed.LocalCluster(
        n_workers=n_workers,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address="127.0.0.1:0",  # its web server too: on 127.0.0.1, any free port
    )


@pytest.fixture(scope="module")
def cluster():
    """Two worker processes with a real scheduler address (for --address)."""
    with _cluster() as c:
        yield c


@pytest.fixture
def sweep_file(tmp_path):
    p = tmp_path / "m_sweep.toml"
    p.write_text(MAP)
    return p


def _spec(sweep_file) -> MapSpec:
    return load_sweep(sweep_file).map


# ----------------------------------------------------------------------------- quick


@pytest.mark.parametrize("threads", [1, 2, 7, 64])
def test_the_chunks_cover_every_column_of_every_material_once(threads):
    spec = MapSpec(tuple(np.linspace(0.1, 0.7, 23)), tuple(np.linspace(0.2, 1.4, 5)))
    chunks = dask_chunks(spec, threads)
    for i in range(len(spec.materials)):
        cols = [c for m, block in chunks if m == i for c in block]
        assert cols == list(range(23))  # contiguous blocks in order, none twice
    assert len(chunks) >= min(2 * threads, 23) * len(spec.materials) // 2


def test_a_missing_chunk_is_a_typed_error_naming_it():
    spec = MapSpec((0.2, 0.3, 0.4, 0.5), (0.5, 0.9), materials=(("neo-hookean", {}),))
    parts = [mapmod._columns("neo-hookean", {}, cols, spec) for cols in ([0, 1], [3])]
    with pytest.raises(MapChunkError) as e:
        mapmod._join(spec, 0, parts, [[0, 1], [3]])  # column 2 never came back
    msg = str(e.value)
    assert "\n" not in msg and "neo-hookean" in msg and "r_c 0.4 to 0.4" in msg
    assert e.value.columns == (2, 2) and e.value.r_c == (0.4, 0.4)
    whole = [mapmod._columns("neo-hookean", {}, cols, spec) for cols in ([0, 1], [2, 3])]
    assert mapmod._join(spec, 0, whole, [[0, 1], [2, 3]])[2].count("\r\n") == 8


def test_a_map_on_dask_without_an_address_is_one_line_and_touches_nothing(
    tmp_path, sweep_file, capsys
):
    pytest.importorskip("distributed")
    out = tmp_path / "out"
    out.mkdir()
    (out / "map.csv").write_text("an earlier map\n")
    code = cli_main(["sweep", str(sweep_file), "--out", str(out), "--executor", "dask"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "\n" not in err and "--address" in err
    assert (out / "map.csv").read_text() == "an earlier map\n"  # not solved locally instead


# ----------------------------------------------------------------------------- on a cluster


@pytest.mark.slow
def test_the_map_on_dask_writes_the_local_bytes_through_the_command_line(
    tmp_path, sweep_file, cluster
):
    local = tmp_path / "local"
    assert cli_main(["sweep", str(sweep_file), "--out", str(local), "--workers", "1"]) == 0
    out = tmp_path / "dask"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-m", "ctrt_sim", "sweep", str(sweep_file), "--out", str(out)]
    cmd += ["--executor", "dask", "--address", cluster.scheduler_address]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=240)
    assert p.returncode == 0, p.stderr
    assert "on Dask (2 worker threads)" in p.stdout
    assert (out / "map.csv").read_bytes() == (local / "map.csv").read_bytes()
    assert (out / "map.png").read_bytes() == (local / "map.png").read_bytes()
    prefix = cluster.scheduler.task_prefixes.get("columns")  # the cells were solved there
    assert prefix is not None and prefix.all_durations["compute"] > 0


@pytest.mark.slow
def test_a_lost_worker_s_chunk_is_recomputed(tmp_path, sweep_file):
    spec = _spec(sweep_file)
    local = map_csv_text(compute_map(spec))
    marker = tmp_path / "killed"
    real = mapmod._columns

    def dies_once(model, params, cols, spec):  # pickled by value: runs on the worker
        if model == "gent" and cols[0] == 0 and not os.path.exists(marker):
            open(marker, "w").close()
            os._exit(1)  # the worker process dies mid-chunk
        return real(model, params, cols, spec)

    distributed = pytest.importorskip("distributed")
    with _cluster() as c, distributed.Client(c) as client:
        res = compute_map(spec, client=client, solve=dies_once)
    assert marker.exists()  # a worker really died on that chunk
    assert res.executor == "dask" and map_csv_text(res) == local


@pytest.mark.slow
def test_a_chunk_that_keeps_failing_is_one_line_naming_it(
    tmp_path, sweep_file, cluster, monkeypatch, capsys
):
    real = mapmod._columns

    def fails(model, params, cols, spec):
        if model == "gent" and 5 in cols:
            raise MemoryError("the worker ran out of memory")
        return real(model, params, cols, spec)

    monkeypatch.setattr(mapmod, "_columns", fails)
    out = tmp_path / "out"
    cmd = ["sweep", str(sweep_file), "--out", str(out), "--executor", "dask"]
    code = cli_main(cmd + ["--address", cluster.scheduler_address])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "\n" not in err, err
    assert "gent(J_m=30)" in err and "r_c 0.264545 to 0.360909 (columns 3-5 of 12)" in err
    assert "MemoryError" in err and "no map.csv" in err
    assert not (out / "map.csv").exists() and not (out / "map.png").exists()
