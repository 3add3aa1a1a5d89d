"""Scene files: the shipped set loads; every kind of bad input gets one clear line."""

import pytest
from conftest import SCENARIOS, base_scene

from ctrt_sim import SceneError, load_scene, scene_from_dict

SHIPPED = sorted(SCENARIOS.glob("*.toml"))


def test_shipped_scenes_exist_and_cover_the_set():
    names = {p.stem for p in SHIPPED}
    for must in (
        "classic_quarter",
        "hookean_quarter",
        "gent_sheet",
        "below_release",
        "no_kinetic_drop",
        "pulse_arrest",
        "physical_units",
    ):
        assert must in names


@pytest.mark.parametrize(
    "path",
    [p for p in SHIPPED if "sweep" not in p.stem and not p.stem.startswith("design_")],
    ids=lambda p: p.stem,
)
def test_shipped_scene_loads_and_says_what_it_shows(path):
    sc = load_scene(path)
    assert sc.name and sc.push.duration > 0
    first = path.read_text().lstrip()
    assert first.startswith("#"), "each scene starts with a comment saying what it shows"


def test_defaults():
    sc = scene_from_dict(base_scene(material=None))
    assert sc.material.name == "neo-hookean" and sc.r_m == 1.2
    sc = scene_from_dict(base_scene(friction={"static": 0.7}))
    assert sc.mu_k == sc.mu_s == 0.7
    assert sc.drag is None and sc.units is None and sc.output is None


def err(d):
    with pytest.raises(SceneError) as e:
        scene_from_dict(d, source="s.toml")
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith("s.toml: ")
    return msg


@pytest.mark.parametrize(
    "over, expect",
    [
        (dict(sheet={"r_c": 1.3}), "sheet.r_c = 1.3: must be in (0, 1)"),
        (dict(sheet={"r_c": 0.0}), "sheet.r_c = 0.0: must be in (0, 1)"),
        (dict(sheet={"r_c": "0.4"}), "sheet.r_c = '0.4': must be a number"),
        (dict(sheet={"r_c": True}), "sheet.r_c = True: must be a number"),
        (dict(sheet={"r_c": float("nan")}), "sheet.r_c = nan: must be finite"),
        (dict(sheet={"r_c": 0.4, "r_m": float("inf")}), "sheet.r_m = inf: must be finite"),
        (dict(sheet={"r_m": 1.2}), "sheet.r_c: missing"),
        (dict(sheet={"r_c": 0.4, "r_m": 0.6}), "sheet.r_m = 0.6: must exceed the hole radius"),
        (dict(sheet={"r_c": 0.4, "r_m": 0.3}), "sheet.r_m = 0.3: must be > sheet.r_c"),
        (dict(sheet={"r_c": 0.4, "rc": 1}), "sheet.rc: unknown key (did you mean 'r_c'?)"),
        (dict(friction={"static": 0.5, "kinetic": 0.6}), "friction.kinetic = 0.6: must be <="),
        (dict(friction={"static": -0.1}), "friction.static = -0.1: must be >= 0"),
        (dict(friction={"statik": 0.5}), "did you mean 'static'?"),
        (dict(friction=None), "[friction]: missing table"),
        (dict(sheet=None), "[sheet]: missing table"),
        (dict(push={"dt": 0.0, "steps": [{"hold": 1}]}), "push.dt = 0.0: must be > 0"),
        (dict(push={"dt": -1, "steps": [{"hold": 1}]}), "push.dt = -1: must be > 0"),
        (dict(push={"dt": 0.1, "steps": []}), "push.steps = []: needs at least one step"),
        (dict(push={"dt": 0.1}), "push.steps: missing"),
        (
            dict(push={"dt": 0.1, "steps": [{"ramp_to": -0.1, "duration": 1}]}),
            "push.steps[0].ramp_to = -0.1: must be >= 0",
        ),
        (
            dict(push={"dt": 0.1, "steps": [{"ramp_to": 0.1, "duration": 0}]}),
            "push.steps[0].duration = 0: must be > 0",
        ),
        (
            dict(push={"dt": 0.1, "steps": [{"ramp_to": 0.1}]}),
            "push.steps[0]: missing key 'duration'",
        ),
        (dict(push={"dt": 0.1, "steps": [{"hold": 1, "ramp_to": 0.1}]}), "not both"),
        (dict(push={"dt": 0.1, "steps": [{"hodl": 1}]}), "did you mean 'hold'?"),
        (dict(push={"dt": 0.1, "steps": [3]}), "push.steps[0] = 3: must be a table"),
        (dict(push={"dt": 1e-9, "steps": [{"hold": 1.0}]}), "output steps"),
        (dict(material={"model": "neo-hokean"}), "did you mean 'neo-hookean'?"),
        (dict(material={"model": "gent", "C01_over_C10": 0.1}), "not a parameter of model"),
        (dict(material={"model": "gent", "J_m": -3}), "material.J_m = -3: must be > 0"),
        (dict(material={"model": "gent", "J_m": 5}), "sheet.r_c = 0.4: the stretch on top"),
        (dict(slip={}), "slip.drag: missing"),
        (dict(output={"animation": "a.avi"}), "must end in .gif or .mp4"),
        (dict(output={"animation": "../a.gif"}), "must be a plain file name"),
        (dict(output={"fps": 0}), "output.fps = 0: must be in [1, 120]"),
        (dict(output={"fps": 2.5}), "output.fps = 2.5: must be a whole number"),
        (dict(units={"coin_radius_mm": 12}), "units.shear_modulus_MPa: missing"),
        (dict(solver={"rtol": 1.0}), "solver.rtol = 1.0: must be in"),
        (dict(extra={"a": 1}), "[extra]: unknown table"),
        (dict(sheet=5), "sheet = 5: must be a table"),
    ],
)
def test_bad_scenes_one_clear_line(over, expect):
    assert expect in err(base_scene(**over))


def test_several_problems_are_all_reported():
    msg = err(base_scene(sheet={"r_c": 2}, friction={"static": -1}))
    assert "sheet.r_c" in msg and "friction.static" in msg


@pytest.mark.parametrize(
    "content, expect",
    [
        (b"", "the file is empty"),
        (b"   \n\n", "the file is empty"),
        (b"\x89PNG\r\n\x1a\n\x00\x00", "binary file"),
        (b"\xff\xfe r_c = 0.4", "not UTF-8"),
        (b"[sheet\nr_c = 0.4", "not valid TOML"),
        (b"this is not toml", "not valid TOML"),
        ('[sheet]\nr_c = 0.4\n["scène"]\nname = "ü"\n'.encode(), "unknown table"),
    ],
)
def test_bad_files(tmp_path, content, expect):
    p = tmp_path / "bad.toml"
    p.write_bytes(content)
    with pytest.raises(SceneError, match="bad.toml") as e:
        load_scene(p)
    assert expect in str(e.value) and "\n" not in str(e.value)


def test_missing_file_and_folder(tmp_path):
    with pytest.raises(SceneError, match="no such file"):
        load_scene(tmp_path / "nope.toml")
    with pytest.raises(SceneError, match="is a folder"):
        load_scene(tmp_path)
