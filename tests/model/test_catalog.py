"""The material registry: a material declared once works everywhere a shipped one does.

A user's material (a Yeoh sheet, written here as a user would, through the public
extension contract) is registered in-process, then used by name in scenes, spec
strings, sweeps and maps; ``summary.json`` inputs reproduce its run. The same
class installed as a package (an entry point) works from the command line with
no import by the user.
"""

import json
import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from conftest import ROOT, base_scene

import ctrt_sim as cs
from ctrt_sim.model import catalog
from ctrt_sim.sim.scene import scene_from_dict

YEOH_SOURCE = '''
import ctrt_sim as cs


class Yeoh(cs.InvariantMaterial):
    """Yeoh: W = (1/2)(I1 - 3) + C2 (I1 - 3)^2 (G = 1)."""

    name = "yeoh"
    description = "Yeoh, two terms: W = (G/2)(I1 - 3) + C2 (I1 - 3)^2"
    parameters = (
        cs.Parameter("C2", default=0.05, low=0.0, high=1.0, meaning="second-order stiffening"),
    )

    def psi(self, I1, I2):
        return 0.5 * (I1 - 3.0) + self.C2 * (I1 - 3.0) ** 2

    def psi_derivs(self, I1, I2):
        return 0.5 + 2.0 * self.C2 * (I1 - 3.0), 0.0, 2.0 * self.C2, 0.0, 0.0
'''
_ns: dict = {}
exec(compile(YEOH_SOURCE, "yeoh", "exec"), _ns)
Yeoh = _ns["Yeoh"]


@pytest.fixture
def yeoh():
    cs.register_material(Yeoh)
    yield Yeoh
    catalog.MATERIALS.pop("yeoh", None)


def yeoh_scene(**material):
    return base_scene(material={"model": "yeoh", **material})


def test_a_registered_material_works_by_name_and_spec_string(yeoh):
    m = cs.get_material("yeoh(C2=0.1)")
    assert isinstance(m, Yeoh) and m.C2 == 0.1
    assert repr(m) == "yeoh(C2=0.1)" and cs.get_material(repr(m)) == m
    assert cs.get_material("yeoh").C2 == 0.05  # the declared default
    e = cs.equilibrium(0.4, 0.05, material="yeoh(C2=0.1)")
    assert e.valid and 0 < e.mu_c < 5


def test_C2_zero_is_neo_hookean(yeoh):
    a = cs.equilibrium(0.4, 0.1, material="yeoh(C2=0)")
    b = cs.equilibrium(0.4, 0.1, material="neo-hookean")
    assert a.r_h == pytest.approx(b.r_h, rel=1e-9) and a.mu_c == pytest.approx(b.mu_c, rel=1e-8)


def test_a_registered_material_in_a_scene_and_its_summary_reproduces_the_run(yeoh):
    sc = scene_from_dict(yeoh_scene(C2=0.1))
    assert sc.material == Yeoh(C2=0.1)
    assert sc.inputs()["material"] == {"model": "yeoh", "C2": 0.1}
    res = cs.simulate(sc)
    again = cs.simulate(scene_from_dict(json.loads(json.dumps(res.summary()["inputs"]))))
    assert [e.as_dict() for e in again.events] == [e.as_dict() for e in res.events]
    assert again.rows == res.rows


def test_scene_problems_name_the_key_of_a_registered_material(yeoh):
    with pytest.raises(cs.SceneError) as e:
        scene_from_dict(yeoh_scene(C22=0.1, C2=2.0))
    msg = str(e.value)
    assert "material.C22: not a parameter of model 'yeoh'" in msg and "(did you mean 'C2'?)" in msg
    assert "material.C2 = 2.0: must be in [0, 1]" in msg
    with pytest.raises(cs.SceneError, match=r"material.model = 'yeo'.*did you mean 'yeoh'"):
        scene_from_dict(base_scene(material={"model": "yeo"}))


def test_a_shipped_model_rejects_another_models_parameter():
    with pytest.raises(cs.SceneError, match="material.C2: not a parameter of model 'gent'"):
        scene_from_dict(base_scene(material={"model": "gent", "C2": 0.1}))


def test_the_catalogue_lists_a_registered_material(yeoh):
    text = "\n".join(catalog.describe())
    assert "yeoh: Yeoh, two terms" in text and "C2 = 0.05 by default (in [0, 1])" in text
    assert catalog.label(Yeoh(C2=0.1)) == "yeoh (C2 = 0.1)"
    assert catalog.style(Yeoh())["color"] == catalog.style(Yeoh(C2=0.2))["color"]


