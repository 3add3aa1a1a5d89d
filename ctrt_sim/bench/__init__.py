"""What accuracy costs in time: the work-precision study behind ``ctrt-sim bench``.

:func:`run` runs every study of :mod:`.studies` and the sweep scaling of
:mod:`.scaling`, and writes each as a CSV table (headed by the machine, the
library versions and the repeat count) and, where it helps, a log-log plot.
"""

from __future__ import annotations

import csv
import io
import time
from pathlib import Path

from ..output.writers import write_text
from .plots import plot_stepping, plot_work_precision
from .scaling import scaling_benchmark
from .studies import (
    machine_info,
    study_equilibrium,
    study_integrators,
    study_scenes,
    study_stepping,
)


def write_table(path: Path, rows: list[dict], info: dict) -> Path:
    """A CSV of ``rows`` under a ``# key=value, ...`` line describing the machine."""
    keys = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    buf.write("# " + ", ".join(f"{k}={v}" for k, v in info.items()) + "\n")
    w = csv.DictWriter(buf, keys, lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    return write_text(path, buf.getvalue())


def run(out, quick: bool = False, log=None) -> list[Path]:
    """Run every study into the folder ``out``; returns the files written.

    Parameters
    ----------
    out : str or Path
        Output folder.
    quick : bool
        Fewer tolerances, states and repeats (under a minute).
    log : callable, optional
        ``log(text)`` is told what runs (the CLI prints it).
    """
    log = log or (lambda s: None)
    out = Path(out)
    repeats = 5 if quick else 15
    info = machine_info(repeats)
    t0 = time.perf_counter()
    written = []

    def step(k, what):
        log(f"study {k}/5: {what} ... ({time.perf_counter() - t0:.0f} s so far)")

    step(1, "single equilibrium, all methods")
    eq = study_equilibrium(quick, repeats)
    written.append(write_table(out / "equilibrium.csv", eq, info))
    written.append(
        plot_work_precision(
            out / "equilibrium.png", eq, "neo-Hookean equilibrium: work vs precision", info
        )
    )
    step(2, "integrators")
    it = study_integrators(quick, repeats)
    written.append(write_table(out / "integrators.csv", it, info))
    written.append(
        plot_work_precision(
            out / "integrators.png",
            it,
            "region-2 ODE: integrators",
            info,
            xlabel="achieved relative error of the end state (l1, ln(r_h/r), W_1)",
        )
    )
    step(3, "time stepping")
    st = study_stepping(quick)
    written.append(write_table(out / "stepping.csv", st, info))
    written.append(plot_stepping(out / "stepping.png", st))
    step(4, "scenes per material")
    written.append(write_table(out / "scenes.csv", study_scenes(3 if quick else 5), info))
    step(5, "sweep scaling, 1 and 2 workers")
    sb = scaling_benchmark(workers=(1, 2), n_points=8 if quick else 12)
    rows = [dict(study="sweep scaling", n_points=sb["n_points"], **r) for r in sb["runs"]]
    written.append(write_table(out / "sweep_scaling.csv", rows, info))
    log(f"done in {time.perf_counter() - t0:.0f} s")
    return written
