"""The animation's clock: which solved state each frame shows and for how long.

Pure functions of a run's rows (no matplotlib). Time is shown honestly:

- stick runs in real time (played faster, with the factor shown, only when a
  long push would need more than :data:`MAX_STICK_FRAMES` frames);
- a quasi-static cascade happens at one instant of the push: every sub-state
  gets a frame of its own, the clock stands still (``slow = 0``);
- rate-dependent slip and creep run in scaled real time, slowed down by a
  round factor when they are short;
- the coin's fall after an ejection runs in free-fall time with ``[units]``
  (slowed down), otherwise as a stated illustration; the end is held
  :data:`END_HOLD_MS` before the animation loops.

A frame never asks for a state that the simulation did not solve: ``row`` is
an index into ``res.rows`` (and ``res.states``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..sim.kinds import EventKind, Phase

MAX_STICK_FRAMES = 150
MAX_CASCADE_FRAMES = 48
SLIP_WALL_S = 1.2  # a short timed slip is slowed down to last at least this long (s)
FALL_WALL_S = 0.6  # the fall is slowed down to last about this long (s)
N_FALL = 14  # frames of an illustrated fall (no [units])
START_HOLD_MS = 700.0
END_HOLD_MS = 2000.0
SLIDES = (EventKind.SLIP_START, EventKind.BACK_SLIP, EventKind.CREEP_START)  # sliding begins


@dataclass(frozen=True)
class Frame:
    """One frame of the animation.

    Attributes
    ----------
    row : int or None
        Index into ``res.rows`` / ``res.states`` of the state drawn; None after
        an ejection (no fold).
    kind : str
        ``stick``, ``slip``, ``creep`` (the rows' :class:`~ctrt_sim.sim.kinds.Phase`),
        or the animation's own ``cascade`` (slip at one instant), ``fall`` or ``end``.
    ms : float
        How long the frame is shown (wall clock, ms).
    slow : float or None
        Wall-clock seconds per simulated second: 1 real time, > 1 slowed down,
        < 1 played faster, 0 a frozen instant (cascade); None: no time scale.
    sub : tuple of int or None
        ``(k, N)``: sub-state ``k`` of ``N`` of a quasi-static cascade.
    fall : float or None
        Fraction of the fall's duration done (fall and end frames); None on the
        end frame of a coin that has nowhere to fall.
    fall_t : float or None
        Time since the ejection (s), when the fall has a time scale.
    """

    row: int | None
    kind: str
    ms: float
    slow: float | None
    sub: tuple[int, int] | None = None
    fall: float | None = None
    fall_t: float | None = None


def round_up(x: float) -> float:
    """``x`` rounded up to one significant digit (at least 1): 26.7 -> 30, 1.2 -> 2."""
    if x <= 1:
        return 1.0
    e = 10.0 ** math.floor(math.log10(x))
    m = math.ceil(x / e - 1e-9)
    return float(m * e)


def episodes(rows) -> list[tuple[str, int, int]]:
    """Runs of rows of one kind: ``(kind, first, last)``, rows inclusive.

    ``stick``, ``cascade`` (slip rows at one frozen time), ``slip`` (slip rows
    with a running clock), ``creep`` and ``ejected``.
    """
    groups: list[list] = []
    for i, r in enumerate(rows):
        if groups and groups[-1][0] == r["phase"]:
            groups[-1][2] = i
        else:
            groups.append([r["phase"], i, i])
    out = []
    for ph, a, b in groups:
        if ph == Phase.SLIP and rows[a]["t_s"] == rows[b]["t_s"]:
            ph = "cascade"
        out.append((ph, a, b))
    return out


def _timed(rows, a, b, slow, fps, kind, t_next):
    """Frames of rows ``a..b`` (running clock) at ``slow`` wall s per simulated s."""
    min_dt = 1.0 / (fps * slow)
    sel = [a]
    for i in range(a + 1, b + 1):
        if rows[i]["t_s"] - rows[sel[-1]]["t_s"] >= min_dt * (1 - 1e-9):
            sel.append(i)
    if sel[-1] != b:
        if len(sel) > 1 and rows[b]["t_s"] - rows[sel[-1]]["t_s"] < 0.5 * min_dt:
            sel[-1] = b
        else:
            sel.append(b)
    times = [rows[i]["t_s"] for i in sel] + [t_next]
    out = []
    for k, i in enumerate(sel):
        nxt = times[k + 1]
        ms = 1000.0 / fps if nxt is None else 1000.0 * (nxt - times[k]) * slow
        out.append(Frame(i, kind, max(ms, 20.0), slow))
    return out


def _cascade(a, b, fps):
    n = b - a + 1
    m = min(n, MAX_CASCADE_FRAMES)
    picks = sorted({a + round(j * (n - 1) / max(m - 1, 1)) for j in range(m)})
    return [Frame(i, "cascade", 1000.0 / fps, 0.0, (i - a + 1, n)) for i in picks]


def _fall(fall_s, fps):
    if fall_s is None:
        return [Frame(None, "fall", 1000.0 / fps, None, fall=k / N_FALL) for k in range(1, N_FALL)]
    slow = round_up(FALL_WALL_S / fall_s)
    n = max(2, math.ceil(fall_s * slow * fps))
    ms = 1000.0 * fall_s * slow / n
    return [Frame(None, "fall", ms, slow, fall=k / n, fall_t=fall_s * k / n) for k in range(1, n)]


def stick_slow(rows, eps, fps) -> float:
    """Wall s per simulated s of the stick phases: 1, or faster for a long push."""
    total = sum(rows[b]["t_s"] - rows[a]["t_s"] for k, a, b in eps if k == Phase.STICK)
    return 1.0 / round_up(total * fps / MAX_STICK_FRAMES)


def schedule(rows, fps: int, fall_s: float | None = None, falls: bool = True) -> list[Frame]:
    """The frames of a run with rows ``rows`` at ``fps`` frames per second of real time.

    Parameters
    ----------
    rows : list of dict
        ``res.rows`` (keys ``t_s``, ``phase``).
    fps : int
        Frames per second when the clock runs in real time.
    fall_s : float or None
        Free-fall time of the coin after an ejection (s); None: an illustration.
    falls : bool
        False: the coin has nowhere to fall (let go below the cup's bottom): no
        fall frames, and the end frame's ``fall`` is None.

    Returns
    -------
    list of Frame
    """
    eps = episodes(rows)
    s_stick = stick_slow(rows, eps, fps)
    frames: list[Frame] = []
    for j, (kind, a, b) in enumerate(eps):
        t_next = rows[eps[j + 1][1]]["t_s"] if j + 1 < len(eps) else None
        if kind == Phase.STICK:
            frames += _timed(rows, a, b, s_stick, fps, "stick", t_next)
        elif kind == "cascade":
            frames += _cascade(a, b, fps)
        elif kind in (Phase.SLIP, Phase.CREEP):
            d = rows[b]["t_s"] - rows[a]["t_s"]
            slow = 1.0 if d >= SLIP_WALL_S or d <= 0 else round_up(SLIP_WALL_S / d)
            frames += _timed(rows, a, b, slow, fps, str(kind), t_next)
    if eps and eps[-1][0] == Phase.EJECTED and not falls:
        frames.append(Frame(None, "end", END_HOLD_MS, None))
    elif eps and eps[-1][0] == Phase.EJECTED:
        frames += _fall(fall_s, fps)
        frames.append(Frame(None, "end", END_HOLD_MS, None, fall=1.0, fall_t=fall_s))
    elif frames:
        last = frames[-1]
        frames.append(Frame(last.row, "end", END_HOLD_MS, None, last.sub))
    if frames:
        frames[0] = replace(frames[0], ms=max(frames[0].ms, START_HOLD_MS))
    return frames


def event_rows(rows, events) -> list[int]:
    """For each event, the index of the row from which it is shown as having happened."""
    out, cur, n = [], 0, len(rows)
    for ev in events:
        if ev.kind in SLIDES:
            j = next(
                (
                    i
                    for i in range(cur, n)
                    if rows[i]["phase"] in (Phase.SLIP, Phase.CREEP)
                    and rows[i]["t_s"] >= ev.t - 1e-12
                ),
                n - 1,
            )
        elif ev.kind == EventKind.EJECTION:
            j = n - 1
        else:  # restick, creep_end: the last sliding row at or before it
            j = next((i - 1 for i in range(cur, n) if rows[i]["t_s"] > ev.t + 1e-12), n - 1)
            j = max(j, cur)
        out.append(j)
        cur = j
    return out
