"""One progress bar for every long job, off unless the command line turns it on.

Library code calls :func:`bar` and updates it; nothing is drawn unless
:func:`enable` was called (the CLI does so when stderr is a terminal), so a
script or a test that runs a sweep or renders an animation prints nothing.
"""

from __future__ import annotations

import sys
import time

_enabled = False
REDRAW_S = 0.1  # at most ten redraws a second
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
        self.t0 = time.monotonic()
        self.last = 0.0
        self.done = 0

    def update(self, n: int = 1, note: str = "") -> None:
        """Advance by ``n``; ``note`` is appended (for example ``"2 failed"``)."""
        self.done += n
        now = time.monotonic()
        if not self.enabled or (now - self.last < REDRAW_S and self.done < self.total):
            return
        self.last = now
        frac = min(self.done / self.total, 1.0)
        el = now - self.t0
        eta = el / frac - el if frac > 0 else 0.0
        unit = f" {self.unit}" if self.unit else ""
        self.stream.write(
            f"\r{self.label}: [{'#' * int(WIDTH * frac):<{WIDTH}}] {self.done}/{self.total}{unit}"
            f"{', ' + note if note else ''}, {_hms(el)} elapsed, ~{_hms(eta)} left "
        )
        self.stream.flush()

    def close(self) -> None:
        """End the line (if anything was drawn)."""
        if self.enabled and self.done:
            self.stream.write("\n")
            self.stream.flush()


def bar(label: str, total: int, unit: str = "") -> Bar:
    """A new :class:`Bar` (drawn only when enabled)."""
    return Bar(label, total, unit)


def _hms(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"