def test_a_registered_material_in_a_map_and_a_sweep(yeoh, tmp_path):
    from ctrt_sim.sweep.map import release_map
    from ctrt_sim.sweep.map_spec import parse_map

    spec_errs: list = []
    spec = parse_map({"r_c": [0.4], "mu_s": [0.8], "materials": ["yeoh(C2=0.1)"]}, spec_errs, None)
    assert not spec_errs and spec.materials == (("yeoh", {"C2": 0.1}),)
    d = release_map([0.4], [0.8], material="yeoh(C2=0.1)")
    want = cs.release_tension(0.4, 0.8, material="yeoh(C2=0.1)")
    assert float(np.asarray(d["T_release"]).ravel()[0]) == pytest.approx(want, rel=1e-6)


def test_register_refuses_what_is_not_a_material():
    class Bad(cs.Material):
        name = "bad"

        def derivs(self, a, b):  # twice the shear modulus: not in units of G
            return 2 * (a - a**-3 * b**-2), 2 * (b - a**-2 * b**-3), 8.0, 4.0

    with pytest.raises(cs.InputError, match=r"\(0, 0, 4, 2\)"):
        cs.register_material(Bad)
    with pytest.raises(cs.InputError, match="not a subclass"):
        cs.register_material(dict)

    class Unnamed(cs.Material):
        pass

    with pytest.raises(cs.InputError, match="lower-case name"):
        cs.register_material(Unnamed)

    class Gent2(cs.Material):
        name = "gent"

    with pytest.raises(cs.InputError, match="taken by ctrt_sim.model.materials.Gent"):
        cs.register_material(Gent2)
    assert "bad" not in cs.MATERIALS and cs.MATERIALS["gent"] is not Gent2


def test_every_shipped_material_is_normalised_and_declares_itself():
    for cls in catalog.MATERIALS.values():
        m = cls()
        assert cls.name and cls.description and cls.limits and cls.title
        np.testing.assert_allclose(m.derivs(1.0, 1.0), (0, 0, 4, 2), atol=1e-12)
        assert cs.get_material(repr(m)) == m
        for p in cls.parameters:
            assert math.isfinite(p.default) and p.meaning


def test_parameter_ranges():
    p = cs.Parameter("x", default=1.0, low=0.0, low_open=True, high=2.0)
    assert p.check(2, "m") == 2.0 and p.allowed() == "in (0, 2]"
    for bad in (0.0, 2.5, math.nan, "1", True):
        with pytest.raises(cs.InputError, match="m: x = "):
            p.check(bad, "m")


# -- a material from an installed package: the entry-point group ctrt_sim.materials -------


@pytest.fixture(scope="module")
def installed_yeoh(tmp_path_factory):
    """A folder that holds an 'installed' package declaring Yeoh under the entry-point
    group (a dist-info folder beside the module), and an environment that sees it."""
    import os

    site = tmp_path_factory.mktemp("site")
    (site / "yeoh_pkg.py").write_text(YEOH_SOURCE)
    info = site / "yeoh_pkg-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: yeoh-pkg\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[ctrt_sim.materials]\nyeoh = yeoh_pkg:Yeoh\n")
    env = dict(os.environ, PYTHONPATH=str(site))
    work = tmp_path_factory.mktemp("work")

    def run(*args):
        return subprocess.run(
            [sys.executable, "-m", "ctrt_sim", *args],
            cwd=work,
            env=env,
            capture_output=True,
            text=True,
            timeout=300,
        )

    return run, work


