"""Running a design (in this process, on a local process pool or on Dask) and its files."""

from __future__ import annotations

import csv
import io
import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import CtrtError
from . import tables
from .compute import QUANTILES, SHARE_KEYS, blocks, run_block, solve_block
from .recommend import recommend
from .spec import Design, load_design
from .values import draw_all, truncation_notes

DESIGN_JSON, DESIGN_CSV, DESIGN_PNG = "design.json", "design.csv", "design.png"
DESIGN_FILES = (DESIGN_JSON, DESIGN_CSV, DESIGN_PNG)  # in the order written


@dataclass
class DesignResult:
    """A computed design: its entries, the recommendation and how it was computed."""

    design: Design
    stretches: list
    recommended: dict | None
    reason: str
    sentence: str
    notes: list = field(default_factory=list)
    wall_s: float = 0.0
    workers: int = 1
    warnings: list = field(default_factory=list)

    def method(self) -> dict:
        """How the numbers were obtained (stated in ``design.json``)."""
        errs = [r["interp_rel_error"] for r in self.stretches]
        return {
            "samples": self.design.samples,
            "seed": self.design.seed,
            "samples_shared": "the same samples for every stretch",
            "interpolation": (
                "per stretch one batch solve on a grid in s = sqrt(mu_s - mu_rest), cubic "
                f"spline; bound: spline through every other point against direct solves "
                f"between (relative, T_release and pull), refined below {tables.TOL:g}"
            ),
            "max_interp_rel_error": max(errs) if errs else 0.0,
            "ejection": "the simulator's rule at frozen release tension (least mu_c along r_c "
            "against mu_k), kept on every 8th grid point, linear in s between",
            "variance_share": "share of the variance of log(pull): exact first-order Sobol "
            "index (log pull is additive in log G, log h0, log d and f(mu_s))",
        }

    def to_dict(self) -> dict:
        """``design.json`` as data (JSON-safe: no NaN)."""
        return {
            "design": self.design.name,
            "material": self.design.material.spec(),
            "recommended": self.recommended,
            "reason": self.reason,
            "sentence": self.sentence,
            "stretches": self.stretches,
            "notes": self.notes,
            "method": self.method(),
            "inputs": self.design.inputs(),
        }

    def csv_text(self) -> str:
        """``design.csv``: one row per stretch, the entries flattened."""
        cols = ["r_c", "stretch", "circle_diameter_mm", "mu_rest", "p_hold", "p_release", "p_ok"]
        cols += [f"pull_N_{k}" for k, _ in QUANTILES]
        cols += [f"T_release_N_per_m_{k}" for k, _ in QUANTILES]
        cols += ["ejects", "p_not_realizable", "interp_rel_error"]
        cols += [f"share_{k}" for k in SHARE_KEYS] + ["beyond_model", "note"]
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(cols)
        for r in self.stretches:
            flat = dict(r)
            for key in ("pull_N", "T_release_N_per_m"):
                for k, _ in QUANTILES:
                    flat[f"{key}_{k}"] = (r[key] or {}).get(k)
            for k in SHARE_KEYS:
                flat[f"share_{k}"] = (r["variance_share"] or {}).get(k)
            w.writerow(["" if flat.get(c) is None else _cell(flat[c]) for c in cols])
        return buf.getvalue()

    def write(self, out) -> list[Path]:
        """Write ``design.json``, ``design.csv`` and ``design.png`` into ``out``, each
        whole; those an earlier design left there are removed first, so that the folder
        never mixes two designs' files (an interrupt meanwhile leaves only this one's).

        Parameters
        ----------
        out : str or Path
            The folder (created if needed).

        Returns
        -------
        list of Path
        """
        from ..output.writers import save_figure, write_text
        from .plot import build_design_figure

        out = Path(out)
        text = json.dumps(self.to_dict(), indent=2, allow_nan=False)
        for name in DESIGN_FILES:
            (out / name).unlink(missing_ok=True)
        paths = [write_text(out / DESIGN_JSON, text + "\n")]
        paths.append(write_text(out / DESIGN_CSV, self.csv_text()))
        paths.append(save_figure(build_design_figure(self), out / DESIGN_PNG))
        return paths


