"""map.csv: the column-wise writer gives byte for byte what the cell-by-cell writer
(kept here as the reference) gave: repr floats that read back exactly, empty cells
where a quantity is undefined, the csv module's quoting and line ends."""

import csv
import math

import numpy as np
import pytest

from ctrt_sim.sweep import load_sweep
from ctrt_sim.sweep.map import MAP_COLUMNS, MapResult, compute_map, write_map_csv

MAP = """\
[sweep]
name = "csv map"
[map]
r_c = { from = 0.1, to = 0.7, num = 9 }
mu_s = { from = 0.2, to = 1.4, num = 7 }
materials = ["hookean", "neo-hookean", { model = "gent", J_m = 30 }]
[units]
coin_radius_mm = 12.13
shear_modulus_MPa = 0.4
thickness_mm = 0.2
"""


def _reference_cell(v) -> str:
    if isinstance(v, str):
        return v
    v = float(v)
    return "" if not math.isfinite(v) else repr(v)


def reference_write(res, path):
    """The writer map.csv had before it was vectorised: one csv row, one cell at a time."""
    keys = [{"T_release_T0": "T_release"}.get(c, c) for c in MAP_COLUMNS[1:]]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(MAP_COLUMNS)
        for label in res.labels:
            d = res.data[label]
            n_mu, n_rc = d["r_c"].shape
            for i in range(n_mu):
                for j in range(n_rc):
                    w.writerow(
                        [label] + [_reference_cell(d[k][i, j]) if k in d else "" for k in keys]
                    )


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    p = tmp_path_factory.mktemp("csvmap") / "m_sweep.toml"
    p.write_text(MAP)
    return compute_map(load_sweep(p).map)


def test_the_map_csv_is_byte_identical_to_the_reference(result, tmp_path):
    a, b = tmp_path / "new.csv", tmp_path / "old.csv"
    write_map_csv(result, a)
    reference_write(result, b)
    assert a.read_bytes() == b.read_bytes()
    outcomes = {r["outcome"] for r in csv.DictReader(open(a, newline=""))}
    assert {"holds", "cannot_hold", "not_realizable", "beyond_limit"} <= outcomes


def test_awkward_values_and_labels_are_written_as_before(result, tmp_path):
    """Signed zeros, infinities, tiny and huge numbers, a label the csv module quotes,
    and a map without units (its last two columns empty)."""
    d = {k: np.array(v, copy=True) for k, v in next(iter(result.data.values())).items()}
    for k in ("T_release_N_per_m", "edge_force_N"):
        d.pop(k, None)
    odd = [-0.0, 0.0, np.inf, -np.inf, np.nan, 1e-300, 5e-324, 1.5e16, 1e16, 0.1, -2.5e-5]
    d["mu_rest"].flat[: len(odd)] = odd
    res = MapResult(result.spec, ['weird, "quoted" label'], {'weird, "quoted" label': d})
    a, b = tmp_path / "new.csv", tmp_path / "old.csv"
    write_map_csv(res, a)
    reference_write(res, b)
    assert a.read_bytes() == b.read_bytes()
    assert b'"weird, ""quoted"" label"' in a.read_bytes() and b",-0.0," in a.read_bytes()


def test_a_pool_writes_the_same_bytes(result, tmp_path, monkeypatch):
    """Two workers solve and format the cells; the file is the serial one."""
    import ctrt_sim.sweep.map as mapmod

    monkeypatch.setattr(mapmod, "PARALLEL_MIN_POINTS", 1)
    pooled = compute_map(result.spec, workers=2)
    assert pooled.workers == 2 and set(pooled.csv_rows) == set(pooled.labels)
    a, b = tmp_path / "pool.csv", tmp_path / "serial.csv"
    write_map_csv(pooled, a)
    reference_write(result, b)
    assert a.read_bytes() == b.read_bytes()
