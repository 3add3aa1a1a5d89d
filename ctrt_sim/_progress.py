"""One progress bar for every long job, off unless the command line turns it on.

Library code calls :func:`bar` and updates it; nothing is drawn unless
:func:`enable` was called (the CLI does so when stderr is a terminal), so a
script or a test that runs a sweep or renders an animation prints nothing.

What the bar promises: it is drawn at once (``0/N``) and redrawn at least once a
second while its job runs, even while the job computes many steps at once; the
time left comes from a smoothed rate and is shown only after :data:`ETA_AFTER_S`
(before that it reads ``estimating``); a job that ends before its total (an
ejection ends a push early) ends the line with ``ended early at done/N``.
"""

from __future__ import annotations

import sys
import threading
import time

_enabled = False
REDRAW_S = 0.1  # at most ten redraws a second from updates
TICK_S = 1.0  # and at least one a second (a heartbeat), while the bar is open
ETA_AFTER_S = 1.0  # no time left shown before this much time has passed
RATE_WINDOW_S = 0.5  # the rate is measured over windows at least this long ...
SMOOTHING = 0.3  # ... and smoothed: rate <- (1 - s) rate + s (rate of the last window)
WIDTH = 28


def enable(on: bool = True) -> None:
    """Draw progress bars on stderr from now on (or stop, with ``on=False``)."""
    global _enabled
    _enabled = bool(on)


class Bar:
    """A one-line bar: ``label: [####    ] done/total unit, elapsed, ~left``."""

    def __init__(self, label: str, total: int, unit: str = "", stream=None):
        self.label, self.total, self.unit = label, max(int(total), 0), unit
        self.enabled = _enabled and self.total > 0
        self.stream = stream or sys.stderr
        self.t0 = self.last = time.monotonic()
        self.done, self.note = 0, ""
        self.rate = None  # smoothed units per second
        self._mark = (self.t0, 0)
        self._lock = threading.Lock()
        self._stop = threading.Event()
        if self.enabled:
            self._draw(self.t0)
            threading.Thread(target=self._tick, name="ctrt-sim progress", daemon=True).start()

    def _tick(self) -> None:
        while not self._stop.wait(TICK_S):
            self._draw(time.monotonic())

    def update(self, n: int = 1, note: str = "") -> None:
        """Advance by ``n``; ``note`` is appended (for example ``"2 failed"``)."""
        self.update_to(self.done + n, note)

    def update_to(self, done: int, note: str = "") -> None:
        """Set the count done (at most the total); ``note`` as in :meth:`update`."""
        self.done, self.note = min(max(int(done), 0), self.total), note
        now = time.monotonic()
        if self.enabled and (now - self.last >= REDRAW_S or self.done >= self.total):
            self._draw(now)

    def _left(self, now: float) -> str:
        t_mark, d_mark = self._mark
        if now - t_mark >= max(RATE_WINDOW_S, 1e-6):
            r = (self.done - d_mark) / (now - t_mark)
            self.rate = r if self.rate is None else (1 - SMOOTHING) * self.rate + SMOOTHING * r
            self._mark = (now, self.done)
        if self.done >= self.total:
            return "done"
        if now - self.t0 < ETA_AFTER_S or not self.rate:
            return "estimating time left"
        return f"~{_hms((self.total - self.done) / self.rate)} left"

    def _draw(self, now: float, end: str = "") -> None:
        with self._lock:
            if self._stop.is_set() and not end:
                return
            self.last = now
            frac = self.done / self.total
            unit = f" {self.unit}" if self.unit else ""
            hashes = "#" * int(WIDTH * frac)
            self.stream.write(
                f"\r\x1b[K{self.label}: [{hashes:<{WIDTH}}] {self.done}/{self.total}{unit}"
                f"{', ' + self.note if self.note else ''}, {_hms(now - self.t0)} elapsed, "
                f"{end or self._left(now)} "
            )
            self.stream.flush()

    def close(self, why: str = "") -> None:
        """End the line: the final count, and ``ended early at ...`` (with ``why``) when the
        job stopped before its total."""
        if not self.enabled or self._stop.is_set():
            return
        self._stop.set()
        end = "done"
        if isinstance(sys.exc_info()[1], KeyboardInterrupt):  # closed on the way out
            why = "Ctrl-C or a termination signal"
        if self.done < self.total:
            end = f"ended early at {self.done}/{self.total} ({100 * self.done / self.total:.0f} %)"
            end += f": {why}" if why else ""
        self._draw(time.monotonic(), end)
        self.stream.write("\n")
        self.stream.flush()


def bar(label: str, total: int, unit: str = "") -> Bar:
    """A new :class:`Bar` (drawn only when enabled).

    Parameters
    ----------
    label : str
        What the bar counts for (a scene's name, ``"rendering"``).
    total : int
        How many units make the whole job.
    unit : str
        The unit's name (``"steps"``, ``"frames"``).

    Returns
    -------
    Bar
    """
    return Bar(label, total, unit)


def _hms(s: float) -> str:
    s = int(round(min(s, 359999.0)))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"
