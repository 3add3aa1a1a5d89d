"""A sweep point's digest holds a user's material by its code: editing the file that
defines the material (or, for one with no file, a method) changes the digest, so a
resumed sweep recomputes those points; a shipped material's digest is its version's."""

import importlib.util
import sys
import textwrap

import pytest
from conftest import base_scene

import ctrt_sim as cs
from ctrt_sim.model import catalog
from ctrt_sim.model.catalog import shipped
from ctrt_sim.sweep.reuse import material_code, point_digest

SOURCE = textwrap.dedent(
    '''
    import ctrt_sim as cs

    C2 = 0.05  # the stiffening, a module constant that a user may edit


    class Stiff(cs.InvariantMaterial):
        """W = (1/2)(I1 - 3) + C2 (I1 - 3)^2 (G = 1)."""

        name = "stiff-test"
        description = "Yeoh with C2 from its module"

        def psi(self, I1, I2):
            return 0.5 * (I1 - 3.0) + C2 * (I1 - 3.0) ** 2

        def psi_derivs(self, I1, I2):
            return 0.5 + 2.0 * C2 * (I1 - 3.0), 0.0, 2.0 * C2, 0.0, 0.0
    '''
)


def _load(path):
    """Import the user's module from ``path``, as ``import user_stiff`` would."""
    spec = importlib.util.spec_from_file_location("user_stiff", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["user_stiff"] = mod
    spec.loader.exec_module(mod)
    return mod.Stiff


@pytest.fixture
def stiff_file(tmp_path):
    path = tmp_path / "user_stiff.py"
    path.write_text(SOURCE)
    cs.register_material(_load(path))
    yield path
    catalog.MATERIALS.pop("stiff-test", None)
    sys.modules.pop("user_stiff", None)


def test_a_shipped_material_has_no_code_of_its_own_in_the_digest():
    assert all(material_code(type(m)) is None for m in shipped())


def test_editing_the_file_of_a_users_material_changes_the_digest(stiff_file):
    scene = base_scene(material={"model": "stiff-test"})
    before = point_digest(scene)
    assert point_digest(scene) == before  # the same code, the same digest
    stiff_file.write_text(SOURCE.replace("C2 = 0.05", "C2 = 0.07"))  # its inputs are equal
    assert point_digest(scene) != before
    stiff_file.write_text(SOURCE)
    assert point_digest(scene) == before


def _exec(source):
    ns: dict = {}
    exec(compile(source, "<session>", "exec"), ns)  # no file: as in an interactive session
    return ns["Stiff"]


def test_a_material_with_no_file_is_digested_by_its_compiled_code():
    a, b = _exec(SOURCE), _exec(SOURCE)
    assert material_code(a) == material_code(b)  # the same code in two definitions
    c = _exec(SOURCE.replace("return 0.5 + 2.0 * C2", "return 0.5 + 3.0 * C2"))
    assert material_code(c) != material_code(a)
