"""What accuracy costs in time, and the speed goals: the studies behind ``ctrt-sim bench``.

:func:`run` runs the goals of :mod:`.goals` (each a ratio measured side by side),
every study of :mod:`.studies` and the sweep scaling of :mod:`.scaling`, and writes
each as a CSV table (headed by the machine, the library versions, the load and the
repeat count), the goals also as a Markdown table, and, where it helps, a log-log plot.
"""

from __future__ import annotations

import csv
import io
import time
from pathlib import Path

from ..output.writers import write_text
from . import commands, goals
from .plots import plot_stepping, plot_work_precision
from .scaling import scaling_benchmark
from .studies import (
    machine_info,
    study_equilibrium,
    study_integrators,
    study_scenes,
    study_stepping,
)

STUDIES = 6


def write_table(path: Path, rows: list[dict], info: dict) -> Path:
    """A CSV of ``rows`` under a ``# key=value, ...`` line describing the machine.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    rows : list of dict
        The table.
    info : dict
        The machine's description (the header line).

    Returns
    -------
    Path
    """
    keys = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    buf.write("# " + ", ".join(f"{k}={v}" for k, v in info.items()) + "\n")
    w = csv.DictWriter(buf, keys, lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    return write_text(path, buf.getvalue())


def _num(v, unit):
    if unit == "s":
        return f"{v * 1e3:.3g} ms" if v < 1 else f"{v:.3g} s"
    return f"{v:.3g}" + (" x" if unit == "x" else "")


def goals_markdown(rows: list[dict], info: dict) -> str:
    """The goal table as Markdown (for the README's Speed section).

    Parameters
    ----------
    rows : list of dict
        From :func:`run_goals`.
    info : dict
        The machine's description.

    Returns
    -------
    str
    """
    head = ", ".join(f"{k} {v}" for k, v in info.items())
    out = [
        f"Measured {head}. Value: median over repeats; spread: smallest to largest repeat.",
        "",
        "| goal | measure | value | spread | target | met | note |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        u = r["unit"]
        tgt = r["target"]
        if tgt != "":
            tgt = ("<= " if r["better"] == "low" else ">= ") + _num(float(tgt), u)
        out.append(
            f"| {r['goal']} | {r['measure']} | {_num(r['value'], u)} | "
            f"{_num(r['lo'], u)} - {_num(r['hi'], u)} | {tgt} | {r['met']} | {r['note']} |"
        )
    return "\n".join(out) + "\n"


def run_goals(quick: bool, repeats: int, log=None) -> list[dict]:
    """Every speed goal of :mod:`.goals`, side by side in this run.

    Parameters
    ----------
    quick : bool
        Smaller cases.
    repeats : int
        Repeats of each timing.
    log : callable, optional
        Told what runs.

    Returns
    -------
    list of dict
    """
    log = log or (lambda s: None)
    heavy = 1 if quick else 2  # runs of seconds each: the GIF, the long push
    rows = []
    for what, fn in (
        ("solve as a process", lambda: goals.goal_solve(repeats)),
        ("one equilibrium", lambda: goals.goal_equilibrium(repeats, quick)),
        ("warm starts", lambda: goals.goal_warm(max(2, repeats // 3))),
        ("100 x output steps", lambda: goals.goal_steps(heavy, quick)),
        ("run with GIF", lambda: goals.goal_animation(heavy, quick)),
        ("the map", lambda: goals.goal_map(quick)),
        (
            "whole commands against a one-figure process",
            lambda: commands.goal_commands(repeats, quick),
        ),
        ("a design", lambda: goals.goal_design(quick)),
    ):
        log(f"  goal: {what}")
        rows += fn()
    return rows


def run(out, quick: bool = False, log=None) -> list[Path]:
    """Run every study into the folder ``out``; returns the files written.

    Parameters
    ----------
    out : str or Path
        Output folder.
    quick : bool
        Fewer tolerances, states and repeats, smaller goals (about a minute).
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
        log(f"study {k}/{STUDIES}: {what} ... ({time.perf_counter() - t0:.0f} s so far)")

    step(1, "the speed goals, side by side")
    gl = run_goals(quick, repeats, log)
    written.append(write_table(out / "goals.csv", gl, info))
    written.append(write_text(out / "goals.md", goals_markdown(gl, info)))
    step(2, "single equilibrium, all methods")
    eq = study_equilibrium(quick, repeats)
    written.append(write_table(out / "equilibrium.csv", eq, info))
    written.append(
        plot_work_precision(
            out / "equilibrium.png", eq, "neo-Hookean equilibrium: work vs precision", info
        )
    )
    step(3, "integrators")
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
    step(4, "time stepping")
    st = study_stepping(quick)
    written.append(write_table(out / "stepping.csv", st, info))
    written.append(plot_stepping(out / "stepping.png", st))
    step(5, "scenes per material")
    written.append(write_table(out / "scenes.csv", study_scenes(3 if quick else 5), info))
    step(6, "sweep scaling, 1 and 2 workers")
    sb = scaling_benchmark(workers=(1, 2), n_points=8 if quick else 12)
    rows = [dict(study="sweep scaling", n_points=sb["n_points"], **r) for r in sb["runs"]]
    written.append(write_table(out / "sweep_scaling.csv", rows, info))
    log(f"done in {time.perf_counter() - t0:.0f} s")
    return written
