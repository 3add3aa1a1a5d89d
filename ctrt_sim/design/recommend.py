"""Which stretch to use, and the plain-words sentence for it.

The recommended stretch has the highest ``p_ok``; among stretches with the same
``p_ok`` the one with the larger *margin*: the factor by which its pull band (``p05``
to ``p95``) sits inside the goal, ``min(max_pull_N / p95, p05 / min_pull_N)`` (only the
first without ``min_pull_N``), taken as a logarithm. It is recommended if its ``p_ok``
reaches ``confidence``; otherwise there is none, and the reason says what limits the
best stretch. The *window* is the run of neighbouring stretches around it that also
reach ``confidence``.
"""

from __future__ import annotations

import math


def margin(row: dict, d) -> float:
    """``log`` of the factor between the pull band and the nearer limit (-inf: no pull).

    Parameters
    ----------
    row : dict
        A stretch's entry.
    d : Design
        The design (its goal).

    Returns
    -------
    float
    """
    q = row["pull_N"]
    if not q or q["p95"] <= 0:
        return -math.inf
    m = math.log(d.max_pull_N / q["p95"])
    if d.min_pull_N:
        m = min(m, math.log(q["p05"] / d.min_pull_N) if q["p05"] > 0 else -math.inf)
    return m


def pct(p: float | None) -> str:
    """A probability as a percentage that never rounds a shortfall up to 100 % or a few
    successes down to 0 %: ``"97 %"``, ``"> 99.9 %"``, ``"100 %"``, ``"< 0.1 %"``."""
    if p is None:
        return "n/a"
    if p >= 1.0:
        return "100 %"
    if p <= 0.0:
        return "0 %"
    if p > 0.999:
        return "> 99.9 %"
    if p < 0.001:
        return "< 0.1 %"
    digits = 0 if 0.01 <= p <= 0.99 else 1
    return f"{100 * p:.{digits}f} %"


def best(rows: list[dict], d) -> int:
    """Index of the stretch with the highest ``p_ok``, ties to the larger margin.

    Parameters
    ----------
    rows : list of dict
        The stretches' entries.
    d : Design
        The design (its goal).

    Returns
    -------
    int
    """
    return max(range(len(rows)), key=lambda i: (rows[i]["p_ok"], margin(rows[i], d), -i))


def window(rows: list[dict], i: int, confidence: float) -> list[float]:
    """``[r_c lo, r_c hi]`` of the neighbouring stretches around ``i`` that reach it.

    Parameters
    ----------
    rows : list of dict
        The stretches' entries, by ``r_c``.
    i : int
        The recommended one.
    confidence : float
        The ``p_ok`` to reach.

    Returns
    -------
    list of float
    """
    lo = hi = i
    while lo > 0 and rows[lo - 1]["p_ok"] >= confidence:
        lo -= 1
    while hi + 1 < len(rows) and rows[hi + 1]["p_ok"] >= confidence:
        hi += 1
    return [rows[lo]["r_c"], rows[hi]["r_c"]]


def sentence(row: dict, d) -> str:
    """What a performer reads: the circle to draw and how sure it is to hold and release.

    Parameters
    ----------
    row : dict
        A stretch's entry.
    d : Design
        The design (its goal).

    Returns
    -------
    str
    """
    words = (
        f"draw a circle {row['circle_diameter_mm']:.1f} mm across on the relaxed sheet, "
        f"stretch it over the coin's edge: holds with {pct(row['p_hold'])}, "
        f"releases under {d.max_pull_N:g} N with {pct(row['p_release'])}"
    )
    if d.min_pull_N:
        words += f"; both, at a pull above {d.min_pull_N:g} N, with {pct(row['p_ok'])}"
    q = row["pull_N"]
    if q:
        words += f" (pull {q['p05']:.2g}-{q['p95']:.2g} N, median {q['p50']:.2g} N)"
    ej = row["ejects"]
    if ej is not None and ej < 0.99:
        words += (
            f"; the first slip ends in ejection only with {pct(ej)}, else the rubber "
            "re-sticks or creeps and needs a harder push"
        )
    return words


def _limit(row: dict, d) -> str:
    """What keeps the best stretch below the confidence, in words."""
    if row["p_hold"] < d.confidence:
        return (
            f"the pocket often cannot hold the coin (holds with {pct(row['p_hold'])}): "
            "more friction or a stronger stretch would help"
        )
    if row["p_release"] is not None and row["p_release"] < d.confidence:
        return (
            f"the pull needed is often above {d.max_pull_N:g} N (releases with "
            f"{pct(row['p_release'])}): a softer or thinner rubber, or less friction would help"
        )
    return (
        f"the pull is often below min_pull_N = {d.min_pull_N:g} N, so the pocket lets go too easily"
    )


def recommend(rows: list[dict], d) -> tuple[dict | None, str, str]:
    """``(recommended, reason, sentence)``.

    Parameters
    ----------
    rows : list of dict
        The stretches' entries, by ``r_c``.
    d : Design
        The design (goal).

    Returns
    -------
    tuple
        ``recommended`` (the entry's ``r_c``, ``stretch``, ``circle_diameter_mm``,
        probabilities, ``window``, ``why``) or None; the reason in words; the sentence for
        the recommended stretch (or for the best one when none is recommended).
    """
    i = best(rows, d)
    row = rows[i]
    text = sentence(row, d)
    circle = row["circle_diameter_mm"]
    head = f"r_c = {row['r_c']:g} (stretch {row['stretch']:.3g}, circle {circle:.1f} mm)"
    if row["p_ok"] < d.confidence:
        reason = (
            f"no stretch reaches the confidence {d.confidence:g}: the best, {head}, works with "
            f"{pct(row['p_ok'])}; {_limit(row, d)}"
        )
        return None, reason, "the best stretch, short of the confidence: " + text
    ties = sum(1 for r in rows if r["p_ok"] == row["p_ok"])
    why = f"the highest P(ok) = {pct(row['p_ok'])} (>= confidence {d.confidence:g})"
    if ties > 1:
        why += (
            f", shared by {ties} stretches: the one whose pull band sits furthest inside the goal"
        )
    rec = {
        "r_c": row["r_c"],
        "stretch": row["stretch"],
        "circle_diameter_mm": row["circle_diameter_mm"],
        "p_hold": row["p_hold"],
        "p_release": row["p_release"],
        "p_ok": row["p_ok"],
        "window": window(rows, i, d.confidence),
        "why": why,
    }
    return rec, f"recommended {head}: {why}", text
