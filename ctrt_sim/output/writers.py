"""Writing files: every file the package writes goes through :func:`atomic_write`.

A file is written under a hidden temporary name in its folder and moved into
place, so an interrupted run never leaves a half-written file (nor the temporary).

A run folder holds one run (:func:`write_run_files`): ``summary.json`` is written
last and lists every file the run wrote (``"files"``, names relative to the folder,
``summary.json`` included), so its presence says the files it lists are complete.
Files that an earlier run listed in the folder's ``summary.json`` and this run did
not write are removed (they would describe another run); nothing else in the
folder is touched, and a ``summary.json`` that cannot be read as a ctrt-sim
summary with a file list protects everything: nothing is removed. An interrupt
(``KeyboardInterrupt``) while the files are written stops the writing;
``summary.json`` is then written with ``stop_reason = "interrupted"``, lists only
the files that were completed, and :class:`RunInterrupted` says what was kept. Any
other error while a file is written (a full disk, a figure that cannot be drawn) is
recorded the same way, with ``stop_reason = "error"`` and the error, before it is raised.
"""

from __future__ import annotations

import dataclasses
import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from ..sim.kinds import StopReason

SUMMARY = "summary.json"


def atomic_write(path, write) -> Path:
    """Call ``write(tmp_path)`` and move the result to ``path``; returns ``path``.

    The temporary file keeps the real extension (writers pick the format by it).
    On any failure the temporary file is removed and the error re-raised (an error in
    moving it names ``path``: e.g. a folder of that name is in the way).

    Parameters
    ----------
    path : str or Path
        The file to write.
    write : callable
        ``write(tmp_path)`` writes the content.

    Returns
    -------
    Path
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp, pending = None, []
    held = _defer_interrupts(pending)  # none can fall between making it and knowing it
    try:
        fd, tmp = tempfile.mkstemp(
            prefix=f".{path.stem}.part-", suffix=path.suffix, dir=path.parent
        )
        os.close(fd)
        held, back = None, held
        _let_interrupts(back, pending)  # (one that came meanwhile is raised here, once)
        write(Path(tmp))
        os.chmod(tmp, 0o644)
        try:
            os.replace(tmp, path)
        except OSError as e:  # (named after the file asked for, not the temporary)
            raise OSError(e.errno, e.strerror, str(path)) from e
    except BaseException:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        if held is not None:  # (an interrupt that came meanwhile wins over the error)
            _let_interrupts(held, pending)
        raise
    return path


def _defer_interrupts(pending: list):
    """Hold SIGINT and SIGTERM back: their handlers only note the signal in ``pending``
    (a signal reaches Python between any two of its steps, and blocking it for this
    thread does not stop another thread from taking it, so it is held at the handler).
    Returns the handlers to put back with :func:`_let_interrupts`, or None where
    handlers cannot be set (not the main thread)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return None
    old = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    if None in old.values():  # a handler set outside Python: it could not be put back
        return None
    try:
        for sig in old:
            signal.signal(sig, lambda signum, frame: pending.append(signum))
    except BaseException:  # one came before both were held: both as they were
        _let_interrupts(old, [])
        raise
    return old


def _let_interrupts(old, pending: list) -> None:
    """Put the handlers ``old`` back and pass the first deferred signal to its own
    handler (ctrt-sim's raise ``KeyboardInterrupt``; the default one of SIGTERM ends the
    process)."""
    import signal

    if old is None:
        return
    for sig, handler in old.items():
        signal.signal(sig, handler)
    if pending:
        handler = old[pending[0]]
        if callable(handler):
            handler(pending[0], None)
        elif handler == signal.SIG_DFL:
            signal.raise_signal(pending[0])


def write_text(path, text: str) -> Path:
    """Write ``text`` atomically.

    Parameters
    ----------
    path : str or Path
        The file.
    text : str
        Its content.

    Returns
    -------
    Path
    """
    return atomic_write(path, lambda p: p.write_text(text))


