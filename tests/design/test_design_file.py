"""Design files: the shipped ones load; every kind of bad input is one line naming the key
(exit 2 on the command line, nothing written); a scene or sweep says which command to use."""

import subprocess
import sys
import tomllib

import pytest
from conftest import ROOT, SCENARIOS

from ctrt_sim import SceneError, load_design
from ctrt_sim.cli import main
from ctrt_sim.design import design_from_dict

SHIPPED = sorted(SCENARIOS.glob("design_*.toml"))


def small(**over):
    """A small design dict; ``over`` replaces tables (None drops one)."""
    d = {
        "design": {"name": "test"},
        "coin": {"diameter_mm": 24.26},
        "sheet": {"model": "neo-hookean", "shear_modulus_MPa": 0.4, "thickness_mm": 0.2},
        "friction": {"static": {"uniform": [0.6, 1.1]}, "kinetic_ratio": 0.8},
        "goal": {"max_pull_N": 4.0},
        "search": {"r_c": [0.4, 0.6], "samples": 500, "seed": 3},
    }
    for k, v in over.items():
        if v is None:
            d.pop(k)
        else:
            d[k] = v
    return d


def test_both_shipped_designs_load_and_say_what_they_are():
    names = {p.stem for p in SHIPPED}
    assert {"design_2euro_balloon", "design_quarter_dental_dam"} <= names
    for p in SHIPPED:
        d = load_design(p)
        assert d.name and len(d.r_c) == 61 and d.samples == 20000
        assert p.read_text().startswith("#")
    q = load_design(SCENARIOS / "design_quarter_dental_dam.toml")
    assert q.material.name == "neo-hookean" and q.coin_radius_mm == pytest.approx(12.13)


def test_inputs_read_back_to_the_same_design():
    d = load_design(SCENARIOS / "design_2euro_balloon.toml")
    again = design_from_dict(d.inputs(), source="x")
    assert again.inputs() == d.inputs() and again.material == d.material
    assert d.inputs()["sheet"]["C01_over_C10"] == 0.1
    assert d.inputs()["sheet"]["thickness_mm"] == {"normal": [0.25, 0.02]}


def test_defaults():
    d = design_from_dict(small(search=None, friction={"static": 0.8}))
    assert d.samples == 20000 and d.seed == 0 and len(d.r_c) == 61 and d.r_c[0] == 0.15
    assert d.values["friction.kinetic_ratio"].a == 1.0 and d.confidence == 0.9
    assert d.r_m == 1.2 and d.min_pull_N is None


@pytest.mark.parametrize(
    "over, key, words",
    [
        (
            {"friction": {"static": {"triangle": [0.5, 1.0]}}},
            "friction.static",
            "unknown distribution",
        ),
        ({"friction": {"static": {"uniform": [1.0, 0.5]}}}, "friction.static", "lo < hi"),
        ({"friction": {"static": {"uniform": [0.5, 0.5]}}}, "friction.static", "lo < hi"),
        (
            {"sheet": {"shear_modulus_MPa": {"normal": [0.4, 0.0]}, "thickness_mm": 0.2}},
            "sheet.shear_modulus_MPa",
            "sd > 0",
        ),
        (
            {"sheet": {"shear_modulus_MPa": {"normal": [0.4, -1]}, "thickness_mm": 0.2}},
            "sheet.shear_modulus_MPa",
            "sd > 0",
        ),
        ({"coin": None}, "[coin]", "missing table"),
        ({"coin": {}}, "coin.diameter_mm", "missing"),
        ({"coin": {"diameter_mm": 24.0, "thicknes_mm": 1.7}}, "coin.thicknes_mm", "unknown key"),
        ({"gaol": {"max_pull_N": 3}}, "[gaol]", "unknown table"),
        ({"friction": {"static": 0.8, "kinetic_ratio": 1.2}}, "friction.kinetic_ratio", "(0, 1]"),
        ({"friction": {"static": {"uniform": [-0.1, 0.5]}}}, "friction.static", ">= 0"),
        ({"friction": {"static": {"normal": [0.8]}}}, "friction.static", "two finite numbers"),
        ({"friction": {"static": "high"}}, "friction.static", "a value is a number"),
        (
            {
                "sheet": {
                    "model": "neo-hookean",
                    "J_m": 30,
                    "shear_modulus_MPa": 0.4,
                    "thickness_mm": 0.2,
                }
            },
            "sheet.J_m",
            "not a parameter",
        ),
        (
            {
                "sheet": {
                    "model": "gent",
                    "J_m": {"uniform": [20, 40]},
                    "shear_modulus_MPa": 0.4,
                    "thickness_mm": 0.2,
                }
            },
            "sheet.J_m",
            "only coin.diameter_mm",
        ),
        (
            {"sheet": {"model": "rubbery", "shear_modulus_MPa": 0.4, "thickness_mm": 0.2}},
            "sheet.model",
            "must be one of",
        ),
        ({"goal": {"max_pull_N": 2.0, "min_pull_N": 3.0}}, "goal.min_pull_N", "< goal.max_pull_N"),
        ({"goal": {"max_pull_N": 2.0, "confidence": 1.0}}, "goal.confidence", "(0, 1)"),
        ({"search": {"r_c": [0.4, 1.2]}}, "search.r_c", "(0, 1)"),
        ({"search": {"samples": 10}}, "search.samples", "[100,"),
    ],
)
def test_bad_input_is_one_line_naming_the_key(over, key, words):
    with pytest.raises(SceneError) as e:
        design_from_dict(small(**over), source="f.toml")
    msg = str(e.value)
    assert "\n" not in msg and key in msg and words in msg and e.value.key == key


