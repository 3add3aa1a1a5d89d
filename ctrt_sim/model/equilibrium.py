"""Equilibrium of the coin pocket: the public solve functions.

``equilibrium(r_c, T_ext)`` solves the physical question (given the stretch on
the coin and the edge tension, where is the hole); ``equilibrium_at_hole(r_c,
r_h)`` the paper's Fig. 12/16 view; ``release_tension(r_c, mu_s)`` the edge
tension at which the capstan limit ``mu_c = mu_s`` is reached (Eqs. 17, 25);
``T_max(r_c)`` the largest edge tension a fold can carry.

Lengths in coin radii, tensions in T0 = 4 G h0. How a state is found is the
material's choice (:attr:`Material.solver`): the Hookean sheet in closed form
(:mod:`ctrt_sim.model._closed_form`), every other material by phase-plane
shooting (:mod:`ctrt_sim.model._general`); :func:`solver_for` is the one
dispatch.
"""

from __future__ import annotations

from .._checks import check_r_c, check_r_m, check_rtol, number
from ..errors import BeyondLimitError, CtrtError, NoEquilibriumError, SolverError
from ._closed_form import ClosedForm
from ._general import Shooting
from .catalog import get_material
from .limit_point import check_fold_rises
from .material import Material
from .state import Equilibrium

SOLVERS = {"closed-form": ClosedForm(), "shooting": Shooting()}


def solver_for(mat: Material):
    """The solver object that material ``mat`` asks for (``mat.solver``)."""
    return SOLVERS[mat.solver]


def _common(r_c, r_m, rtol, material, limit_point=False):
    """Checked arguments and the solver; refuses ``r_c`` beyond the material's limit
    and (``limit_point``) where its edge tension peaks before the fold's end
    (:mod:`ctrt_sim.model.limit_point`)."""
    r_c = check_r_c(r_c)
    r_m = check_r_m(r_m, r_c)
    rtol = check_rtol(rtol)
    mat = get_material(material)
    if not mat.top_within_limit(r_c):
        raise BeyondLimitError(
            f"r_c = {r_c:g}: the stretch on top of the coin (1/r_c = {1 / r_c:.4g}) is beyond "
            f"the limit of {mat!r}",
            key="r_c",
        )
    if limit_point:
        check_fold_rises(mat, r_c, r_m)
    return r_c, r_m, rtol, mat, solver_for(mat)


HINT = (
    "the sheet's equations became too stiff to integrate here (a strongly softening "
    "material at strong stretch, or one near its locking stretch): a weaker stretch, a "
    "larger r_c, may work"
)


def _guard(fn, r_c=None, mat=None):
    """Turn integrator failures into typed errors (never a raw traceback); a
    :class:`SolverError` says at which ``r_c``, for which material, and what may help."""
    try:
        return fn()
    except SolverError as e:
        if r_c is None:
            raise
        raise SolverError(f"r_c = {r_c:g}, {mat!r}: {e}; {HINT}", key="r_c") from None
    except CtrtError:
        raise
    except (ZeroDivisionError, OverflowError, ValueError) as e:
        raise SolverError(f"numerical failure in the shooting solve: {e}") from None


def T_max(r_c: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8) -> float:
    """Largest edge tension a fold can carry at ``r_c``: the limit ``r_h -> r_c``.

    There ``R_h -> 1`` and region 2 vanishes; above it the coin is ejected.

    Parameters
    ----------
    r_c : float
        Material radius on the coin's edge, in ``(0, 1)``.
    material : str or Material
        ``hookean``, ``neo-hookean`` (default), ``mooney-rivlin``, ``gent`` or an object.
    r_m : float
        Material radius of the held edge (coin radii), ``> r_c``.
    rtol : float
        Relative tolerance, in ``[1e-12, 1e-2]``.

    Returns
    -------
    float
        ``T_max`` in T0.

    Raises
    ------
    InputError
        An argument out of range.
    NoEquilibriumError
        The stretch on the coin is beyond the material's limit.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> round(cs.T_max(0.4), 4)  # the largest edge tension a fold at r_c = 0.4 carries (T0)
    0.1772
    """
    r_c, r_m, rtol, mat, solver = _common(r_c, r_m, rtol, material, limit_point=True)
    return _guard(lambda: solver.T_max(mat, r_c, r_m, rtol), r_c, mat)


