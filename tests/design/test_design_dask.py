"""A design on a Dask cluster: ``ctrt-sim design FILE --executor dask --address ADDR`` runs
its blocks of stretches on the cluster's workers and writes the local design.json byte for
byte; a block that keeps failing is one line naming its stretches, nothing written.

The cluster is a ``distributed.LocalCluster`` on 127.0.0.1, closed by its fixture even
when a test fails."""

import importlib
import os
import subprocess
import sys

import pytest
from conftest import ROOT

from ctrt_sim.cli import main as cli_main

design_run = importlib.import_module("ctrt_sim.design.run")  # ctrt_sim.design is the function

DESIGN = """\
[design]
name = "dask design"
[coin]
diameter_mm = { normal = [24.26, 0.05] }
[sheet]
model = "neo-hookean"
shear_modulus_MPa = { uniform = [0.3, 0.5] }
thickness_mm = { normal = [0.2, 0.02] }
[friction]
static = { uniform = [0.35, 1.1] }
kinetic_ratio = { uniform = [0.7, 0.9] }
[goal]
max_pull_N = 4.0
[search]
r_c = { from = 0.25, to = 0.6, num = 40 }   # two blocks of stretches
samples = 500
seed = 3
"""


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address="127.0.0.1:0",  # its web server too: on 127.0.0.1, any free port
    ) as c:
        yield c


@pytest.fixture
def design_file(tmp_path):
    p = tmp_path / "d.toml"
    p.write_text(DESIGN)
    return p


@pytest.mark.slow
def test_the_design_on_dask_writes_the_local_design_json(tmp_path, design_file, cluster):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    base = [sys.executable, "-m", "ctrt_sim", "design", str(design_file), "--out"]
    local = subprocess.run(
        base + [str(tmp_path / "local")], capture_output=True, text=True, env=env, timeout=240
    )
    assert local.returncode == 0, local.stderr
    cmd = base + [str(tmp_path / "dask"), "--executor", "dask"]
    cmd += ["--address", cluster.scheduler_address]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=240)
    assert p.returncode == 0, p.stderr
    assert "on Dask" in p.stdout
    a, b = (tmp_path / d / "design.json" for d in ("local", "dask"))
    assert a.read_bytes() == b.read_bytes()
    prefix = cluster.scheduler.task_prefixes.get("run_block")  # the blocks ran there
    assert prefix is not None and prefix.all_durations["compute"] > 0


@pytest.mark.slow
def test_a_block_that_keeps_failing_is_one_line_naming_its_stretches(
    tmp_path, design_file, cluster, monkeypatch, capsys
):
    real = design_run.run_block

    def fails(payload, source):  # pickled by value: runs on the worker
        if payload["block"][0] == 1:
            raise MemoryError("the worker ran out of memory")
        return real(payload, source)

    monkeypatch.setattr(design_run, "run_block", fails)
    out = tmp_path / "out"
    cmd = ["design", str(design_file), "--out", str(out), "--executor", "dask"]
    code = cli_main(cmd + ["--address", cluster.scheduler_address])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "\n" not in err, err
    assert (
        "20 stretches r_c = 0.258974, 0.276923, 0.294872, ..., 0.6 failed" in err
        and "on the cluster" in err
    )
    assert "MemoryError" in err and not out.exists()
