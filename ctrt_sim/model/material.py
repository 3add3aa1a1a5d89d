"""What a material is: an incompressible strain energy ``W(l1, l2)`` that declares itself.

Units: ``W`` is per unit undeformed volume in units of the small-strain shear
modulus ``G`` (so every model has ``G = 1``: ``W_11(1, 1) = 4`` and
``W_12(1, 1) = 2``), and tensions come out in ``T0 = 4 G h0``. ``l1`` is the
radial stretch ``|R'|``, ``l2`` the hoop stretch ``R/r``; the thickness stretch
is ``l3 = 1/(l1 l2)``.

A material class carries everything ctrt-sim needs to know about it, once:
its ``name``, a one-line ``description``, its ``parameters`` (:class:`Parameter`:
default, range, meaning, symbol), its ``limits`` in words, a display ``title``
and optionally a figure ``style``; and it computes ``W`` and
``(W_1, W_2, W_11, W_12)`` (``W_i = dW/dl_i``), for floats and for numpy arrays.
The catalogue (:mod:`ctrt_sim.model.catalog`) derives the rest from the class:
scene keys, spec strings such as ``"gent(J_m=20)"``, ``summary.json`` inputs,
``ctrt-sim materials``, labels and styles. Models written through the invariants
``I1 = l1^2 + l2^2 + l3^2`` and ``I2 = l1^-2 + l2^-2 + l3^-2`` only need
``psi(I1, I2)`` and its derivatives (:class:`InvariantMaterial`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError

L1_LO, L1_HI = 1e-6, 1e6  # the bracket of the tension-free radial stretch
L1_ITER = 100  # safeguarded Newton steps at most
L1_RTOL = 1e-15  # ... until a step is this small, relative


@dataclass(frozen=True)
class Parameter:
    """One parameter of a strain energy: default, allowed range, meaning and symbol.

    Parameters
    ----------
    name : str
        The keyword (a Python identifier): the scene key ``material.<name>``.
    default : float
        Its value when not given.
    low, high : float
        The allowed range (``-inf``/``inf``: unbounded on that side).
    low_open, high_open : bool
        Whether the bound itself is excluded.
    meaning : str
        What it does, in a few words (``ctrt-sim materials``).
    symbol : str or None
        How figures write it (matplotlib TeX, e.g. ``"$J_m$"``); default: the name.
    """

    name: str
    default: float
    low: float = -math.inf
    low_open: bool = False
    high: float = math.inf
    high_open: bool = False
    meaning: str = ""
    symbol: str | None = None

    def check(self, value, model: str) -> float:
        """``value`` as a float inside the allowed range, or :class:`InputError`.

        Parameters
        ----------
        value : float
            The value given.
        model : str
            The material's name, for the message.

        Returns
        -------
        float

        Raises
        ------
        InputError
            Not a number, not finite, or out of range (the message names the key).
        """
        key = f"{model}: {self.name}"
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"{key} = {value!r}: must be a number", key=self.name)
        v = float(value)
        lo_bad = v <= self.low if self.low_open else v < self.low
        hi_bad = v >= self.high if self.high_open else v > self.high
        if not math.isfinite(v) or lo_bad or hi_bad:
            raise InputError(f"{key} = {value!r}: must be {self.allowed()}", key=self.name)
        return v

    def allowed(self) -> str:
        """The allowed range as text (``> 0``, ``>= 0``, ``in (0, 10]``, ``finite``)."""
        lo = f"{'>' if self.low_open else '>='} {self.low:g}"
        hi = f"{'<' if self.high_open else '<='} {self.high:g}"
        if math.isfinite(self.low) and math.isfinite(self.high):
            return (
                f"in {'(' if self.low_open else '['}{self.low:g}, "
                f"{self.high:g}{')' if self.high_open else ']'}"
            )
        return lo if math.isfinite(self.low) else hi if math.isfinite(self.high) else "finite"

    @property
    def tex(self) -> str:
        """The symbol for figures."""
        return self.symbol or self.name.replace("_", r"\_")


def number_text(v: float) -> str:
    """A parameter value as ctrt-sim writes it: ``30``, ``0.1``, ``12.63457`` (round trip)."""
    s = f"{v:g}"
    return s if float(s) == v else repr(float(v))


def _l1_free_newton(derivs, b):
    """``W_1(a, b) = 0`` for an array ``b`` (see :meth:`Material.l1_free`), elementwise
    the same bracket, start and safeguarded Newton steps; ``nan`` where no root."""
    import numpy as np

    hi = np.where(b > 0, 1.0 / np.sqrt(b), 1.0)
    alive = np.ones(b.shape, bool)
    while True:  # widen the bracket until W_1(hi) >= 0 (as the scalar loop does)
        short = alive & (derivs(hi, b)[0] < 0.0)
        if not short.any():
            break
        hi = np.where(short, 2.0 * hi, hi)
        alive &= hi <= L1_HI
    lo = np.full(b.shape, L1_LO)
    alive &= ~(derivs(lo, b)[0] > 0.0)
    a = np.clip(1.0 / np.sqrt(b), lo, hi)
    idx = np.flatnonzero(alive)  # the elements still iterating
    for _ in range(L1_ITER):
        if not idx.size:
            break
        ai, bi, lo_i, hi_i = a[idx], b[idx], lo[idx], hi[idx]
        w1, _, w11, _ = derivs(ai, bi)
        up = w1 > 0
        hi_i, lo_i = np.where(up, ai, hi_i), np.where(up, lo_i, ai)
        a_new = ai - np.where(w11 > 0, w1 / w11, np.inf)
        a_new = np.where((lo_i < a_new) & (a_new < hi_i), a_new, 0.5 * (lo_i + hi_i))
        a[idx], lo[idx], hi[idx] = a_new, lo_i, hi_i
        idx = idx[np.abs(a_new - ai) > L1_RTOL * ai]
    return np.where(alive, a, np.nan)


def radial_tension(W1, l2):
    """Radial tension per deformed length in T0 from the stress ``W_1``: ``W_1 / (4 l2)``.

    (``T_r = sigma_rr h`` with ``h = h0/(l1 l2)`` and ``sigma_rr = l1 W_1`` in units of G,
    over ``T0 = 4 G h0``; paper Eqs. 9, 23.) Floats or arrays.

    Parameters
    ----------
    W1 : float or ndarray
        The stress ``dW/dl1`` (units of G).
    l2 : float or ndarray
        The hoop stretch.

    Returns
    -------
    float or ndarray
        ``T_r`` in T0.
    """
    return W1 / (4.0 * l2)


class Material:
    """Base class: an incompressible strain energy ``W(l1, l2)`` (units of G).

    A subclass sets the class attributes below and implements :meth:`W` and
    :meth:`derivs`; :func:`ctrt_sim.register_material` makes it usable everywhere.
    The default ``__init__`` takes the declared parameters (keywords, or positional
    in declaration order), checks their ranges and stores them as attributes of
    the same name.

    Attributes
    ----------
    name : str
        How scenes and spec strings name it (lower case, e.g. ``"gent"``).
    title : str or None
        How figures and reports name it (e.g. ``"Gent"``); default: ``name``.
    description : str
        One line: what it models (its energy).
    parameters : tuple of Parameter
        Its parameters.
    limits : str
        Where it stops being valid, in words.
    style : dict or None
        Figure style (``color``, ``lw``, ``alpha``, ``zorder``); None: a default one.
    solver : str
        ``"shooting"`` (phase-plane shooting, any material) or ``"closed-form"`` (the
        Hookean solution of paper Eq. 8).
    """

    name = "material"
    title: str | None = None
    description = ""
    parameters: tuple[Parameter, ...] = ()
    limits = "none: any stretch"
    style: dict | None = None
    solver = "shooting"

    def __init__(self, *args, **params):
        if len(args) > len(self.parameters):
            raise InputError(f"{self.name}: takes {len(self.parameters)} parameters")
        for p, v in zip(self.parameters, args, strict=False):  # positional, in order
            if p.name in params:
                raise InputError(f"{self.name}: {p.name} given twice", key=p.name)
            params[p.name] = v
        known = {p.name: p for p in self.parameters}
        for k in params:
            if k not in known:
                raise InputError(f"{self.name}: {k} is not a parameter", key=k)
        for p in self.parameters:
            object.__setattr__(self, p.name, p.check(params.get(p.name, p.default), self.name))

    def params(self) -> dict:
        """The parameters' values, ``{name: float}``, in declaration order."""
        return {p.name: float(getattr(self, p.name)) for p in self.parameters}

    def spec(self) -> str:
        """The material as text that :func:`ctrt_sim.get_material` reads back:
        ``neo-hookean``, ``gent(J_m=20)``."""
        p = self.params()
        inner = ", ".join(f"{k}={number_text(v)}" for k, v in p.items())
        return f"{self.name}({inner})" if p else self.name

    def __repr__(self) -> str:
        return self.spec()

    def __eq__(self, other) -> bool:
        return type(other) is type(self) and other.params() == self.params()

    def __hash__(self) -> int:
        return hash((type(self), tuple(self.params().items())))

    def W(self, a: float, b: float) -> float:  # noqa: N802 (paper's symbol)
        raise NotImplementedError

    def derivs(self, a: float, b: float) -> tuple[float, float, float, float]:
        """Return ``(W_1, W_2, W_11, W_12)`` at ``l1 = a``, ``l2 = b``."""
        raise NotImplementedError

    def W1(self, a: float, b: float) -> float:  # noqa: N802
        return self.derivs(a, b)[0]

    def T_radial(self, a: float, b: float) -> float:  # noqa: N802
        """Radial tension per deformed length, T0 units: ``T_r = W_1 / (4 l2)``."""
        return radial_tension(self.W1(a, b), b)

    def T_hoop(self, a: float, b: float) -> float:  # noqa: N802
        """Hoop tension per deformed length, T0 units: ``T_phi = W_2 / (4 l1)``."""
        return self.derivs(a, b)[1] / (4.0 * a)

    def top_within_limit(self, r_c):
        """Whether the stretch on top of the coin, ``l1 = l2 = 1/r_c``, is within the
        material's limit (Gent locks; the others have none). Floats or arrays of ``r_c``."""
        if isinstance(r_c, float):  # the scalar path: no numpy
            W1 = self.derivs(1.0 / r_c, 1.0 / r_c)[0]
            return math.isfinite(W1) and W1 > 0
        import numpy as np

        L = 1.0 / np.asarray(r_c, dtype=float)
        with np.errstate(all="ignore"):
            W1 = np.asarray(self.derivs(L, L)[0], dtype=float) * np.ones_like(L)
        ok = np.isfinite(W1) & (W1 > 0)
        return bool(ok) if ok.ndim == 0 else ok

    def lock_r_c(self) -> float | None:
        """Smallest ``r_c`` whose stretch on the coin the material can take, or None
        when there is no limit in ``(1e-3, 1)`` (bisection to 1e-15)."""
        if self.top_within_limit(1e-3) or not self.top_within_limit(0.999):
            return None
        lo, hi = 1e-3, 0.999
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if self.top_within_limit(mid) else (mid, hi)
        return hi

    def l1_free(self, b: float) -> float:
        """Radial stretch with zero radial tension (``W_1(l1, b) = 0``) at hoop stretch b.

        This is the boundary condition at the hole (paper Table 1). Returns
        ``nan`` where no positive root exists (caller flags it). Default:
        safeguarded Newton from the neo-Hookean value ``b**-0.5``.
        """
        lo, hi = L1_LO, 1.0 / math.sqrt(b) if b > 0 else 1.0
        while self.W1(hi, b) < 0.0:
            hi *= 2.0
            if hi > L1_HI:
                return math.nan
        if self.W1(lo, b) > 0.0:
            return math.nan
        a = 1.0 / math.sqrt(b)
        a = min(max(a, lo), hi)
        for _ in range(L1_ITER):
            w1, _, w11, _ = self.derivs(a, b)
            if w1 > 0:
                hi = a
            else:
                lo = a
            step = w1 / w11 if w11 > 0 else math.inf
            a_new = a - step
            if not lo < a_new < hi:
                a_new = 0.5 * (lo + hi)
            if abs(a_new - a) <= L1_RTOL * a:
                return a_new
            a = a_new
        return a

    def l1_free_vec(self, b):
        """Array version of :meth:`l1_free` (``nan`` where no root): the same safeguarded
        Newton on all elements at once (``derivs`` must take arrays, as the batch
        solver needs anyway)."""
        import numpy as np

        b = np.asarray(b, dtype=float)
        flat = b.ravel()
        with np.errstate(all="ignore"):
            a = _l1_free_newton(self.derivs, flat)
        return a.reshape(b.shape)


