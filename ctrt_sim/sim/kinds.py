"""Every event kind, row phase and stop reason of a run, declared once.

Each member is a string (``EventKind.SLIP_START == "slip_start"``), so
``summary.json``, the CSV and comparisons with plain text keep working; its
attributes say how every report and picture shows it: ``words`` (the console
and the timeline), ``label`` (a legend), ``color`` and ``marker`` (matplotlib).
Code branches on members, never on message or stop-reason text.

To add an event kind: add a member here with its words, label, colour and
marker; the result, ``summary.json``, the console report, the timeline and the
animation read this table.
"""

from __future__ import annotations

from enum import StrEnum


class _Styled(StrEnum):
    """A string member with the words, legend label, colour and marker that show it."""

    def __new__(cls, value: str, words: str, label: str, color: str, marker: str = "o"):
        obj = str.__new__(cls, value)
        obj._value_ = value
        obj.words, obj.label, obj.color, obj.marker = words, label, color, marker
        return obj


class EventKind(_Styled):
    """What happened at an event (``Event.kind``)."""

    SLIP_START = "slip_start", "slip starts", "slip", "tab:red", "v"
    RESTICK = "restick", "re-sticks", "re-stick", "tab:green", "^"
    EJECTION = "ejection", "coin ejected", "ejection", "black", "X"
    BACK_SLIP = "back_slip", "back-slip", "back-slip", "tab:brown", "v"
    CREEP_START = "creep_start", "creep starts", "creep", "tab:orange", ">"
    CREEP_END = "creep_end", "creep ends", "creep ends", "tab:orange", "<"


class Phase(_Styled):
    """What the rubber does in a row of the time series (``row["phase"]``)."""

    STICK = "stick", "stuck", "stuck", "tab:green"
    SLIP = "slip", "slipping", "slip", "tab:purple"
    CREEP = "creep", "creeping", "creep", "tab:orange"
    EJECTED = "ejected", "ejected", "ejected", "0.3"


class StopReason(_Styled):
    """Why a run ended (``Result.stop_reason``). ``words`` is the console's sentence."""

    END_OF_PUSH = "end of push", "end of the push (the coin is held)", "held", "0.2"
    CREEPING = (
        "end of push (creeping)",
        "end of the push (the rubber is still creeping)",
        "still creeping",
        "tab:orange",
    )
    SLIPPING = (
        "end of push (still slipping)",
        "end of the push (the rubber is still slipping)",
        "still slipping",
        "tab:purple",
    )
    EJECTION = "ejection", "the coin was ejected", "ejected", "black"
    NOT_REALIZABLE = "not realizable", "the model's limit was reached", "model limit", "tab:gray"
    ERROR = "error", "a solve failed", "solve failed", "tab:red"
    INTERRUPTED = (
        "interrupted",
        "interrupted (Ctrl-C or a termination signal): the run did not finish",
        "interrupted",
        "tab:red",
    )

    @property
    def push_ended(self) -> bool:
        """The push ran to its end (held, creeping or slipping)."""
        return self in (StopReason.END_OF_PUSH, StopReason.CREEPING, StopReason.SLIPPING)


EVENT_KINDS = tuple(EventKind)
PHASES = tuple(Phase)
STOP_REASONS = tuple(StopReason)
