"""The text the command line shows: pure functions from results to lines (no printing).

Kept apart from :mod:`ctrt_sim.cli` so that what a user reads can be tested as
plain strings.
"""

from __future__ import annotations

import re

from ._resources import shipped_files
from .sim._schema import kind_of, read_toml
from .sim.kinds import EventKind, StopReason

_SENTENCE_END = re.compile(r"(?<!Sect)(?<!Figs)(?<!Fig)(?<!Eqs)(?<!Eq)(?<!e\.g)\.\s+(?=[A-Z(])")
MAX_LISTED = 12  # events listed one by one; beyond, the first and last few and the counts


def plural(n: int, word: str) -> str:
    """``"1 push step"``, ``"3 push steps"``."""
    return f"{n} {word}{'' if n == 1 else 's'}"


def event_line(e) -> str:
    """One event: time, what happened, the tension and ``r_c``, and why."""
    return (
        f"  t = {e.t:8.4f} s  {e.kind.words:13s} "
        f"T_ext = {e.T_ext:.5f} T0  r_c = {e.r_c:.5f}  ({e.note})"
    )


def run_report(res) -> list[str]:
    """What ``ctrt-sim run`` prints about a finished run."""
    sc = res.scene
    slip = "rate-dependent slip" if sc.drag else "quasi-static slip"
    lines = [
        f"{sc.name} ({sc.material!r}, r_c = {sc.r_c:g}, mu_s = {sc.mu_s:g}, "
        f"mu_k = {sc.mu_k:g}, {slip}): {plural(len(res.events), 'event')}"
    ]
    ev = res.events
    if len(ev) <= MAX_LISTED:
        lines += [event_line(e) for e in ev]
    else:
        k = MAX_LISTED // 2
        counts = ", ".join(f"{n} {kind.words}" for kind in EventKind if (n := res.count(kind)))
        lines += [event_line(e) for e in ev[:k]]
        lines.append(f"  ... {len(ev) - 2 * k} more ({counts} in all) ...")
        lines += [event_line(e) for e in ev[-k:]]
    if not ev:
        lines.append("  no slip: the pocket held the coin throughout")
    lines.append(f"  stopped: {StopReason(res.stop_reason).words}")
    return lines


def equilibrium_lines(e, tmax: float, release) -> list[str]:
    """What ``ctrt-sim solve`` prints: the state, ``T_max`` and (with ``--mu``) the release."""
    lines = [str(e), f"T_max(r_c = {e.r_c:g}) = {tmax:.6g} T0: above it no fold can hold"]
    if release is not None:
        mu, T_rel, why = release
        if T_rel is None:
            lines.append(f"mu_s = {mu:g}: no release tension ({why})")
        else:
            holds = "holds" if e.T_ext <= T_rel else "slips"
            lines.append(
                f"release tension at mu_s = {mu:g}: {T_rel:.6g} T0 "
                f"(the pocket {holds} at T_ext = {e.T_ext:g} T0)"
            )
    return lines


def first_sentence(path) -> str:
    """The first sentence of a file's leading ``#`` comment."""
    words = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            words.append(line.lstrip("#").strip())
    text = " ".join(words)
    m = _SENTENCE_END.search(text)
    return text if m is None else text[: m.start() + 1]


def scenes_lines() -> list[str]:
    """What ``ctrt-sim scenes`` prints: every shipped file, its kind, what it shows."""
    rows = []
    for p in shipped_files():
        kind = kind_of(read_toml(p)) or "?"
        rows.append((p.stem, kind, first_sentence(p)))
    width = max(len(n) for n, _, _ in rows)
    lines = [f"{n:<{width}}  {k:6s}  {what}" for n, k, what in rows]
    lines.append(
        "Run one by name from anywhere: ctrt-sim run NAME (a scene), ctrt-sim sweep NAME "
        "(a sweep) or ctrt-sim design NAME (a design)."
    )
    return lines
