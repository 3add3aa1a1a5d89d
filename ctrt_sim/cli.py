"""Command line: ``ctrt-sim run | validate | solve | materials | scenes | figures | bench |
sweep | design``.

This module owns argparse and every command's ``main``; it is the only one that
prints (progress bars go through :mod:`ctrt_sim._progress`, which it turns on
when stderr is a terminal; the text comes from :mod:`ctrt_sim._report`). Exit
status: 0 the command did its job; 1 a run stopped early (a solve failed or the
model's limit was reached; what was computed is written); 2 bad input (one line
on stderr, nothing written). Each command imports what it needs when it runs.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from . import _progress
from ._streams import guarded
from ._version import __version__
from .errors import CtrtError, InputError, SceneError


def _resolve(name: str, kind: str | None = None) -> Path:
    """A file path, or the name of a shipped scene or sweep (with or without .toml).

    A file of that name wins; a folder of that name (an earlier run's output, say)
    does not hide the shipped file; an unknown bare name names the closest shipped ones.
    """
    from .sim.shipped import resolve

    return resolve(name, kind)


def _cmd_solve(args) -> int:
    from ._report import equilibrium_lines
    from .errors import NoEquilibriumError
    from .model.equilibrium import T_max, equilibrium, release_tension

    kw = dict(material=_material_option(args.material), r_m=args.r_m, rtol=args.rtol)
    e = equilibrium(args.r_c, args.T_ext, **kw)
    release = None
    if args.mu is not None:
        try:
            release = (args.mu, release_tension(args.r_c, args.mu, **kw), None)
        except NoEquilibriumError as err:
            release = (args.mu, None, str(err).split(": ", 1)[-1])
    for line in equilibrium_lines(e, T_max(args.r_c, **kw), release):
        print(line)
    if args.out:
        from .output.plots import plot_profile

        path = plot_profile(e, Path(args.out) / "profile.png")
        print(f"R(r) plot written to {path}")
    else:
        print("(add --out DIR to save the R(r), tension and thickness plot)")
    return 0


def _material_option(spec: str):
    """The material of ``--material SPEC``; a bad one is an error naming the option."""
    from .model.catalog import get_material

    try:
        return get_material(spec)
    except InputError as e:
        head = "--material" if e.key == "material" else f"--material {spec!r}"  # (quoted in e)
        raise InputError(f"{head}: {e}", key="--material") from None


def _cmd_validate(args) -> int:
    from ._report import plural
    from .sim.scene import load_scene

    path = _resolve(args.scene, "scene")
    sc = load_scene(path)
    effects = [
        n
        for n, on in (
            ("rate-dependent slip", sc.drag),
            ("units", sc.units),
            ("animation", sc.output and sc.output.animation),
        )
        if on
    ]
    print(
        f"{path}: ok ({sc.name!r}, {sc.material!r}, r_c = {sc.r_c:g}, "
        f"mu_s = {sc.mu_s:g}, mu_k = {sc.mu_k:g}, {plural(len(sc.push.segments), 'push step')} "
        f"over {sc.push.duration:g} s, {plural(_n_out(sc), 'output step')}; "
        f"effects: {', '.join(effects) or 'none'})"
    )
    return 0


def _n_out(sc) -> int:
    import math

    return max(1, math.ceil(sc.push.duration / sc.dt - 1e-9))


def _with_animation(sc, name):
    """The scene with ``[output] animation = name`` (checked like the scene's own key)."""
    import dataclasses

    from .sim.scene import Output, animation_problem

    why = animation_problem(name)
    if why:
        raise SceneError(f"--animation {name!r}: {why}", key="--animation")
    out = sc.output or Output()
    return dataclasses.replace(sc, output=dataclasses.replace(out, animation=name))


def _cmd_run(args) -> int:
    """Simulate, then write the run folder (see :mod:`ctrt_sim.output.writers`): an
    interrupt during the simulation writes nothing; one while the files are written keeps
    the complete ones, recorded in ``summary.json`` (``stop_reason = "interrupted"``)."""
    from ._report import folder_lines, interrupted_line, run_report
    from .output.writers import RunInterrupted, write_run_files
    from .sim.scene import load_scene
    from .sim.stepper import simulate

    path = _resolve(args.scene, "scene")
    sc = load_scene(path)  # a bad scene stops here: nothing is written
    if args.animation:
        sc = _with_animation(sc, args.animation)
    out = Path(args.out) if args.out else Path("outputs") / path.stem
    _check_out(out)
    try:
        res = simulate(sc)
    except KeyboardInterrupt:
        print("ctrt-sim: interrupted during the simulation: nothing written", file=sys.stderr)
        return 130
    try:
        rf = write_run_files(res, out, plot=args.plot)
    except RunInterrupted as stop:
        print(interrupted_line(stop.files), file=sys.stderr)
        return 130
    for line in run_report(res) + folder_lines(rf):
        print(line)
    if res.error:
        print(f"ctrt-sim: run stopped early: {res.error}", file=sys.stderr)
        return 1
    return 0


def _check_out(out) -> None:
    """Raise :class:`InputError` (one line, before any work) when folder ``out`` cannot be
    made or written: it is a file, a folder on its way is a file, or it is not writable."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out}: is a file, not a folder", key="--out")
    base = next((q for q in (out, *out.parents) if q.exists()), Path("."))
    if not base.is_dir():
        raise InputError(f"--out {out}: {base} is a file, not a folder", key="--out")
    if not os.access(base, os.W_OK | os.X_OK):
        raise InputError(f"--out {out}: cannot write in {base} (permission denied)", key="--out")


def _cmd_materials(args) -> int:
    from .model.catalog import describe

    for line in describe():
        print(line)
    return 0


def _cmd_scenes(args) -> int:
    from ._report import scenes_lines

    for line in scenes_lines():
        print(line)
    return 0


def _cmd_figures(args) -> int:
    """Write the figure set; 1 if a figure could not be made (the others are still written)."""
    from .figures import FIGURES, make_figures

    failed = []

    def on_error(name, err):
        failed.append(name)
        print(f"ctrt-sim: error: figure {name}: {err}", file=sys.stderr)

    t0 = time.perf_counter()
    done = []

    def log(p):
        done.append(p)
        print(p, flush=True)

    try:
        paths = make_figures(
            Path(args.out), log=log, on_error=on_error, workers=args.workers or os.cpu_count() or 1
        )
    except KeyboardInterrupt:
        print(
            f"ctrt-sim: interrupted: {len(done)} of {len(FIGURES)} figures written, each whole "
            f"(in {args.out})",
            file=sys.stderr,
        )
        return 130
    print(f"{len(paths)} figures in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 1 if failed else 0


def _cmd_bench(args) -> int:
    from .bench import run

    for p in run(Path(args.out), quick=args.quick, log=lambda s: print(s, file=sys.stderr)):
        print(f"wrote {p}")
    return 0


def _cmd_sweep(args) -> int:
    """A bad sweep file raises :class:`SceneError` before anything is written. Ctrl-C or
    SIGTERM: exit 130 with one line naming what ``sweep.csv`` kept (a re-run resumes)."""
    from .sweep.report import grid_line, interrupted_line
    from .sweep.run import run_sweep
    from .sweep.spec import load_sweep

    path = _resolve(args.sweep)
    sweep = load_sweep(path)
    out = Path(args.out) if args.out else Path("outputs") / path.stem
    try:
        res = run_sweep(
            sweep, out, executor=args.executor, workers=args.workers, address=args.address
        )
    except KeyboardInterrupt as e:
        print(f"ctrt-sim: {interrupted_line(getattr(e, 'run', None))}", file=sys.stderr)
        return 130
    for w in res.warnings:
        print(f"ctrt-sim: warning: {w}", file=sys.stderr)
    if sweep.keys:
        print(grid_line(res, "on Dask" if args.executor == "dask" else "locally"))
    if res.map_seconds:
        workers = getattr(res, "map_workers", 1) or 1
        where = f"{workers} worker{'s' if workers > 1 else ''}"
        if getattr(res, "map_executor", "local") == "dask":
            where = f"Dask ({workers} worker thread{'s' if workers > 1 else ''})"
        print(
            f"map: {len(sweep.map.r_c)} x {len(sweep.map.mu_s)} points per material in "
            f"{res.map_wall_s:.2f} s on {where} ("
            + ", ".join(f"{m} {s:.2f} s" for m, s in res.map_seconds.items())
            + " of solver time)"
        )
    for p in res.written:
        print(f"wrote {p}")
    return 0


def _cmd_design(args) -> int:
    """A bad design file raises :class:`SceneError` before anything is written; an
    interrupt while it is computed writes nothing, one while its files are written
    keeps the whole ones (and none of an earlier design's)."""
    from .design import design, load_design
    from .design.run import DESIGN_FILES

    path = _resolve(args.design)
    d = load_design(path)
    out = Path(args.out) if args.out else Path("outputs") / path.stem
    try:
        res = design(d, workers=args.workers, executor=args.executor, address=args.address)
    except KeyboardInterrupt:
        print("ctrt-sim: interrupted during the design: nothing written", file=sys.stderr)
        return 130
    for w in res.warnings:
        print(f"ctrt-sim: warning: {w}", file=sys.stderr)
    try:
        written = res.write(out)
    except KeyboardInterrupt:
        kept = [n for n in DESIGN_FILES if (out / n).exists()]
        lost = [n for n in DESIGN_FILES if n not in kept]
        said = f"kept {', '.join(kept)}" if kept else "kept no file"
        print(
            f"ctrt-sim: interrupted: {said}; {', '.join(lost)} not written (in {out})",
            file=sys.stderr,
        )
        return 130
    where = "on Dask" if args.executor == "dask" else f"on {res.workers} worker(s)"
    print(
        f"{d.name} ({d.material.spec()}): {len(d.r_c)} stretches x {d.samples} samples "
        f"(the same for every stretch, seed {d.seed}) in {res.wall_s:.2f} s {where}"
    )
    for note in res.notes:
        print(f"  note: {note}")
    print(res.reason)
    print(res.sentence[0].upper() + res.sentence[1:])
    for p in written:
        print(f"wrote {p}")
    return 0


def _add_solve(sub):
    s = sub.add_parser("solve", help="one equilibrium state (r_c, T_ext); T_max and the release")
    s.add_argument("r_c", type=float, help="material radius on the coin edge (0 < r_c < 1)")
    s.add_argument(
        "T_ext", type=float, nargs="?", default=0.0, help="edge tension in T0 (default 0, at rest)"
    )
    s.add_argument(
        "--material",
        default="neo-hookean",
        help="a material name (default neo-hookean), or with parameters as printed, e.g. "
        "'gent(J_m=20)'; `ctrt-sim materials` lists them all",
    )
    s.add_argument(
        "--mu",
        type=float,
        default=None,
        help="a static friction mu_s: also print the release tension (where mu_c = mu_s)",
    )
    s.add_argument("--r-m", dest="r_m", type=float, default=1.2, help="held edge (default 1.2)")
    s.add_argument("--rtol", type=float, default=1e-8, help="relative tolerance (default 1e-8)")
    s.add_argument("--out", default=None, help="folder for profile.png")
    s.set_defaults(func=_cmd_solve)


def _add_run(sub):
    r = sub.add_parser(
        "run",
        help="simulate a push scene; writes summary.json, the time series"
        " and the outputs the scene asks for",
    )
    r.add_argument("scene", help="scene file (TOML), or the name of a shipped scene")
    r.add_argument(
        "--out",
        default=None,
        help="output folder (default outputs/STEM, STEM the scene file's name without .toml)",
    )
    r.add_argument("--plot", action="store_true", help="also write timeline.png")
    r.add_argument(
        "--animation",
        default=None,
        metavar="NAME.gif|NAME.mp4",
        help="write this animation (in the output folder), in place of the scene's own",
    )
    r.set_defaults(func=_cmd_run)


def build_parser() -> argparse.ArgumentParser:
    """The ``ctrt-sim`` argument parser (every command and option)."""
    p = argparse.ArgumentParser(
        prog="ctrt-sim",
        description="Coin-through-the-rubber trick: equilibrium, slip and ejection.",
    )
    p.add_argument("--version", action="version", version=f"ctrt-sim {__version__}")
    sub = p.add_subparsers(dest="cmd", metavar="COMMAND")
    _add_solve(sub)
    _add_run(sub)
    v = sub.add_parser("validate", help="check a scene file without running it")
    v.add_argument("scene", help="scene file (TOML), or the name of a shipped scene")
    v.set_defaults(func=_cmd_validate)
    sub.add_parser("materials", help="the materials, their parameters and limits").set_defaults(
        func=_cmd_materials
    )
    sub.add_parser("scenes", help="the shipped scenes, sweeps and designs").set_defaults(
        func=_cmd_scenes
    )
    f = sub.add_parser("figures", help="reproduce the paper's figures (and more) as PNG")
    f.add_argument("--out", default="outputs/figures", help="default outputs/figures")
    f.add_argument(
        "--workers", type=_processes, default=None, help="local processes (default: all cores)"
    )
    f.set_defaults(func=_cmd_figures)
    b = sub.add_parser("bench", help="work-precision study: what accuracy costs in time")
    b.add_argument("--quick", action="store_true", help="a shorter run (about a minute)")
    b.add_argument("--out", default="outputs/bench", help="default outputs/bench")
    b.set_defaults(func=_cmd_bench)
    w = sub.add_parser("sweep", help="parameter sweep over a base scene; the 'will it work?' map")
    w.add_argument("sweep", help="sweep file (TOML), or the name of a shipped sweep")
    w.add_argument("--out", default=None, help="output folder (default outputs/STEM)")
    w.add_argument("--executor", choices=["local", "dask"], default="local")
    w.add_argument("--address", default=None, help="Dask scheduler address (with --executor dask)")
    w.add_argument(
        "--workers", type=_processes, default=None, help="local processes (default: all cores)"
    )
    w.set_defaults(func=_cmd_sweep)
    g = sub.add_parser("design", help="which stretch makes the trick work, with uncertain inputs")
    g.add_argument("design", help="design file (TOML), or the name of a shipped design")
    g.add_argument("--out", default=None, help="output folder (default outputs/STEM)")
    g.add_argument("--executor", choices=["local", "dask"], default="local")
    g.add_argument("--address", default=None, help="Dask scheduler address (with --executor dask)")
    g.add_argument(
        "--workers", type=_processes, default=None, help="local processes (default 1: this process)"
    )
    g.set_defaults(func=_cmd_design)
    return p


def _processes(text: str) -> int:
    """``--workers``: a whole number of processes, at least 1."""
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of processes (1 or more)")
    return n


def _dispatch(args) -> int:
    try:
        if getattr(args, "out", None) is not None:
            _check_out(args.out)
        return args.func(args)
    except CtrtError as e:
        print(f"ctrt-sim: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # a full disk, a folder made read-only while running, ...
        where = f" {e.filename}" if getattr(e, "filename", None) else ""
        print(f"ctrt-sim: error: cannot write{where}: {e.strerror or e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ctrt-sim: interrupted", file=sys.stderr)
        return 130


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``ctrt-sim``.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 ok (also when the reader of stdout went away early); 1 a run
        stopped early; 2 bad input (also no command: the help is printed); 130
        interrupted (Ctrl-C or SIGTERM).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.cmd is None:
        parser.print_help(sys.stderr)
        print("ctrt-sim: error: no command given (choose one above)", file=sys.stderr)
        return 2
    try:
        with guarded():
            _progress.enable(sys.stderr.isatty())
            try:
                return _dispatch(args)
            finally:
                _progress.enable(False)
    except KeyboardInterrupt:  # one that no command caught, or a late one on the way out
        return 130


if __name__ == "__main__":
    sys.exit(main())
