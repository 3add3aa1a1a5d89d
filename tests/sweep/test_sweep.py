"""Parameter sweeps and the "will the trick work?" map: the sweep file format and its
one-line errors, real runs on a process pool and on a Dask LocalCluster, resuming after
a crash (reuse and interrupts: test_sweep_reuse.py), failing and crashing points, and the
map's accuracy."""

import csv
import os
import sys

import pytest
from conftest import ROOT, SCENARIOS

from ctrt_sim import SceneError, _progress, release_tension
from ctrt_sim.cli import main as cli_main
from ctrt_sim.errors import CtrtError
from ctrt_sim.sweep import load_sweep, point_scene, run_point, run_sweep
from ctrt_sim.sweep.spec import RESULT_COLUMNS

SMALL_BASE = """\
# a short push for tests
[scene]
name = "small"
[sheet]
r_c = 0.4
[material]
model = "neo-hookean"
[friction]
static = 0.6
kinetic = 0.45
[push]
dt = 0.05
steps = [{ ramp_to = 0.25, duration = 1.0 }]
[output]
animation = "never.gif"
"""


def write(tmp_path, text, name="s_sweep.toml", base=SMALL_BASE):
    (tmp_path / "base.toml").write_text(base)
    p = tmp_path / name
    p.write_text(text)
    return p


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


GRID = """\
[sweep]
name = "test sweep"
base = "base.toml"
[grid]
"sheet.r_c" = { from = 0.3, to = 0.5, num = 3 }
"friction.static" = [0.6, 0.8]
"""


# ----------------------------------------------------------------------------- the file


def test_shipped_sweep_files_load_and_say_what_they_show():
    files = sorted(SCENARIOS.glob("*sweep*.toml"))
    assert {p.stem for p in files} >= {"will_it_work_sweep", "quarter_sweep"}
    for p in files:
        sw = load_sweep(p)
        assert sw.keys or sw.map is not None
        assert p.read_text().lstrip().startswith("#")
    m = load_sweep(SCENARIOS / "will_it_work_sweep.toml").map
    assert len(m.r_c) == len(m.mu_s) == 100 and len(m.materials) == 4
    assert m.units["shear_modulus_MPa"] == 0.4 and m.T0_N_per_m == pytest.approx(320.0)


def test_grid_ranges_lists_and_scalars(tmp_path):
    p = write(
        tmp_path,
        GRID
        + '"slip.drag" = { from = 0.01, to = 1.0, num = 3, scale = "log" }\n'
        + '"push.steps[0].ramp_to" = 0.3\n',
    )
    sw = load_sweep(p)
    assert sw.base_path == tmp_path / "base.toml"  # relative to the sweep file
    assert sw.values[0] == (0.3, 0.4, 0.5)  # rounded: not 0.30000000000000004
    assert sw.values[2] == (0.01, 0.1, 1.0) and sw.log_keys == ("slip.drag",)
    assert sw.values[3] == (0.3,)
    assert sw.values[1] == (0.6, 0.8) and all(isinstance(v, float) for v in sw.values[1])
    assert len(sw.points()) == 3 * 2 * 3
    assert sw.columns[:4] == ["sheet.r_c", "friction.static", "slip.drag", "push.steps[0].ramp_to"]


def test_point_scene_substitutes_and_drops_the_animation(tmp_path):
    p = write(tmp_path, GRID + '"push.speed" = [2]\n"slip.drag" = [0.1]\n')
    sw = load_sweep(p)
    d = sw.point_scene((0.5, 0.8, 2, 0.1))
    assert "output" not in d  # sweep points never render an animation
    assert d["sheet"]["r_c"] == 0.5 and d["friction"]["static"] == 0.8
    assert d["slip"] == {"drag": 0.1}  # a table the base lacks is added
    assert d["push"]["dt"] == 0.025 and d["push"]["steps"][0]["duration"] == 0.5
    assert sw.base["push"]["dt"] == 0.05  # the base is not modified
    assert "sheet.r_c=0.5" in d["scene"]["name"]
    # switching the model drops the base model's parameters the new one does not take
    base = {"sheet": {"r_c": 0.4}, "material": {"model": "gent", "J_m": 20}}
    assert point_scene(base, ("material.model",), ("neo-hookean",))["material"] == {
        "model": "neo-hookean"
    }
    # ... unless the grid names them: then the point is invalid, with its reason
    d = point_scene(base, ("material.model", "material.J_m"), ("neo-hookean", 30))
    assert d["material"] == {"model": "neo-hookean", "J_m": 30}