class InvariantMaterial(Material):
    """A model given as ``psi(I1, I2)``; stretch derivatives follow by the chain rule.

    Subclasses implement :meth:`psi_derivs` returning
    ``(psi_1, psi_2, psi_11, psi_12, psi_22)`` (derivatives with respect to I1, I2).
    """

    def invariants(self, a, b):
        c = 1.0 / (a * a * b * b)
        return a * a + b * b + c, 1.0 / (a * a) + 1.0 / (b * b) + a * a * b * b

    def psi(self, I1, I2):  # noqa: N803
        raise NotImplementedError

    def psi_derivs(self, I1, I2):  # noqa: N803
        raise NotImplementedError

    def W(self, a, b):
        return self.psi(*self.invariants(a, b))

    def derivs(self, a, b):
        """``W_1, W_2, W_11, W_12`` by the chain rule through ``I1, I2``.

        With ``c = l3^2 = 1/(a^2 b^2)``: ``I1 = a^2 + b^2 + c``, ``I2 = 1/a^2 + 1/b^2 +
        a^2 b^2``; ``I1_a = 2 (a - c/a)``, ``I2_a = 2 (a b^2 - 1/a^3)``, ``I1_aa = 2 + 6 c/a^2``,
        ``I1_ab = 4 c/(a b)``, ``I2_aa = 6/a^4 + 2 b^2``, ``I2_ab = 4 a b`` (``b`` alike), and
        ``W_1 = psi_1 I1_a + psi_2 I2_a``, ``W_11 = psi_11 I1_a^2 + 2 psi_12 I1_a I2_a +
        psi_22 I2_a^2 + psi_1 I1_aa + psi_2 I2_aa``, ``W_12`` alike. A derivative of ``psi``
        that is a plain zero (Mooney-Rivlin's second ones, Gent's ``psi_2``) drops its
        terms: this runs at every step of every integration.
        """
        aa, bb = a * a, b * b
        ia, ib = 1.0 / a, 1.0 / b
        ia2, ib2 = ia * ia, ib * ib
        c = ia2 * ib2
        p1, p2, p11, p12, p22 = self.psi_derivs(aa + bb + c, ia2 + ib2 + aa * bb)
        ca, cb = c * ia, c * ib
        I1a, I1b = 2.0 * (a - ca), 2.0 * (b - cb)
        W1, W2 = p1 * I1a, p1 * I1b
        W11 = p1 * (2.0 + 6.0 * c * ia2)
        W12 = p1 * (4.0 * ca * ib)
        if not _zero(p11):
            W11 = W11 + p11 * I1a * I1a
            W12 = W12 + p11 * I1a * I1b
        if _zero(p2) and _zero(p12) and _zero(p22):
            return W1, W2, W11, W12
        I2a, I2b = 2.0 * (a * bb - ia2 * ia), 2.0 * (aa * b - ib2 * ib)
        W1, W2 = W1 + p2 * I2a, W2 + p2 * I2b
        W11 = W11 + p2 * (6.0 * ia2 * ia2 + 2.0 * bb)
        W12 = W12 + p2 * (4.0 * a * b)
        if not _zero(p12):
            W11 = W11 + 2.0 * p12 * I1a * I2a
            W12 = W12 + p12 * (I1a * I2b + I2a * I1b)
        if not _zero(p22):
            W11 = W11 + p22 * I2a * I2a
            W12 = W12 + p22 * I2a * I2b
        return W1, W2, W11, W12


def _zero(p) -> bool:
    """Whether a derivative of ``psi`` is a plain number equal to zero (not an array)."""
    return isinstance(p, (int, float)) and p == 0