def save_figure(fig, path, dpi: int = 120) -> Path:
    """Save a matplotlib figure atomically (the format from the extension).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or Path
        The file (``.png`` ...).
    dpi : int
        Resolution.

    Returns
    -------
    Path
    """
    return atomic_write(path, lambda p: fig.savefig(p, dpi=dpi))


def summary_json(res, files: list[str] | None = None) -> str:
    """Deterministic JSON text of the run summary (same scene -> same bytes).

    Parameters
    ----------
    res : Result
        The run.
    files : list of str, optional
        The files the run wrote (stored as ``"files"``).

    Returns
    -------
    str
    """
    return json.dumps(res.summary(files), indent=2, allow_nan=False) + "\n"


def write_run(res, out, plot: bool = False) -> list[Path]:
    """Write everything a run produces into ``out``; returns the paths written.

    Parameters
    ----------
    res : Result
        A finished run.
    out : str or Path
        The output folder.
    plot : bool
        Also write ``timeline.png``.

    Returns
    -------
    list of Path
        ``summary.json`` last (it lists them). Files that an earlier run's
        ``summary.json`` in ``out`` listed and this run did not write are removed, so
        the folder never mixes two runs; nothing else there is touched.
    """
    return write_run_files(res, out, plot).written


@dataclass
class Earlier:
    """What an earlier run left in a folder, read from its ``summary.json``.

    Attributes
    ----------
    files : list of str
        The files it listed (plain names, ``summary.json`` left out).
    scene : str or None
        Its scene's name.
    why_not : str or None
        Why an existing ``summary.json`` was not trusted (then ``files`` is empty).
    """

    files: list[str] = field(default_factory=list)
    scene: str | None = None
    why_not: str | None = None


@dataclass
class RunFiles:
    """What writing a run did to its folder.

    Attributes
    ----------
    folder : Path
        The run folder.
    written : list of Path
        The complete files this run wrote, ``summary.json`` last (when written).
    not_written : list of str
        Files the run was to write but did not complete (it was interrupted).
    removed : list of str
        Files an earlier run listed, which this run did not write, removed.
    earlier : Earlier
        What the folder's earlier ``summary.json`` said.
    interrupted : bool
        Whether an interrupt stopped the writing.
    notes : list of str
        What the animation could not draw as the scene gives it (see
        :func:`ctrt_sim.output.render.render_animation`).
    """

    folder: Path
    written: list[Path] = field(default_factory=list)
    not_written: list[str] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    earlier: Earlier = field(default_factory=Earlier)
    interrupted: bool = False


class RunInterrupted(KeyboardInterrupt):
    """An interrupt while a run's files were written; ``files`` (:class:`RunFiles`) says
    which files were kept (complete) and which were not written."""

    def __init__(self, files: RunFiles):
        super().__init__("interrupted while writing the run's files")
        self.files = files


def _plain(name) -> bool:
    return isinstance(name, str) and name not in (".", "..") and Path(name).parts == (name,)


def earlier_run(out) -> Earlier:
    """What the ``summary.json`` already in folder ``out`` lists (nothing if none).

    Parameters
    ----------
    out : str or Path
        The run folder.

    Returns
    -------
    Earlier
        A file that is not JSON, not a ctrt-sim summary, has no ``"files"`` list or
        lists anything but plain file names is not trusted: ``why_not`` says why.
    """
    p = Path(out) / SUMMARY
    if not p.is_file():
        return Earlier()
    try:
        d = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return Earlier(why_not="cannot be read as JSON")
    files = d.get("files") if isinstance(d, dict) else None
    if not (isinstance(d, dict) and "inputs" in d and "stop_reason" in d):
        return Earlier(why_not="is not a ctrt-sim summary")
    if not isinstance(files, list) or not all(_plain(n) for n in files):
        return Earlier(why_not="has no list of plain file names (an older ctrt-sim wrote it?)")
    scene = d.get("scene") if isinstance(d.get("scene"), str) else None
    return Earlier([n for n in files if n != SUMMARY], scene)


