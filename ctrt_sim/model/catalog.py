"""The catalogue of materials: one registry, and everything derived from it.

A material is a :class:`~ctrt_sim.model.material.Material` class that declares its
name, parameters and limits. The registry holds the shipped ones
(:data:`~ctrt_sim.model.materials.SHIPPED`), those registered in-process with
:func:`register_material`, and those installed packages declare under the
entry-point group ``ctrt_sim.materials`` (read only when a name is not found
otherwise, so the plain path costs nothing). From the registry come: the
material of a name or a spec string (``"gent(J_m=20)"`` both ways), the scene
keys of a model, ``summary.json`` inputs, ``ctrt-sim materials``, labels and
figure styles.
"""

from __future__ import annotations

import math
import re
import zlib

from .._checks import suggest
from ..errors import InputError
from .material import InvariantMaterial, Material, Parameter, number_text
from .materials import SHIPPED

ENTRY_POINT_GROUP = "ctrt_sim.materials"
DEFAULT = "neo-hookean"
_NAME = re.compile(r"^[a-z][a-z0-9_-]*$")
_TEXT = re.compile(r"^\s*([A-Za-z][\w-]*)\s*(?:\((.*)\))?\s*$")
# figure styles for materials that declare none: well-separated hues, chosen by name
_PALETTE = ("tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")

MATERIALS: dict[str, type[Material]] = {cls.name: cls for cls in SHIPPED}
_entry_points_read = False
_INSTALLED: set[str] = set()  # the names registered from entry points
HANDOVER_ERROR = ""  # why a worker could not load its parent's materials (see adopt)


def register_material(cls: type[Material]) -> type[Material]:
    """Make a material class usable everywhere: scenes, spec strings, the CLI, sweeps, maps.

    The class is checked before it is accepted: a lower-case ``name``, parameters
    declared as :class:`Parameter`, and an energy in units of the small-strain
    shear modulus (at the reference state ``W_1 = W_2 = 0``, ``W_11 = 4``,
    ``W_12 = 2``, evaluated with the default parameters). Registering the same
    class twice is harmless, and a class defined again under the same module and name
    (a notebook cell run twice) replaces the old one; usable as a class decorator. The
    process pools of sweeps and maps, and a Dask cluster's workers, are handed the
    classes registered here (by value where their module cannot be imported there).

    Parameters
    ----------
    cls : type
        A subclass of :class:`~ctrt_sim.model.material.Material`.

    Returns
    -------
    type
        ``cls`` itself.

    Raises
    ------
    InputError
        Not a material class, a bad name or parameter declaration, a name taken by
        another class, or an energy not normalised to ``G = 1``.

    Examples
    --------
    A class whose energy is not in units of the shear modulus is refused (the
    developer guide registers a whole Yeoh material):

    >>> import ctrt_sim as cs
    >>> class Stiff(cs.InvariantMaterial):
    ...     name = "doc-stiff"
    ...     description = "twice the modulus: not normalised"
    ...     def psi(self, I1, I2):
    ...         return 1.0 * (I1 - 3.0)
    ...     def psi_derivs(self, I1, I2):
    ...         return 1.0, 0.0, 0.0, 0.0, 0.0
    >>> cs.register_material(Stiff)
    Traceback (most recent call last):
    ...
    ctrt_sim.errors.InputError: doc-stiff: at l1 = l2 = 1, (W_1, W_2, W_11, W_12) = (0, 0, 8, 4)...
    """
    if not (isinstance(cls, type) and issubclass(cls, Material)):
        raise InputError(f"register_material: {cls!r} is not a subclass of ctrt_sim.Material")
    name = getattr(cls, "name", None)
    if not (isinstance(name, str) and _NAME.match(name)) or name == Material.name:
        raise InputError(
            f"register_material: {cls.__name__}.name = {name!r}: must be a lower-case name "
            "such as 'ogden1' (letters, digits, '-' and '_')"
        )
    have = MATERIALS.get(name)
    if have is not None and have is not cls and not _redefined(have, cls):
        raise InputError(
            f"register_material: the name {name!r} is taken by {have.__module__}.{have.__name__}"
        )
    _check_declaration(cls)
    MATERIALS[name] = cls
    return cls


def _redefined(have, cls) -> bool:
    """Whether ``cls`` is ``have`` defined again (a notebook cell run twice): the same
    module and name, not a shipped class. It then replaces ``have``."""
    return (
        have not in SHIPPED
        and have.__module__ == cls.__module__
        and have.__qualname__ == cls.__qualname__
    )


def session_materials() -> tuple[type[Material], ...]:
    """The classes registered in this process that another process would not find by
    itself (neither shipped nor installed under the entry points): what the pools hand
    their workers (see :func:`adopt`).

    Returns
    -------
    tuple of type
    """
    return tuple(
        cls for name, cls in MATERIALS.items() if cls not in SHIPPED and name not in _INSTALLED
    )


def adopt(classes) -> None:
    """Register ``classes`` that the process which handed them over has checked (a pool's
    worker is given its parent's :func:`session_materials`); each replaces a class of
    the same name.

    Parameters
    ----------
    classes : iterable of type
    """
    for cls in classes:
        MATERIALS[cls.name] = cls


