"""The text the command line shows: pure functions from results to lines (no printing).

Kept apart from :mod:`ctrt_sim.cli` so that what a user reads can be tested as
plain strings.
"""

from __future__ import annotations

from ._resources import first_sentence, shipped_files
from .sim._schema import kind_of, read_toml
from .sim.kinds import EventKind, Phase, StopReason

MAX_LISTED = 12  # events listed one by one; beyond, the first and last few and the counts


def plural(n: int, word: str) -> str:
    """``"1 push step"``, ``"3 push steps"``."""
    return f"{n} {word}{'' if n == 1 else 's'}"


def event_line(e, T0_N_per_m: float | None = None, pull_N: float | None = None) -> str:
    """One event: time, what happened, the tension and ``r_c``, and why; with ``[units]``
    (``T0_N_per_m``) the tension in N/m too, and the pull on the held edge in N when the
    event's state has one (``pull_N``; none at the ejection, where the fold is gone)."""
    si = ""
    if T0_N_per_m is not None:
        si = f" = {e.T_ext * T0_N_per_m:.4g} N/m"
        si += "" if pull_N is None else f", edge pull {pull_N:.4g} N"
    return (
        f"  t = {e.t:8.4f} s  {e.kind.words:13s} "
        f"T_ext = {e.T_ext:.5f} T0{si}  r_c = {e.r_c:.5f}  ({e.note})"
    )


def _pulls(res) -> dict:
    """``(t, r_c) -> edge_force_N`` of the first row with a pull at each (t, r_c)."""
    out: dict = {}
    for r in res.rows:
        if r.get("edge_force_N") is not None:
            out.setdefault((r["t_s"], r["r_c"]), r["edge_force_N"])
    return out


def _units_line(res) -> str:
    """With ``[units]``: T0 in N/m and the largest pull on the held edge (N)."""
    sc = res.scene
    line = (
        f"  units: T0 = {sc.units.T0_N_per_m:.4g} N/m (coin radius {sc.units.coin_radius_mm:g} mm)"
    )
    rows = [r for r in res.rows if r.get("edge_force_N") is not None]
    if rows:
        top = max(rows, key=lambda r: r["edge_force_N"])
        line += (
            f"; the largest pull on the held edge {top['edge_force_N']:.4g} N "
            f"(t = {top['t_s']:.4f} s, T_ext = {top['T_ext_N_per_m']:.4g} N/m, "
            f"the rubber {Phase(top['phase']).words})"
        )
    return line


def run_report(res) -> list[str]:
    """What ``ctrt-sim run`` prints about a finished run (with ``[units]`` also in N/m and N)."""
    sc = res.scene
    slip = "rate-dependent slip" if sc.drag else "quasi-static slip"
    lines = [
        f"{sc.name} ({sc.material!r}, r_c = {sc.r_c:g}, mu_s = {sc.mu_s:g}, "
        f"mu_k = {sc.mu_k:g}, {slip}): {plural(len(res.events), 'event')}"
    ]
    T0, pulls = (sc.units.T0_N_per_m, _pulls(res)) if sc.units else (None, {})

    def line(e):
        return event_line(e, T0, pulls.get((e.t, e.r_c)))

    ev = res.events
    if len(ev) <= MAX_LISTED:
        lines += [line(e) for e in ev]
    else:
        k = MAX_LISTED // 2
        counts = ", ".join(f"{n} {kind.words}" for kind in EventKind if (n := res.count(kind)))
        lines += [line(e) for e in ev[:k]]
        lines.append(f"  ... {len(ev) - 2 * k} more ({counts} in all) ...")
        lines += [line(e) for e in ev[-k:]]
    if not ev:
        lines.append("  no slip: the pocket held the coin throughout")
    lines.append(f"  stopped: {StopReason(res.stop_reason).words}")
    if sc.units:
        lines.append(_units_line(res))
    return lines


def _names(names) -> str:
    return ", ".join(sorted(names))


def folder_lines(rf) -> list[str]:
    """What ``ctrt-sim run`` says about its folder (a :class:`RunFiles`): what an earlier
    run left that was removed, an earlier ``summary.json`` not trusted, the files written."""
    lines = []
    if rf.removed:
        by = f" of {rf.earlier.scene}" if rf.earlier.scene else ""
        lines.append(f"removed {_names(rf.removed)}: left by an earlier run{by}")
    if rf.earlier.why_not:
        lines.append(
            f"note: the earlier {rf.folder / 'summary.json'} {rf.earlier.why_not}: replaced; "
            "no other file was removed"
        )
    lines += [f"animation: {n}" for n in rf.notes]
    return lines + [f"wrote {p}" for p in rf.written]


def interrupted_line(rf) -> str:
    """The one line after an interrupt while a run's files were written (a :class:`RunFiles`)."""
    kept = [p.name for p in rf.written]
    line = "ctrt-sim: interrupted: " + (f"kept {_names(kept)}" if kept else "kept no file")
    if rf.not_written:
        verb = "was" if len(rf.not_written) == 1 else "were"
        line += f"; {_names(rf.not_written)} {verb} not written"
    if rf.removed:
        by = f" of {rf.earlier.scene}" if rf.earlier.scene else ""
        line += f"; removed {_names(rf.removed)} (left by an earlier run{by})"
    return f"{line} (in {rf.folder})"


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