@pytest.mark.slow
def test_an_installed_material_works_from_the_command_line(installed_yeoh):
    run, work = installed_yeoh
    p = run("materials")
    assert (
        p.returncode == 0 and "yeoh: Yeoh, two terms" in p.stdout and "[from yeoh_pkg]" in p.stdout
    )
    p = run("solve", "0.4", "0.05", "--material", "yeoh(C2=0.1)", "--mu", "0.8")
    assert p.returncode == 0, p.stderr
    assert "yeoh(C2=0.1)" in p.stdout
    scene = textwrap.dedent(
        """
        [sheet]
        r_c = 0.4
        [material]
        model = "yeoh"
        C2 = 0.1
        [friction]
        static = 0.6
        kinetic = 0.45
        [push]
        dt = 0.05
        steps = [{ ramp_to = 0.2, duration = 2.0 }]
        """
    )
    (work / "y.toml").write_text(scene)
    assert run("validate", "y.toml").returncode == 0
    p = run("run", "y.toml", "--out", "out")
    assert p.returncode == 0, p.stderr
    summary = json.loads((work / "out" / "summary.json").read_text())
    assert summary["material"] == "yeoh(C2=0.1)" and summary["inputs"]["material"]["C2"] == 0.1
    sweep = textwrap.dedent(
        """
        [sweep]
        base = "y.toml"
        [grid]
        "material.C2" = [0.0, 0.2]
        [map]
        r_c = [0.3, 0.5]
        mu_s = [0.7, 0.9]
        materials = ["yeoh", "neo-hookean"]
        """
    )
    (work / "s.toml").write_text(sweep)
    p = run("sweep", "s.toml", "--out", "sw", "--workers", "1")
    assert p.returncode == 0, p.stderr
    rows = (work / "sw" / "sweep.csv").read_text().splitlines()
    assert len(rows) == 3 and all(",ok," in r for r in rows[1:])
    assert "yeoh(C2=0.05)" in (work / "sw" / "map.csv").read_text()
    design = textwrap.dedent(
        """
        [design]
        name = "a quarter under a Yeoh sheet"
        [coin]
        diameter_mm = 24.26
        [sheet]
        model = "yeoh"
        C2 = 0.1
        shear_modulus_MPa = 0.4
        thickness_mm = { uniform = [0.18, 0.22] }
        [friction]
        static = { uniform = [0.6, 1.1] }
        kinetic_ratio = 0.8
        [goal]
        max_pull_N = 6.0
        [search]
        r_c = { from = 0.3, to = 0.6, num = 4 }
        samples = 500
        seed = 2
        """
    )
    (work / "d.toml").write_text(design)
    p = run("design", "d.toml", "--out", "dz")
    assert p.returncode == 0, p.stderr
    d = json.loads((work / "dz" / "design.json").read_text())
    assert len(d["stretches"]) == 4 and "yeoh" in json.dumps(d["inputs"])


def test_shipped_names_do_not_read_entry_points():
    path = str(ROOT / "scenarios" / "gent_sheet.toml")
    code = (
        "import ctrt_sim as cs\nfrom ctrt_sim.model import catalog\n"
        f"cs.simulate(cs.load_scene({path!r}))\ncs.get_material('gent(J_m=20)')\n"
        "assert not catalog._entry_points_read\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_register_refuses_derivatives_that_do_not_match_the_energy(monkeypatch):
    """Normalised at l1 = l2 = 1 but wrong elsewhere (psi_11 left out): the solvers use
    derivs only, so the wrong sheet would be solved silently."""
    monkeypatch.setattr(catalog, "MATERIALS", dict(catalog.MATERIALS))

    class WrongYeoh(cs.InvariantMaterial):
        """Yeoh with psi_11 = 0 instead of 2 C2."""

        name = "wrong-yeoh"
        parameters = (cs.Parameter("C2", default=0.05, low=0.0, high=1.0, meaning="stiffening"),)

        def psi(self, I1, I2):
            return 0.5 * (I1 - 3.0) + self.C2 * (I1 - 3.0) ** 2

        def psi_derivs(self, I1, I2):
            return 0.5 + 2.0 * self.C2 * (I1 - 3.0), 0.0, 0.0, 0.0, 0.0

    with pytest.raises(cs.InputError) as e:
        cs.register_material(WrongYeoh)
    assert str(e.value).startswith("wrong-yeoh: at (l1, l2) = (1.3, 0.9) derivs gives W_11")
    assert "wrong-yeoh" not in cs.MATERIALS

    class WrongW1(cs.Material):
        """neo-Hookean derivatives with W_1 off by a term that vanishes at l1 = l2 = 1."""

        name = "wrong-w1"

        def W(self, a, b):
            return 0.5 * (a * a + b * b + (a * b) ** -2 - 3.0)

        def derivs(self, a, b):
            c = (a * b) ** -2
            w1 = a - c / a + (a - 1) ** 2 * (b - 1)
            return w1, b - c / b, 1 + 3 * c / a**2, 2 * c / (a * b)

    with pytest.raises(
        cs.InputError, match=r"at \(l1, l2\) = \(1.3, 0.9\) derivs gives .*check derivs"
    ):
        cs.register_material(WrongW1)


def test_an_unknown_name_says_how_ones_own_material_reaches_the_command_line():
    for name, close in (("yeoh", None), ("ogdn", "ogden")):
        with pytest.raises(cs.InputError) as e:
            cs.get_material(name)
        assert "cs.register_material" in str(e.value)
        assert "'ctrt_sim.materials'" in str(e.value)
        if close:
            assert f"did you mean {close!r}?" in str(e.value)
