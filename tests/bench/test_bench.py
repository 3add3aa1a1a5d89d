"""`ctrt-sim bench --quick` runs from a plain (non-editable) install, in another folder,
and writes well-formed tables, the speed goals among them (not a timing test)."""

import csv
import math

import pytest

from ctrt_sim.bench.scaling import scaling_benchmark
from ctrt_sim.model.catalog import shipped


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
    assert (tmp_path / "goals.md").exists()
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
    assert {r["material"] for r in sc} == {m.name for m in shipped()}
    sw = _read(tmp_path / "sweep_scaling.csv")
    assert [int(r["workers"]) for r in sw] == [1, 2] and all(float(r["wall_s"]) > 0 for r in sw)
    _check_goals(tmp_path)


GOALS = ("1 solve", "2 equilibrium", "3 warm start", "4 output steps", "5 animation", "6 map")
GOALS += ("7-8 baseline", "7 sweep", "8 figures", "9 map scaling")  # (10: the full bench only)
GOALS += ("11 design",)


def _check_goals(folder):
    """goals.csv: every goal measured, every value a finite positive number with its spread
    around it, a verdict wherever there is a target; goals.md the same rows."""
    rows = _read(folder / "goals.csv")
    head = (folder / "goals.csv").read_text().splitlines()[0]
    assert "load_avg_1min=" in head and "numpy=" in head and "date=" in head
    assert {r["goal"] for r in rows} == set(GOALS)
    for r in rows:
        v, lo, hi = (float(r[k]) for k in ("value", "lo", "hi"))
        assert all(math.isfinite(x) and x > 0 for x in (v, lo, hi)), r
        assert lo <= v <= hi and int(r["repeats"]) >= 1, r
        assert r["met"] in ("yes", "no") if r["target"] else r["met"] == "n/a", r
    ratios = [r for r in rows if r["unit"] == "x"]
    assert len(ratios) >= 8  # each goal is a ratio measured side by side
    md = (folder / "goals.md").read_text()
    assert md.count("\n| ") == len(rows) + 1 and "repeats" in md


@pytest.mark.slow
def test_scaling_benchmark_runs():
    b = scaling_benchmark(workers=(1, 2), n_points=4)
    assert b["n_points"] == 4 and [r["workers"] for r in b["runs"]] == [1, 2]
    for r in b["runs"]:
        assert r["wall_s"] > 0 and r["point_s"] > 0 and math.isfinite(r["speedup"])
    assert b["runs"][0]["speedup"] == 1.0