def equilibrium(
    r_c: float,
    T_ext: float = 0.0,
    *,
    material="neo-hookean",
    r_m: float = 1.2,
    rtol: float = 1e-8,
    q_guess: float | None = None,
    warm: dict | None = None,
) -> Equilibrium:
    """Equilibrium for a stretch on the coin ``r_c`` and an edge tension ``T_ext``.

    Solves for the hole radius ``r_h`` (``r_c < r_h < r_m``) with the boundary
    conditions of paper Table 1.

    Parameters
    ----------
    r_c : float
        Material radius on the coin's edge, in ``(0, 1)`` (``1/r_c`` is the stretch on top).
    T_ext : float
        Edge tension at ``r_m`` in T0 = 4 G h0, ``>= 0``.
    material : str or Material
        ``hookean``, ``neo-hookean`` (default), ``mooney-rivlin``, ``gent`` or an object.
    r_m : float
        Material radius of the held edge (coin radii), ``> r_c`` and beyond the rest hole.
    rtol : float
        Relative tolerance of ``r_h``, ``R_h`` and ``mu_c``, in ``[1e-12, 1e-2]``.
    q_guess : float, optional
        A previous ``R_h/r_h`` to start from when stepping along a path.
    warm : dict, optional
        The caller's store of what earlier solves on each curve left (start empty, keep
        it for one path, e.g. one simulation): with ``q_guess`` a solve starts from it.
        Nothing is kept between calls without it (the result depends on the arguments
        alone). Ignored by the closed-form (Hookean) solver.

    Returns
    -------
    Equilibrium
        The state; ``valid`` is False (with ``reason``) when it is not realizable.

    Raises
    ------
    InputError
        An argument out of range.
    NoEquilibriumError
        ``T_ext >= T_max(r_c)`` (no fold can hold), or a stretch beyond the
        material's limit.
    SolverError
        A numerical solve failed.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> e = cs.equilibrium(0.5, 0.0, material="hookean")  # r_c, T_ext (T0)
    >>> print(e)
    Equilibrium[hookean, r_m=1.2] r_c=0.5 T_ext=0 T0 -> r_h=0.772703 R_h=0.772703 ... [valid]
    >>> e = cs.equilibrium(0.4, 0.1)  # neo-Hookean, the default
    >>> print(round(e.r_h, 4), round(e.R_h, 4), round(e.mu_c, 4))
    0.552 0.8785 0.4162
    """
    r_c, r_m, rtol, mat, solver = _common(r_c, r_m, rtol, material)
    T_ext = number("T_ext", T_ext, 0.0, None, lo_open=False)
    kw = {} if warm is None or mat.solver != "shooting" else {"warm": warm}
    try:
        return _guard(
            lambda: solver.at_tension(mat, r_c, T_ext, r_m, rtol, q_guess, **kw), r_c, mat
        )
    except NoEquilibriumError as err:
        if type(err) is NoEquilibriumError:  # at or above the fold end's tension: a fold
            check_fold_rises(mat, r_c, r_m)  # may still hold there if T_ext peaks before
        raise


def equilibrium_at_hole(
    r_c: float, r_h: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
) -> Equilibrium:
    """Equilibrium for a given hole radius ``r_h`` in ``(r_c, r_m)``; ``T_ext`` is computed.

    The paper's view of Figs. 12 and 16. A hole wider than the rest hole needs
    ``T_ext < 0`` (the rim pushing inward): such a state is returned with
    ``valid = False``.

    Parameters
    ----------
    r_c, r_h : float
        Material radii of the coin's edge and of the hole.
    material, r_m, rtol
        As for :func:`equilibrium`.

    Returns
    -------
    Equilibrium

    Raises
    ------
    InputError, NoEquilibriumError, SolverError
        As for :func:`equilibrium`.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> round(cs.equilibrium_at_hole(0.5, 0.6, material="hookean").mu_c, 3)  # paper: 0.804
    0.804
    """
    r_c, r_m, rtol, mat, solver = _common(r_c, r_m, rtol, material, limit_point=True)
    r_h = number("r_h", r_h, r_c, r_m)
    return _guard(lambda: solver.at_hole(mat, r_c, r_h, r_m, rtol), r_c, mat)