def _check_declaration(cls) -> None:
    """The parameters are :class:`Parameter` objects and the energy is in units of G."""
    params = getattr(cls, "parameters", ())
    if not isinstance(params, tuple) or not all(isinstance(p, Parameter) for p in params):
        raise InputError(f"{cls.name}: parameters must be a tuple of ctrt_sim.Parameter")
    for p in params:
        p.check(p.default, cls.name)
    try:
        mat = cls(**{p.name: p.default for p in params})
        w1, w2, w11, w12 = (float(x) for x in mat.derivs(1.0, 1.0))
        missing = [p.name for p in params if not hasattr(mat, p.name)]
    except InputError:
        raise
    except Exception as e:  # a user's class: say what failed, in one line
        raise InputError(
            f"{cls.name}: cannot evaluate derivs(1, 1) with the default parameters "
            f"({type(e).__name__}: {e})"
        ) from None
    if missing:
        raise InputError(f"{cls.name}: does not store its parameters {missing} as attributes")
    want = (0.0, 0.0, 4.0, 2.0)
    got = (w1, w2, w11, w12)
    if not all(
        math.isclose(g, w, rel_tol=1e-6, abs_tol=1e-6) for g, w in zip(got, want, strict=True)
    ):
        raise InputError(
            f"{cls.name}: at l1 = l2 = 1, (W_1, W_2, W_11, W_12) = "
            f"({', '.join(f'{g:.6g}' for g in got)}); an energy in units of the small-strain "
            "shear modulus G gives (0, 0, 4, 2)"
        )
    _check_derivatives(cls.name, mat)


CHECK_STRETCHES = ((1.3, 0.9), (0.8, 1.5), (1.6, 1.25))  # (l1, l2) where derivs is checked
FD_STEP, FD_TOL = 1e-5, 1e-4  # central differences: relative step, relative tolerance


def _check_derivatives(name: str, mat) -> None:
    """``derivs`` against central differences at :data:`CHECK_STRETCHES`: ``W_11`` and
    ``W_12`` against ``W_1``, and ``W_1``, ``W_2`` against ``W`` where ``W`` is given (a
    wrong derivative would otherwise go unnoticed: the solvers use ``derivs`` only)."""

    def d(a, b):
        return [float(x) for x in mat.derivs(a, b)]

    def energy(a, b):
        try:
            return float(mat.W(a, b))
        except NotImplementedError:
            return None

    which = "psi_derivs" if isinstance(mat, InvariantMaterial) else "derivs"
    for a, b in CHECK_STRETCHES:
        h = FD_STEP * a
        try:
            w1, w2, w11, w12 = d(a, b)
            checks = []
            if energy(a, b) is not None:  # the first derivatives first: W_11 follows W_1
                checks += [
                    ("W_1", w1, (energy(a + h, b) - energy(a - h, b)) / (2 * h), "dW/dl1"),
                    ("W_2", w2, (energy(a, b + h) - energy(a, b - h)) / (2 * h), "dW/dl2"),
                ]
            checks += [
                ("W_11", w11, (d(a + h, b)[0] - d(a - h, b)[0]) / (2 * h), "dW_1/dl1"),
                ("W_12", w12, (d(a, b + h)[0] - d(a, b - h)[0]) / (2 * h), "dW_1/dl2"),
            ]
        except Exception:  # a stretch the material does not cover: not checked there
            continue
        for what, got, fd, of in checks:
            if math.isfinite(got) and math.isfinite(fd):
                if abs(got - fd) > FD_TOL * (abs(got) + abs(fd)) + 1e-6:
                    raise InputError(
                        f"{name}: at (l1, l2) = ({a:g}, {b:g}) derivs gives {what} = {got:.6g} "
                        f"but {of} = {fd:.6g} (central differences): check {which}"
                    )


def _read_entry_points() -> None:
    """Register the materials of installed packages (once, on the first unknown name)."""
    global _entry_points_read
    if _entry_points_read:
        return
    _entry_points_read = True
    from importlib.metadata import entry_points

    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name in MATERIALS:
            continue
        try:
            cls = ep.load()
        except Exception as e:
            raise InputError(
                f"material {ep.name!r} (entry point {ep.value!r}) cannot be loaded: "
                f"{type(e).__name__}: {e}"
            ) from None
        if getattr(cls, "name", None) != ep.name:
            raise InputError(
                f"entry point {ep.name!r} = {ep.value!r}: the class is named "
                f"{getattr(cls, 'name', None)!r}, not {ep.name!r}"
            )
        register_material(cls)
        _INSTALLED.add(ep.name)


def names() -> tuple[str, ...]:
    """Every material name: shipped, registered and installed (entry points)."""
    _read_entry_points()
    return tuple(MATERIALS)


