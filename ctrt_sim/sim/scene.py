"""Scene files: plain TOML data (read with ``tomllib``), validated fully before a run.

Every problem is reported as ``FILE: key.path = value: what is allowed`` on one
line (several problems are joined with ``; ``), unknown keys with a
did-you-mean suggestion. An effect is asked for by its table being present:
``[slip]`` (rate-dependent slip), ``[units]`` (physical units), ``[output]``
(animation); nothing else is computed. The shipped scenes in ``scenarios/``
are examples.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

from .._checks import R_M_DEFAULT, fmt, suggest
from ..errors import CtrtError, SceneError
from ..model import capstan
from ..model.catalog import DEFAULT, get_material, material_class, parse_material
from ..model.equilibrium import equilibrium
from ..model.limit_point import check_fold_rises
from ..model.material import Material
from ._schema import (
    MAX_OUTPUT_STEPS,
    Problems,
    check_kind,
    check_tables,
    read_toml,
)
from .push import Push
from .shipped import resolve

DEFAULT_RTOL = 1e-8
DEFAULT_FPS = 20
DEFAULT_CSV = "timeseries.csv"


@dataclass(frozen=True)
class Units:
    """Physical scales: lengths in mm, modulus in MPa; ``T0 = 4 G h0`` in N/m.

    ``coin_thickness_mm`` and ``cup_depth_mm`` (from the sheet's rim down to the
    bottom of the cup) are optional; the animation draws them to scale.
    """

    coin_radius_mm: float
    shear_modulus_MPa: float
    thickness_mm: float
    coin_thickness_mm: float | None = None
    cup_depth_mm: float | None = None

    @property
    def T0_N_per_m(self) -> float:
        """The tension unit ``T0 = 4 G h0`` in N/m."""
        return capstan.T0_N_per_m(self.shear_modulus_MPa, self.thickness_mm)


@dataclass(frozen=True)
class Output:
    """What a run writes besides ``summary.json``: the CSV name and an animation."""

    animation: str | None = None
    fps: int = DEFAULT_FPS
    csv: str = DEFAULT_CSV


@dataclass(frozen=True)
class Scene:
    """A validated scene.

    Attributes
    ----------
    name : str
        The scene's name (default: the file name).
    r_c, r_m : float
        Material radii of the coin's edge and of the held edge (coin radii).
    material : Material
        The sheet's strain energy.
    mu_s, mu_k : float
        Static and kinetic friction (``mu_k = mu_s`` without ``friction.kinetic``).
    push : Push
        The edge tension ``T_ext(t)`` (T0, s).
    dt : float
        Output step (s).
    drag : float or None
        ``eta`` of the rate-dependent slip (T0 s per unit r_c); None: quasi-static.
    units : Units or None
        Physical scales, with ``[units]``.
    output : Output or None
        Extra outputs, with ``[output]``.
    rtol : float
        Tolerance of every equilibrium solve.
    path : str or None
        The file it came from.
    """

    name: str
    r_c: float
    r_m: float
    material: Material
    mu_s: float
    mu_k: float
    push: Push
    dt: float
    drag: float | None = None
    units: Units | None = None
    output: Output | None = None
    rtol: float = DEFAULT_RTOL
    path: str | None = None
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    def inputs(self) -> dict:
        """The whole normalised scene as plain data: what :func:`scene_from_dict` reads,
        defaults filled in, so a run can be reproduced from it alone."""
        mat = {"model": self.material.name, **self.material.params()}
        d = {
            "scene": {"name": self.name},
            "sheet": {"r_c": self.r_c, "r_m": self.r_m},
            "material": mat,
            "friction": {"static": self.mu_s, "kinetic": self.mu_k},
            "push": {
                "dt": self.dt,
                "start": self.push.start,
                "steps": [dict(s) for s in self.push.steps],
            },
            "solver": {"rtol": self.rtol},
        }
        if self.drag is not None:
            d["slip"] = {"drag": self.drag}
        if self.units is not None:
            d["units"] = {k: v for k, v in asdict(self.units).items() if v is not None}
        if self.output is not None:
            d["output"] = {k: v for k, v in asdict(self.output).items() if v is not None}
        return d


def load_scene(path) -> Scene:
    """Read and validate a scene file, or a shipped scene by its name.

    Parameters
    ----------
    path : str or Path
        A TOML scene file, or the name of a shipped scene (``"classic_quarter"``,
        with or without ``.toml``; :func:`ctrt_sim.scenes` lists them), found from
        any folder. A file of that name wins over the shipped scene.

    Returns
    -------
    Scene

    Raises
    ------
    SceneError
        One line naming the file, every key at fault and what is allowed; for a
        name that is neither a file nor a shipped scene, the closest shipped names.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> sc = cs.load_scene("classic_quarter")  # a shipped scene by name, from any folder
    >>> print(sc.name, sc.r_c, sc.mu_s, sc.mu_k)
    classic quarter push 0.4 0.6 0.45
    """
    path = resolve(path, "scene")
    raw = read_toml(path)
    check_kind(raw, path, "scene")
    return scene_from_dict(raw, source=str(path))


def _material(vals, probs):
    """The sheet's material from ``[material]``: ``model`` (any registered name, or a spec
    string such as ``"gent(J_m=20)"``) and the model's own parameters, each checked
    against the model's declaration (one problem line per key)."""
    mat_t = vals.get("material", {})
    model = mat_t.get("model", DEFAULT)
    params = {k: v for k, v in mat_t.items() if k != "model"}
    try:
        if "(" in model:  # written as ctrt-sim prints it: "gent(J_m=20)"
            model, inline = parse_material(model)
            both = sorted(set(inline) & set(params))
            if both:
                probs.add("material.model", f"material.model: {', '.join(both)} given twice")
            params = {**inline, **params}
        cls = material_class(model)
    except CtrtError as e:
        probs.add("material.model", f"material.model = {fmt(mat_t.get('model'))}: {_why(e)}")
        return None
    declared = {p.name: p for p in cls.parameters}
    checked, n0 = {}, len(probs)
    for k, v in params.items():
        p = declared.get(k)
        if p is None:
            allowed = ", ".join(declared) or "none"
            probs.add(
                f"material.{k}",
                f"material.{k}: not a parameter of model '{cls.name}'{suggest(k, declared)} "
                f"(its parameters: {allowed})",
            )
            continue
        try:
            checked[k] = p.check(v, cls.name)
        except CtrtError:
            probs.add(f"material.{k}", f"material.{k} = {fmt(v)}: must be {p.allowed()}")
    return cls(**checked) if len(probs) == n0 else None


