"""What users wait for around the solvers: whole commands, as processes, against a fresh
process that imports matplotlib and saves one figure (the least a picture costs).

Rows as in :mod:`.goals` (``{goal, measure, value, unit, target, ...}``), measured side
by side: the baseline and each command alternate, repeat by repeat, and a ratio is the
median of the repeat ratios.

7. ``sweep will_it_work_sweep`` (the shipped map, 100 x 100 x 4) at most 4 x the baseline.
8. ``figures`` (the paper's figure set) at most 10 x the baseline.
9. the 300 x 300 x 4 map, end to end: 2 workers at most 1/1.75 of the time of 1.
10. (full bench only) a 1000 x 1000 map, per material.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .._resources import scenario_path
from ..sweep.map_spec import material_label
from .goals import _ratios, _row

SWEEP_TARGET = 4.0  # `ctrt-sim sweep will_it_work_sweep` / one-figure process
FIGURES_TARGET = 10.0  # `ctrt-sim figures` / one-figure process
SCALING_TARGET = 1.75  # the 300 x 300 x 4 map: 1 worker / 2 workers, end to end
BASELINE = (
    "from matplotlib.figure import Figure; from matplotlib.backends.backend_agg import "
    "FigureCanvasAgg; import sys; f = Figure(); FigureCanvasAgg(f); f.savefig(sys.argv[1])"
)


def _timed(args) -> float:
    """Seconds of one process ``python args`` (it must succeed)."""
    t = time.perf_counter()
    subprocess.run([sys.executable, *args], capture_output=True, check=True)
    return time.perf_counter() - t


def map_sweep_file(folder: Path, n: int) -> Path:
    """The shipped will-it-work sweep with an ``n`` x ``n`` grid, written into ``folder``.

    Parameters
    ----------
    folder : Path
        Where to write it.
    n : int
        Points along ``r_c`` and along ``mu_s``.

    Returns
    -------
    Path
    """
    text = Path(scenario_path("will_it_work_sweep.toml")).read_text()
    text = re.sub(r"num = \d+", f"num = {n}", text)
    p = folder / f"map{n}_sweep.toml"
    p.write_text(text)
    return p


def goal_commands(repeats: int, quick: bool) -> list[dict]:
    """Goals 7-9 (and 10 without ``quick``): whole commands against the baseline.

    Parameters
    ----------
    repeats : int
        Interleaved repeats of the short commands (the figure set and the large map run
        fewer: they take tens of seconds each).
    quick : bool
        Skip the 1000 x 1000 map, and scale a 150 x 150 map instead of 300 x 300.

    Returns
    -------
    list of dict
    """
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        base = ["-c", BASELINE, str(tmp / "one.png")]
        sweep = ["-m", "ctrt_sim", "sweep", "will_it_work_sweep", "--out", str(tmp / "w")]
        figs = ["-m", "ctrt_sim", "figures", "--out", str(tmp / "f")]
        _timed(base), _timed(sweep)  # warm the disk caches
        heavy = 1 if quick else max(2, repeats // 5)
        b, s, f = [], [], []
        for k in range(max(repeats // 3, heavy, 1)):
            b.append(_timed(base))
            s.append(_timed(sweep))
            if k < heavy:
                f.append(_timed(figs))
        rows = [
            _row("7-8 baseline", "one-figure matplotlib process (the baseline)", b, "s"),
            _row("7 sweep", "ctrt-sim sweep will_it_work_sweep (every core), process", s, "s"),
            _row("7 sweep", "sweep / baseline", _ratios(s, b), "x", SWEEP_TARGET),
            _row("8 figures", "ctrt-sim figures (every core), process", f, "s"),
            _row("8 figures", "figures / baseline", _ratios(f, b[: len(f)]), "x", FIGURES_TARGET),
        ]
        rows += _scaling(tmp, heavy, 150 if quick else 300)
        if not quick:
            rows += _big_map(tmp)
    return rows


def _scaling(tmp: Path, repeats: int, n: int = 300) -> list[dict]:
    """Goal 9: ``ctrt-sim sweep`` on the ``n x n x 4`` map (the goal: 300; ``--quick``
    150), ``--workers 1`` and ``2``."""
    spec = map_sweep_file(tmp, n)
    runs = {1: [], 2: []}
    for _ in range(repeats):
        for w in (1, 2):
            out = tmp / f"m300_{w}"
            runs[w].append(
                _timed(
                    ["-m", "ctrt_sim", "sweep", str(spec), "--workers", str(w), "--out", str(out)]
                )
            )
    return [
        _row("9 map scaling", f"{n} x {n} x 4 map, --workers 1, process", runs[1], "s"),
        _row("9 map scaling", f"{n} x {n} x 4 map, --workers 2, process", runs[2], "s"),
        _row(
            "9 map scaling",
            "1 worker / 2 workers (speedup)",
            _ratios(runs[1], runs[2]),
            "x",
            SCALING_TARGET,
            better="high",
        ),
    ]


def _big_map(tmp: Path) -> list[dict]:
    """Goal 10 (reported): a 1000 x 1000 map of each material of the shipped map, one
    material a command (a map holds at most a million points), on every core."""
    from ..sweep.spec import load_sweep

    rows = []
    for model, params in load_sweep(scenario_path("will_it_work_sweep.toml")).map.materials:
        label = material_label(model, params)
        p = tmp / "map1000_sweep.toml"
        p.write_text(
            f'[sweep]\nname = "1000 x 1000 {label}"\n[map]\n'
            "r_c = { from = 0.1, to = 0.7, num = 1000 }\n"
            "mu_s = { from = 0.2, to = 1.4, num = 1000 }\n"
            f'materials = ["{label}"]\n'
        )
        wall = _timed(["-m", "ctrt_sim", "sweep", str(p), "--out", str(tmp / "m1000")])
        rows.append(
            _row("10 big map", f"1000 x 1000 map of {label}, every core, process", [wall], "s")
        )
    return rows
