"""The public contract: the names, signatures and outputs users and checks rely on."""

import inspect
import json

import ctrt_sim as cs


def test_public_names_and_signatures():
    sig = inspect.signature(cs.equilibrium)
    assert list(sig.parameters)[:2] == ["r_c", "T_ext"]
    for name, default in (
        ("T_ext", 0.0),
        ("material", "neo-hookean"),
        ("r_m", 1.2),
        ("rtol", 1e-8),
    ):
        assert sig.parameters[name].default == default
    for f in (cs.equilibrium_at_hole, cs.release_tension):
        p = inspect.signature(f).parameters
        assert p["material"].default == "neo-hookean" and p["r_m"].default == 1.2
    assert set(cs.MATERIALS) >= {"hookean", "neo-hookean", "mooney-rivlin", "gent", "ogden"}
    for name in ("load_scene", "simulate"):
        assert callable(getattr(cs, name))


def test_equilibrium_object_fields_and_profile():
    e = cs.equilibrium(0.4, 0.05)
    for k in ("r_c", "r_h", "R_h", "T_ext", "T_top", "T_bottom", "mu_c", "valid", "reason"):
        assert hasattr(e, k)
    p = e.profile(20)
    for k in ("r", "R", "T_r", "T_phi", "thickness"):
        assert len(getattr(p, k)) == 60  # 20 points in each of the three regions


def test_simulation_result_contract(scenarios):
    res = cs.simulate(cs.load_scene(scenarios / "no_kinetic_drop.toml"))
    assert res.ejected is True
    assert {e.kind for e in res.events} <= {"slip_start", "restick", "ejection", "back_slip"}
    for e in res.events:
        assert {"kind", "t", "T_ext", "r_c"} <= set(e.as_dict())
    s = json.loads(json.dumps(res.summary()))
    assert {"ejected", "release", "ejection", "events"} <= set(s)
    assert res.columns[:3] == ["t_s", "step", "T_ext_T0"]


def test_version_is_one_and_the_same():
    import tomllib
    from pathlib import Path

    meta = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())
    assert cs.__version__ == meta["project"]["version"]