def _write(tmp_path, d):
    import json

    lines = []
    for t, body in d.items():
        lines.append(f"[{t}]")
        for k, v in body.items():
            if isinstance(v, dict):
                ((kind, pair),) = v.items()
                lines.append(f"{k} = {{ {kind} = {json.dumps(pair)} }}")
            else:
                lines.append(f"{k} = {json.dumps(v)}")
    p = tmp_path / "d.toml"
    p.write_text("\n".join(lines) + "\n")
    assert tomllib.loads(p.read_text()) == d
    return p


def _cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "ctrt_sim", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"},
        timeout=120,
    )


def test_cli_bad_design_exits_2_with_one_line_and_writes_nothing(tmp_path):
    p = _write(tmp_path, small(friction={"static": {"normal": [0.8, 0.0]}}))
    out = tmp_path / "o"
    r = _cli("design", str(p), "--out", str(out))
    assert r.returncode == 2 and not out.exists()
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "friction.static" in lines[0] and "sd > 0" in lines[0]


def test_each_command_says_which_one_a_file_is_for(capsys):
    code = main(["design", str(SCENARIOS / "classic_quarter.toml")])
    err = capsys.readouterr().err
    assert code == 2 and "is a scene file" in err and "ctrt-sim run" in err
    code = main(["run", str(SCENARIOS / "design_2euro_balloon.toml")])
    err = capsys.readouterr().err
    assert code == 2 and "is a design file" in err and "ctrt-sim design" in err
    code = main(["sweep", str(SCENARIOS / "design_2euro_balloon.toml")])
    err = capsys.readouterr().err
    assert code == 2 and "is a design file" in err and "ctrt-sim design" in err


def test_cli_writes_the_three_files_and_prints_the_sentence(tmp_path):
    p = _write(tmp_path, small(goal={"max_pull_N": 4.0, "min_pull_N": 0.5}))
    out = tmp_path / "o"
    r = _cli("design", str(p), "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert sorted(x.name for x in out.iterdir()) == ["design.csv", "design.json", "design.png"]
    assert "Draw a circle " in r.stdout and " mm across on the relaxed sheet" in r.stdout
    assert "holds with" in r.stdout
    assert "releases under 4 N with" in r.stdout
    import json

    j = json.loads((out / "design.json").read_text())
    assert j["sentence"][:1].upper() + j["sentence"][1:] in r.stdout
    assert set(j) >= {"stretches", "recommended", "inputs", "reason", "notes", "method"}
    assert (out / "design.csv").read_text().count("\n") == 3  # header + 2 stretches


def _shipped_here():
    from ctrt_sim._resources import shipped_files

    return any(p.resolve().parent == SCENARIOS.resolve() for p in shipped_files())


@pytest.mark.skipif(not _shipped_here(), reason="ctrt_sim.scenarios is another checkout's")
def test_load_design_by_shipped_name():
    d = load_design("design_quarter_dental_dam")
    assert d.name == "a US quarter under a latex dental dam"
    assert load_design("design_2euro_balloon.toml").material.name == "mooney-rivlin"


def test_an_interrupt_while_computing_writes_nothing(tmp_path, capsys, monkeypatch):
    import importlib

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    # (the package's top level exports the function design, which hides the module)
    monkeypatch.setattr(importlib.import_module("ctrt_sim.design"), "design", interrupted)
    out = tmp_path / "o"
    assert main(["design", str(_write(tmp_path, small())), "--out", str(out)]) == 130
    assert "interrupted during the design: nothing written" in capsys.readouterr().err
    assert not out.exists()


def test_an_interrupt_while_writing_keeps_whole_files_and_none_of_an_earlier_design(
    tmp_path, capsys, monkeypatch
):
    import ctrt_sim.output.writers as W

    out = tmp_path / "o"
    out.mkdir()
    (out / "design.png").write_bytes(b"an earlier design's picture")
    (out / "mine.txt").write_text("kept")

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(W, "save_figure", interrupted)  # design.png is written last
    assert main(["design", str(_write(tmp_path, small())), "--out", str(out)]) == 130
    err = capsys.readouterr().err
    assert "kept design.json, design.csv; design.png not written" in err
    assert sorted(p.name for p in out.iterdir()) == ["design.csv", "design.json", "mine.txt"]
