"""Where the points of a sweep run: a local process pool or an existing Dask cluster.

``local`` runs the points on a ``ProcessPoolExecutor`` (one process per core by
default) and isolates a point that kills its worker; ``dask`` runs them on a
``dask.distributed`` cluster, about two points per worker thread in flight.
:func:`run_dask_calls` runs other work (the map's chunks, a design's blocks) there.

A lost worker's tasks are run again by the Dask scheduler on another worker (up to
its ``allowed-failures``, 3 by default); a task that raises is retried
:data:`DASK_RETRIES` times before it counts as failed.
"""

from __future__ import annotations

import uuid
from collections import deque

from .._pool import close, context, materials_payload, with_materials, worker_init
from .._version import __version__
from ..errors import CtrtError, WorkerDiedError
from .spec import RESULT_COLUMNS

DASK_RETRIES = 2  # a task that raises is run again this many times before it fails


def _crashed(msg):
    row = dict.fromkeys(RESULT_COLUMNS)
    row.update(status="crashed", error=msg)
    return row


def run_local(tasks, workers, run, record):
    """Run ``tasks`` (list of (key, scene dict, source)) on a process pool.

    At most ``workers`` points are in flight, so when a worker process dies (the pool
    breaks) the suspects are known: they are re-run one at a time in a fresh pool, and a
    point that kills its worker alone is recorded as ``crashed``.

    Parameters
    ----------
    tasks : list of tuple
        ``(key, scene dict, source)``.
    workers : int
        Processes.
    run : callable
        ``run(scene dict, source) -> row``.
    record : callable
        ``record(key, row)`` for each finished point.
    """
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    ctx = context()
    pending = deque(tasks)
    suspects: set = set()
    mats = (materials_payload(),)  # the materials registered in this process

    def new_pool():
        return ProcessPoolExecutor(workers, mp_context=ctx, initializer=worker_init, initargs=mats)

    pool = new_pool()
    running: dict = {}
    idle_breaks = 0
    try:
        while pending or running:
            isolate = bool(suspects)
            if not isolate:
                ok = _start(pool, pending, running, workers, run)
            elif not running:  # suspects first, alone
                i = next(i for i, t in enumerate(pending) if t[0] in suspects)
                pending.rotate(-i)
                ok = _start(pool, pending, running, 1, run)
            else:
                ok = True
            if not ok and not running:  # a worker died with no point of ours on it
                idle_breaks += 1
                if idle_breaks > IDLE_BREAKS:
                    raise WorkerDiedError(
                        f"the sweep's worker processes died {idle_breaks} times in a row with "
                        "no point running (killed, or out of memory): the finished points are "
                        "kept; run again"
                    )
                pool.shutdown(wait=True, cancel_futures=True)
                pool = new_pool()
                continue
            idle_breaks = 0
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            broken = _collect(done, running, suspects, record)
            if broken:
                broken += list(running.values())
                running.clear()
                pool.shutdown(wait=True, cancel_futures=True)
                pool = new_pool()
                if isolate and len(broken) == 1:
                    suspects.discard(broken[0][0])
                    record(broken[0][0], _crashed("the worker process died running this point"))
                else:
                    suspects.update(t[0] for t in broken)
                    pending.extendleft(reversed(broken))
    finally:  # points still in flight (an interrupt, a failed record) are abandoned now
        close(pool, now=bool(running))  # (a re-run computes them)


IDLE_BREAKS = 3  # pools replaced in a row because a worker died with no point on it


def _start(pool, pending, running, n, run) -> bool:
    """Submit points from the front of ``pending`` until ``n`` are running; False if the
    pool broke since the last wait (a worker died): the point goes back to the front."""
    from concurrent.futures.process import BrokenProcessPool

    while pending and len(running) < n:
        task = pending.popleft()
        try:
            running[pool.submit(run, task[1], task[2])] = task
        except BrokenProcessPool:
            pending.appendleft(task)
            return False
    return True


def _collect(done, running, suspects, record) -> list:
    """Record the finished points of ``done``; returns those whose worker died."""
    from concurrent.futures.process import BrokenProcessPool

    broken = []
    for f in done:
        task = running.pop(f)
        try:
            res = f.result()
        except BrokenProcessPool:
            broken.append(task)
            continue
        except Exception as e:  # pickling problems and the like
            res = dict.fromkeys(RESULT_COLUMNS)
            res.update(status="error", error=f"{type(e).__name__}: {e}")
        suspects.discard(task[0])
        record(task[0], res)
    return broken


def dask_client(address: str | None):
    """A ``distributed.Client`` on ``address``, or a one-line :class:`CtrtError` why not."""
    try:
        import distributed
    except ImportError:
        raise CtrtError(
            "--executor dask needs the optional 'cluster' extra, which is not installed: "
            "pip install 'ctrt-sim[cluster]' (or dask[distributed])"
        ) from None
    if not address:
        raise CtrtError(
            "--executor dask needs --address, the scheduler of a running cluster "
            "(e.g. tcp://10.0.0.5:8786)"
        )
    try:
        client = distributed.Client(address, timeout="20s", set_as_default=False)
    except Exception as e:
        msg = " ".join(str(e).split()) or type(e).__name__
        raise CtrtError(
            f"--address {address}: cannot connect to a Dask scheduler ({msg})"
        ) from None
    return client


