"""The one error hierarchy of ctrt-sim. Every class is a ``ValueError``.

Callers decide what to do by the class of an error and its attributes, never
by its message text.

- :class:`CtrtError`: base of everything the package raises on purpose.
  ``key`` names the argument or scene key at fault when there is one.
- :class:`InputError`: an argument is out of its allowed range.
- :class:`NoEquilibriumError`: the arguments are fine but no folded
  equilibrium exists there (for example ``T_ext`` above ``T_max(r_c)``).

  - :class:`CannotHoldError`: the pocket cannot hold even at rest
    (``mu_c(r_c, T_ext = 0) > mu_s``); ``mu_rest`` and ``mu_s`` say by how much.
  - :class:`NotRealizableError`: the state exists in the model but is not
    physical (a Hookean fold with ``R' >= 0`` inside region 2, paper Sect. 2.1.3).
  - :class:`FoldLostError`: region 2 reaches ``R' = 0`` while being integrated.
  - :class:`BeyondLimitError`: a stretch beyond the material's limit (Gent's
    locking stretch).

    - :class:`LimitPointError`: the material's edge tension peaks before the
      fold vanishes (a softening material's snap), which the model does not describe.

- :class:`SolverError`: a numerical solve failed; the message says where.
- :class:`SceneError`: a scene or sweep file is wrong; ``source`` is the file,
  ``problems`` the list of one-line problems (``key`` is the first key named).
"""

from __future__ import annotations


class CtrtError(ValueError):
    """Base class of all errors ctrt-sim raises on purpose.

    Parameters
    ----------
    message : str
        One line saying what is wrong and what is allowed.
    key : str, optional
        The argument or scene key at fault (for example ``"r_m"``).
    """

    def __init__(self, message: str = "", *, key: str | None = None):
        super().__init__(one_line(message))
        self.key = key


def one_line(text) -> str:
    """``text`` with every character that does not print (a line break, a tab, a
    terminal escape: a key or value read from a file may hold one) written as its
    Python escape, so that an error's message stays one line, e.g. ``friction.\\n``.

    Parameters
    ----------
    text : str
        A message, or a part of one.

    Returns
    -------
    str
    """
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class InputError(CtrtError):
    """An argument is outside its allowed range."""


class NoEquilibriumError(CtrtError):
    """No folded (pocket) equilibrium exists for the given arguments."""


class CannotHoldError(NoEquilibriumError):
    """The pocket cannot hold even at rest: ``|mu_c(r_c, T_ext = 0)| > mu_s``.

    ``mu_rest < 0`` (the tension under the coin's edge above the one on top) means
    the rubber would slide off the top into the pocket, not over the edge.

    Attributes
    ----------
    mu_rest : float
        The friction coefficient the pocket needs at rest.
    mu_s : float
        The static friction coefficient available.
    """

    def __init__(self, message: str, *, mu_rest: float, mu_s: float, key: str | None = None):
        super().__init__(message, key=key)
        self.mu_rest = mu_rest
        self.mu_s = mu_s

    @classmethod
    def at_rest(cls, mu_rest: float, mu_s: float) -> CannotHoldError:
        """The error for a pocket that needs ``|mu_rest| > mu_s`` at ``T_ext = 0``."""
        why = f"mu_c = {mu_rest:.6g}"
        if mu_rest < 0:
            why += (
                ": the tension under the coin's edge exceeds the one on top, so the rubber "
                "slides off the top into the pocket"
            )
        return cls(
            f"mu_s = {mu_s:g}: the pocket cannot hold even at rest ({why})",
            mu_rest=mu_rest,
            mu_s=mu_s,
            key="mu_s",
        )


class NotRealizableError(NoEquilibriumError):
    """The model has a state there, but it is not physically realizable."""


class FoldLostError(NoEquilibriumError):
    """Region 2 reached ``R' = 0``: the fold (pocket) is not realizable there."""


class BeyondLimitError(NoEquilibriumError):
    """A stretch beyond the material's limit (for example Gent's locking stretch)."""


class LimitPointError(BeyondLimitError):
    """The edge tension peaks before the fold vanishes (a limit point, where the sheet
    snaps), so ``T_max`` from the fold's end does not describe the material there."""


class WorkerDiedError(CtrtError):
    """A worker process of a local pool died (killed by a signal, or out of memory); the
    message says what was kept."""


class SolverError(CtrtError):
    """A numerical solve did not converge; the message gives the state."""


class SceneError(CtrtError):
    """A scene or sweep file is malformed: one line naming the file, key, value and what is allowed.

    Attributes
    ----------
    source : str or None
        The file (or ``"<scene>"`` for a dict).
    problems : list of str
        Every problem found, one line each (the message joins them with ``"; "``).
    """

    def __init__(
        self,
        message: str,
        *,
        source: str | None = None,
        problems: list[str] | None = None,
        key: str | None = None,
    ):
        super().__init__(message, key=key)
        self.source = source
        self.problems = [one_line(p) for p in problems or []]
