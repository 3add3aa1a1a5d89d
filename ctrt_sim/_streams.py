"""A command's streams and signals: SIGTERM takes Ctrl-C's path, and a reader that goes
away (a closed pipe, ``ctrt-sim run ... | head -1``) is not an error."""

from __future__ import annotations

import contextlib
import io
import os
import signal
import sys


class Reader(io.TextIOBase):
    """A text stream that stops writing, quietly, once its reader has gone (a closed pipe,
    e.g. ``ctrt-sim run ... | head -1``): the rest goes to the null device, as Python's
    documentation recommends, and the command carries on to its own exit status."""

    def __init__(self, stream):
        self.stream, self.gone = stream, False

    def _mute(self) -> None:
        self.gone = True
        with contextlib.suppress(AttributeError, OSError, ValueError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), self.stream.fileno())

    def write(self, text: str) -> int:
        if not self.gone:
            try:
                self.stream.write(text)
            except BrokenPipeError:
                self._mute()
        return len(text)

    def flush(self) -> None:
        if not self.gone:
            try:
                self.stream.flush()
            except BrokenPipeError:
                self._mute()

    def isatty(self) -> bool:
        return not self.gone and self.stream.isatty()

    @property
    def encoding(self):
        return getattr(self.stream, "encoding", None)

    def fileno(self) -> int:
        return self.stream.fileno()


def _on_sigterm(signum, frame):
    raise KeyboardInterrupt  # a termination signal takes Ctrl-C's path


@contextlib.contextmanager
def guarded():
    """For one command: SIGTERM raises ``KeyboardInterrupt``, and a closed stdout or stderr
    is not an error; both are restored afterwards.

    Returns
    -------
    context manager
    """
    streams = sys.stdout, sys.stderr
    try:
        old = signal.signal(signal.SIGTERM, _on_sigterm)
    except ValueError:  # not the main thread: signals cannot be handled here
        old = None
    sys.stdout, sys.stderr = Reader(sys.stdout), Reader(sys.stderr)
    try:
        yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        sys.stdout, sys.stderr = streams
        if old is not None:
            signal.signal(signal.SIGTERM, old)
