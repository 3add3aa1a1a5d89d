"""atomic_write never leaves its temporary behind, even when an interrupt arrives the
moment the temporary exists (the signal is held until its name is known)."""

import os
import signal
import sys
import tempfile
import threading

import pytest

from ctrt_sim.output import writers
from ctrt_sim.output.writers import atomic_write


class Interrupted(BaseException):
    """What the test's signal handler raises (as the CLI's handler raises KeyboardInterrupt)."""


@pytest.fixture
def interrupt_on_sigint():
    def handler(signum, frame):
        raise Interrupted

    old = signal.signal(signal.SIGINT, handler)
    yield
    signal.signal(signal.SIGINT, old)


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("when", ["made", "written"])
def test_an_interrupt_as_the_temporary_is_made_or_written_leaves_nothing(
    tmp_path, monkeypatch, interrupt_on_sigint, when
):
    real = tempfile.mkstemp

    def mkstemp_then_signal(*a, **k):
        made = real(*a, **k)
        if when == "made":  # the signal lands the moment the file exists
            os.kill(os.getpid(), signal.SIGINT)
        return made

    def write(p):
        p.write_text("half")
        os.kill(os.getpid(), signal.SIGINT)
        p.write_text("whole")

    monkeypatch.setattr(writers.tempfile, "mkstemp", mkstemp_then_signal)
    idle = threading.Event()  # another thread, as numpy's: it may take the signal
    other = threading.Thread(target=idle.wait)
    other.start()
    try:
        with pytest.raises(Interrupted):
            atomic_write(tmp_path / "a.txt", write if when == "written" else lambda p: None)
    finally:
        idle.set()
        other.join()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_an_interrupt_held_while_the_temporary_is_made_is_raised_once(
    tmp_path, monkeypatch, interrupt_on_sigint
):
    real, raised = tempfile.mkstemp, []

    def mkstemp_then_signal(*a, **k):
        made = real(*a, **k)
        os.kill(os.getpid(), signal.SIGINT)
        return made

    def handler(signum, frame):
        raised.append(signum)
        raise Interrupted

    signal.signal(signal.SIGINT, handler)
    monkeypatch.setattr(writers.tempfile, "mkstemp", mkstemp_then_signal)
    with pytest.raises(Interrupted) as e:
        atomic_write(tmp_path / "a.txt", lambda p: None)
    assert raised == [signal.SIGINT] and e.value.__context__ is None
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_an_interrupt_as_the_handlers_are_swapped_leaves_both_as_they_were(
    tmp_path, monkeypatch, interrupt_on_sigint
):
    """The interrupt lands just after SIGINT's handler was swapped, before SIGTERM's: it
    is raised, and neither handler stays swapped (a lost Ctrl-C afterwards)."""
    real = signal.signal
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

    def swap_then_interrupt(sig, handler):
        old = real(sig, handler)
        if sig == signal.SIGINT and getattr(handler, "__name__", "") == "<lambda>":
            raise Interrupted  # as the handler in place a moment before would have
        return old

    monkeypatch.setattr(signal, "signal", swap_then_interrupt)
    with pytest.raises(Interrupted):
        atomic_write(tmp_path / "a.txt", lambda p: p.write_text("x"))
    monkeypatch.undo()
    assert {s: signal.getsignal(s) for s in before} == before
    assert list(tmp_path.iterdir()) == []


def test_a_written_file_is_whole_and_the_temporary_gone(tmp_path):
    p = atomic_write(tmp_path / "b.csv", lambda q: q.write_text("x,y\n"))
    assert p.read_text() == "x,y\n" and [f.name for f in tmp_path.iterdir()] == ["b.csv"]


def test_a_folder_in_the_way_is_named_not_the_temporary(tmp_path):
    (tmp_path / "timeseries.csv").mkdir()
    with pytest.raises(OSError) as ei:
        atomic_write(tmp_path / "timeseries.csv", lambda p: p.write_text("t_s\n"))
    assert ei.value.filename == str(tmp_path / "timeseries.csv")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["timeseries.csv"]  # no temporary


def test_a_failure_while_a_run_is_written_is_recorded_before_it_is_raised(tmp_path, monkeypatch):
    """As for an interrupt: summary.json lists only the complete files and says what failed,
    so the folder never holds a run it does not describe."""
    import json

    import ctrt_sim as cs
    from ctrt_sim.output import timeline

    def broken(d, note=None):
        raise RuntimeError("the timeline could not be drawn")

    monkeypatch.setattr(timeline, "build_timeline", broken)
    res = cs.simulate(cs.load_scene("below_release"))
    with pytest.raises(RuntimeError, match="could not be drawn"):
        writers.write_run(res, tmp_path, plot=True)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["stop_reason"] == "error"
    assert summary["error"].startswith("writing timeline.png failed (RuntimeError: the timeline")
    assert "timeline.png" not in summary["files"]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(summary["files"])
