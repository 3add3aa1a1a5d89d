"""Running a sweep: one point (validate and simulate one scene) and the whole grid."""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import _progress
from .._version import __version__
from ..errors import CannotHoldError, CtrtError, NoEquilibriumError, SceneError
from ..model.equilibrium import release_tension
from ..output.writers import atomic_write, write_text
from ..sim.kinds import StopReason
from ..sim.scene import scene_from_dict
from ..sim.stepper import simulate
from . import executors, reuse
from ._signals import sigterm_as_interrupt
from .spec import MAP_CSV, MAP_PNG, RESULT_COLUMNS, SUMMARY_JSON, SWEEP_CSV, SWEEP_PNG, Sweep, cell
from .table import Table


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C (or SIGTERM) during :func:`run_sweep`; ``run`` (a :class:`SweepRun`) says
    what was kept: ``sweep.csv`` holds whole rows only and a re-run resumes from them."""

    def __init__(self, run):
        super().__init__()
        self.run = run


@dataclass
class SweepRun:
    """What :func:`run_sweep` did: ``rows`` (key -> CSV row dict, as strings, as on disk),
    the keys ``computed`` now and ``reused``, ``why`` each computed point was (key ->
    reason), the old rows ``set_aside`` (reason -> count) into ``stale``, and whether it
    was ``interrupted`` (then ``stage`` says where: ``prepare``, ``grid``, ``plot`` or
    ``map``)."""

    sweep: Sweep
    out: Path
    rows: dict = field(default_factory=dict)
    computed: list = field(default_factory=list)
    reused: list = field(default_factory=list)
    why: dict = field(default_factory=dict)
    set_aside: dict = field(default_factory=dict)
    stale: Path | None = None
    damaged: int = 0
    n_points: int = 0
    interrupted: bool = False
    stage: str = "prepare"
    wall_s: float = 0.0
    written: list = field(default_factory=list)
    map_seconds: dict = field(default_factory=dict)
    map_wall_s: float = 0.0
    map_workers: int = 1
    map_executor: str = "local"
    warnings: list = field(default_factory=list)


def run_point(scene_dict: dict, source: str) -> dict:
    """Validate and simulate one point; never raises. Returns the result columns.

    Parameters
    ----------
    scene_dict : dict
        The point's scene.
    source : str
        Named in messages.

    Returns
    -------
    dict
        The result columns of :data:`RESULT_COLUMNS`.
    """
    t0 = time.perf_counter()
    row = dict.fromkeys(RESULT_COLUMNS)
    try:
        _simulate_point(scene_dict, source, row)
    except Exception as e:  # a bug or a solver failure must not stop the sweep
        row.update(status="error", error=f"{type(e).__name__}: {e}")
    row["run_time_s"] = time.perf_counter() - t0
    if row["error"]:
        row["error"] = " ".join(str(row["error"]).split())  # one line: one CSV line per row
    return row


def _simulate_point(scene_dict, source, row):
    try:
        sc = scene_from_dict(scene_dict, source=source)
    except SceneError as e:
        row.update(status="invalid", error=str(e))
        return
    row["push_peak_T0"] = sc.push.peak
    try:
        T_rel = release_tension(sc.r_c, sc.mu_s, material=sc.material, r_m=sc.r_m, rtol=sc.rtol)
        row["holds_at_rest"] = True
        row["release_tension_T0"] = T_rel
        if sc.units:
            row["release_tension_N_per_m"] = T_rel * sc.units.T0_N_per_m
    except CannotHoldError:
        row["holds_at_rest"] = False
    except NoEquilibriumError:  # holds at rest, but the release state is not realizable
        row["holds_at_rest"] = True
    res = simulate(sc)
    rel, ej = res.first("slip_start"), res.first("ejection")
    row.update(
        released=rel is not None,
        release_t_s=None if rel is None else rel.t,
        release_T_ext_T0=None if rel is None else rel.T_ext,
        ejected=res.ejected,
        ejection_t_s=None if ej is None else ej.t,
        ejection_r_c=None if ej is None else ej.r_c,
        n_events=len(res.events),
        stop_reason=res.stop_reason,
    )
    if res.error:
        row.update(status="error", error=res.error)
    else:
        row["status"] = "ok"


def run_sweep(
    sweep: Sweep,
    out,
    *,
    executor: str = "local",
    workers: int | None = None,
    address: str | None = None,
    client=None,
    plots: bool = True,
    run=run_point,
) -> SweepRun:
    """Run the grid of ``sweep`` into ``out`` (reusing the rows of ``out/sweep.csv`` whose
    input is unchanged, see :mod:`ctrt_sim.sweep.reuse`) and, with a ``[map]``, the map.

    Every other file the sweep writes is removed first and written afresh. Ctrl-C or
    SIGTERM stops the sweep: ``sweep.csv`` keeps the finished points (whole lines),
    ``sweep_summary.json`` says ``"interrupted": true``, and a re-run resumes.

    Parameters
    ----------
    sweep : Sweep
        From :func:`ctrt_sim.sweep.load_sweep`.
    out : str or Path
        Output folder.
    executor : {"local", "dask"}
        Where the points run.
    workers : int, optional
        Local processes (default: all cores), or the most points in flight on Dask.
        A large map shares its ``r_c`` columns among the local processes too.
    address : str, optional
        Dask scheduler address (executor ``dask``).
    client : distributed.Client, optional
        An existing Dask client instead of ``address``.
    plots : bool
        Write ``sweep.png``.
    run : callable
        ``run(scene_dict, source) -> row`` (default :func:`run_point`).

    Returns
    -------
    SweepRun

    Raises
    ------
    CtrtError
        Bad ``workers`` or ``executor``, an unreachable cluster, or a CSV of another sweep.
    SweepInterrupted
        Ctrl-C or SIGTERM (a :class:`KeyboardInterrupt`); its ``run`` says what was kept.
    """
    out = Path(out)
    t0 = time.perf_counter()
    res = SweepRun(sweep, out)
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise CtrtError(f"--workers = {workers!r}: must be a whole number >= 1", key="workers")
    if executor not in ("local", "dask"):
        raise CtrtError(f"--executor {executor!r}: must be local or dask", key="executor")
    with sigterm_as_interrupt():
        try:
            _run(sweep, out, res, executor, workers, address, client, plots, run)
        except KeyboardInterrupt:
            res.interrupted = True
            res.wall_s = time.perf_counter() - t0
            if res.stage != "prepare":  # old outputs are gone: say what is there now
                res.rows = _disk_rows(res)
                res.written.append(_write_summary(res, res.rows))
            raise SweepInterrupted(res) from None
    res.wall_s = time.perf_counter() - t0
    res.written.append(_write_summary(res, _disk_rows(res)))
    return res


def _run(sweep, out, res, executor, workers, address, client, plots, run):
    table = pl = None
    if sweep.keys:
        table = Table(out / SWEEP_CSV, sweep.keys)
        table.read()  # a CSV of another sweep stops here, before anything is written
        pl = reuse.plan(sweep, table)
    # one connection for the grid and the map, made before any file is touched
    own = executor == "dask" and client is None and (bool(pl and pl.todo) or sweep.map is not None)
    if own:
        client = executors.dask_client(address)
    try:
        if own:
            res.warnings += executors.check_workers(client, address)
        _run_files(sweep, out, res, table, pl, executor, workers, client, plots, run)
    finally:
        if own:
            client.close()


def _run_files(sweep, out, res, table, pl, executor, workers, client, plots, run):
    for name, mine in (
        (SUMMARY_JSON, True),
        (SWEEP_PNG, bool(sweep.keys)),
        (MAP_CSV, sweep.map is not None),
        (MAP_PNG, sweep.map is not None),
    ):
        if mine:  # nothing of an earlier run survives to look like this one's
            (out / name).unlink(missing_ok=True)
    if sweep.keys:
        from .._pool import Meanwhile
        from .map_plot import prepare  # matplotlib, imported while the points run

        ahead = Meanwhile(prepare if plots else None)
        _run_grid(sweep, res, table, pl, executor, workers, client, run)
        ahead.join()
        if plots:
            from .plot import plot_sweep  # matplotlib only when plotting

            res.stage = "plot"
            rows = list(res.rows.values())
            res.written.append(atomic_write(out / SWEEP_PNG, lambda p: plot_sweep(sweep, rows, p)))
    if sweep.map is not None:
        from .map import compute_map, write_map_csv
        from .map_plot import map_png, prepare

        res.stage = "map"
        # locally the map shares its r_c columns among processes, like the grid's points;
        # on Dask its chunks of columns go to the cluster's workers. map.png is drawn here
        # once the cells are solved, while a local pool formats map.csv; both written after
        local = workers or os.cpu_count() or 1
        on_dask = client if executor == "dask" else None
        png = []
        m = compute_map(
            sweep.map,
            workers=local,
            client=on_dask,
            meanwhile=prepare,
            then=lambda m: png.append(map_png(m)),
        )
        res.map_seconds = dict(m.seconds)
        res.map_wall_s, res.map_workers, res.map_executor = m.wall_s, m.workers, m.executor
        res.written.append(atomic_write(out / MAP_CSV, lambda p: write_map_csv(m, p)))
        res.written.append(atomic_write(out / MAP_PNG, lambda p: p.write_bytes(png[0])))
    res.stage = "done"


def _run_grid(sweep, res, table, pl, executor, workers, client, run):
    """The grid points not reused from ``sweep.csv``, each appended as it finishes."""
    res.n_points, res.reused, res.why = len(pl.keys), pl.reused, pl.why
    res.set_aside, res.damaged = pl.set_aside, table.damaged
    res.rows = {k: table.rows[k] for k in pl.reused}
    res.stale = reuse.set_aside(pl, table, res.out)
    if res.stale is not None:
        res.written.append(res.stale)
    res.stage = "grid"  # from here sweep.csv holds only rows of this grid's inputs
    todo = pl.todo
    bar = _progress.bar(sweep.name, len(todo), "points")
    failed = [0]

    def record(key, r):
        res.rows[key] = table.append(key, r, pl.digests[key])
        res.computed.append(key)
        failed[0] += r.get("status") != "ok"
        bar.update(note=f"{failed[0]} failed" if failed[0] else "")

    try:
        if todo and executor == "dask":
            table.open()
            executors.run_dask(todo, client, workers, run, record)
        elif todo:
            table.open()
            executors.run_local(todo, min(workers or os.cpu_count() or 1, len(todo)), run, record)
    finally:
        bar.close()
        table.close()
    table.rewrite(pl.keys)
    res.rows = {k: table.rows[k] for k in pl.keys}
    res.written.append(table.path)


def _disk_rows(res: SweepRun) -> dict:
    """The rows of ``sweep.csv`` as they are on disk (what the summary counts)."""
    if not res.sweep.keys:
        return {}
    table = Table(res.out / SWEEP_CSV, res.sweep.keys)
    table.read()
    return table.rows


def _write_summary(res: SweepRun, rows: dict) -> Path:
    """``sweep_summary.json``: its counts are those of ``rows``, the rows on disk."""
    return write_text(res.out / SUMMARY_JSON, json.dumps(_summary(res, rows), indent=2))


def _count(values) -> dict[str, int]:
    out: dict[str, int] = {}
    for v in values:
        out[v] = out.get(v, 0) + 1
    return dict(sorted(out.items()))


def _summary(res: SweepRun, rows: dict) -> dict:
    sw = res.sweep
    reused = set(res.reused)
    now = [k for k in rows if k not in reused]
    return {
        "sweep": sw.name,
        "file": str(sw.path),
        "base": None if sw.base_path is None else str(sw.base_path),
        "ctrt_sim": __version__,
        "grid": {k: [cell(v) for v in vals] for k, vals in zip(sw.keys, sw.values, strict=True)},
        StopReason.INTERRUPTED.value: res.interrupted,  # "interrupted": true or false
        "n_points": res.n_points,
        "n_rows": len(rows),
        "remaining": res.n_points - len(rows),
        "status": _count(r["status"] for r in rows.values()),
        "reused": len(rows) - len(now),
        "computed_now": len(now),
        "computed_because": _count(res.why.get(k, reuse.NEW) for k in now),
        "set_aside": res.set_aside,
        "set_aside_file": None if res.stale is None else str(res.stale),
        "torn_lines_dropped": res.damaged,
        "map_seconds": res.map_seconds,
        "map_wall_s": res.map_wall_s,
        "map_workers": res.map_workers,
        "map_executor": res.map_executor,
        "wall_time_s": res.wall_s,
    }