def release_tension(
    r_c: float, mu_s: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
) -> float:
    """Edge tension (T0) at which a sheet held at ``r_c`` starts to slip: ``mu_c = mu_s``.

    ``mu_c`` rises monotonically with ``T_ext`` from its rest value to infinity at
    ``T_max``, so the root is unique.

    Parameters
    ----------
    r_c : float
        Material radius on the coin's edge, in ``(0, 1)``.
    mu_s : float
        Static friction coefficient of rubber on the coin, ``>= 0``.
    material, r_m, rtol
        As for :func:`equilibrium`.

    Returns
    -------
    float
        The release tension in T0.

    Raises
    ------
    CannotHoldError
        The pocket cannot hold even at rest (``mu_c(r_c, 0) > mu_s``).
    NotRealizableError
        The state at release is not realizable (Hookean, ``r_c < 1/3``).
    InputError, SolverError
        As for :func:`equilibrium`.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> round(cs.release_tension(0.4, 0.6), 4)  # r_c = 0.4, mu_s = 0.6: in T0
    0.1418
    """
    return release_state(r_c, mu_s, material=material, r_m=r_m, rtol=rtol).T_ext


def release_state(
    r_c: float, mu_s: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
) -> Equilibrium:
    """The equilibrium at the release point (see :func:`release_tension`).

    Returns
    -------
    Equilibrium
        The state with ``mu_c = mu_s``.

    Raises
    ------
    CannotHoldError, NotRealizableError, InputError, SolverError
        As for :func:`release_tension`.

    Parameters
    ----------
    r_c, mu_s : float
        As for :func:`release_tension`.
    material, r_m, rtol
        As for :func:`equilibrium`.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> s = cs.release_state(0.4, 0.6)
    >>> print(round(s.T_ext, 4), round(s.mu_c, 4))
    0.1418 0.6
    """
    return outward_release(r_c, mu_s, material=material, r_m=r_m, rtol=rtol, inward=True)


def outward_release(r_c, mu_s, *, material, r_m, rtol, inward: bool = False) -> Equilibrium:
    """The state where ``mu_c`` reaches ``mu_s`` as ``T_ext`` rises (the rubber about to
    slip onto the coin's top), as :func:`release_state`; with ``inward`` False a rest
    state that the tension under the edge wins (``mu_c < -mu_s``) is not refused: the
    simulator, which follows that back-slip itself, asks so.

    Parameters
    ----------
    r_c, mu_s, material, r_m, rtol
        As for :func:`release_state`.
    inward : bool
        Refuse (:class:`CannotHoldError`) a rest state with ``mu_c < -mu_s`` too.

    Returns
    -------
    Equilibrium
    """
    r_c, r_m, rtol, mat, solver = _common(r_c, r_m, rtol, material, limit_point=True)
    mu_s = number("mu_s", mu_s, 0.0, None, lo_open=False)
    return _guard(lambda: solver.at_release(mat, r_c, mu_s, r_m, rtol, inward), r_c, mat)


def rest_friction(
    r_c: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
) -> float:
    """``mu_c`` at rest (``T_ext = 0``): the least friction that holds the coin at all.

    Parameters
    ----------
    r_c : float
        Material radius on the coin's edge, in ``(0, 1)``.
    material, r_m, rtol
        As for :func:`equilibrium`.

    Returns
    -------
    float
        ``mu_c(r_c, T_ext = 0)``; the pocket holds at rest when ``mu_s`` is at least this.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> round(cs.rest_friction(0.4), 4)  # a pocket at r_c = 0.4 holds at rest for mu_s >= this
    0.3125
    """
    r_c, r_m, rtol, mat, solver = _common(r_c, r_m, rtol, material)
    return _guard(lambda: solver.mu_rest(mat, r_c, r_m, rtol), r_c, mat)


def state_from_q(
    r_c: float, q: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
) -> Equilibrium:
    """The state with hole hoop stretch ``q = R_h/r_h`` (shooting, any material).

    Used by the rate-dependent slip, whose algebraic unknown is ``q``.

    Parameters
    ----------
    r_c : float
        Material radius on the coin's edge.
    q : float
        ``R_h / r_h``, in ``[1, 1/r_c)``.
    material, r_m, rtol
        As for :func:`equilibrium`.

    Returns
    -------
    Equilibrium
    """
    mat = get_material(material)
    return _guard(lambda: SOLVERS["shooting"].at_q(mat, r_c, q, r_m, rtol))
