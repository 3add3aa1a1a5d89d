"""Scene files: plain TOML data (read with ``tomllib``), validated fully before a run.

Every problem is reported as ``FILE: key.path = value: what is allowed`` on one
line (several problems are joined with ``; ``), unknown keys with a
did-you-mean suggestion. An effect is asked for by its table being present:
``[slip]`` (rate-dependent slip), ``[units]`` (physical units), ``[output]``
(animation). See DESIGN.md section 6 and ``scenarios/`` for examples.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .errors import CtrtError, SceneError
from .materials import MATERIALS, Material, get_material
from .push import Push

MAX_OUTPUT_STEPS = 200_000
MAX_PUSH_STEPS = 1_000

# table -> key -> (kind, required, check). kind: "num", "int", "str", "steps".
_SCHEMA: dict[str, dict[str, tuple]] = {
    "scene": {"name": ("str", False, None), "description": ("str", False, None)},
    "sheet": {"r_c": ("num", True, ("open", 0.0, 1.0)), "r_m": ("num", False, ("gt", 0.0))},
    "material": {
        "model": ("str", False, None),
        "C01_over_C10": ("num", False, ("ge", 0.0)),
        "J_m": ("num", False, ("gt", 0.0)),
    },
    "friction": {"static": ("num", True, ("ge", 0.0)), "kinetic": ("num", False, ("ge", 0.0))},
    "slip": {"drag": ("num", True, ("gt", 0.0))},
    "push": {
        "dt": ("num", True, ("gt", 0.0)),
        "steps": ("steps", True, None),
        "start": ("num", False, ("ge", 0.0)),
    },
    "units": {
        "coin_radius_mm": ("num", True, ("gt", 0.0)),
        "coin_thickness_mm": ("num", False, ("gt", 0.0)),
        "shear_modulus_MPa": ("num", True, ("gt", 0.0)),
        "thickness_mm": ("num", True, ("gt", 0.0)),
    },
    "output": {
        "animation": ("str", False, None),
        "fps": ("int", False, ("range", 1, 120)),
        "csv": ("str", False, None),
    },
    "solver": {"rtol": ("num", False, ("range", 1e-12, 1e-2))},
}
_REQUIRED_TABLES = ("sheet", "friction", "push")
_MODEL_PARAMS = {"mooney-rivlin": {"C01_over_C10"}, "gent": {"J_m"}}
_STEP_KEYS = {"ramp_to", "duration", "hold"}


@dataclass(frozen=True)
class Units:
    """Physical scales: lengths in mm, modulus in MPa. ``T0 = 4 G h0`` in N/m."""

    coin_radius_mm: float
    shear_modulus_MPa: float
    thickness_mm: float
    coin_thickness_mm: float | None = None

    @property
    def T0_N_per_m(self) -> float:
        return 4.0 * self.shear_modulus_MPa * 1e6 * self.thickness_mm * 1e-3


@dataclass(frozen=True)
class Output:
    animation: str | None = None
    fps: int = 20
    csv: str = "timeseries.csv"


@dataclass(frozen=True)
class Scene:
    """A validated scene. ``drag`` is None without ``[slip]`` (quasi-static cascade)."""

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
    rtol: float = 1e-8
    path: str | None = None
    raw: dict = field(default_factory=dict, repr=False, compare=False)


def _fmt(v) -> str:
    s = repr(v)
    return s if len(s) <= 60 else s[:57] + "..."


def _suggest(key: str, allowed) -> str:
    m = difflib.get_close_matches(key, list(allowed), n=1, cutoff=0.6)
    return f" (did you mean '{m[0]}'?)" if m else ""


def _check_value(path, v, kind, check, errs):
    if kind in ("num", "int"):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            errs.append(f"{path} = {_fmt(v)}: must be a number")
            return None
        if kind == "int" and not isinstance(v, int):
            errs.append(f"{path} = {_fmt(v)}: must be a whole number")
            return None
        if not math.isfinite(v):
            errs.append(f"{path} = {_fmt(v)}: must be finite")
            return None
        if check:
            op, *lim = check
            ok = {
                "open": lambda: lim[0] < v < lim[1],
                "gt": lambda: v > lim[0],
                "ge": lambda: v >= lim[0],
                "range": lambda: lim[0] <= v <= lim[1],
            }[op]()
            if not ok:
                if op == "open":
                    what = f"must be in ({lim[0]:g}, {lim[1]:g})"
                elif op == "range":
                    what = f"must be in [{lim[0]:g}, {lim[1]:g}]"
                else:
                    what = f"must be {'>' if op == 'gt' else '>='} {lim[0]:g}"
                errs.append(f"{path} = {_fmt(v)}: {what}")
                return None
        return v
    if kind == "str":
        if not isinstance(v, str):
            errs.append(f"{path} = {_fmt(v)}: must be a string")
            return None
        return v
    return v


def _check_steps(steps, errs):
    if not isinstance(steps, list):
        errs.append(
            f"push.steps = {_fmt(steps)}: must be a list of steps like "
            "{ ramp_to = 0.1, duration = 1.0 } or { hold = 0.5 }"
        )
        return None
    if not steps:
        errs.append("push.steps = []: needs at least one step")
        return None
    if len(steps) > MAX_PUSH_STEPS:
        errs.append(f"push.steps: {len(steps)} steps, at most {MAX_PUSH_STEPS}")
        return None
    ok = True
    for i, st in enumerate(steps):
        p = f"push.steps[{i}]"
        if not isinstance(st, dict):
            errs.append(
                f"{p} = {_fmt(st)}: must be a table like {{ ramp_to = 0.1, duration = 1.0 }}"
            )
            ok = False
            continue
        for k in st:
            if k not in _STEP_KEYS:
                errs.append(
                    f"{p}.{k}: unknown key{_suggest(k, _STEP_KEYS)}; "
                    "a step has ramp_to + duration, or hold"
                )
                ok = False
        if "hold" in st:
            if "ramp_to" in st or "duration" in st:
                errs.append(f"{p}: a step is either a ramp (ramp_to, duration) or a hold, not both")
                ok = False
            elif _check_value(f"{p}.hold", st["hold"], "num", ("gt", 0.0), errs) is None:
                ok = False
        elif "ramp_to" in st or "duration" in st:
            for k, chk in (("ramp_to", ("ge", 0.0)), ("duration", ("gt", 0.0))):
                if k not in st:
                    errs.append(f"{p}: missing key '{k}' (a ramp needs ramp_to and duration)")
                    ok = False
                elif _check_value(f"{p}.{k}", st[k], "num", chk, errs) is None:
                    ok = False
        elif all(k in _STEP_KEYS for k in st):
            errs.append(f"{p}: empty step; use {{ ramp_to = T, duration = s }} or {{ hold = s }}")
            ok = False
    return steps if ok else None


def read_toml(path: Path, what: str = "scene") -> dict:
    """Read a TOML file as data; any problem is a one-line :class:`SceneError`."""
    path = Path(path)
    if not path.exists():
        raise SceneError(f"{path}: no such file")
    if path.is_dir():
        raise SceneError(f"{path}: is a folder, not a {what} file")
    try:
        data = path.read_bytes()
    except OSError as e:
        raise SceneError(f"{path}: cannot be read ({e.strerror or e})") from None
    if not data.strip():
        hint = "; a scene needs [sheet], [friction] and [push]" if what == "scene" else ""
        raise SceneError(f"{path}: the file is empty{hint}")
    if b"\x00" in data:
        raise SceneError(f"{path}: is a binary file, not a TOML {what} file")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise SceneError(f"{path}: is not UTF-8 text, not a TOML {what} file") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(f"{path}: not valid TOML: {e}") from None


def load_scene(path) -> Scene:
    """Read and validate a scene file; raises :class:`SceneError` (one line) on any problem."""
    path = Path(path)
    return scene_from_dict(read_toml(path), source=str(path))


def scene_from_dict(raw: dict, source: str = "<scene>") -> Scene:
    """Validate a scene given as a dict (what ``tomllib`` returns)."""
    errs: list[str] = []
    vals: dict[str, dict] = {}
    if not isinstance(raw, dict):
        raise SceneError(f"{source}: a scene must be a TOML document of tables")
    for t, body in raw.items():
        if t not in _SCHEMA:
            errs.append(
                f"[{t}]: unknown table{_suggest(t, _SCHEMA)}; allowed: {', '.join(_SCHEMA)}"
            )
            continue
        if not isinstance(body, dict):
            errs.append(f"{t} = {_fmt(body)}: must be a table [{t}]")
            continue
        vals[t] = {}
        for k, v in body.items():
            if k not in _SCHEMA[t]:
                errs.append(
                    f"{t}.{k}: unknown key{_suggest(k, _SCHEMA[t])}; "
                    f"allowed: {', '.join(_SCHEMA[t])}"
                )
                continue
            kind, _, check = _SCHEMA[t][k]
            got = (
                _check_steps(v, errs)
                if kind == "steps"
                else _check_value(f"{t}.{k}", v, kind, check, errs)
            )
            if got is not None:
                vals[t][k] = got
        for k, (_, req, _) in _SCHEMA[t].items():
            if req and k not in body:
                errs.append(f"{t}.{k}: missing (required in [{t}])")
    for t in _REQUIRED_TABLES:
        if t not in raw:
            errs.append(f"[{t}]: missing table (a scene needs [sheet], [friction] and [push])")
    if errs:
        raise SceneError(f"{source}: " + "; ".join(errs))

    # cross-key checks
    mat_t = vals.get("material", {})
    model = mat_t.get("model", "neo-hookean")
    if model not in MATERIALS:
        errs.append(
            f"material.model = {_fmt(model)}: must be one of {', '.join(MATERIALS)}"
            f"{_suggest(model, MATERIALS)}"
        )
    params = {k: v for k, v in mat_t.items() if k != "model"}
    for k in params:
        if k not in _MODEL_PARAMS.get(model, set()):
            errs.append(f"material.{k}: not a parameter of model '{model}'")
    fr = vals["friction"]
    mu_s = fr.get("static")
    mu_k = fr.get("kinetic", mu_s)
    if mu_s is not None and mu_k is not None and mu_k > mu_s:
        errs.append(f"friction.kinetic = {mu_k!r}: must be <= friction.static = {mu_s!r}")
    sheet = vals["sheet"]
    r_c, r_m = sheet.get("r_c"), sheet.get("r_m", 1.2)
    if r_c is not None and r_m is not None and r_m <= r_c:
        errs.append(f"sheet.r_m = {r_m!r}: must be > sheet.r_c = {r_c!r}")
    pu = vals["push"]
    push = None
    if "steps" in pu:
        push = Push.from_steps(pu["steps"], pu.get("start", 0.0))
        if "dt" in pu and push.duration / pu["dt"] > MAX_OUTPUT_STEPS:
            errs.append(
                f"push.dt = {pu['dt']!r}: gives {push.duration / pu['dt']:.3g} output "
                f"steps over {push.duration:g} s; at most {MAX_OUTPUT_STEPS}"
            )
    out = vals.get("output")
    output = None
    if out is not None:
        anim = out.get("animation")
        if anim is not None:
            if Path(anim).suffix.lower() not in (".gif", ".mp4"):
                errs.append(f"output.animation = {_fmt(anim)}: must end in .gif or .mp4")
            elif Path(anim).is_absolute() or ".." in Path(anim).parts or Path(anim).name != anim:
                errs.append(
                    f"output.animation = {_fmt(anim)}: must be a plain file name "
                    "(it is written inside the output folder)"
                )
        csv = out.get("csv", "timeseries.csv")
        if Path(csv).name != csv or not csv.endswith(".csv"):
            errs.append(f"output.csv = {_fmt(csv)}: must be a plain file name ending in .csv")
        output = Output(anim, out.get("fps", 20), csv)
    if errs:
        raise SceneError(f"{source}: " + "; ".join(errs))

    material = get_material(model, **params)
    rtol = vals.get("solver", {}).get("rtol", 1e-8)
    # the sheet must hold a fold at rest: r_m beyond the hole, top within the material's limit
    from .equilibrium import equilibrium

    try:
        equilibrium(r_c, 0.0, material=material, r_m=r_m, rtol=max(rtol, 1e-6))
    except CtrtError as e:
        key = "sheet.r_m" if "r_m" in str(e) else "sheet.r_c"
        val = r_m if key == "sheet.r_m" else r_c
        raise SceneError(f"{source}: {key} = {val!r}: {str(e).split(': ', 1)[-1]}") from None
    u = vals.get("units")
    units = (
        Units(
            u["coin_radius_mm"],
            u["shear_modulus_MPa"],
            u["thickness_mm"],
            u.get("coin_thickness_mm"),
        )
        if u
        else None
    )
    sc = vals.get("scene", {})
    name = sc.get("name") or Path(source).stem
    drag = vals["slip"]["drag"] if "slip" in vals else None
    return Scene(
        name, r_c, r_m, material, mu_s, mu_k, push, pu["dt"], drag, units, output, rtol, source, raw
    )