BAD = [
    ("[grdi]\n", "[grdi]", "did you mean 'grid'"),
    ('[sweep]\nbase = "base.toml"\n[grid]\n"sheet.rc" = [0.3]\n', "sheet.rc", "sheet.r_c"),
    ('[sweep]\nbase = "base.toml"\n[grid]\n"frction.static" = [1]\n', "frction", "friction.static"),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"sheet.r_c" = { from = 0.2, to = 0.5 }\n',
        "sheet.r_c",
        "missing num",
    ),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"sheet.r_c" = { from = 0.2, to = 0.5, num = 0 }\n',
        "sheet.r_c",
        "num = 0",
    ),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"sheet.r_c" = { from = 0.2, to = 0.5, nm = 4 }\n',
        "nm",
        "did you mean 'num'",
    ),
    ('[sweep]\nbase = "base.toml"\n[grid]\n"sheet.r_c" = []\n', "sheet.r_c", "at least one"),
    ('[sweep]\nbase = "base.toml"\n[grid]\n"sheet.r_c" = ["a"]\n', "sheet.r_c", "number"),
    ('[sweep]\nbase = "base.toml"\n[grid]\n"sheet.r_c" = [0.3, 0.3]\n', "sheet.r_c", "repeats"),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"material.model" = ["neo-hokean"]\n',
        "neo-hokean",
        "did you mean 'neo-hookean'",
    ),
    ('[sweep]\nbase = "nope.toml"\n[grid]\n"sheet.r_c" = [0.3]\n', "sweep.base", "no such file"),
    ('[grid]\n"sheet.r_c" = [0.3]\n', "sweep.base", "missing"),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"push.steps[3].hold" = [1]\n',
        "push.steps[3]",
        "1 steps",
    ),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"push.steps[0].hold" = [1]\n',
        "push.steps[0]",
        "ramp step",
    ),
    ('[sweep]\nbase = "base.toml"\n[grid]\n"push.speed" = [0]\n', "push.speed", "> 0"),
    ('[sweep]\nbase = "base.toml"\n[grid]\n"output.fps" = [10]\n', "output.fps", "cannot be"),
    (
        '[sweep]\nbase = "base.toml"\nbsae = 1\n[grid]\n"sheet.r_c" = [0.3]\n',
        "sweep.bsae",
        "did you mean 'base'",
    ),
    ('[sweep]\nname = "x"\n', "[grid]", "[map]"),
    ("[map]\nr_c = [0.3]\nmu = [0.5]\n", "map.mu", "did you mean 'mu_s'"),
    ('[map]\nr_c = [0.3]\nmu_s = [0.5]\nmaterials = ["gnet"]\n', "gnet", "did you mean 'gent'"),
    ("[map]\nr_c = [1.3]\nmu_s = [0.5]\n", "map.r_c", "(0, 1)"),
    ("[map]\nr_c = [0.3]\nmu_s = [0.5]\n[units]\ncoin_radius_mm = 12\n", "units.", "missing"),
    ("[sweep\n", "not valid TOML", "line 1"),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"material.J_m" = [20, 30]\n',
        "material.J_m",
        "not a parameter of neo-hookean",
    ),
    # a value wrong on its own, as it would be in a scene (not a row marked invalid)
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"friction.static" = [0.6, -0.8]\n',
        "friction.static",
        "value -0.8 must be >= 0",
    ),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"sheet.r_c" = { from = 0.5, to = 1.5, num = 3 }\n',
        "sheet.r_c",
        "value 1.0 must be in (0, 1)",
    ),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"push.steps[0].duration" = [1.0, 0.0]\n',
        "push.steps[0].duration",
        "value 0.0 must be > 0",
    ),
    (
        '[sweep]\nbase = "base.toml"\n[grid]\n"material.model" = ["gent"]\n'
        '"material.J_m" = [30, -1]\n',
        "material.J_m",
        "value -1.0 must be > 0 (gent)",
    ),
]


