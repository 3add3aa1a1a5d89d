"""The parts of the documentation generated from the code at every build.

- ``_generated/*.md``: the scene keys (from the scene schema), the materials and their
  parameters (from the registry), the event kinds and stop reasons (from the kinds table),
  the command line's help (from the argument parser) and the measured subcritical
  boundaries (a root of d mu_c / d r_c at rest). Included by the pages.
- ``gallery/``: one page per shipped file, by the kind ``ctrt-sim scenes`` gives it. Each
  scene is run through the command line (``ctrt-sim run NAME --plot --animation``) and its
  page shows the console summary, the GIF and the timeline; each sweep is run with
  ``ctrt-sim sweep`` (its pictures and summary); a design file is run with ``ctrt-sim
  design`` when that command exists, and otherwise its page says so.

Runs are deterministic (two runs of one input give the same bytes); the console text is
written with paths relative to the run's folder. ``CTRT_DOCS_REUSE=1`` keeps the runs a
previous build left (for editing the pages only).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
GEN = HERE / "_generated"
GALLERY = HERE / "gallery"
LINE = re.compile(r"^(\S+)\s+(\S+)\s+(.*)$")


def _cli(*args, cwd=None, timeout=600) -> subprocess.CompletedProcess:
    env = dict(os.environ, COLUMNS="100")
    return subprocess.run(
        [sys.executable, "-m", "ctrt_sim", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
        check=False,
    )


def _write(path: Path, text: str) -> None:
    """Write only when the content changed (Sphinx then rebuilds only what changed)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def _table(head, rows) -> str:
    esc = [[str(c).replace("|", "\\|").replace("\n", " ") for c in r] for r in rows]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(r) + " |" for r in esc]
    return "\n".join(out) + "\n"


# ----------------------------------------------------------------- tables from the code

KEY_WORDS = {  # what each scene key means; a key of the schema missing here fails the build
    "scene.name": ("the scene's name (reports, pictures)", "the file's name"),
    "scene.description": ("what the scene shows, in words", "none"),
    "sheet.r_c": ("material radius on the coin's edge; 1/r_c is the stretch on top", "required"),
    "sheet.r_m": ("material radius of the held edge; must lie beyond the hole", "1.2"),
    "material.model": ("a material's name, or with its parameters: `gent(J_m=20)`", "neo-hookean"),
    "friction.static": ("static friction mu_s of rubber on the coin", "required"),
    "friction.kinetic": ("kinetic friction mu_k, at most mu_s", "= static"),
    "slip.drag": ("eta, T0 s per unit r_c: turns on rate-dependent slip", "quasi-static"),
    "push.dt": ("output step (s); event times do not depend on it", "required"),
    "push.steps": ("the push: `{ramp_to, duration}` and `{hold}` steps", "required"),
    "push.start": ("T_ext at t = 0 (T0)", "0"),
    "units.coin_radius_mm": ("the coin's radius (mm)", "required in [units]"),
    "units.coin_thickness_mm": ("the coin's thickness, drawn to scale (mm)", "illustration"),
    "units.cup_depth_mm": ("the cup's depth: drawn to scale, the fall time (mm)", "illustration"),
    "units.shear_modulus_MPa": ("the rubber's shear modulus G (MPa)", "required in [units]"),
    "units.thickness_mm": ("the sheet's unstretched thickness h0 (mm)", "required in [units]"),
    "output.animation": ("`NAME.gif` or `NAME.mp4`, written inside --out", "none"),
    "output.fps": ("frames per second of the animation", "20"),
    "output.csv": ("the time series' file name", "timeseries.csv"),
    "solver.rtol": ("relative tolerance of every equilibrium solve", "1e-08"),
}


def _allowed(kind, check) -> str:
    if check is None:
        return {"str": "text", "steps": "a list of steps", "num": "a number"}.get(kind, kind)
    op, *v = check
    return {
        "open": lambda: f"in ({v[0]:g}, {v[1]:g})",
        "gt": lambda: f"> {v[0]:g}",
        "ge": lambda: f">= {v[0]:g}",
        "range": lambda: f"in [{v[0]:g}, {v[1]:g}]",
    }[op]()