def _cell(v):
    return f"{v:.10g}" if isinstance(v, float) else v


def _check_args(workers, executor):
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise CtrtError(f"--workers = {workers!r}: must be a whole number >= 1", key="workers")
    if executor not in ("local", "dask"):
        raise CtrtError(f"--executor {executor!r}: must be local or dask", key="executor")


def _run_tasks(d, parts, executor, workers, address, client, warnings):
    """Every block's entries, by block index: on a local pool of ``workers`` processes,
    or on Dask (at most ``workers`` blocks in flight, or two per worker thread; a block
    that raises is retried, a lost worker's block is run again by the scheduler)."""
    got: dict[int, dict] = {}
    tasks = [(b, {"inputs": d.inputs(), "block": idx}, str(d.path)) for b, idx in enumerate(parts)]
    from ..sweep import executors

    if executor == "dask":
        own = client is None
        client = client or executors.dask_client(address)
        try:
            if own:
                warnings += executors.check_workers(client, address)
            executors.run_dask(
                tasks, client, workers, run_block, got.__setitem__, executors.DASK_RETRIES
            )
        finally:
            if own:
                client.close()
    else:
        n = workers or os.cpu_count() or 1
        executors.run_local(tasks, min(n, len(tasks)), run_block, got.__setitem__)
    for b, idx in enumerate(parts):
        if got.get(b, {}).get("status") != "ok":
            rc = [f"{d.r_c[i]:.6g}" for i in idx]
            rc = ", ".join(rc) if len(rc) <= 4 else ", ".join(rc[:3]) + f", ..., {rc[-1]}"
            raise CtrtError(
                f"{d.path}: the block of {len(idx)} stretches r_c = {rc} failed "
                f"{'on the cluster' if executor == 'dask' else 'locally'}: "
                f"{got.get(b, {}).get('error') or 'no result came back'}"
            )
    return got


def design(
    spec,
    *,
    workers: int | None = None,
    executor: str = "local",
    address: str | None = None,
    client=None,
) -> DesignResult:
    """Which stretch makes the trick work: compute a design.

    Parameters
    ----------
    spec : Design, str or Path
        A design, a design file or the name of a shipped one.
    workers : int, optional
        Local processes (default 1: in this process); with ``dask``, the most blocks in
        flight.
    executor : {"local", "dask"}
        Where the blocks of stretches run.
    address : str, optional
        The Dask scheduler (``executor="dask"``).
    client : distributed.Client, optional
        An existing Dask client (instead of ``address``).

    Returns
    -------
    DesignResult

    Raises
    ------
    SceneError
        A bad design file.
    CtrtError
        Bad ``workers`` or ``executor``, an unreachable cluster, a failed block.
    """
    _check_args(workers, executor)
    d = spec if isinstance(spec, Design) else load_design(spec)
    t = time.perf_counter()
    parts = blocks(len(d.r_c))
    rows: list = [None] * len(d.r_c)
    warnings: list = []
    n_workers = 1
    if executor == "local" and (workers or 1) == 1:
        smp = draw_all(d.values, d.samples, d.seed)
        for idx in parts:
            for i, row in zip(idx, solve_block(d, idx, smp), strict=True):
                rows[i] = row
    else:
        got = _run_tasks(d, parts, executor, workers, address, client, warnings)
        n_workers = workers or 1
        for b, idx in enumerate(parts):
            for i, row in zip(idx, got[b]["rows"], strict=True):
                rows[i] = row
    rec, reason, text = recommend(rows, d)
    notes = truncation_notes(d.values)
    return DesignResult(
        d, rows, rec, reason, text, notes, time.perf_counter() - t, n_workers, warnings
    )