@pytest.mark.parametrize("text, key, what", BAD, ids=[b[1] for b in BAD])
def test_bad_sweep_file_one_line_nothing_written(tmp_path, capsys, text, key, what):
    p = write(tmp_path, text)
    with pytest.raises(SceneError) as ei:
        load_sweep(p)
    msg = str(ei.value)
    assert "\n" not in msg and msg.startswith(str(p)) and key in msg and what in msg, msg
    out = tmp_path / "out"
    assert cli_main(["sweep", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and key in err
    assert not out.exists()


def test_bad_base_scene_is_reported_on_the_sweep_file(tmp_path):
    p = write(tmp_path, GRID, base=SMALL_BASE.replace("static = 0.6", "statik = 0.6"))
    with pytest.raises(SceneError, match=r"sweep\.base = 'base\.toml'.*did you mean 'static'"):
        load_sweep(p)


# ----------------------------------------------------------------------------- running


def test_one_point_result(tmp_path):
    sw = load_sweep(write(tmp_path, GRID))
    r = run_point(sw.point_scene((0.4, 0.6)), "x")
    assert set(r) == set(RESULT_COLUMNS) and r["status"] == "ok" and r["ejected"]
    # the simulated slip onset is the release tension of the sheet
    assert r["release_T_ext_T0"] == pytest.approx(release_tension(0.4, 0.6), rel=1e-6)
    assert r["release_T_ext_T0"] == pytest.approx(0.14182691568, rel=1e-7)
    assert r["release_t_s"] == pytest.approx(r["release_T_ext_T0"] / 0.25, rel=1e-9)
    bad = run_point(sw.point_scene((1.5, 0.6)), "file.toml [sheet.r_c=1.5]")
    assert bad["status"] == "invalid" and "sheet.r_c = 1.5" in bad["error"]
    assert bad["error"].startswith("file.toml [sheet.r_c=1.5]")


def test_sweep_runs_on_a_process_pool_and_records_invalid_points(tmp_path, capsys):
    p = write(tmp_path, GRID + '"friction.kinetic" = [0.45, 0.7]\n')
    out = tmp_path / "out"
    assert cli_main(["sweep", str(p), "--out", str(out), "--workers", "2"]) == 0
    so = capsys.readouterr()
    assert "12 points: 0 reused, 12 computed locally (12 new): 3 invalid, 9 ok" in so.out
    assert so.err == ""  # no progress bar when stderr is not a terminal
    rows = read_csv(out / "sweep.csv")
    assert len(rows) == 12
    assert [(r["sheet.r_c"], r["friction.static"], r["friction.kinetic"]) for r in rows[:3]] == [
        ("0.3", "0.6", "0.45"),
        ("0.3", "0.6", "0.7"),
        ("0.3", "0.8", "0.45"),
    ]  # rewritten in grid order at the end
    bad = [r for r in rows if r["status"] != "ok"]
    assert len(bad) == 3  # mu_k = 0.7 > mu_s = 0.6 for three r_c
    assert all(r["friction.static"] == "0.6" and r["friction.kinetic"] == "0.7" for r in bad)
    assert all("friction.kinetic = 0.7: must be <= friction.static" in r["error"] for r in bad)
    ok = [r for r in rows if r["status"] == "ok"]
    for r in ok:
        T = release_tension(float(r["sheet.r_c"]), float(r["friction.static"]))
        assert float(r["release_tension_T0"]) == pytest.approx(T, rel=1e-7)
        assert float(r["release_T_ext_T0"]) == pytest.approx(T, rel=1e-7)
        assert r["ejected"] == "True" and int(r["n_events"]) >= 2
        assert float(r["run_time_s"]) > 0
    # release tension falls as r_c grows, rises with friction
    T = {(r["sheet.r_c"], r["friction.static"]): float(r["release_tension_T0"]) for r in ok}
    assert T[("0.3", "0.6")] > T[("0.4", "0.6")] > T[("0.5", "0.6")]
    assert T[("0.4", "0.8")] > T[("0.4", "0.6")]
    assert (out / "sweep.png").stat().st_size > 10_000
    assert not (out / "never.gif").exists()  # the base's animation is not rendered
    assert not list(out.glob(".*"))  # no temporary files left


def test_resume_computes_only_the_missing_points(tmp_path):
    sw = load_sweep(write(tmp_path, GRID))
    out = tmp_path / "out"
    first = run_sweep(sw, out, workers=2, plots=False)
    assert len(first.computed) == 6 and not first.reused
    path = out / "sweep.csv"
    lines = path.read_text().splitlines(keepends=True)
    gone = [lines[2], lines[5]]
    kept = [ln for ln in lines if ln not in gone]
    # drop two rows and leave a torn last line, as a crash in mid-write would
    path.write_text("".join(kept) + gone[0][: len(gone[0]) // 2])
    again = run_sweep(sw, out, workers=2, plots=False)
    want = {tuple(next(csv.reader([g]))[:2]) for g in gone}
    assert set(again.computed) == want and len(again.reused) == 4 and again.damaged == 1
    now = path.read_text().splitlines(keepends=True)
    assert len(now) == 7 and now[0] == lines[0]
    rows = read_csv(path)
    assert len(rows) == 6 and len({(r["sheet.r_c"], r["friction.static"]) for r in rows}) == 6
    for ln in kept[1:]:  # the points done before are untouched, byte for byte
        assert ln in now
    third = run_sweep(sw, out, workers=1, plots=False)
    assert third.computed == [] and len(third.reused) == 6


def test_resume_refuses_a_csv_of_another_sweep(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "sweep.csv").write_text("a,b,c\n1,2,3\n")
    sw = load_sweep(write(tmp_path, GRID))
    with pytest.raises(CtrtError, match="different sweep"):
        run_sweep(sw, out)
    assert (out / "sweep.csv").read_text() == "a,b,c\n1,2,3\n"


def _fragile(scene, source):
    """A run function whose worker dies on one point and raises on another."""
    if "friction.static=0.8" in source and "sheet.r_c=0.4" in source:
        os._exit(3)
    if "sheet.r_c=0.5" in source and "friction.static=0.6" in source:
        raise RuntimeError("boom")
    return run_point(scene, source)


def test_failing_and_crashing_points_are_recorded_and_the_sweep_goes_on(tmp_path):
    sw = load_sweep(write(tmp_path, GRID))
    res = run_sweep(sw, tmp_path / "out", workers=2, plots=False, run=_fragile)
    st = {k: r["status"] for k, r in res.rows.items()}
    assert st.pop(("0.4", "0.8")) == "crashed"
    assert st.pop(("0.5", "0.6")) == "error"
    assert set(st.values()) == {"ok"} and len(st) == 4
    assert "RuntimeError: boom" in res.rows[("0.5", "0.6")]["error"]
    assert "died" in res.rows[("0.4", "0.8")]["error"]


def test_a_pool_that_broke_since_the_last_wait_keeps_the_point_in_line():
    """A worker can die between the pool's last results and the next submission: that
    point goes back to the front of the line (the dead worker's own point is then
    isolated), never a BrokenProcessPool out of the sweep."""
    from collections import deque
    from concurrent.futures.process import BrokenProcessPool

    from ctrt_sim.sweep import executors

    class Broken:
        def submit(self, *args):
            raise BrokenProcessPool("a child process terminated abruptly")

    pending, running = deque([("a", {}, "a"), ("b", {}, "b")]), {}
    assert not executors._start(Broken(), pending, running, 2, run_point)
    assert list(pending) == [("a", {}, "a"), ("b", {}, "b")] and not running


def test_workers_that_keep_dying_with_no_point_running_end_the_sweep(tmp_path, monkeypatch):
    from ctrt_sim.errors import WorkerDiedError
    from ctrt_sim.sweep import executors

    calls = []

    def broken_at_once(*args):  # every submission finds the pool broken
        calls.append(1)
        assert len(calls) < 50, "no bound: new pools without end"
        return False

    monkeypatch.setattr(executors, "_start", broken_at_once)
    with pytest.raises(WorkerDiedError, match="died 4 times in a row with no point running"):
        executors.run_local([("a", {}, "a")], 1, run_point, lambda k, r: None)
    assert len(calls) == executors.IDLE_BREAKS + 1  # bounded: no endless new pools


def test_progress_bar_only_when_asked():
    class S:
        text = ""

        def write(self, s):
            self.text += s

        def flush(self):
            pass

    on, off = S(), S()
    try:
        for s, enabled in ((on, True), (off, False)):
            _progress.enable(enabled)
            bar = _progress.Bar("demo", 3, "points", stream=s)
            for k in range(3):
                bar.update(note="1 failed" if k >= 1 else "")
            bar.close()
    finally:
        _progress.enable(False)
    assert off.text == ""
    assert "3/3 points, 1 failed" in on.text and on.text.endswith("\n")


def test_bad_workers_and_executor(tmp_path):
    sw = load_sweep(write(tmp_path, GRID))
    with pytest.raises(CtrtError, match="--workers"):
        run_sweep(sw, tmp_path / "o", workers=0)
    with pytest.raises(CtrtError, match="--executor"):
        run_sweep(sw, tmp_path / "o", executor="slurm")
    assert not (tmp_path / "o").exists()


# ----------------------------------------------------------------------------- dask


def test_dask_missing_gives_one_clear_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import fails as if not installed
    p = write(tmp_path, GRID)
    out = tmp_path / "out"
    code = cli_main(["sweep", str(p), "--out", str(out), "--executor", "dask", "--address", "x"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "\n" not in err and "cluster" in err and "dask[distributed]" in err
    assert not (out / "sweep.csv").exists()


def test_dask_needs_an_address(tmp_path, capsys):
    pytest.importorskip("distributed")
    p = write(tmp_path, GRID)
    code = cli_main(["sweep", str(p), "--out", str(tmp_path / "o"), "--executor", "dask"])
    assert code == 2 and "--address" in capsys.readouterr().err


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_rows(tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    monkeypatch.setenv("PYTHONPATH", str(ROOT))  # the workers import ctrt_sim
    sw = load_sweep(write(tmp_path, GRID))
    local = run_sweep(sw, tmp_path / "local", workers=2, plots=False)
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        res = run_sweep(sw, tmp_path / "dask", executor="dask", address=cluster.scheduler_address)
        assert len(res.computed) == 6
        # resume works the same way on the cluster
        path = tmp_path / "dask" / "sweep.csv"
        lines = path.read_text().splitlines(keepends=True)
        path.write_text("".join(lines[:-2]))
        again = run_sweep(sw, tmp_path / "dask", executor="dask", address=cluster.scheduler_address)
        assert len(again.computed) == 2 and len(again.reused) == 4
    skip = {"run_time_s"}
    for k, r in local.rows.items():
        d = again.rows[k]
        assert {c: v for c, v in r.items() if c not in skip} == {
            c: v for c, v in d.items() if c not in skip
        }
