"""Design files: which stretch makes the trick work for my coin and my rubber.

A design file is plain TOML data, validated fully before anything is computed::

    [design]
    name = "a 2-euro coin under balloon latex"    # optional (default: the file name)

    [coin]
    diameter_mm = 25.75                 # a value (see below)

    [sheet]
    model = "mooney-rivlin"             # any material, as in a scene (default neo-hookean)
    C01_over_C10 = 0.1                  # the model's own parameters: numbers
    shear_modulus_MPa = { uniform = [0.3, 0.5] }   # G, a value
    thickness_mm = { normal = [0.25, 0.02] }       # h0, a value
    r_m = 1.2                           # the held edge (material radius, coin radii; >= 1)

    [friction]
    static = { uniform = [0.5, 1.0] }   # mu_s, a value
    kinetic_ratio = 0.8                 # mu_k / mu_s, a value in (0, 1] (default 1)

    [goal]
    max_pull_N = 10.0                   # the largest pull the performer gives at the held edge
    min_pull_N = 1.0                    # optional: below this the pocket could let go by accident
    confidence = 0.9                    # optional (default 0.9), in (0, 1)

    [search]                            # optional
    r_c = { from = 0.15, to = 0.75, num = 61 }   # or a list (default: this range)
    samples = 20000                     # Monte-Carlo samples (default 20000), in [100, 1e8]
    seed = 1                            # default 0

A value is a number, ``{ uniform = [lo, hi] }`` or ``{ normal = [mean, sd] }`` (see
:mod:`ctrt_sim.design.values`). Only the coin's diameter, ``G``, ``h0``, ``mu_s`` and
``mu_k / mu_s`` may be uncertain: the material's own parameters and ``r_m`` change the
shape of the pocket, so they are numbers (run one design per value to compare).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .._checks import R_M_DEFAULT, fmt
from .._resources import scenario_path
from ..errors import SceneError
from ..model.material import Material
from ..sim._schema import Problems, check_kind, check_value, read_toml, walk_tables
from ..sim.scene import _material
from .values import UNCERTAIN, Value, parse_value

DEFAULT_R_C = {"from": 0.15, "to": 0.75, "num": 61}
DEFAULT_SAMPLES = 20_000
SAMPLES_RANGE = (100, 100_000_000)
MAX_STRETCHES = 1_000
DEFAULT_CONFIDENCE = 0.9
DEFAULT_RTOL = 1e-8
# table -> key -> (kind, required, check): kind "value" (see values.py), or as in a scene
SCHEMA: dict[str, dict[str, tuple]] = {
    "design": {"name": ("str", False, None), "description": ("str", False, None)},
    "coin": {"diameter_mm": ("value", True, None)},
    "sheet": {
        "model": ("str", False, None),
        "shear_modulus_MPa": ("value", True, None),
        "thickness_mm": ("value", True, None),
        "r_m": ("num", False, ("ge", 1.0)),
    },
    "friction": {"static": ("value", True, None), "kinetic_ratio": ("value", False, None)},
    "goal": {
        "max_pull_N": ("num", True, ("gt", 0.0)),
        "min_pull_N": ("num", False, ("ge", 0.0)),
        "confidence": ("num", False, ("open", 0.0, 1.0)),
    },
    "search": {
        "r_c": ("grid", False, None),
        "samples": ("int", False, ("range", *SAMPLES_RANGE)),
        "seed": ("int", False, ("ge", 0)),
    },
}
REQUIRED = ("design", "coin", "sheet", "friction", "goal")
ONLY_UNCERTAIN = (
    "only coin.diameter_mm, sheet.shear_modulus_MPa, sheet.thickness_mm, friction.static "
    "and friction.kinetic_ratio may be uncertain; give a number (one design per value)"
)


@dataclass(frozen=True)
class Design:
    """A validated design.

    Attributes
    ----------
    name : str
        The design's name.
    material : Material
        The sheet's strain energy (its parameters fixed).
    r_m : float
        The held edge (material radius, coin radii).
    values : dict
        ``key -> Value`` for every key of :data:`ctrt_sim.design.values.UNCERTAIN`
        (diameter in mm, G in MPa, h0 in mm, ``mu_s``, ``mu_k / mu_s``).
    max_pull_N, min_pull_N : float, float or None
        The goal's pulls (N).
    confidence : float
        The probability a recommended stretch must reach.
    r_c : tuple of float
        The stretches searched (material radius on the coin's edge, ascending).
    samples, seed : int
        Monte-Carlo samples and the seed.
    rtol : float
        Tolerance of every solve.
    path : str or None
        The file it came from.
    """

    name: str
    material: Material
    r_m: float
    values: dict
    max_pull_N: float
    min_pull_N: float | None
    confidence: float
    r_c: tuple
    samples: int
    seed: int
    rtol: float = DEFAULT_RTOL
    path: str | None = None
    description: str | None = None

    @property
    def coin_radius_mm(self) -> float:
        """The coin's nominal radius (mm): half the diameter's number, midpoint or mean."""
        return 0.5 * self.values["coin.diameter_mm"].nominal

    def inputs(self) -> dict:
        """The whole normalised design as plain data, defaults filled in:
        :func:`design_from_dict` reads it back to the same design."""
        v = {k: self.values[k].as_data() for k in UNCERTAIN}
        d = {"design": {"name": self.name}}
        if self.description:
            d["design"]["description"] = self.description
        goal = {"max_pull_N": self.max_pull_N, "confidence": self.confidence}
        if self.min_pull_N is not None:
            goal["min_pull_N"] = self.min_pull_N
        d.update(
            coin={"diameter_mm": v["coin.diameter_mm"]},
            sheet={
                "model": self.material.name,
                **self.material.params(),
                "shear_modulus_MPa": v["sheet.shear_modulus_MPa"],
                "thickness_mm": v["sheet.thickness_mm"],
                "r_m": self.r_m,
            },
            friction={"static": v["friction.static"], "kinetic_ratio": v["friction.kinetic_ratio"]},
            goal=goal,
            search={"r_c": list(self.r_c), "samples": self.samples, "seed": self.seed},
        )
        return d


def _grid(raw, probs) -> tuple | None:
    """``search.r_c``: a list of numbers or ``{from, to, num}``; each in ``(0, 1)``."""
    key = "search.r_c"
    if isinstance(raw, dict):
        bad = [k for k in raw if k not in ("from", "to", "num")]
        if bad or any(k not in raw for k in ("from", "to", "num")):
            probs.add(key, f"{key} = {fmt(raw)}: a range is {{ from = a, to = b, num = n }}")
            return None
        a, b, n = raw["from"], raw["to"], raw["num"]
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_STRETCHES:
            probs.add(f"{key}.num", f"{key}.num = {fmt(n)}: must be a whole number in [1, 1000]")
            return None
        ends = [check_value(f"{key}.{k}", raw[k], "num", None, probs) for k in ("from", "to")]
        if None in ends:
            return None
        vals = [a + (b - a) * i / (n - 1) for i in range(n)] if n > 1 else [a]
        raw = [float(f"{x:.12g}") for x in vals]
    if not isinstance(raw, list) or not raw or len(raw) > MAX_STRETCHES:
        probs.add(key, f"{key} = {fmt(raw)}: a list of 1 to 1000 numbers or {{ from, to, num }}")
        return None
    bad = [x for x in raw if not isinstance(x, (int, float)) or isinstance(x, bool)]
    bad += [x for x in raw if x not in bad and not 0.0 < x < 1.0]
    if bad:
        probs.add(key, f"{key}: {fmt(bad[0])}: every r_c must be a number in (0, 1)")
        return None
    if len(set(raw)) != len(raw):
        probs.add(key, f"{key}: a value repeats")
        return None
    return tuple(sorted(float(x) for x in raw))


def _tables(raw, probs) -> dict:
    """Every table and key against :data:`SCHEMA`; the model's parameters pass through
    (numbers only: a material parameter cannot be uncertain)."""

    def read(key, v, kind, check):
        if kind == "value":
            return parse_value(key, v, probs)
        if kind == "grid":
            return _grid(v, probs)
        if key == "sheet.r_m" and isinstance(v, dict):
            probs.add(key, f"{key} = {fmt(v)}: {ONLY_UNCERTAIN}")
            return None
        return check_value(key, v, kind, check, probs)

    def extra(t, k, v):
        if t != "sheet":
            return False, None
        if isinstance(v, dict):  # a model parameter: the model checks it
            probs.add(f"{t}.{k}", f"{t}.{k} = {fmt(v)}: {ONLY_UNCERTAIN}")
            return True, None
        return True, v

    needs = "a design needs " + ", ".join(f"[{x}]" for x in REQUIRED)
    return walk_tables(raw, probs, SCHEMA, REQUIRED, needs, read, extra)


def _sheet_material(vals, probs):
    """The material from ``[sheet]``, checked as a scene's ``[material]`` (its messages
    name ``sheet.KEY``)."""
    sheet = vals.get("sheet", {})
    mat = {k: v for k, v in sheet.items() if k not in SCHEMA["sheet"] or k == "model"}
    own = Problems()
    material = _material({"material": mat}, own)
    for key, text in own.items:
        probs.add("sheet" + key[len("material") :], "sheet" + text[len("material") :])
    return material


def _goal(vals, probs):
    g = vals.get("goal", {})
    hi, lo = g.get("max_pull_N"), g.get("min_pull_N")
    if hi is not None and lo is not None and lo >= hi:
        probs.add(
            "goal.min_pull_N", f"goal.min_pull_N = {lo!r}: must be < goal.max_pull_N = {hi!r}"
        )
    return hi, lo, g.get("confidence", DEFAULT_CONFIDENCE)


def design_from_dict(raw: dict, source: str = "<design>") -> Design:
    """Validate a design given as a dict (what ``tomllib`` returns, or ``Design.inputs()``).

    Parameters
    ----------
    raw : dict
        The design's tables.
    source : str
        Named in messages (the file, or ``"<design>"``).

    Returns
    -------
    Design

    Raises
    ------
    SceneError
        Every problem at once, one line, each naming its key.
    """
    if not isinstance(raw, dict):
        raise SceneError(f"{source}: a design must be a TOML document of tables", source=source)
    probs = Problems()
    vals = _tables(raw, probs)
    material = _sheet_material(vals, probs)
    max_pull, min_pull, confidence = _goal(vals, probs)
    search = vals.get("search", {})
    given = isinstance(raw.get("search"), dict) and "r_c" in raw["search"]
    r_c = search.get("r_c") if given else _grid(DEFAULT_R_C, probs)
    probs.raise_if_any(source)
    r_m = vals["sheet"].get("r_m", R_M_DEFAULT)
    values = {k: vals[k.split(".")[0]].get(k.split(".")[1]) for k in UNCERTAIN}
    if values["friction.kinetic_ratio"] is None:
        values["friction.kinetic_ratio"] = Value("friction.kinetic_ratio", "fixed", 1.0)
    name = vals["design"].get("name") or Path(source).stem
    return Design(
        name=name,
        material=material,
        r_m=float(r_m),
        values=values,
        max_pull_N=float(max_pull),
        min_pull_N=None if min_pull is None else float(min_pull),
        confidence=float(confidence),
        r_c=r_c,
        samples=int(search.get("samples", DEFAULT_SAMPLES)),
        seed=int(search.get("seed", 0)),
        path=source,
        description=vals["design"].get("description"),
    )


def resolve(path_or_name) -> Path:
    """A design file's path: a file, or the name of a shipped design (with or without
    ``.toml``); an unknown name comes back as given (the loader says "no such file")."""
    p = Path(path_or_name)
    if p.is_file() or p.suffix == ".toml" and p.parent != Path("."):
        return p
    try:
        return scenario_path(str(path_or_name))
    except FileNotFoundError:
        return p


def load_design(path_or_name) -> Design:
    """Read and validate a design file.

    Parameters
    ----------
    path_or_name : str or Path
        A TOML design file, or the name of a shipped one (``"design_2euro_balloon"``).

    Returns
    -------
    Design

    Raises
    ------
    SceneError
        One line naming the file, every key at fault and what is allowed (also for a
        scene or sweep file: which command it is for).
    """
    path = resolve(path_or_name)
    raw = read_toml(path, what="design")
    check_kind(raw, path, "design")
    return design_from_dict(raw, source=str(path))
