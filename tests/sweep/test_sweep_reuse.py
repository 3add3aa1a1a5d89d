"""A sweep's rows are keyed on their point's full input: through the command line, as a
user meets it. Editing the base scene or a single-value grid key recomputes; rows of
points no longer in the grid are set aside and reported; an unchanged re-run reuses every
row byte for byte; an old sweep.csv without digests is not reused; Ctrl-C and SIGTERM
leave whole rows, say so, and a re-run resumes from exactly those rows."""

import csv
import json
import os
import re
import signal
import subprocess
import sys
import time

import pytest
from conftest import ROOT, sigint_as_at_a_terminal

from ctrt_sim.sweep import reuse

BASE = """\
[scene]
name = "reuse base"
[sheet]
r_c = 0.4
[material]
model = "neo-hookean"
[friction]
static = 0.6
kinetic = 0.45
[push]
dt = 0.05
steps = [{ ramp_to = 0.16, duration = 1.6 }]
"""

SWEEP = """\
[sweep]
name = "reuse"
base = "base.toml"
[grid]
"friction.static" = [0.6, 0.8]
"""


def setup(tmp_path, sweep=SWEEP, base=BASE):
    (tmp_path / "base.toml").write_text(base)
    (tmp_path / "s_sweep.toml").write_text(sweep)
    return tmp_path / "out"


