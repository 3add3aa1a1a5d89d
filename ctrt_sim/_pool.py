"""The local process pools of the map, the sweep and the figures: one start method,
one worker initializer (which also registers the session's own materials), one way to
stop the workers at once, and this process's own work while a pool starts."""

from __future__ import annotations

import multiprocessing as mp


def context():
    """The multiprocessing context of every local pool: ``forkserver`` where there is
    one (workers forked from a server that imported the package once; plain ``fork``
    is unsafe beside numpy's threads), else ``spawn``."""
    return mp.get_context("forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn")


def materials_payload() -> bytes | None:
    """The materials registered in this process that a worker would not find by itself
    (:func:`ctrt_sim.model.catalog.session_materials`), pickled for the workers: each
    by value where its module cannot be imported there (a class typed in a notebook or
    an interactive session: ``cloudpickle``), else by reference, with the reasons of any
    that cannot be pickled; None if there are none.

    Returns
    -------
    bytes or None
    """
    from .model.catalog import session_materials

    classes = session_materials()
    if not classes:
        return None
    import pickle

    import cloudpickle

    sent, why = [], []
    for cls in classes:
        try:
            sent.append(cloudpickle.dumps(cls))
        except Exception as e:  # a user's class: whatever fails, said where it is missed
            why.append(f"{cls.name} cannot be sent: {type(e).__name__}: {e}")
    return pickle.dumps((sent, why))


def adopt_materials(payload: bytes | None) -> None:
    """Register the materials of :func:`materials_payload` in this process (a worker). The
    reasons of those that could not be sent or loaded are kept: an unknown material then
    says so."""
    if payload is None:
        return
    import pickle

    from .model import catalog

    sent, why = pickle.loads(payload)
    for one in sent:
        try:
            catalog.adopt([pickle.loads(one)])
        except Exception as e:  # a user's class: whatever fails, said where it is missed
            why.append(f"{type(e).__name__}: {e}")
    catalog.HANDOVER_ERROR = "; ".join(why)


def with_materials(materials: bytes | None, fn, *args):
    """``fn(*args)`` after :func:`adopt_materials`: a task for a Dask worker, which has
    no initializer of ours."""
    adopt_materials(materials)
    return fn(*args)


def worker_init(materials: bytes | None = None) -> None:
    """A worker's initializer: Ctrl-C is the parent's to handle, not the worker's; the
    parent's own materials (:func:`materials_payload`) are registered."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    adopt_materials(materials)


def array_worker_init(materials: bytes | None = None) -> None:
    """:func:`worker_init` for a worker that allocates and frees numpy arrays by the
    thousand (the map's): glibc's malloc is told to keep the heap it grows. By default
    every array over 128 KiB is mapped afresh and the heap's top handed back, and each of
    those pages is then faulted in again: a fresh worker of a 300 x 300 map spent 1.3 to
    1.6 s of system time on it, against 0.3 s with these settings. Elsewhere (another
    C library) nothing changes."""
    import sys

    worker_init(materials)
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
    """Stop a ``ProcessPoolExecutor``'s worker processes now, not after their tasks.

    This process's end for writing results is closed too (only the workers write there):
    a worker stopped while it sends a large result (a map block's rows, megabytes) leaves
    half a message in the pipe, and the pool's thread reading it would wait for the rest
    for ever, the pipe being held open here; closed, the pipe ends once the workers are
    gone, the pool ends broken, and shutting it down returns."""
    for proc in list((getattr(pool, "_processes", None) or {}).values()):
        proc.terminate()
    writer = getattr(getattr(pool, "_result_queue", None), "_writer", None)
    if writer is not None:
        writer.close()


def close(pool, now: bool = False) -> None:
    """Shut ``pool`` down and wait for its manager thread; with ``now``, its workers are
    stopped first (:func:`terminate`), so the wait is short. Not left to the
    interpreter's exit, where Python 3.11's hook that wakes the pool's thread may race
    the thread closing its pipe (the likely source of an ``OSError: Bad file
    descriptor`` traceback seen once after an interrupted sweep's one line)."""
    if now:
        terminate(pool)
    pool.shutdown(wait=True, cancel_futures=True)


class Meanwhile:
    """``fn()`` on a thread from now until :meth:`join`, which raises what it raised (no
    thread without ``fn``): work of this process while a pool starts (its first
    submissions wait for the server to fork the workers)."""

    def __init__(self, fn):
        import threading

        self.error = None
        self.thread = None if fn is None else threading.Thread(target=self._run, args=(fn,))
        if self.thread is not None:
            self.thread.start()

    def _run(self, fn):
        try:
            fn()
        except BaseException as e:  # handed to the caller by join()
            self.error = e

    def join(self):
        if self.thread is not None:
            self.thread.join()
        if self.error is not None:
            raise self.error