def material_class(name: str) -> type[Material]:
    """The class of material ``name`` (case-insensitive).

    Parameters
    ----------
    name : str
        A material name, e.g. ``"gent"``.

    Returns
    -------
    type

    Raises
    ------
    InputError
        No such material (with the closest name).
    """
    key = str(name).strip().lower()
    if key not in MATERIALS:
        _read_entry_points()
    if key not in MATERIALS:
        why = HANDOVER_ERROR and (
            "; this worker could not load the materials registered in the process that "
            f"started it ({HANDOVER_ERROR})"
        )
        hint = suggest(key, MATERIALS) + (
            "; a material of your own is registered in its process (cs.register_material), "
            f"or installed by a package under the entry-point group {ENTRY_POINT_GROUP!r} "
            "(the command line sees only those)"
        )
        raise InputError(
            f"material = {name!r}: must be one of {', '.join(MATERIALS)}{hint}{why}",
            key="material",
        )
    return MATERIALS[key]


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
    material_class(name)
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
    """The parameters of material ``name`` checked against its declaration (floats).

    Parameters
    ----------
    name : str
        A material name (``gent``, ``mooney-rivlin``, ...).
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
    known = {p.name: p for p in material_class(name).parameters}
    for k in params:
        if k not in known:
            allowed = ", ".join(known) or "none"
            raise InputError(
                f"{name}: {k} is not a parameter{suggest(k, known)} (allowed: {allowed})", key=k
            )
    return {k: known[k].check(v, name) for k, v in params.items()}


def get_material(material: str | Material = DEFAULT, **params) -> Material:
    """A material object from a name and its parameters, or an object passed through.

    Parameters
    ----------
    material : str or Material
        A registered name (``hookean``, ``neo-hookean``, ``mooney-rivlin``, ``gent``, or
        one of yours), also written with its parameters as ctrt-sim prints it
        (``"gent(J_m=20)"``), or a :class:`Material` (returned as it is).
    **params
        The model's parameters (see ``ctrt-sim materials``).

    Returns
    -------
    Material

    Raises
    ------
    InputError
        An unknown name, a parameter the model does not take, or a value out of range.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> m = cs.get_material("gent(J_m=20)")  # a name, with its parameters as printed
    >>> print(repr(m), m.J_m)
    gent(J_m=20) 20.0
    >>> cs.get_material("mooney-rivlin", C01_over_C10=0.2)
    mooney-rivlin(C01_over_C10=0.2)
    """
    if isinstance(material, Material):
        if params:
            raise InputError("material parameters given with a material object")
        return material
    name, inline = parse_material(material)
    if set(inline) & set(params):
        raise InputError(f"material {material!r}: a parameter given twice", key="material")
    checked = check_parameters(name, {**inline, **params})
    return material_class(name)(**checked)


def shipped() -> list[Material]:
    """One material of each shipped model, with its default parameters, in catalogue
    order: what the figures and the default map compare."""
    return [cls() for cls in SHIPPED]


def title(mat: Material) -> str:
    """The model's display name (``neo-Hookean``); its ``name`` when it declares none."""
    return mat.title or mat.name


def label(mat: Material, tex: bool = True) -> str:
    """The material for a legend: ``Gent ($J_m$ = 30)``, ``neo-Hookean``.

    Parameters
    ----------
    mat : Material
        The material.
    tex : bool
        Parameter symbols as matplotlib TeX (else their names).

    Returns
    -------
    str
    """
    p = mat.params()
    if not p:
        return title(mat)
    syms = {q.name: (q.tex if tex else q.name) for q in mat.parameters}
    inner = ", ".join(f"{syms[k]} = {number_text(v)}" for k, v in p.items())
    return f"{title(mat)} ({inner})"


def style(mat: Material) -> dict:
    """Figure style ``dict(color, lw, alpha, zorder)``: the material's own, or a default
    colour picked by its name (the same in every run) for a material that declares none."""
    own = getattr(mat, "style", None)
    if own:
        return {"lw": 1.8, "alpha": 1.0, "zorder": 2.5, **own}
    color = _PALETTE[zlib.crc32(mat.name.encode()) % len(_PALETTE)]
    return dict(color=color, lw=1.8, alpha=1.0, zorder=2.5)


def summary(cls) -> str:
    """The one-line description of a material class (its docstring's first line if it
    declares none)."""
    doc = (cls.__doc__ or "").strip().splitlines()
    return cls.description or (doc[0] if doc else "")


def describe() -> list[str]:
    """Lines for ``ctrt-sim materials``: each material, its parameters and limits."""
    lines = []
    for name in names():
        cls = MATERIALS[name]
        origin = "" if cls in SHIPPED else f" [from {cls.__module__}]"
        lines.append(f"{name}: {summary(cls)}{origin}")
        for p in cls.parameters:
            lines.append(f"    {p.name} = {p.default:g} by default ({p.allowed()}): {p.meaning}")
        lines.append(f"    limits: {cls.limits}")
    lines.append(
        "Write a material with its parameters as ctrt-sim prints it, e.g. "
        "'gent(J_m=20)' or 'mooney-rivlin(C01_over_C10=0.2)'; every model has the same "
        "small-strain shear modulus G, so T0 = 4 G h0 means the same for all."
    )
    return lines
