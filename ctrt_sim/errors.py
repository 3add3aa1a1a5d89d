"""The one error hierarchy of ctrt-sim. Every class is a ``ValueError``.

- :class:`CtrtError`: base of everything the package raises on purpose.
- :class:`InputError`: an argument is out of its allowed range (names it).
- :class:`NoEquilibriumError`: the arguments are fine but no folded equilibrium
  exists there (for example ``T_ext`` above ``T_max(r_c)``).
- :class:`SolverError`: a numerical solve failed; the message says where.
- :class:`SceneError`: a scene or sweep file is wrong (names file and key).
"""


class CtrtError(ValueError):
    """Base class of all errors ctrt-sim raises on purpose."""


class InputError(CtrtError):
    """An argument is outside its allowed range."""


class NoEquilibriumError(CtrtError):
    """No folded (pocket) equilibrium exists for the given arguments."""


class SolverError(CtrtError):
    """A numerical solve did not converge; the message gives the state."""


class SceneError(CtrtError):
    """A scene file is malformed: one line naming the file, key, value and what is allowed."""
