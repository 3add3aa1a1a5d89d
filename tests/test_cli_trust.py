"""Outputs a user can trust, met as a user meets them: through ``ctrt-sim`` in a
subprocess. A run folder holds one run; an interrupt (Ctrl-C, SIGTERM) keeps only
complete files and says which; a closed stdout is not an error; names, folders and
units are checked and explained before any work."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest
from conftest import ROOT, base_scene, sigint_as_at_a_terminal
from test_cli import toml

ENV = dict(os.environ, PYTHONPATH=str(ROOT))
# a command line whose simulate() says when it starts (to interrupt it there)
HOOKED = (
    "import sys; from ctrt_sim.sim import stepper; from ctrt_sim import cli\n"
    "real = stepper.simulate\n"
    "def sim(sc):\n"
    "    print('simulating', file=sys.stderr, flush=True); return real(sc)\n"
    "stepper.simulate = sim; sys.exit(cli.main(sys.argv[1:]))\n"
)


def ctrt(*args, cwd, **kw):
    return subprocess.run(
        [sys.executable, "-m", "ctrt_sim", *map(str, args)],
        cwd=cwd,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=120,
        **kw,
    )


def start(*args, cwd, text=True):
    """``python -m ctrt_sim *args`` (or ``python -c CODE ...`` when ``args`` starts with
    ``-c``) started in ``cwd`` with pipes for its output; not waited for."""
    cmd = [sys.executable, *(args if args[0] == "-c" else ("-m", "ctrt_sim", *args))]
    return subprocess.Popen(
        [str(a) for a in cmd],
        cwd=cwd,
        env=ENV,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=text,
        preexec_fn=sigint_as_at_a_terminal,
    )


def small_gif_scene(tmp_path):
    """A quick scene that asks for an animation (a few frames)."""
    d = base_scene(
        push={"dt": 0.2, "steps": [{"ramp_to": 0.1, "duration": 0.6}]},
        output={"animation": "release.gif", "fps": 5},
    )
    d["scene"]["name"] = "tiny push"
    p = tmp_path / "tiny.toml"
    p.write_text(toml(d))
    return p


def summary(out):
    return json.loads((out / "summary.json").read_text())


def names(out):
    return sorted(p.name for p in out.iterdir())


# ------------------------------------------------------------- a run folder holds one run


@pytest.mark.slow
def test_a_reused_folder_holds_only_the_second_run(tmp_path):
    out = tmp_path / "X"
    p = ctrt("run", small_gif_scene(tmp_path), "--plot", "--out", out, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert summary(out)["files"] == [
        "timeseries.csv",
        "release.gif",
        "timeline.png",
        "summary.json",
    ]
    (out / "notes.txt").write_text("mine")  # the user's own file
    p = ctrt("run", "below_release", "--out", out, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "removed release.gif, timeline.png: left by an earlier run of tiny push" in p.stdout
    assert names(out) == ["notes.txt", "summary.json", "timeseries.csv"]
    assert (out / "notes.txt").read_text() == "mine"
    s = summary(out)
    assert s["scene"] == "gentle push, no release"
    assert s["files"] == ["timeseries.csv", "summary.json"]


def test_files_ctrt_sim_did_not_list_are_never_touched(tmp_path):
    out = tmp_path / "X"
    out.mkdir()
    (out / "release.gif").write_text("the user's own picture")
    (out / "summary.json").write_text(json.dumps({"hello": 1, "files": ["release.gif"]}))
    p = ctrt("run", "below_release", "--out", out, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert not any(x.startswith("removed") for x in p.stdout.splitlines())
    assert "is not a ctrt-sim summary" in p.stdout and "no other file was removed" in p.stdout
    assert (out / "release.gif").read_text() == "the user's own picture"
    (out / "summary.json").write_text("{not json")
    (out / "old.csv").write_text("x")
    p = ctrt("run", "below_release", "--out", out, cwd=tmp_path)
    assert "cannot be read as JSON" in p.stdout
    assert not any(x.startswith("removed") for x in p.stdout.splitlines())
    assert (out / "old.csv").exists() and (out / "release.gif").exists()


def test_an_earlier_summary_cannot_make_ctrt_sim_remove_files_outside_the_folder(tmp_path):
    out, outside = tmp_path / "X", tmp_path / "keep.txt"
    out.mkdir()
    outside.write_text("x")
    s = {"scene": "s", "stop_reason": "ejection", "inputs": {}, "files": ["../keep.txt"]}
    (out / "summary.json").write_text(json.dumps(s))
    p = ctrt("run", "below_release", "--out", out, cwd=tmp_path)
    assert p.returncode == 0 and outside.exists() and "no other file was removed" in p.stdout


# --------------------------------------------------------------------- interrupts


def _interrupt_while(tmp_path, out, pattern, sig, *extra):
    """Run classic_quarter with its GIF into ``out``; send ``sig`` once a file matching
    ``pattern`` appears in ``out`` (a temporary: that file is being written)."""
    proc = start("run", "classic_quarter", "--out", out, *extra, cwd=tmp_path)
    t0 = time.monotonic()
    while not list(out.glob(pattern)) and proc.poll() is None and time.monotonic() - t0 < 60:
        time.sleep(0.002)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    proc.send_signal(sig)
    so, se = proc.communicate(timeout=60)
    return proc.returncode, so, se


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupt_while_the_gif_is_drawn_keeps_only_complete_files(tmp_path, sig):
    out = tmp_path / "X"
    # an earlier complete run of the same scene left a GIF and a plot in the folder
    assert ctrt("run", "classic_quarter", "--plot", "--out", out, cwd=tmp_path).returncode == 0
    code, so, se = _interrupt_while(tmp_path, out, ".release.part-*", sig, "--plot")
    assert code == 130 and "Traceback" not in se, (code, se)
    assert se.strip().splitlines() == [
        "ctrt-sim: interrupted: kept summary.json, timeseries.csv; release.gif, timeline.png "
        f"were not written; removed release.gif, timeline.png (left by an earlier run of "
        f"classic quarter push) (in {out})"
    ]
    assert names(out) == ["summary.json", "timeseries.csv"]  # no stale GIF, no temporary
    s = summary(out)
    assert s["stop_reason"] == "interrupted" and "release.gif" in s["error"]
    assert s["files"] == ["timeseries.csv", "summary.json"] and s["ejected"] is True
    assert (out / "timeseries.csv").read_text().count("\n") == s["n_rows"] + 1


def test_an_interrupt_during_the_simulation_writes_nothing(tmp_path):
    big = tmp_path / "big.toml"
    push = {"dt": 1e-5, "steps": [{"ramp_to": 0.3, "duration": 2.0}]}  # 200,000 output steps
    big.write_text(toml(base_scene(push=push)))
    out = tmp_path / "X"
    proc = start("-c", HOOKED, "run", big, "--out", out, cwd=tmp_path)
    assert proc.stderr.readline() == "simulating\n"
    time.sleep(0.3)
    proc.send_signal(signal.SIGTERM)
    so, se = proc.communicate(timeout=60)
    assert proc.returncode == 130 and so == ""
    assert se.strip() == "ctrt-sim: interrupted during the simulation: nothing written"
    assert not out.exists()


def test_sigterm_handler_is_restored_after_the_command(tmp_path):
    from ctrt_sim.cli import main

    before = signal.getsignal(signal.SIGTERM)
    assert main(["validate", "below_release"]) == 0
    assert signal.getsignal(signal.SIGTERM) is before


# ----------------------------------------------------------------------- closed stdout


def test_a_closed_stdout_is_not_an_error(tmp_path):
    out = tmp_path / "D"
    proc = start("run", "below_release", "--plot", "--out", out, cwd=tmp_path, text=False)
    proc.stdout.close()  # the reader has gone (`| head -0`)
    se = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 0, se
    assert se == ""  # no "Broken pipe", no traceback, no "Exception ignored"
    s = summary(out)
    assert s["stop_reason"] == "end of push"
    assert sorted(s["files"]) == names(out) == ["summary.json", "timeline.png", "timeseries.csv"]


# ------------------------------------------------------------- names, folders, units


def test_bare_command_prints_the_commands(tmp_path):
    p = ctrt(cwd=tmp_path)
    assert p.returncode == 2
    for cmd in ("run", "validate", "solve", "materials", "scenes", "figures", "bench", "sweep"):
        assert f"    {cmd}" in p.stderr
    assert (
        p.stderr.strip().splitlines()[-1] == "ctrt-sim: error: no command given (choose one above)"
    )


def test_did_you_mean_for_scenes_and_materials(tmp_path):
    p = ctrt("run", "classic_quartr", cwd=tmp_path)
    assert p.returncode == 2 and len(p.stderr.splitlines()) == 1
    assert "did you mean 'classic_quarter'?" in p.stderr and "ctrt-sim scenes" in p.stderr
    assert not (tmp_path / "outputs").exists()
    p = ctrt("sweep", "quarter_swep", cwd=tmp_path)
    assert p.returncode == 2 and "did you mean 'quarter_sweep'?" in p.stderr
    p = ctrt("solve", "0.4", "--material", "neohookean", cwd=tmp_path)
    assert p.returncode == 2 and len(p.stderr.splitlines()) == 1
    assert "did you mean 'neo-hookean'?" in p.stderr


@pytest.mark.parametrize(
    "cmd",
    [["run", "below_release"], ["sweep", "quarter_sweep"], ["figures"], ["bench", "--quick"]],
)
def test_out_pointing_at_a_file_fails_before_any_work(tmp_path, cmd):
    f = tmp_path / "f"
    f.write_text("mine")
    t0 = time.monotonic()
    for out in (f, f / "sub"):
        p = ctrt(*cmd, "--out", out, cwd=tmp_path)
        assert p.returncode == 2 and p.stdout == ""
        assert p.stderr.strip().splitlines() == [
            f"ctrt-sim: error: --out {out}: "
            + ("is a file, not a folder" if out == f else f"{f} is a file, not a folder")
        ]
    assert f.read_text() == "mine" and time.monotonic() - t0 < 20


def test_a_scene_with_units_shows_N_per_m_and_N(tmp_path):
    p = ctrt("run", "physical_units", "--out", tmp_path / "o", cwd=tmp_path)
    assert p.returncode == 0
    slip = next(x for x in p.stdout.splitlines() if "slip starts" in x)
    rows = summary(tmp_path / "o")
    T0 = rows["units"]["T0_N_per_m"]
    T = rows["release"]["T_ext"]
    assert f"T_ext = {T:.5f} T0 = {T * T0:.4g} N/m, edge pull " in slip and " N  r_c" in slip
    assert f"units: T0 = {T0:.4g} N/m" in p.stdout and "largest pull on the held edge" in p.stdout


# ----------------------------------------------------------------------- the API


def test_load_scene_by_name_from_anywhere_and_scenes(tmp_path, monkeypatch):
    import ctrt_sim as cs

    monkeypatch.chdir(tmp_path)
    assert cs.load_scene("classic_quarter").name == "classic quarter push"
    assert cs.load_scene("classic_quarter.toml").name == "classic quarter push"
    listed = cs.scenes()
    from ctrt_sim.sim._schema import kind_of, read_toml

    shipped = {
        p.stem for p in (ROOT / "scenarios").glob("*.toml") if kind_of(read_toml(p)) == "scene"
    }
    assert set(listed) == shipped and "scenes" in cs.__all__
    lines = ctrt("scenes", cwd=tmp_path).stdout.splitlines()
    for name, what in listed.items():
        assert what and any(x.split()[0] == name and x.endswith(what) for x in lines)
    for name in listed:
        assert cs.load_scene(name).name
    with pytest.raises(cs.SceneError, match="did you mean 'classic_quarter'"):
        cs.load_scene("classic_quartr")
    (tmp_path / "classic_quarter.toml").write_text(toml(base_scene()))  # a file wins
    assert cs.load_scene("classic_quarter.toml").name == "test"
    assert cs.load_scene("classic_quarter").name == "classic quarter push"


# ----------------------------------------------------------------------- the progress bar


class Term:
    def __init__(self):
        self.text = ""

    def write(self, s):
        self.text += s

    def flush(self):
        pass

    def lines(self):
        return [x for x in self.text.replace("\n", "\r").split("\r") if x.strip()]


def test_bar_counts_the_true_total_and_says_when_a_push_ends_early(monkeypatch):
    from ctrt_sim import _progress, scene_from_dict
    from ctrt_sim.sim import stepper

    term = Term()
    monkeypatch.setattr(_progress.sys, "stderr", term)
    _progress.enable(True)
    try:
        held = base_scene(push={"dt": 0.01, "steps": [{"ramp_to": 0.05, "duration": 2.0}]})
        stepper.simulate(scene_from_dict(held))  # 200 output steps, held throughout
        last = term.lines()[-1]
        assert "200/200 steps" in last and last.rstrip().endswith("done")
        assert term.lines()[0].count("0/200 steps") and "estimating" in term.lines()[0]
        term.text = ""
        stepper.simulate(scene_from_dict(base_scene()))  # ejected at about t = 1.42 of 1.6 s
        last = term.lines()[-1]
        assert "ended early at 70/80 (88 %): the coin was ejected" in last
    finally:
        _progress.enable(False)


def test_bar_heartbeat_and_a_sane_time_left(monkeypatch):
    from ctrt_sim import _progress

    monkeypatch.setattr(_progress, "TICK_S", 0.05)
    monkeypatch.setattr(_progress, "RATE_WINDOW_S", 0.05)
    monkeypatch.setattr(_progress, "ETA_AFTER_S", 0.2)
    monkeypatch.setattr(_progress, "REDRAW_S", 0.0)  # every update draws
    term = Term()
    _progress.enable(True)
    try:
        monkeypatch.setattr(_progress, "RATE_WINDOW_S", 1e-4)  # a rate from the first step
        b = _progress.Bar("job", 100, "steps", stream=term)
        time.sleep(0.12)  # short of ETA_AFTER_S
        b.update_to(1)  # one step: no time left promised from it
        assert "1/100 steps" in term.lines()[-1] and "estimating time left" in term.lines()[-1]
        monkeypatch.setattr(_progress, "RATE_WINDOW_S", 0.05)
        time.sleep(0.3)  # nothing updated: the heartbeat still redraws (elapsed moves)
        assert len(term.lines()) >= 4
        for k in range(2, 11):
            b.update_to(k * 5)
            time.sleep(0.06)
        left = term.lines()[-1].split(", ")[-1]
        assert left.startswith("~0:00:0") and left.strip().endswith("left"), left
        b.close()
        n = len(term.text)
        time.sleep(0.15)
        assert len(term.text) == n  # closed: the heartbeat stopped
        assert "ended early at 50/100 (50 %)" in term.lines()[-1]
    finally:
        _progress.enable(False)


def test_bar_on_a_real_terminal(tmp_path):
    pty = pytest.importorskip("pty")
    pid, fd = pty.fork()
    if pid == 0:  # the child: ctrt-sim on a terminal
        os.chdir(tmp_path)
        os.execve(sys.executable, [sys.executable, "-m", "ctrt_sim", "run", "below_release"], ENV)
    text = b""
    while True:
        try:
            chunk = os.read(fd, 4096)
        except OSError:
            break
        if not chunk:
            break
        text += chunk
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
    shown = text.decode().replace("\r\n", "\n")
    assert "gentle push, no release: [" in shown and "250/250 steps" in shown
    assert "251/" not in shown and "done" in shown


@pytest.mark.slow
def test_an_interrupt_of_the_figure_pool_keeps_whole_files_and_stops_the_workers(tmp_path):
    out = tmp_path / "F"
    proc = start("figures", "--workers", "2", "--out", out, cwd=tmp_path)
    assert proc.stdout.readline().strip().endswith(".png")  # the first figure is written
    proc.send_signal(signal.SIGINT)
    so, se = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "Traceback" not in se
    (line,) = se.strip().splitlines()
    n = len(list(out.iterdir()))
    assert line == f"ctrt-sim: interrupted: {n} of 16 figures written, each whole (in {out})"
    assert 1 <= n < 16
    for p in out.iterdir():  # no temporary left, every PNG whole
        data = p.read_bytes()
        assert p.suffix == ".png" and data[:8] == b"\x89PNG\r\n\x1a\n" and data[-8:-4] == b"IEND"


def _pool_workers(pid):
    """The pool's worker processes of the command ``pid``: forked by its forkserver, so
    grandchildren (read from /proc)."""
    parent = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                stat = open(f"/proc/{d}/stat").read()  # noqa: SIM115
            except OSError:
                continue
            parent[int(d)] = int(stat.rpartition(")")[2].split()[1])
    kids = {p for p, pp in parent.items() if pp == pid}
    return sorted(p for p, pp in parent.items() if pp in kids)


def _kill_a_worker(proc, ready):
    """SIGKILL one pool worker of ``proc`` once ``ready()``; returns its stderr."""
    t0 = time.monotonic()
    while not (ready() and _pool_workers(proc.pid)) and time.monotonic() - t0 < 60:
        time.sleep(0.01)
    assert proc.poll() is None, "the command ended before a worker could be killed"
    os.kill(_pool_workers(proc.pid)[0], signal.SIGKILL)
    _, se = proc.communicate(timeout=60)
    return se


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_a_figure_worker_that_dies_is_one_line_naming_what_was_kept(tmp_path):
    out = tmp_path / "F"
    proc = start("figures", "--workers", "2", "--out", out, cwd=tmp_path)
    se = _kill_a_worker(proc, lambda: True)
    assert proc.returncode == 2 and "Traceback" not in se, se
    (line,) = se.strip().splitlines()
    n = len(list(out.iterdir()))
    assert line.startswith("ctrt-sim: error: a worker process died (killed, or out of memory): ")
    assert line.endswith(
        f"{n} of 16 figures written, each whole (in {out}); run again, or with --workers 1"
    )
    assert all(p.suffix == ".png" for p in out.iterdir())  # no temporary left


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_a_map_worker_that_dies_is_one_line(tmp_path):
    from test_cli import toml

    spec = tmp_path / "m.toml"
    grid = {"from": 0.1, "to": 0.7, "num": 200}
    spec.write_text(
        toml({"sweep": {"name": "m"}, "map": {"r_c": grid, "mu_s": dict(grid, to=1.4)}})
    )
    proc = start("sweep", spec, "--workers", "2", "--out", tmp_path / "M", cwd=tmp_path)
    se = _kill_a_worker(proc, lambda: len(_pool_workers(proc.pid)) >= 2)
    assert proc.returncode == 2 and "Traceback" not in se, se
    assert se.strip().splitlines() == [
        "ctrt-sim: error: a worker process died (killed, or out of memory) while solving "
        "the map: nothing of it was written; run again, or with --workers 1"
    ]
    assert not (tmp_path / "M" / "map.csv").exists()
