"""What a run produces: its events, its time series and its summary.

Units: times in s, tensions in T0 = 4 G h0, lengths in coin radii; with
``[units]`` also N/m and N. Quantities that do not exist (after ejection there
is no fold) are ``None`` in a row and an empty cell in the CSV.
"""

from __future__ import annotations

import csv
from dataclasses import asdict, dataclass, field

from .kinds import EventKind, StopReason
from .scene import Scene

COLUMNS = ["t_s", "step", "T_ext_T0", "r_c", "r_h", "R_h", "mu_c", "phase"]
UNIT_COLUMNS = ["T_ext_N_per_m", "edge_force_N"]


@dataclass(frozen=True)
class Event:
    """A stick-slip event.

    Attributes
    ----------
    kind : EventKind
        What happened (:class:`~ctrt_sim.sim.kinds.EventKind`; plain text is
        read as its member, and an unknown kind raises ``ValueError``).
    t : float
        Time (s).
    T_ext : float
        Edge tension at that time (T0).
    r_c : float
        Material radius on the coin's edge then.
    note : str
        Why it happened, in words.
    """

    kind: str
    t: float
    T_ext: float
    r_c: float
    note: str = ""

    def __post_init__(self):
        object.__setattr__(self, "kind", EventKind(self.kind))

    def as_dict(self) -> dict:
        """The event as a dict of plain values (for ``summary.json``)."""
        return asdict(self) | {"kind": self.kind.value}


@dataclass
class Result:
    """Outcome of :func:`~ctrt_sim.sim.stepper.simulate`.

    Attributes
    ----------
    scene : Scene
        What was run.
    events : list of Event
        In time order.
    rows : list of dict
        One per output step or cascade sub-state, keys :data:`COLUMNS` (plus
        :data:`UNIT_COLUMNS` with ``[units]``); ``phase`` is a
        :class:`~ctrt_sim.sim.kinds.Phase` value (``stick``, ``slip``, ``creep``
        or ``ejected``); quantities undefined after ejection are ``None``.
    states : list of Equilibrium or None
        The solved state of each row (``None`` where there is no fold), so that
        drawing a run never solves a state again.
    stop_reason : StopReason or str
        Why the run ended: a :class:`~ctrt_sim.sim.kinds.StopReason` (or its
        value as plain text; read it with ``StopReason(res.stop_reason)``).
    error : str or None
        The message of a failed solve (the run stopped there).
    """

    scene: Scene
    events: list[Event] = field(default_factory=list)
    rows: list[dict] = field(default_factory=list)
    states: list = field(default_factory=list, repr=False)
    stop_reason: str = StopReason.END_OF_PUSH
    error: str | None = None

    @property
    def ejected(self) -> bool:
        """Whether the coin was ejected."""
        return any(e.kind == EventKind.EJECTION for e in self.events)

    def first(self, kind: EventKind) -> Event | None:
        """The first event of ``kind`` (an :class:`EventKind` or its value), or None."""
        return next((e for e in self.events if e.kind == kind), None)

    def count(self, kind: EventKind) -> int:
        """How many events of ``kind`` (an :class:`EventKind` or its value)."""
        return sum(1 for e in self.events if e.kind == kind)

    @property
    def columns(self) -> list[str]:
        """The CSV columns of this run."""
        return COLUMNS + (UNIT_COLUMNS if self.scene.units else [])

    def summary(self, files: list[str] | None = None) -> dict:
        """The ``summary.json`` content; the same scene gives the same dict.

        Parameters
        ----------
        files : list of str, optional
            The files the run wrote into its folder (names relative to it,
            ``summary.json`` included), stored as ``"files"``; without it there
            is no ``"files"`` key.

        Returns
        -------
        dict
        """
        sc = self.scene

        def ev(e):
            return None if e is None else {"t": e.t, "T_ext": e.T_ext, "r_c": e.r_c}

        out = {
            "scene": sc.name,
            "material": repr(sc.material),
            "r_c": sc.r_c,
            "r_m": sc.r_m,
            "mu_s": sc.mu_s,
            "mu_k": sc.mu_k,
            "slip_model": "rate-dependent" if sc.drag else "quasi-static",
            "drag": sc.drag,
            "ejected": self.ejected,
            "release": ev(self.first(EventKind.SLIP_START)),
            "ejection": ev(self.first(EventKind.EJECTION)),
            "events": [e.as_dict() for e in self.events],
            "stop_reason": str(self.stop_reason),
            "error": self.error,
            "n_rows": len(self.rows),
            "event_counts": {k.value: n for k in EventKind if (n := self.count(k))},
            "inputs": sc.inputs(),
        }
        if files is not None:
            out["files"] = list(files)
        if sc.units:
            T0 = sc.units.T0_N_per_m
            rel = self.first(EventKind.SLIP_START)
            pulls = [r for r in self.rows if r.get("edge_force_N") is not None]
            at_rel = [
                r for r in pulls if rel is not None and (r["t_s"], r["r_c"]) == (rel.t, rel.r_c)
            ]
            top = max(pulls, key=lambda r: r["edge_force_N"]) if pulls else None
            out["units"] = {
                "T0_N_per_m": T0,
                "release_T_ext_N_per_m": None if rel is None else rel.T_ext * T0,
                # the pull on the held edge, T_ext 2 pi R(r_m) R_c (N): at the release,
                # and the largest of the run (during a slip R(r_m) grows at frozen T_ext)
                "release_edge_force_N": at_rel[0]["edge_force_N"] if at_rel else None,
                "max_edge_force_N": None if top is None else top["edge_force_N"],
                "max_edge_force_t_s": None if top is None else top["t_s"],
            }
        return out

    def to_csv(self, path) -> None:
        """Write the time series; empty cells where a quantity is undefined."""
        cols = self.columns
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            for r in self.rows:
                w.writerow(["" if r.get(c) is None else _cell(r.get(c)) for c in cols])


def _cell(v):
    """A CSV cell: floats (numpy's too) as their shortest round-trip text."""
    return repr(float(v)) if isinstance(v, float) else v
