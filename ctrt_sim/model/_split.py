"""A batch solved in parts where its shared step gives up.

The batch integrator takes one step for every element, so one element it cannot
integrate (next to a locking stretch, or a strongly softening sheet at strong stretch)
stops the whole batch with a :class:`~ctrt_sim.SolverError`. :func:`solve_in_parts`
then solves the halves apart (split by ``r_c``, then by position) down to single
elements; an element that fails alone is marked ``failed``, with ``nan`` values. Each
element is solved to its own tolerance, so the parts give what the whole would have
(to that tolerance; the release batch, with no shared first guesses, exactly).
"""

from __future__ import annotations

import numpy as np

from ..errors import SolverError


def _halves(rc: np.ndarray) -> np.ndarray:
    """A cut of ``rc``'s elements in two: by value of ``r_c``, else by position."""
    cols = np.unique(rc)
    if cols.size > 1:
        return rc < cols[cols.size // 2]
    return np.arange(rc.size) < rc.size // 2


def solve_in_parts(run, rc: np.ndarray, empty: dict) -> dict:
    """``run(idx)`` for every element, in parts where a part fails.

    Parameters
    ----------
    run : callable
        ``run(idx) -> dict of ndarray`` for the elements ``idx`` (int array); it raises
        :class:`~ctrt_sim.SolverError` when the integrator gives up.
    rc : ndarray
        Every element's ``r_c`` (flat), which the parts are cut by first.
    empty : dict of ndarray
        The result for every element as a failed one gives it (the inputs and ``nan``,
        flags False); filled in place where the parts succeed.

    Returns
    -------
    dict of ndarray
        ``empty`` filled, with ``failed`` (bool): True where an element failed alone.
    """
    out = empty
    out["failed"] = np.zeros(rc.size, bool)
    todo = [np.arange(rc.size)]
    while todo:  # each failure splits its part in two: at most 2 n - 1 parts
        idx = todo.pop()
        try:
            part = run(idx)
        except SolverError:
            if idx.size == 1:
                out["failed"][idx] = True
                continue
            cut = _halves(rc[idx])
            todo += [idx[~cut], idx[cut]]
            continue
        for k, v in part.items():
            out[k][idx] = v
    return out