def cli(tmp_path, *extra, timeout=120):
    cmd = [sys.executable, "-m", "ctrt_sim", "sweep", "s_sweep.toml", "--out", "out"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    r = subprocess.run(
        cmd + ["--workers", "1", *extra],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    return r.returncode, r.stdout, r.stderr


def rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def summary(out):
    return json.loads((out / "sweep_summary.json").read_text())


def agrees(out):
    """sweep_summary.json counts exactly the rows of sweep.csv."""
    got, s = rows(out / "sweep.csv"), summary(out)
    status = {}
    for r in got:
        status[r["status"]] = status.get(r["status"], 0) + 1
    assert s["n_rows"] == len(got) and s["status"] == status
    assert s["reused"] + s["computed_now"] == len(got)
    return got, s


def test_editing_the_base_recomputes_and_an_unchanged_rerun_reuses_every_byte(tmp_path):
    out = setup(tmp_path)
    code, so, se = cli(tmp_path)
    assert code == 0, se
    assert "2 points: 0 reused, 2 computed locally (2 new)" in so
    first = rows(out / "sweep.csv")
    assert [(r["push_peak_T0"], r["ejected"]) for r in first] == [
        ("0.16", "True"),
        ("0.16", "False"),
    ]
    # the user lowers the push peak in the base scene: no point ejects any more
    (tmp_path / "base.toml").write_text(BASE.replace("ramp_to = 0.16", "ramp_to = 0.10"))
    code, so, se = cli(tmp_path)
    assert code == 0, se
    assert "2 points: 0 reused, 2 computed locally (2 input changed)" in so
    assert "2 old rows moved to sweep.stale.csv (2 input changed)" in so
    now, s = agrees(out)
    assert [(r["push_peak_T0"], r["ejected"]) for r in now] == [("0.1", "False"), ("0.1", "False")]
    assert s["n_points"] == 2 and s["reused"] == 0 and s["interrupted"] is False
    assert s["computed_because"] == {reuse.CHANGED: 2}
    assert [r["push_peak_T0"] for r in rows(out / "sweep.stale.csv")] == ["0.16", "0.16"]
    # the same input again: every row reused, sweep.csv unchanged byte for byte
    before = (out / "sweep.csv").read_bytes()
    code, so, se = cli(tmp_path)
    assert code == 0, se
    assert "2 points: 2 reused, 0 computed locally: 2 ok" in so
    assert "stale" not in so
    assert (out / "sweep.csv").read_bytes() == before
    assert agrees(out)[1]["reused"] == 2


def test_a_changed_single_value_key_recomputes_and_never_mixes_rows(tmp_path):
    out = setup(tmp_path, SWEEP + '"push.steps[0].ramp_to" = 0.16\n')
    assert cli(tmp_path)[0] == 0
    (tmp_path / "s_sweep.toml").write_text(SWEEP + '"push.steps[0].ramp_to" = 0.10\n')
    code, so, se = cli(tmp_path)
    assert code == 0, se
    assert "0 reused, 2 computed locally (2 new)" in so
    assert "2 old rows moved to sweep.stale.csv (2 no longer in the grid)" in so
    got, s = agrees(out)
    assert len(got) == 2 == s["n_points"]
    assert {r["push.steps[0].ramp_to"] for r in got} == {"0.1"}
    assert {r["push_peak_T0"] for r in got} == {"0.1"} and {r["ejected"] for r in got} == {"False"}
    assert s["set_aside"] == {reuse.GONE: 2}


def test_a_removed_grid_value_drops_its_row_and_says_so(tmp_path):
    out = setup(tmp_path)
    assert cli(tmp_path)[0] == 0
    lines = (out / "sweep.csv").read_text().splitlines()
    (tmp_path / "s_sweep.toml").write_text(SWEEP.replace("[0.6, 0.8]", "[0.6]"))
    code, so, se = cli(tmp_path)
    assert code == 0, se
    assert "1 point: 1 reused, 0 computed locally; 1 old row moved to sweep.stale.csv" in so
    assert "(1 no longer in the grid)" in so
    assert (out / "sweep.csv").read_text().splitlines() == lines[:2]  # the kept row, as it was
    assert (out / "sweep.stale.csv").read_text().splitlines() == [lines[0], lines[2]]
    got, s = agrees(out)
    assert len(got) == 1 and s["n_points"] == 1 and s["set_aside"] == {reuse.GONE: 1}


def test_an_old_csv_without_digests_is_recomputed_with_a_message(tmp_path):
    out = setup(tmp_path)
    assert cli(tmp_path)[0] == 0
    # what an earlier ctrt-sim wrote: the same columns without input_sha256
    old = "".join(
        ln.rpartition(",")[0] + "\n" for ln in (out / "sweep.csv").read_text().splitlines()
    )
    (out / "sweep.csv").write_text(old)
    code, so, se = cli(tmp_path)
    assert code == 0, se
    assert "0 reused, 2 computed locally (no input digest: written by an earlier ctrt-sim)" in so
    assert "the old sweep.csv (2 rows, no input digests) was not reused" in so
    assert (out / "sweep.stale.csv").read_text() == old
    got, s = agrees(out)
    assert len(got) == 2 and all(re.fullmatch("[0-9a-f]{64}", r["input_sha256"]) for r in got)
    assert s["set_aside"] == {reuse.UNDIGESTED: 2}


def test_the_map_is_recomputed_every_time(tmp_path):
    out = setup(
        tmp_path,
        '[sweep]\nname = "m"\n[map]\nr_c = { from = 0.3, to = 0.5, num = 3 }\n'
        'mu_s = { from = 0.6, to = 0.8, num = 2 }\nmaterials = ["neo-hookean"]\n',
    )
    out.mkdir()
    (out / "map.csv").write_text("stale\n")
    (out / "map.png").write_bytes(b"stale")
    assert cli(tmp_path)[0] == 0
    got = rows(out / "map.csv")
    assert len(got) == 6 and (out / "map.png").read_bytes()[:4] == b"\x89PNG"


def test_the_digest_is_of_the_normalised_input_and_the_version(monkeypatch):
    scene = {
        "sheet": {"r_c": 0.4},
        "material": {"model": "gent"},
        "friction": {"static": 0.6},
        "push": {"dt": 0.05, "steps": [{"ramp_to": 0.16, "duration": 1.6}]},
    }
    spelled = {  # the same scene with its defaults written out
        **scene,
        "sheet": {"r_c": 0.4, "r_m": 1.2},
        "material": {"model": "gent", "J_m": 30},
        "friction": {"static": 0.6, "kinetic": 0.6},
        "solver": {"rtol": 1e-8},
    }
    d = reuse.point_digest(scene)
    assert reuse.point_digest(spelled) == d
    assert reuse.point_digest({**scene, "material": {"model": "gent", "J_m": 20}}) != d
    assert reuse.point_digest({**scene, "sheet": {"r_c": 1.5}}) != d  # rejected: digested raw
    monkeypatch.setattr(reuse, "__version__", "999.0")
    assert reuse.point_digest(scene) != d


# ----------------------------------------------------------------------------- signals

SLOW_BASE = BASE.replace("dt = 0.05", "dt = 0.0005")  # 3200 output steps: about 0.3 s a point
LONG_SWEEP = SWEEP.replace("[0.6, 0.8]", "{ from = 0.5, to = 0.9, num = 24 }")


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_an_interrupted_sweep_keeps_whole_rows_and_resumes(tmp_path, sig):
    out = setup(tmp_path, LONG_SWEEP, SLOW_BASE)
    out.mkdir()
    (out / "sweep.png").write_bytes(b"an earlier run's plot")
    cmd = [sys.executable, "-m", "ctrt_sim", "sweep", "s_sweep.toml", "--out", "out"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        cmd + ["--workers", "2"],
        env=env,
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=sigint_as_at_a_terminal,
    )
    path = out / "sweep.csv"
    t0 = time.monotonic()
    while time.monotonic() - t0 < 60 and proc.poll() is None:
        if path.exists() and len(path.read_bytes().splitlines()) >= 4:  # header + 3 rows
            break
        time.sleep(0.01)
    proc.send_signal(sig)
    t1 = time.monotonic()
    so, se = proc.communicate(timeout=60)
    assert time.monotonic() - t1 < 5  # the points in flight are abandoned, not awaited
    assert proc.returncode == 130, se
    assert se.count("\n") == 1 and se.startswith("ctrt-sim: interrupted: ")
    assert "run the same command again to resume" in se
    data = path.read_bytes()
    assert data.endswith(b"\n")
    kept = rows(path)
    n = len(kept)
    assert 3 <= n < 24 and f"keeps {n} of 24 points" in se
    assert all(
        len(r) == 17 and None not in r and None not in r.values() for r in kept
    )  # whole rows only
    assert all(r["status"] == "ok" and len(r["input_sha256"]) == 64 for r in kept)
    s = summary(out)
    assert s["interrupted"] is True and s["n_rows"] == n and s["remaining"] == 24 - n
    assert not (out / "sweep.png").exists()  # nothing of an earlier run looks like this one
    code, so, se = cli(tmp_path, "--workers", "2")
    assert code == 0, se
    assert f"24 points: {n} reused, {24 - n} computed locally ({24 - n} new)" in so
    lines = path.read_bytes().splitlines(keepends=True)
    assert len(lines) == 25 and all(ln in lines for ln in data.splitlines(keepends=True))
    got, s = agrees(out)
    assert s["interrupted"] is False and s["reused"] == n and len(got) == 24