def _why(err) -> str:
    """An error's message without its ``key = value:`` head (the caller names the key)."""
    return str(err).split(": ", 1)[-1]


def _friction(vals, probs):
    fr = vals.get("friction", {})
    mu_s = fr.get("static")
    mu_k = fr.get("kinetic", mu_s)
    if mu_s is not None and mu_k is not None and mu_k > mu_s:
        probs.add(
            "friction.kinetic",
            f"friction.kinetic = {mu_k!r}: must be <= friction.static = {mu_s!r}",
        )
    return mu_s, mu_k


def _sheet(vals, probs):
    sheet = vals.get("sheet", {})
    r_c, r_m = sheet.get("r_c"), sheet.get("r_m", R_M_DEFAULT)
    if r_c is not None and r_m is not None and r_m <= r_c:
        probs.add("sheet.r_m", f"sheet.r_m = {r_m!r}: must be > sheet.r_c = {r_c!r}")
    return r_c, r_m


def _push(vals, probs):
    pu = vals.get("push", {})
    if "steps" not in pu:
        return None
    push = Push.from_steps(pu["steps"], pu.get("start", 0.0))
    if "dt" in pu and push.duration / pu["dt"] > MAX_OUTPUT_STEPS:
        probs.add(
            "push.dt",
            f"push.dt = {pu['dt']!r}: gives {push.duration / pu['dt']:.3g} output "
            f"steps over {push.duration:g} s; at most {MAX_OUTPUT_STEPS}",
        )
    return push


