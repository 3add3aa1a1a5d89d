"""SIGTERM as Ctrl-C while a sweep runs: one small helper (the command line may install
the same conversion for every command; then this one stands aside)."""

from __future__ import annotations

import contextlib
import signal
import threading


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


@contextlib.contextmanager
def sigterm_as_interrupt():
    """Inside, SIGTERM raises :class:`KeyboardInterrupt` in the main thread, as Ctrl-C does.

    Installed only in the main thread and only when SIGTERM still has its default action
    (a handler someone else installed is left alone); the previous one is restored after.
    """
    if (
        threading.current_thread() is not threading.main_thread()
        or signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL
    ):
        yield
        return
    old = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)
