"""How a sweep of full pushes scales with the number of worker processes."""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

from .._resources import scenario_path
from ..sweep.run import run_sweep
from ..sweep.spec import load_sweep


def scaling_benchmark(
    workers=(1, 2),
    n_points: int = 12,
    *,
    executor: str = "local",
    address: str | None = None,
    base=None,
) -> dict:
    """How a small sweep scales with the number of workers.

    Runs the same ``n_points`` sweep (the classic quarter push over ``friction.static``,
    no animation) once per entry of ``workers`` in a fresh temporary folder. Returns
    ``{"n_points", "cpu_count", "runs": [{"workers", "wall_s", "point_s" (mean time of
    one point in its worker), "speedup", "efficiency", "load_avg_before"}]}``; speedup is
    against the first entry. Other work on the machine shows up as ``point_s`` growing with
    the number of workers (and in the load average). 10 to 20 s with the defaults on two
    cores.

    Parameters
    ----------
    workers : sequence of int
        The worker counts to compare.
    n_points : int
        Points of the sweep.
    executor : str
        ``local`` or ``dask``.
    address : str, optional
        The Dask scheduler.
    base : str or Path, optional
        The base scene (default: the shipped classic quarter).
    """
    base = Path(base) if base else scenario_path("classic_quarter")
    mus = [round(0.55 + 0.6 * i / max(n_points - 1, 1), 6) for i in range(n_points)]
    runs = []
    with tempfile.TemporaryDirectory(prefix="ctrt-scaling-") as tmp:
        sf = Path(tmp) / "scaling_sweep.toml"
        sf.write_text(
            f'[sweep]\nname = "scaling benchmark"\nbase = {json.dumps(str(base))}\n'
            f'[grid]\n"friction.static" = {json.dumps(mus)}\n"friction.kinetic" = [0.45]\n'
        )
        sweep = load_sweep(sf)
        for w in workers:
            out = Path(tmp) / f"w{w}"
            load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
            t = time.perf_counter()
            r = run_sweep(sweep, out, executor=executor, workers=w, address=address, plots=False)
            wall = time.perf_counter() - t
            per = [float(x["run_time_s"]) for x in r.rows.values()]
            runs.append(
                {
                    "workers": w,
                    "wall_s": wall,
                    "point_s": sum(per) / len(per),
                    "load_avg_before": load,
                }
            )
    for x in runs:
        x["speedup"] = runs[0]["wall_s"] / x["wall_s"]
        x["efficiency"] = x["speedup"] * runs[0]["workers"] / x["workers"]
    return {"n_points": n_points, "cpu_count": os.cpu_count(), "executor": executor, "runs": runs}
