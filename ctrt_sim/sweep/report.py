"""The words ``ctrt-sim sweep`` shows: pure functions of a :class:`SweepRun`."""

from __future__ import annotations

from .reuse import NEW, UNDIGESTED
from .spec import STALE_CSV, SWEEP_CSV


def _count(values) -> dict[str, int]:
    out: dict[str, int] = {}
    for v in values:
        out[v] = out.get(v, 0) + 1
    return out


def grid_line(res, where: str) -> str:
    """One line: the points, how many were reused and computed and why, what was set aside.

    Parameters
    ----------
    res : SweepRun
        A finished sweep with a ``[grid]``.
    where : str
        Where the points ran (``locally``, ``on Dask``).

    Returns
    -------
    str
        E.g. ``"q: 12 points: 8 reused, 4 computed locally (4 input changed); 6 old rows
        moved to sweep.stale.csv (4 input changed, 2 no longer in the grid): 12 ok"``.
    """
    why = _count(res.why.get(k, NEW) for k in res.computed)
    because = ", ".join(f"{n} {w}" if w != UNDIGESTED else w for w, n in sorted(why.items()))
    text = (
        f"{res.sweep.name}: {res.n_points} point{'s' * (res.n_points != 1)}: "
        f"{len(res.reused)} reused, "
        f"{len(res.computed)} computed {where}" + (f" ({because})" if because else "")
    )
    if UNDIGESTED in res.set_aside:
        text += (
            f"; the old {SWEEP_CSV} ({res.set_aside[UNDIGESTED]} rows, no input digests) was "
            f"not reused and is now {STALE_CSV}"
        )
    aside = {w: n for w, n in res.set_aside.items() if w != UNDIGESTED}
    if aside:
        n = sum(aside.values())
        text += (
            f"; {n} old row{'s' * (n != 1)} moved to {STALE_CSV} ("
            + ", ".join(f"{k} {w}" for w, k in sorted(aside.items()))
            + ")"
        )
    if res.damaged:
        text += f"; {res.damaged} torn line{'s' * (res.damaged != 1)} dropped"
    st = _count(r["status"] for r in res.rows.values())
    return text + ": " + ", ".join(f"{n} {s}" for s, n in sorted(st.items()))


def interrupted_line(res) -> str:
    """One line after Ctrl-C or SIGTERM: what was kept and that a re-run resumes.

    Parameters
    ----------
    res : SweepRun or None
        What the sweep had done (None: interrupted before it started).

    Returns
    -------
    str
    """
    if res is None or res.stage == "prepare":
        return "interrupted before any point was computed; run the same command again"
    csv = res.out / SWEEP_CSV
    if not res.sweep.keys:
        return "interrupted while computing the map; no map was written; run the same command again"
    n, total = len(res.rows), res.n_points
    if res.stage == "grid":
        now = n - len(res.reused)
        return (
            f"interrupted: {csv} keeps {n} of {total} points as whole rows ({len(res.reused)} "
            f"reused, {now} computed now); run the same command again to resume: those "
            f"{n} are reused and the other {total - n} computed"
        )
    what = "the plot" if res.stage == "plot" else "the map"
    return (
        f"interrupted while making {what}: {csv} has all {n} points; run the same command "
        f"again to finish (the rows are reused)"
    )
