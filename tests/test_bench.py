"""`ctrt-sim bench --quick` runs and writes well-formed tables (not a timing test)."""

import csv
import math

import pytest

from ctrt_sim.cli import main


def _read(path):
    lines = path.read_text().splitlines()
    assert lines[0].startswith("# machine=") and "repeats=" in lines[0]
    return list(csv.DictReader(lines[1:]))


@pytest.mark.slow
def test_quick_bench_writes_tables_and_plots(tmp_path, capsys):
    assert main(["bench", "--quick", "--out", str(tmp_path)]) == 0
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