def scene_table() -> str:
    from ctrt_sim.sim import _schema

    rows = []
    for table, keys in _schema.SCHEMA.items():
        for key, (kind, required, check) in keys.items():
            name = f"{table}.{key}"
            if name not in KEY_WORDS:
                raise RuntimeError(f"docs: the scene key {name} has no words in ctrt_docs.py")
            words, default = KEY_WORDS[name]
            default = "required" if required and default.startswith("required") else default
            rows.append((f"`{name}`", _allowed(kind, check), default, words))
    limits = (
        f"\nA scene has at most {_schema.MAX_OUTPUT_STEPS:,} output steps and "
        f"{_schema.MAX_PUSH_STEPS:,} push steps. Required tables: "
        + ", ".join(f"`[{t}]`" for t in _schema.REQUIRED_TABLES)
        + ". A material's own parameters are keys of `[material]` (see the materials below).\n"
    )
    return _table(("key", "allowed", "default", "meaning"), rows) + limits


def materials_table() -> str:
    from ctrt_sim.model.catalog import MATERIALS

    rows, params = [], []
    for name, cls in MATERIALS.items():
        rows.append((f"`{name}`", cls.description, cls.limits))
        for p in cls.parameters:
            params.append(
                (f"`{name}`", f"`material.{p.name}`", f"{p.default:g}", p.allowed(), p.meaning)
            )
    return (
        _table(("model", "what it is", "limits"), rows)
        + "\n**Their parameters:**\n\n"
        + _table(("model", "key", "default", "allowed", "meaning"), params)
    )


def kinds_table() -> str:
    from ctrt_sim.sim.kinds import EventKind, StopReason

    ev = _table(("event `kind`", "words"), [(f"`{k.value}`", k.words) for k in EventKind])
    st = _table(("`stop_reason`", "words"), [(f"`{k.value}`", k.words) for k in StopReason])
    return ev + "\n" + st


def cli_help() -> str:
    from ctrt_sim.cli import build_parser

    p = build_parser()
    out = ["```text", p.format_help().rstrip(), "```", ""]
    sub = next(a for a in p._actions if a.__class__.__name__ == "_SubParsersAction")
    for name, sp in sub.choices.items():
        out += [f"**`ctrt-sim {name}`**", "", "```text", sp.format_help().rstrip(), "```", ""]
    return "\n".join(out)


def boundaries() -> str:
    """Where mu_c at rest stops falling with r_c: a root of its derivative."""
    from scipy.optimize import brentq

    import ctrt_sim as cs

    def slope(r, m, h=1e-5):
        f = cs.rest_friction
        return (f(r + h, material=m, rtol=1e-11) - f(r - h, material=m, rtol=1e-11)) / (2 * h)

    rows = []
    for m, lo, hi in (("mooney-rivlin(C01_over_C10=0.1)", 0.2, 0.45), ("gent(J_m=30)", 0.26, 0.5)):
        r = brentq(lambda x, m=m: slope(x, m), lo, hi, xtol=1e-8)
        rows.append((f"`{m}`", f"{r:.3f}", f"{cs.rest_friction(r, material=m):.4f}"))
    return _table(("material", "r_c where d mu_c/d r_c = 0 at T_ext = 0", "mu_c there"), rows)


def write_tables() -> None:
    _write(GEN / "scene_keys.md", scene_table())
    _write(GEN / "materials.md", materials_table())
    _write(GEN / "kinds.md", kinds_table())
    _write(GEN / "cli_help.md", cli_help())
    _write(GEN / "boundaries.md", boundaries())


def _generate(app) -> None:
    from ctrt_gallery import write_gallery

    write_tables()
    write_gallery()


def _resolve(app, env, node, contnode):
    """A reference the Python domain did not find: a public name by the module that
    defines it (``ctrt_sim.sim.stepper.simulate`` is documented as ``ctrt_sim.simulate``),
    or a bare name (``EventKind``) that names exactly one documented object."""
    import ctrt_sim

    if node.get("refdomain") != "py":
        return None
    py, target = env.get_domain("py"), node.get("reftarget", "")
    parts = target.split(".")
    cands = [
        "ctrt_sim." + ".".join(parts[i:]) for i in range(len(parts)) if parts[i] in ctrt_sim.__all__
    ]
    if not cands and "." not in target:
        cands = [n for n in py.objects if n.endswith("." + target)]
        cands = cands if len(cands) == 1 else []
    for cand in cands:
        if cand in py.objects:
            return py.resolve_xref(
                env, node["refdoc"], app.builder, py.objects[cand].objtype, cand, node, contnode
            )
    return None


def setup(app):
    app.connect("builder-inited", _generate)
    app.connect("missing-reference", _resolve)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
