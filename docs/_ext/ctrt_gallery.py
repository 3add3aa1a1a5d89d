"""The scene gallery: every shipped file run through the command line, one page each.

The kinds come from ``ctrt-sim scenes`` (``scene``, ``sweep``, and ``design`` once the
design command ships); a kind this generator does not know gets a page that says so.
Each page shows the command, what it printed and the pictures it wrote. The animation is
the scene's own (its ``[output] fps``, default 20): the gallery shows exactly what a user
gets.
"""

from __future__ import annotations

import os
import shutil
from concurrent.futures import ThreadPoolExecutor

from ctrt_docs import GALLERY, LINE, _cli, _write

RUNS = GALLERY / "_runs"


def shipped() -> list[tuple[str, str, str]]:
    """``(name, kind, description)`` of every shipped file, as ``ctrt-sim scenes`` lists them."""
    from ctrt_sim._resources import shipped_files

    stems = {p.stem for p in shipped_files()}
    p = _cli("scenes")
    if p.returncode != 0:
        raise RuntimeError(f"docs: ctrt-sim scenes failed: {p.stderr.strip()}")
    out = []
    for line in p.stdout.splitlines():
        m = LINE.match(line)
        if m and m.group(1) in stems:
            name, kind, words = m.groups()
            out.append((name, "design" if _is_design(name) else kind, words))
    return out


def _is_design(name: str) -> bool:
    """A file with a ``[design]`` table is a design, whatever an older CLI calls it."""
    import tomllib

    from ctrt_sim._resources import scenario_path

    with open(scenario_path(name), "rb") as fh:
        return "design" in tomllib.load(fh)


def _has_design() -> bool:
    return _cli("design", "--help").returncode == 0


def _run(name: str, kind: str, design: bool) -> tuple[str, str, int]:
    """Run one shipped file into ``_runs/NAME``; the command line as shown, its output."""
    out = RUNS / name
    reuse = os.environ.get("CTRT_DOCS_REUSE") == "1" and (out / "console.txt").exists()
    args = {
        "scene": ["run", name, "--plot", "--animation", "release.gif"],
        "sweep": ["sweep", name],
        "design": ["design", name],
    }.get(kind)
    if args is None or (kind == "design" and not design):
        return "", "", -1
    shown = "ctrt-sim " + " ".join(args + ["--out", name])
    if reuse:
        text = (out / "console.txt").read_text(encoding="utf-8")
        return shown, text, int((out / "status.txt").read_text())
    shutil.rmtree(out, ignore_errors=True)
    RUNS.mkdir(parents=True, exist_ok=True)
    p = _cli(*args, "--out", name, cwd=RUNS, timeout=900)
    text = p.stdout + (p.stderr if p.stderr.strip() else "")
    out.mkdir(parents=True, exist_ok=True)
    (out / "console.txt").write_text(text, encoding="utf-8")
    (out / "status.txt").write_text(str(p.returncode))
    return shown, text, p.returncode


def _pictures(name: str) -> list[str]:
    order = ("release.gif", "timeline.png", "map.png", "sweep.png")
    d = RUNS / name
    first = [f for f in order if (d / f).exists()]
    rest = sorted(f.name for f in d.glob("*.png") if f.name not in order)
    return first + rest


def _page(name, kind, words, shown, text, status, design) -> str:
    from ctrt_sim._resources import scenario_path

    lines = [f"# {name}", "", f"*{kind}*: {words}", ""]
    if status == -1:
        why = (
            "the `ctrt-sim design` command is not in this version"
            if kind == "design"
            else f"the gallery does not know the kind `{kind}`"
        )
        lines += [f"```{{note}}\nNot run: {why}. See {{doc}}`../design`.\n```", ""]
    else:
        lines += ["```sh", shown, "```", "", f"It printed (exit status {status}):", ""]
        lines += ["```text", text.rstrip(), "```", ""]
        for pic in _pictures(name):
            lines += [f"![{name}: {pic}](_runs/{name}/{pic})", ""]
    copy = RUNS / name / f"{name}.toml"
    copy.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(scenario_path(name), copy)
    lines += ["The file:", "", f"```{{literalinclude}} _runs/{name}/{name}.toml"]
    lines += [":language: toml", "```", ""]
    return "\n".join(lines)


def write_gallery() -> None:
    files = shipped()
    design = _has_design()
    with ThreadPoolExecutor(max_workers=2) as pool:  # the runs are separate processes
        runs = list(pool.map(lambda f: _run(f[0], f[1], design), files))
    index = [
        "# Gallery",
        "",
        "Every scene, sweep and design shipped with ctrt-sim, run through the command line "
        "by the documentation's build (nothing here is pasted): the command, what it printed "
        "and the pictures it wrote. Run any of them yourself from any folder with the command "
        "shown.",
        "",
    ]
    for kind, title in (("scene", "Scenes"), ("sweep", "Sweeps"), ("design", "Designs")):
        these = [(f, r) for f, r in zip(files, runs, strict=True) if f[1] == kind]
        index += [f"## {title}", ""]
        if not these:
            index += [f"No {kind} files ship with this version.", ""]
        for (name, k, words), (shown, text, status) in these:
            _write(GALLERY / f"{name}.md", _page(name, k, words, shown, text, status, design))
            index += [f"- {{doc}}`{name}`: {words}"]
        index += [""]
    other = [f for f in files if f[1] not in ("scene", "sweep", "design")]
    for name, k, words in other:
        _write(GALLERY / f"{name}.md", _page(name, k, words, "", "", -1, design))
    names = [f[0] for f in files]
    index += ["```{toctree}", ":hidden:", "", *names, "```", ""]
    _write(GALLERY / "index.md", "\n".join(index))
    for stale in GALLERY.glob("*.md"):
        if stale.stem != "index" and stale.stem not in names:
            stale.unlink()
