"""Command line: run/validate/solve, exit codes, nothing half-written, repeatability,
and a fuzzer that throws malformed and extreme scenes at it."""

import json
import math
import subprocess
import sys

import pytest
from conftest import ROOT, SCENARIOS, base_scene
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ctrt_sim.cli import main


def toml(d) -> str:
    """A tiny TOML writer for the fuzzer (tables of scalars, lists and inline tables)."""

    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, float):
            if math.isnan(v):
                return "nan"
            if math.isinf(v):
                return "inf" if v > 0 else "-inf"
            return repr(v)
        if isinstance(v, int):
            return str(v)
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{" + ", ".join(f"{json.dumps(k)} = {val(x)}" for k, x in v.items()) + "}"
        raise TypeError(v)

    out = []
    for t, body in d.items():
        if isinstance(body, dict):
            out.append(f"[{json.dumps(t)}]")
            out += [f"{json.dumps(k)} = {val(v)}" for k, v in body.items()]
        else:
            out.insert(0, f"{json.dumps(t)} = {val(body)}")
    return "\n".join(out) + "\n"


def run_cli(args, capsys):
    code = main(args)
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def test_run_writes_summary_and_timeseries(tmp_path, capsys):
    out = tmp_path / "o"
    code, so, _ = run_cli(
        ["run", str(SCENARIOS / "no_kinetic_drop.toml"), "--out", str(out)], capsys
    )
    assert code == 0 and "ejected" in so
    s = json.loads((out / "summary.json").read_text())
    assert s["ejected"] is True and s["release"]["T_ext"] > 0 and s["ejection"]["r_c"] > 0.3
    assert [e["kind"] for e in s["events"]] == ["slip_start", "ejection"]
    head = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert head[:8] == ["t_s", "step", "T_ext_T0", "r_c", "r_h", "R_h", "mu_c", "phase"]
    assert not list(out.glob(".*"))  # no temporary files left behind


def test_same_scene_gives_byte_identical_summary(tmp_path, capsys):
    for d in ("a", "b"):
        assert (
            run_cli(
                ["run", str(SCENARIOS / "hookean_quarter.toml"), "--out", str(tmp_path / d)], capsys
            )[0]
            == 0
        )
    a = (tmp_path / "a" / "summary.json").read_bytes()
    assert a == (tmp_path / "b" / "summary.json").read_bytes()
    assert (tmp_path / "a" / "timeseries.csv").read_bytes() == (
        tmp_path / "b" / "timeseries.csv"
    ).read_bytes()


def test_bad_scene_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(toml(base_scene(sheet={"r_c": 1.3})))
    out = tmp_path / "out"
    code, so, se = run_cli(["run", str(bad), "--out", str(out)], capsys)
    assert code == 2 and so == ""
    assert se.count("\n") == 1 and "sheet.r_c = 1.3: must be in (0, 1)" in se
    assert "Traceback" not in se
    assert not out.exists()


def test_validate(tmp_path, capsys):
    code, so, _ = run_cli(["validate", str(SCENARIOS / "pulse_arrest.toml")], capsys)
    assert code == 0 and "ok" in so and "rate-dependent slip" in so
    code, _, se = run_cli(["validate", str(tmp_path / "missing.toml")], capsys)
    assert code == 2 and "no such file" in se


def test_solve_command(capsys):
    code, so, _ = run_cli(["solve", "0.5", "0", "--material", "hookean"], capsys)
    assert code == 0 and "r_h=0.7727" in so
    code, _, se = run_cli(["solve", "1.5"], capsys)
    assert code == 2 and "r_c = 1.5" in se


def test_console_script_exit_code_as_a_process(tmp_path):
    bad = tmp_path / "b.toml"
    bad.write_bytes(b"\x00\x01binary")
    p = subprocess.run(
        [sys.executable, "-m", "ctrt_sim.cli", "run", str(bad)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2 and "binary" in p.stderr and "Traceback" not in p.stderr


# ------------------------------------------------------------------------- fuzzing

scalars = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**6), 10**6),
    st.text(max_size=8),
    st.booleans(),
)
KEYS = {
    "sheet": ["r_c", "r_m"],
    "friction": ["static", "kinetic"],
    "push": ["dt", "steps", "start"],
    "material": ["model", "J_m", "C01_over_C10"],
    "slip": ["drag"],
    "output": ["fps", "csv"],
}


