"""Running a sweep: one point (validate and simulate one scene) and the whole grid."""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import _progress
from ..errors import CannotHoldError, CtrtError, NoEquilibriumError, SceneError
from ..model.equilibrium import release_tension
from ..output.writers import atomic_write, write_text
from ..sim.scene import scene_from_dict
from ..sim.stepper import simulate
from . import executors
from .spec import MAP_CSV, MAP_PNG, RESULT_COLUMNS, SUMMARY_JSON, SWEEP_CSV, SWEEP_PNG, Sweep, cell
from .table import Table


@dataclass
class SweepRun:
    """What :func:`run_sweep` did: ``rows`` (key -> CSV row dict, as strings), the keys
    computed now and those found already done in the CSV."""

    sweep: Sweep
    out: Path
    rows: dict = field(default_factory=dict)
    computed: list = field(default_factory=list)
    skipped: list = field(default_factory=list)
    wall_s: float = 0.0
    written: list = field(default_factory=list)
    map_seconds: dict = field(default_factory=dict)
    map_wall_s: float = 0.0
    map_workers: int = 1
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
    """Run the grid of ``sweep`` into ``out`` (resuming from ``out/sweep.csv``) and, with
    a ``[map]``, the map.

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
    if sweep.keys:
        _run_grid(sweep, out, res, executor, workers, address, client, run)
        if plots:
            from .plot import plot_sweep  # matplotlib only when plotting

            rows = list(res.rows.values())
            res.written.append(atomic_write(out / SWEEP_PNG, lambda p: plot_sweep(sweep, rows, p)))
    if sweep.map is not None:
        from .map import compute_map, write_map_csv
        from .map_plot import plot_map

        # the map shares its r_c columns among local processes, like the grid's points (on
        # Dask too it runs here: one map is seconds of work, not worth shipping out)
        local = workers or os.cpu_count() or 1
        m = compute_map(sweep.map, workers=local if executor == "local" else 1)
        res.map_seconds = dict(m.seconds)
        res.map_wall_s, res.map_workers = m.wall_s, m.workers
        res.written.append(atomic_write(out / MAP_CSV, lambda p: write_map_csv(m, p)))
        res.written.append(atomic_write(out / MAP_PNG, lambda p: plot_map(m, p)))
    res.wall_s = time.perf_counter() - t0
    res.written.append(write_text(out / SUMMARY_JSON, json.dumps(_summary(res), indent=2)))
    return res


def _run_grid(sweep, out, res, executor, workers, address, client, run):
    """The grid points not yet in ``out/sweep.csv``, each appended as it finishes."""
    table = Table(out / SWEEP_CSV, sweep.columns)
    table.read()  # a CSV of another sweep stops here, before anything is written
    points = sweep.points()
    keys = [tuple(cell(v) for v in p) for p in points]
    todo = [
        (k, sweep.point_scene(p), f"{sweep.path} [{sweep.label(p)}]")
        for k, p in zip(keys, points, strict=True)
        if k not in table.rows
    ]
    res.skipped = [k for k in keys if k in table.rows]
    own_client = bool(todo) and executor == "dask" and client is None
    if own_client:
        client = executors.dask_client(address)
    bar = _progress.bar(sweep.name, len(todo), "points")
    failed = [0]

    def record(key, r):
        res.computed.append(key)
        table.append(key, r)
        failed[0] += r.get("status") != "ok"
        bar.update(note=f"{failed[0]} failed" if failed[0] else "")

    try:
        if todo and executor == "dask":
            if own_client:
                res.warnings += executors.check_workers(client, address)
            table.open()
            executors.run_dask(todo, client, workers, run, record)
        elif todo:
            table.open()
            executors.run_local(todo, min(workers or os.cpu_count() or 1, len(todo)), run, record)
    finally:
        bar.close()
        table.close()
        if own_client:
            client.close()
    table.rewrite(keys)
    res.rows = {k: table.rows[k] for k in keys}
    res.written.append(table.path)


def _summary(res: SweepRun) -> dict:
    sw = res.sweep
    status: dict[str, int] = {}
    for r in res.rows.values():
        status[r["status"]] = status.get(r["status"], 0) + 1
    return {
        "sweep": sw.name,
        "file": str(sw.path),
        "base": None if sw.base_path is None else str(sw.base_path),
        "grid": {k: [cell(v) for v in vals] for k, vals in zip(sw.keys, sw.values, strict=True)},
        "n_points": len(res.rows),
        "status": status,
        "computed_now": len(res.computed),
        "already_done": len(res.skipped),
        "map_seconds": res.map_seconds,
        "map_wall_s": res.map_wall_s,
        "map_workers": res.map_workers,
        "wall_time_s": res.wall_s,
    }
