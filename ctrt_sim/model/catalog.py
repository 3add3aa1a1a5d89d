"""The catalogue of materials: names, parameters, defaults, ranges, limits, and how a
material is written as text.

A material is named the way ctrt-sim prints it: ``neo-hookean``, ``gent(J_m=20)``,
``mooney-rivlin(C01_over_C10=0.1)``. :func:`parse_material` reads that text back,
so the same string works in the Python API, on the command line and in files.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from .._checks import suggest
from ..errors import InputError


@dataclass(frozen=True)
class Parameter:
    """One parameter of a strain energy: its default, the allowed range and its meaning."""

    name: str
    default: float
    low: float
    low_open: bool
    meaning: str

    def check(self, value, model: str) -> float:
        """``value`` as a float inside the allowed range, or :class:`InputError`."""
        key = f"{model}: {self.name}"
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"{key} = {value!r}: must be a number", key=self.name)
        v = float(value)
        if not math.isfinite(v) or (v <= self.low if self.low_open else v < self.low):
            raise InputError(f"{key} = {value!r}: must be {self.allowed()}", key=self.name)
        return v

    def allowed(self) -> str:
        """The allowed range as text (``> 0``, ``>= 0``)."""
        return f"{'>' if self.low_open else '>='} {self.low:g}"


@dataclass(frozen=True)
class Entry:
    """A material of the catalogue: what it models, its parameters and its limits."""

    name: str
    models: str
    parameters: tuple[Parameter, ...] = ()
    limits: str = "none: any stretch"


CATALOG = {
    e.name: e
    for e in (
        Entry(
            "hookean",
            "small-strain (quadratic) elasticity, paper Eq. (5); solved in closed form "
            "(Table 1, Eq. 8)",
            limits="not realizable at strong stretch near T_max (r_c < 1/3: R' >= 0 "
            "inside region 2, paper Sect. 2.1.3)",
        ),
        Entry("neo-hookean", "ideal rubber, W = (G/2)(I1 - 3), paper Eq. (21); the default"),
        Entry(
            "mooney-rivlin",
            "Rivlin's Eq. (1) to first order in both invariants, W = C10 (I1 - 3) + C01 (I2 - 3)",
            (Parameter("C01_over_C10", 0.1, 0.0, False, "weight of the I2 term (0: neo-Hookean)"),),
        ),
        Entry(
            "gent",
            "strain-stiffening rubber, W = -(G J_m/2) ln(1 - (I1 - 3)/J_m), locking as "
            "I1 -> 3 + J_m",
            (Parameter("J_m", 30.0, 0.0, True, "locking limit of I1 - 3 (large: neo-Hookean)"),),
            limits="locks: no sheet with I1 - 3 >= J_m; on the coin I1 - 3 = 2/r_c^2 + r_c^4 "
            "- 3, so r_c must exceed the locking radius (about 0.246 for J_m = 30)",
        ),
    )
}

_TEXT = re.compile(r"^\s*([A-Za-z][\w-]*)\s*(?:\((.*)\))?\s*$")


def parse_material(text: str) -> tuple[str, dict]:
    """``"gent(J_m=20)"`` -> ``("gent", {"J_m": 20.0})``; a bare name has no parameters.

    Parameters
    ----------
    text : str
        A material name, optionally followed by ``(key=value, ...)``.

    Returns
    -------
    tuple of (str, dict)
        The lower-case name and the parameters as floats.

    Raises
    ------
    InputError
        Not of that form, an unknown name or parameter, or a value out of range.
    """
    m = _TEXT.match(str(text))
    if not m:
        raise InputError(
            f"material = {text!r}: write a name, or a name with parameters such as 'gent(J_m=20)'",
            key="material",
        )
    name, inner = m.group(1).lower(), m.group(2)
    if name not in CATALOG:
        raise InputError(
            f"material = {text!r}: must be one of {', '.join(CATALOG)}{suggest(name, CATALOG)}",
            key="material",
        )
    params = {}
    for part in filter(None, (p.strip() for p in (inner or "").split(","))):
        key, eq, value = part.partition("=")
        if not eq:
            raise InputError(f"material = {text!r}: {part!r} is not key=value", key="material")
        try:
            params[key.strip()] = float(value)
        except ValueError:
            raise InputError(
                f"material = {text!r}: {key.strip()} = {value.strip()!r} is not a number",
                key=key.strip(),
            ) from None
    return name, check_parameters(name, params)


def check_parameters(name: str, params: dict) -> dict:
    """The parameters of material ``name`` checked against the catalogue (floats).

    Parameters
    ----------
    name : str
        A catalogue name (``gent``, ``mooney-rivlin``, ...).
    params : dict
        Parameter names and values.

    Returns
    -------
    dict
        The parameters as floats.

    Raises
    ------
    InputError
        A parameter the material does not take, or a value out of range.
    """
    entry = CATALOG[name]
    known = {p.name: p for p in entry.parameters}
    for k in params:
        if k not in known:
            allowed = ", ".join(known) or "none"
            raise InputError(
                f"{name}: {k} is not a parameter{suggest(k, known)} (allowed: {allowed})", key=k
            )
    return {k: known[k].check(v, name) for k, v in params.items()}


def material_parameters(mat) -> dict:
    """The catalogue parameters of a material object, ``{name: value}`` (empty for
    materials without parameters or outside the catalogue)."""
    entry = CATALOG.get(getattr(mat, "name", None))
    return {p.name: float(getattr(mat, p.name)) for p in entry.parameters} if entry else {}


def describe() -> list[str]:
    """Lines for ``ctrt-sim materials``: each material, its parameters and limits."""
    lines = []
    for e in CATALOG.values():
        lines.append(f"{e.name}: {e.models}")
        for p in e.parameters:
            lines.append(f"    {p.name} = {p.default:g} by default ({p.allowed()}): {p.meaning}")
        lines.append(f"    limits: {e.limits}")
    lines.append(
        "Write a material with its parameters as ctrt-sim prints it, e.g. "
        "'gent(J_m=20)' or 'mooney-rivlin(C01_over_C10=0.2)'; every model has the same "
        "small-strain shear modulus G, so T0 = 4 G h0 means the same for all."
    )
    return lines
