"""The local process pools of the map, the sweep and the figures: one start method,
one worker initializer, one way to stop the workers at once."""

from __future__ import annotations

import multiprocessing as mp


def context():
    """The multiprocessing context of every local pool: ``forkserver`` where there is
    one (workers forked from a server that imported the package once; plain ``fork``
    is unsafe beside numpy's threads), else ``spawn``."""
    return mp.get_context("forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn")


def worker_init() -> None:
    """A worker's initializer: Ctrl-C is the parent's to handle, not the worker's."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def array_worker_init() -> None:
    """:func:`worker_init` for a worker that allocates and frees numpy arrays by the
    thousand (the map's): glibc's malloc is told to keep the heap it grows. By default
    every array over 128 KiB is mapped afresh and the heap's top handed back, and each of
    those pages is then faulted in again: a fresh worker of a 300 x 300 map spent 1.3 to
    1.6 s of system time on it, against 0.3 s with these settings. Elsewhere (another
    C library) nothing changes."""
    import sys

    worker_init()
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return
    mallopt(-3, 32 << 20)  # M_MMAP_THRESHOLD: arrays up to 32 MiB from the heap
    mallopt(-1, 256 << 20)  # M_TRIM_THRESHOLD: keep up to 256 MiB of free heap


def terminate(pool) -> None:
    """Stop a ``ProcessPoolExecutor``'s worker processes now, not after their tasks."""
    for proc in list((getattr(pool, "_processes", None) or {}).values()):
        proc.terminate()


def close(pool, now: bool = False) -> None:
    """Shut ``pool`` down and wait for its manager thread; with ``now``, its workers are
    stopped first (:func:`terminate`), so the wait is short. Never left to the
    interpreter's exit: there, Python 3.11's hook that wakes the pool's thread can race
    the thread closing its pipe and print ``OSError: Bad file descriptor`` after an
    interrupt's one line."""
    if now:
        terminate(pool)
    pool.shutdown(wait=True, cancel_futures=True)