def _output(vals, probs):
    out = vals.get("output")
    if out is None:
        return None
    anim = out.get("animation")
    why = None if anim is None else animation_problem(anim)
    if why:
        probs.add("output.animation", f"output.animation = {fmt(anim)}: {why}")
    csv = out.get("csv", DEFAULT_CSV)
    if Path(csv).name != csv or not csv.endswith(".csv"):
        probs.add(
            "output.csv", f"output.csv = {fmt(csv)}: must be a plain file name ending in .csv"
        )
    return Output(anim, out.get("fps", DEFAULT_FPS), csv)


def animation_problem(name: str) -> str | None:
    """What is wrong with an animation file name (None: fine)."""
    if Path(name).suffix.lower() not in (".gif", ".mp4"):
        return "must end in .gif or .mp4"
    if Path(name).is_absolute() or ".." in Path(name).parts or Path(name).name != name:
        return "must be a plain file name (it is written inside the output folder)"
    return None


def _units(vals):
    u = vals.get("units")
    if not u:
        return None
    return Units(
        u["coin_radius_mm"],
        u["shear_modulus_MPa"],
        u["thickness_mm"],
        u.get("coin_thickness_mm"),
        u.get("cup_depth_mm"),
    )


def _check_holds_a_fold(source, r_c, r_m, material, rtol):
    """The sheet must hold a fold at rest: rim beyond the hole, top within the limit; and
    the model must describe its release: no limit point at ``r_c``."""
    try:
        equilibrium(r_c, 0.0, material=material, r_m=r_m, rtol=max(rtol, 1e-6))
        check_fold_rises(get_material(material), r_c, r_m)
    except CtrtError as e:
        key = "sheet.r_m" if e.key == "r_m" else "sheet.r_c"
        val = r_m if key == "sheet.r_m" else r_c
        what = str(e).split(": ", 1)[-1]
        raise SceneError(
            f"{source}: {key} = {val!r}: {what}", source=source, problems=[what], key=key
        ) from None


def scene_from_dict(raw: dict, source: str = "<scene>") -> Scene:
    """Validate a scene given as a dict (what ``tomllib`` returns).

    Parameters
    ----------
    raw : dict
        The scene's tables.
    source : str
        Named in messages (the file, or ``"<scene>"``).

    Returns
    -------
    Scene

    Raises
    ------
    SceneError
        Every problem at once, one line.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> sc = cs.scene_from_dict({
    ...     "sheet": {"r_c": 0.4},
    ...     "friction": {"static": 0.6, "kinetic": 0.45},
    ...     "push": {"dt": 0.01, "steps": [{"ramp_to": 0.16, "duration": 1.6}]},
    ... })
    >>> print(sc.name, repr(sc.material), sc.r_m)
    <scene> neo-hookean 1.2
    """
    if not isinstance(raw, dict):
        raise SceneError(f"{source}: a scene must be a TOML document of tables", source=source)
    probs = Problems()
    vals = check_tables(raw, probs)
    material = _material(vals, probs)
    mu_s, mu_k = _friction(vals, probs)
    r_c, r_m = _sheet(vals, probs)
    push = _push(vals, probs)
    output = _output(vals, probs)
    probs.raise_if_any(source)
    rtol = vals.get("solver", {}).get("rtol", DEFAULT_RTOL)
    _check_holds_a_fold(source, r_c, r_m, material, rtol)
    name = vals.get("scene", {}).get("name") or Path(source).stem
    drag = vals["slip"]["drag"] if "slip" in vals else None
    return Scene(
        name,
        r_c,
        r_m,
        material,
        mu_s,
        mu_k,
        push,
        vals["push"]["dt"],
        drag,
        _units(vals),
        output,
        rtol,
        source,
        raw,
    )