def _plan(res, plot: bool, notes: list) -> list[tuple[str, object]]:
    """The files a run writes besides ``summary.json``, in order: ``(name, write(tmp))``;
    the animation's notes are appended to ``notes``."""
    sc = res.scene
    plan = [(sc.output.csv if sc.output else "timeseries.csv", res.to_csv)]
    if sc.output and sc.output.animation and not res.error:
        from .render import render_animation  # only scenes that ask for it pay for matplotlib

        def movie(p):
            notes.extend(render_animation(res, p, fps=sc.output.fps) or ())

        plan.append((sc.output.animation, movie))
    if plot:
        from .timeline import build_timeline, timeline_data

        plan.append(("timeline.png", lambda p: save_figure(build_timeline(timeline_data(res)), p)))
    return plan


def _remove_stale(out: Path, earlier: Earlier, keep: list[str]) -> list[str]:
    """Remove the files ``earlier`` listed that are not in ``keep``; the names removed."""
    removed = []
    for name in earlier.files:
        p = out / name
        if name in keep or not (p.is_file() or p.is_symlink()):
            continue
        try:
            p.unlink()
        except OSError:
            continue  # left in place; not claimed as removed
        removed.append(name)
    return removed


def _interrupted(res, at: str, failure: Exception | None = None):
    """The run as its summary records it when writing ``at`` was interrupted (or failed,
    with ``failure``)."""
    before = f"the simulation had {'stopped early: ' + res.error if res.error else 'finished'}"
    if not res.error:
        before += f" ({StopReason(res.stop_reason).words})"
    if failure is not None:
        what = f"writing {at} failed ({type(failure).__name__}: {failure})"
        return dataclasses.replace(res, stop_reason=StopReason.ERROR, error=f"{what}; {before}")
    return dataclasses.replace(
        res, stop_reason=StopReason.INTERRUPTED, error=f"interrupted while writing {at}; {before}"
    )


def write_run_files(res, out, plot: bool = False) -> RunFiles:
    """Write a run into folder ``out`` by the folder rule (see the module's docstring).

    Parameters
    ----------
    res : Result
        A finished run.
    out : str or Path
        The run folder (created if needed).
    plot : bool
        Also write ``timeline.png``.

    Returns
    -------
    RunFiles
        What was written and what was removed.

    Raises
    ------
    RunInterrupted
        A ``KeyboardInterrupt`` arrived while the files were written; what was
        kept is recorded (``summary.json`` marked ``"interrupted"``) before it is raised.
    """
    out = Path(out)
    rf = RunFiles(out, earlier=earlier_run(out))
    plan, stopped, failure = _plan(res, plot, rf.notes), None, None
    try:
        for name, write in plan:
            stopped = name
            rf.written.append(atomic_write(out / name, write))
        stopped = None
    except KeyboardInterrupt:
        rf.interrupted = True
    except Exception as err:  # the folder still says what it holds; then the error goes on
        failure = err
    names = [p.name for p in rf.written]
    rf.not_written = [n for n, _ in plan if n not in names]
    rf.removed = _remove_stale(out, rf.earlier, names)
    last = _interrupted(res, stopped or SUMMARY, failure)
    for attempt in ((res,) if stopped is None else ()) + (last,):
        try:
            rf.written.append(write_text(out / SUMMARY, summary_json(attempt, names + [SUMMARY])))
            break
        except KeyboardInterrupt:
            rf.interrupted = True
    else:  # the interrupted summary was interrupted too: no earlier summary may stay
        if rf.earlier.why_not is None:
            (out / SUMMARY).unlink(missing_ok=True)
        rf.not_written.append(SUMMARY)
    if rf.interrupted:
        raise RunInterrupted(rf)
    if failure is not None:
        raise failure
    return rf
