"""A material registered in this process reaches the workers: a sweep's grid points and a
map's columns on the local pool, and their tasks on a Dask cluster, solve it as this
process does, also when its class has no module to import (typed in a notebook or an
interactive session: it is sent by value). A class defined again under the same name
(a notebook cell run twice) replaces the old one."""

import numpy as np
import pytest

import ctrt_sim as cs
import ctrt_sim.sweep.map as mapmod
from ctrt_sim.model import catalog
from ctrt_sim.sweep import load_sweep, run_sweep
from ctrt_sim.sweep.map import MapSpec, compute_map

YEOH = '''
import ctrt_sim as cs


class Yeoh(cs.InvariantMaterial):
    """Yeoh: W = (1/2)(I1 - 3) + C2 (I1 - 3)^2, in units of G."""

    name = "yeoh-session"
    description = "two-term Yeoh"
    parameters = (cs.Parameter("C2", default=0.05, low=0.0, high=1.0, meaning="stiffening"),)

    def psi(self, I1, I2):
        return 0.5 * (I1 - 3.0) + self.C2 * (I1 - 3.0) ** STIFF

    def psi_derivs(self, I1, I2):
        return 0.5 + 2.0 * self.C2 * (I1 - 3.0), 0.0, 2.0 * self.C2, 0.0, 0.0
'''


def typed_in_a_session(stiff=2):
    """The class as a notebook cell makes it: its module is not importable anywhere else
    (and a module-level name, STIFF, that the class reads)."""
    ns = {"__name__": "a_notebook_cell", "STIFF": stiff}
    exec(compile(YEOH, "<cell>", "exec"), ns)
    return ns["Yeoh"]


@pytest.fixture
def yeoh(monkeypatch):
    monkeypatch.setattr(catalog, "MATERIALS", dict(catalog.MATERIALS))  # undone after
    cls = typed_in_a_session()
    cs.register_material(cls)
    return cls


def test_only_the_session_s_own_materials_are_handed_over(yeoh):
    assert catalog.session_materials() == (yeoh,)


BASE = """\
[scene]
name = "a session material"
[sheet]
r_c = 0.4
[material]
model = "yeoh-session"
C2 = 0.1
[friction]
static = 0.8
[push]
dt = 0.01
steps = [{ ramp_to = 0.3, duration = 3.0 }]
"""
SWEEP = """\
[sweep]
name = "session material"
base = "base.toml"
[grid]
"friction.static" = [0.7, 0.8, 1.0]
"""


def sweep_file(tmp_path):
    (tmp_path / "base.toml").write_text(BASE)
    p = tmp_path / "s_sweep.toml"
    p.write_text(SWEEP)
    return p


@pytest.mark.slow
def test_a_sweep_s_pool_solves_a_material_typed_in_the_session(yeoh, tmp_path):
    res = run_sweep(load_sweep(sweep_file(tmp_path)), tmp_path / "out", workers=2, plots=False)
    rows = list(res.rows.values())
    assert [r["status"] for r in rows] == ["ok"] * 3, [r["error"] for r in rows]
    for r in rows:
        mu = float(r["friction.static"])
        want = cs.release_tension(0.4, mu, material="yeoh-session(C2=0.1)")
        assert float(r["release_tension_T0"]) == pytest.approx(want, rel=1e-6)


@pytest.mark.slow
def test_a_map_s_pool_solves_a_material_typed_in_the_session(yeoh, monkeypatch):
    spec = MapSpec(
        tuple(np.linspace(0.2, 0.6, 8)),
        tuple(np.linspace(0.4, 1.2, 5)),
        materials=(("yeoh-session", {"C2": 0.1}), ("neo-hookean", {})),
    )
    monkeypatch.setattr(mapmod, "PARALLEL_MIN_POINTS", 0)  # this small map on the pool
    pooled = compute_map(spec, workers=2)
    assert pooled.workers == 2
    here = compute_map(spec, workers=1)
    for label in here.labels:
        a, b = pooled.data[label], here.data[label]
        assert np.array_equal(a["outcome"], b["outcome"])
        assert np.array_equal(a["T_release"], b["T_release"], equal_nan=True)
    assert np.isfinite(pooled.data[here.labels[0]]["T_release"]).any()


def test_a_class_defined_again_replaces_the_old_one(yeoh):
    again = typed_in_a_session(stiff=2)
    assert again is not yeoh
    cs.register_material(again)  # the cell run a second time
    assert catalog.MATERIALS["yeoh-session"] is again
    other = type("Other", (yeoh,), {"__module__": "somewhere_else"})
    with pytest.raises(cs.InputError, match="taken by a_notebook_cell.Yeoh"):
        cs.register_material(other)


def test_a_worker_that_cannot_load_them_says_so(yeoh, monkeypatch):
    """A class that cannot be pickled (it holds a lock) does not stop the others; a worker
    (this process with only the shipped materials) names it and why."""
    import threading

    from ctrt_sim._pool import adopt_materials, materials_payload

    locked = type(
        "Locked",
        (yeoh,),
        {"__module__": "a_notebook_cell", "name": "locked", "guard": threading.Lock()},
    )
    cs.register_material(locked)
    payload = materials_payload()
    monkeypatch.setattr(catalog, "MATERIALS", {c.name: c for c in catalog.SHIPPED})
    monkeypatch.setattr(catalog, "HANDOVER_ERROR", "")
    adopt_materials(payload)
    assert catalog.MATERIALS["yeoh-session"].__name__ == "Yeoh"  # the other one came
    with pytest.raises(cs.InputError, match="locked cannot be sent: TypeError: cannot pickle"):
        cs.get_material("locked")


@pytest.mark.slow
def test_dask_workers_solve_a_material_typed_in_the_session(yeoh, tmp_path):
    distributed = pytest.importorskip("distributed")
    p = sweep_file(tmp_path)
    with (
        distributed.LocalCluster(
            n_workers=1,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        res = run_sweep(
            load_sweep(p), tmp_path / "out", executor="dask", client=client, plots=False
        )
    rows = list(res.rows.values())
    assert [r["status"] for r in rows] == ["ok"] * 3, [r["error"] for r in rows]