@st.composite
def mutated_scenes(draw):
    d = base_scene(push={"dt": 0.05, "steps": [{"ramp_to": 0.16, "duration": 1.6}]})
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["del_table", "del_key", "set", "extra", "steps", "model"]))
        t = draw(st.sampled_from(sorted(KEYS)))
        if op == "del_table":
            d.pop(t, None)
        elif op == "del_key" and t in d and d[t]:
            d[t].pop(draw(st.sampled_from(sorted(d[t]))), None)
        elif op == "set":
            d.setdefault(t, {})[draw(st.sampled_from(KEYS[t]))] = draw(scalars)
        elif op == "extra":
            d.setdefault(t, {})[draw(st.text(min_size=1, max_size=6))] = draw(scalars)
        elif op == "steps":
            n = draw(st.sampled_from([0, 1, 3, 5000]))
            step = draw(
                st.sampled_from(
                    [
                        {"hold": 0.1},
                        {"ramp_to": 0.1, "duration": 0.1},
                        {"ramp_to": -1.0, "duration": 1},
                        {"x": 1},
                    ]
                )
            )
            d["push"] = {"dt": draw(st.sampled_from([0.05, 1e-9, 0.5])), "steps": [step] * n}
        elif op == "model":
            d["material"] = {
                "model": draw(
                    st.sampled_from(
                        ["hookean", "gent", "mooney-rivlin", "neo-hookean", "rubber", "ünï"]
                    )
                )
            }
    return d


@pytest.mark.slow
@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(d=mutated_scenes())
def test_fuzz_cli_never_crashes(tmp_path, d, capsys):
    p = tmp_path / "fuzz.toml"
    p.write_text(toml(d), encoding="utf-8")
    out = tmp_path / "fuzz-out"
    code = main(["run", str(p), "--out", str(out)])
    cap = capsys.readouterr()
    assert code in (0, 2), cap.err
    if code == 2:
        assert cap.err.count("\n") == 1 and cap.err.startswith("ctrt-sim: error: ")
    else:
        assert json.loads((out / "summary.json").read_text())["stop_reason"]


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(blob=st.binary(max_size=200) | st.text(max_size=200).map(lambda s: s.encode()))
def test_fuzz_garbage_files(tmp_path, blob, capsys):
    p = tmp_path / "g.toml"
    p.write_bytes(blob)
    code = main(["validate", str(p)])
    cap = capsys.readouterr()
    assert code == 2 and cap.err.count("\n") == 1


