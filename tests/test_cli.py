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
    assert code == 2 and se.count("\n") == 1 and "cannot write" in se
    assert "Traceback" not in se
