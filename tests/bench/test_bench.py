"""`ctrt-sim bench --quick` runs from a plain (non-editable) install, in another folder,
and writes well-formed tables (not a timing test)."""

import csv
import math

import pytest

from ctrt_sim.bench.scaling import scaling_benchmark


def _read(path):
    lines = path.read_text().splitlines()
    assert lines[0].startswith("# machine=") and "repeats=" in lines[0]
    return list(csv.DictReader(lines[1:]))


@pytest.mark.slow
def test_quick_bench_writes_tables_and_plots(installed_copy):
    run, work = installed_copy
    done = run("bench", "--quick", "--out", "bench")
    assert done.returncode == 0, done.stderr
    tmp_path = work / "bench"
    for name in ("equilibrium", "integrators", "stepping"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    eq = _read(tmp_path / "equilibrium.csv")
    methods = {r["method"] for r in eq}
    assert len(methods - {"Hookean closed form (floor)"}) >= 4
    for r in eq:
        if r["method"].startswith("ctrt-sim"):
            err, tol, t = float(r["error"]), float(r["tol"]), float(r["time_s"])
            assert math.isfinite(err) and t > 0
            assert err <= 10 * tol  # the package honours its tolerance here too
    st = _read(tmp_path / "stepping.csv")
    qs = [r for r in st if r["model"] == "quasi-static" and r["rtol"] == "1e-08"]
    assert qs and all(float(r["release_err_s"]) < 1e-8 for r in qs)  # dt-independent
    sc = _read(tmp_path / "scenes.csv")
    assert {r["material"] for r in sc} == {"hookean", "neo-hookean", "mooney-rivlin", "gent"}
    sw = _read(tmp_path / "sweep_scaling.csv")
    assert [int(r["workers"]) for r in sw] == [1, 2] and all(float(r["wall_s"]) > 0 for r in sw)


@pytest.mark.slow
def test_scaling_benchmark_runs():
    b = scaling_benchmark(workers=(1, 2), n_points=4)
    assert b["n_points"] == 4 and [r["workers"] for r in b["runs"]] == [1, 2]
    for r in b["runs"]:
        assert r["wall_s"] > 0 and r["point_s"] > 0 and math.isfinite(r["speedup"])
    assert b["runs"][0]["speedup"] == 1.0