def _probe():
    import ctrt_sim._version  # on the worker: is ctrt-sim installed there, and which one?

    return ctrt_sim._version.__version__


def check_workers(client, address) -> list[str]:
    """Wait for a worker and check each imports ctrt_sim; returns warnings (version skew).

    Parameters
    ----------
    client : distributed.Client
        The cluster.
    address : str
        Its address (for messages).

    Returns
    -------
    list of str

    Raises
    ------
    CtrtError
        No workers, or a worker without ctrt_sim.
    """
    try:
        client.wait_for_workers(1, timeout=60)
    except Exception:
        client.close()
        raise CtrtError(f"--address {address}: the cluster has no workers (waited 60 s)") from None
    got = client.run(_probe, on_error="return")
    for w, v in got.items():
        if isinstance(v, BaseException):
            client.close()
            raise CtrtError(
                f"--address {address}: worker {w} cannot import ctrt_sim ({type(v).__name__}: "
                f"{v}); install ctrt-sim on every worker"
            )
    return [
        f"worker {w} runs ctrt_sim {v}, this is {__version__}"
        for w, v in got.items()
        if v != __version__
    ]


def cluster_threads(client) -> int:
    """The worker threads of the cluster ``client`` is connected to (at least 1)."""
    return sum(client.nthreads().values()) or 1


def failure_text(err: BaseException) -> str:
    """One line for a task that failed on the cluster (a lost worker said so plainly)."""
    kind = type(err).__name__
    if kind == "KilledWorker":
        return "its worker process died each time it ran it (KilledWorker)"
    return f"{kind}: {' '.join(str(err).split())}"


def _submit(client, mats, fn, *args, **kw):
    """``client.submit`` of ``fn(*args)``, with this process's own materials (``mats``,
    :func:`~ctrt_sim._pool.materials_payload`) when it has some; the task keeps the
    name of ``fn`` on the cluster's dashboard."""
    if mats is None:
        return client.submit(fn, *args, **kw)
    key = f"{getattr(fn, '__name__', 'task')}-{uuid.uuid4().hex}"
    return client.submit(with_materials, mats, fn, *args, key=key, **kw)


def run_dask_calls(client, calls, done, *, retries: int = DASK_RETRIES):
    """Run every call on the cluster at once and hand each result over as it arrives;
    stop at the first call that fails for good (the rest are cancelled).

    Parameters
    ----------
    client : distributed.Client
        The cluster.
    calls : list of tuple
        ``(key, function, args)``; ``function(*args)`` runs on a worker.
    done : callable
        ``done(key, result)`` for each finished call, in the order they finish.
    retries : int
        Times a call that raises is run again.

    Returns
    -------
    tuple or None
        ``(key, one-line reason)`` of the first call that failed, or None when all ran.
    """
    from distributed import as_completed

    futs = {}
    mats = materials_payload()  # the materials registered in this process
    for key, fn, args in calls:
        f = _submit(client, mats, fn, *args, retries=retries, pure=False)
        futs[f.key] = (key, f)
    try:
        for f in as_completed([f for _, f in futs.values()], loop=client.loop):
            key = futs.pop(f.key)[0]
            try:
                value = f.result()
            except Exception as e:  # failed for good: retried, or its worker kept dying
                return key, failure_text(e)
            finally:
                f.release()
            done(key, value)
        return None
    finally:
        for _, f in futs.values():  # a failure or Ctrl-C: drop what is still queued
            f.cancel()


def run_dask(tasks, client, limit, run, record, retries: int = 0):
    """Run ``tasks`` on a Dask cluster, keeping about two points per worker thread queued.

    Parameters
    ----------
    tasks : list of tuple
        ``(key, scene dict, source)``.
    client : distributed.Client
        The cluster.
    limit : int or None
        The most points in flight.
    run, record : callable
        As for :func:`run_local`.
    retries : int
        Times a point whose ``run`` raises is run again.
    """
    from distributed import as_completed

    pending = deque(tasks)
    ac = as_completed(loop=client.loop)
    meta = {}  # future key -> (point key, future)
    mats = materials_payload()  # the materials registered in this process

    def window():
        n = cluster_threads(client)
        return min(limit, 2 * n) if limit else 2 * n

    def submit():
        key, scene, source = pending.popleft()
        f = _submit(client, mats, run, scene, source, pure=False, retries=retries)
        meta[f.key] = (key, f)
        ac.add(f)

    try:
        for _ in range(min(window(), len(pending))):
            submit()
        for f in ac:
            key = meta.pop(f.key)[0]
            try:
                res = f.result()
            except Exception as e:  # KilledWorker: it took its worker down, more than once
                kind = type(e).__name__
                res = (
                    _crashed(f"the worker process died running this point ({kind})")
                    if kind == "KilledWorker"
                    else {
                        **dict.fromkeys(RESULT_COLUMNS),
                        "status": "error",
                        "error": f"{kind}: {e}",
                    }
                )
            f.release()
            record(key, res)
            while pending and len(meta) < window():
                submit()
    finally:
        for _, f in meta.values():  # interrupted: drop what is still queued on the cluster
            f.cancel()