def test_unwritable_output_folder_is_one_line_exit_2(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    code, _, se = run_cli(
        ["run", str(SCENARIOS / "below_release.toml"), "--out", str(blocker / "out")], capsys
    )
    assert code == 2 and se.count("\n") == 1 and "is a file, not a folder" in se
    assert "--out" in se and "Traceback" not in se


# ------------------------------------------------------------------ a command line that helps


def test_version(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    import ctrt_sim

    assert capsys.readouterr().out.strip() == f"ctrt-sim {ctrt_sim.__version__}"


def test_materials_lists_parameters_defaults_and_limits(capsys):
    code, so, _ = run_cli(["materials"], capsys)
    assert code == 0
    for name in ("hookean", "neo-hookean", "mooney-rivlin", "gent"):
        assert any(line.startswith(f"{name}:") for line in so.splitlines())
    assert "J_m = 30 by default" in so and "C01_over_C10 = 0.1 by default" in so
    assert "locking" in so and "gent(J_m=20)" in so


def test_scenes_lists_every_shipped_file_with_its_kind(capsys):
    code, so, _ = run_cli(["scenes"], capsys)
    assert code == 0
    lines = so.splitlines()
    for p in SCENARIOS.glob("*.toml"):
        line = next(x for x in lines if x.split()[0] == p.stem)
        kind = (
            "design" if p.stem.startswith("design_") else "sweep" if "sweep" in p.stem else "scene"
        )
        assert line.split()[1] == kind and len(line.split()) > 3


def test_run_a_shipped_scene_by_name_from_anywhere(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, so, _ = run_cli(["run", "no_kinetic_drop"], capsys)
    assert code == 0
    assert (tmp_path / "outputs" / "no_kinetic_drop" / "summary.json").exists()


def test_a_folder_named_like_a_shipped_scene_does_not_hide_it(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "below_release").mkdir()  # e.g. an earlier `--out below_release`
    code, so, _ = run_cli(["run", "below_release", "--out", "below_release"], capsys)
    assert code == 0 and "no slip" in so
    assert (tmp_path / "below_release" / "summary.json").exists()
    (tmp_path / "not_shipped").mkdir()
    code, _, se = run_cli(["run", "not_shipped"], capsys)
    assert code == 2 and "not_shipped: is a folder, not a scene file" in se


def test_run_help_names_the_default_output_folder(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    assert "outputs/STEM" in capsys.readouterr().out


def test_console_report_names_every_event_and_why_it_stopped(tmp_path, capsys):
    code, so, _ = run_cli(["run", "restick_staircase", "--out", str(tmp_path)], capsys)
    assert code == 0
    assert "4 events" in so
    assert so.count("slip starts") == 2 and "re-sticks" in so and "coin ejected" in so
    assert "stopped: the coin was ejected" in so


def test_run_plot_writes_the_timeline(tmp_path, capsys):
    code, so, _ = run_cli(["run", "below_release", "--out", str(tmp_path), "--plot"], capsys)
    assert code == 0 and "no slip" in so
    assert (tmp_path / "timeline.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_run_animation_option_checks_the_name(tmp_path, capsys):
    code, _, se = run_cli(
        ["run", "below_release", "--out", str(tmp_path), "--animation", "a.png"], capsys
    )
    assert code == 2 and "--animation" in se and ".gif or .mp4" in se
    assert not tmp_path.exists() or not any(tmp_path.iterdir())


@pytest.mark.slow
def test_run_animation_option_adds_an_animation(tmp_path, capsys):
    d = base_scene(push={"dt": 0.2, "steps": [{"ramp_to": 0.1, "duration": 0.6}]})
    p = tmp_path / "s.toml"
    p.write_text(toml(d))
    code, _, _ = run_cli(
        ["run", str(p), "--out", str(tmp_path / "o"), "--animation", "a.gif"], capsys
    )
    assert code == 0 and (tmp_path / "o" / "a.gif").stat().st_size > 1000


def test_solve_accepts_printed_material_names_and_gives_release_and_T_max(capsys):
    import ctrt_sim as cs

    code, so, _ = run_cli(
        ["solve", "0.4", "0.1", "--material", "gent(J_m=20)", "--mu", "0.6"], capsys
    )
    assert code == 0 and "gent(J_m=20)" in so
    tmax = cs.T_max(0.4, material=cs.get_material("gent", J_m=20))
    assert f"{tmax:.6g}" in so
    rel = cs.release_tension(0.4, 0.6, material="gent(J_m=20)")
    assert f"{rel:.6g}" in so
    code, so, _ = run_cli(["solve", "0.4", "--mu", "0.01"], capsys)
    assert code == 0 and "cannot hold even at rest" in so
    code, _, se = run_cli(["solve", "0.4", "--material", "gent(Jm=20)"], capsys)
    assert code == 2 and "did you mean 'J_m'" in se and len(se.strip().splitlines()) == 1
    assert se.startswith("ctrt-sim: error: --material 'gent(Jm=20)': ")  # the option named
    code, _, se = run_cli(["solve", "0.4", "--material", "gent(J_m=20"], capsys)
    assert code == 2 and se.startswith("ctrt-sim: error: --material: material = 'gent(J_m=20'")


def test_a_sweep_file_is_named_as_such(capsys):
    code, _, se = run_cli(["validate", str(SCENARIOS / "quarter_sweep.toml")], capsys)
    assert code == 2 and "is a sweep file" in se and "ctrt-sim sweep" in se
    code, _, se = run_cli(["sweep", str(SCENARIOS / "classic_quarter.toml")], capsys)
    assert code == 2 and "is a scene file" in se and "ctrt-sim run" in se


def test_every_problem_of_a_scene_at_once(tmp_path, capsys):
    d = base_scene(sheet={"r_c": 2.0}, output={"animation": "a.png", "fps": 0})
    p = tmp_path / "bad.toml"
    p.write_text(toml(d))
    code, _, se = run_cli(["validate", str(p)], capsys)
    assert code == 2 and len(se.strip().splitlines()) == 1
    assert "sheet.r_c" in se and "output.fps" in se and "output.animation" in se


def test_singular_push_step(capsys):
    code, so, _ = run_cli(["validate", str(SCENARIOS / "restick_staircase.toml")], capsys)
    assert code == 0 and "1 push step " in so


def test_hookean_beyond_validity_validates_then_stops_with_one_line(tmp_path, capsys):
    d = base_scene(
        sheet={"r_c": 0.2},
        material={"model": "hookean"},
        push={"dt": 0.02, "steps": [{"ramp_to": 0.5, "duration": 1.0}]},
    )
    p = tmp_path / "h.toml"
    p.write_text(toml(d))
    assert run_cli(["validate", str(p)], capsys)[0] == 0
    code, so, se = run_cli(["run", str(p), "--out", str(tmp_path / "o")], capsys)
    assert code == 1 and len(se.strip().splitlines()) == 1 and "neo-hookean" in se
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["stop_reason"] == "not realizable" and s["error"]
    assert (tmp_path / "o" / "timeseries.csv").exists()


def test_progress_bar_on_a_terminal(capsys):
    from ctrt_sim import _progress, scene_from_dict, simulate

    _progress.enable(True)
    try:
        simulate(scene_from_dict(base_scene()))
    finally:
        _progress.enable(False)
    err = capsys.readouterr().err
    assert "steps" in err and "elapsed" in err
    simulate(scene_from_dict(base_scene()))
    assert capsys.readouterr().err == ""
