"""Command line: ``ctrt-sim run | validate | solve | figures | bench | sweep``.

This module owns argparse and every command's ``main``; it is the only one that
prints (progress bars go through :mod:`ctrt_sim._progress`, which it turns on
when stderr is a terminal). Errors a user can fix exit with status 2 and one
line on stderr. Each command imports what it needs when it runs.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from . import _progress
from .errors import CtrtError


def _cmd_solve(args) -> int:
    from .model.equilibrium import equilibrium

    e = equilibrium(args.r_c, args.T_ext, material=args.material, r_m=args.r_m, rtol=args.rtol)
    print(e)
    if args.out:
        from .output.plots import plot_profile

        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        path = plot_profile(e, out / "profile.png")
        print(f"R(r) plot written to {path}")
    else:
        print("(add --out DIR to save the R(r), tension and thickness plot)")
    return 0


def _cmd_validate(args) -> int:
    from .sim.scene import load_scene

    sc = load_scene(args.scene)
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
        f"{args.scene}: ok ({sc.name!r}, {sc.material!r}, r_c = {sc.r_c:g}, "
        f"mu_s = {sc.mu_s:g}, mu_k = {sc.mu_k:g}, {len(sc.push.segments)} push steps over "
        f"{sc.push.duration:g} s; effects: {', '.join(effects) or 'none'})"
    )
    return 0


def _cmd_run(args) -> int:
    from .output.writers import write_run
    from .sim.scene import load_scene
    from .sim.stepper import simulate

    sc = load_scene(args.scene)  # a bad scene stops here: nothing is written
    out = Path(args.out) if args.out else Path("outputs") / Path(args.scene).stem
    res = simulate(sc)
    written = write_run(res, out)
    rel = res.first("slip_start")
    ej = res.first("ejection")
    print(
        f"{sc.name}: "
        + (f"slip starts at t = {rel.t:.4f} s (T_ext = {rel.T_ext:.5f} T0)" if rel else "no slip")
        + (f"; coin ejected at t = {ej.t:.4f} s (r_c = {ej.r_c:.4f})" if ej else "; coin held")
    )
    for p in written:
        print(f"wrote {p}")
    if res.error:
        print(f"ctrt-sim: error: {res.error}", file=sys.stderr)
        return 1
    return 0


def _cmd_figures(args) -> int:
    """Write the figure set; 1 if a figure could not be made (the others are still written)."""
    from .figures import make_figures

    failed = []

    def on_error(name, err):
        failed.append(name)
        print(f"ctrt-sim: error: figure {name}: {err}", file=sys.stderr)

    t0 = time.perf_counter()
    paths = make_figures(Path(args.out), log=lambda p: print(p, flush=True), on_error=on_error)
    print(f"{len(paths)} figures in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 1 if failed else 0


def _cmd_bench(args) -> int:
    from .bench import run

    for p in run(Path(args.out), quick=args.quick, log=lambda s: print(s, file=sys.stderr)):
        print(f"wrote {p}")
    return 0


def _cmd_sweep(args) -> int:
    """A bad sweep file raises :class:`SceneError` before anything is written."""
    from .sweep.run import run_sweep
    from .sweep.spec import SWEEP_CSV, load_sweep

    sweep = load_sweep(args.sweep)
    out = Path(args.out) if args.out else Path("outputs") / Path(args.sweep).stem
    res = run_sweep(sweep, out, executor=args.executor, workers=args.workers, address=args.address)
    for w in res.warnings:
        print(f"ctrt-sim: warning: {w}", file=sys.stderr)
    if sweep.keys:
        st: dict[str, int] = {}
        for r in res.rows.values():
            st[r["status"]] = st.get(r["status"], 0) + 1
        where = "on Dask" if args.executor == "dask" else "locally"
        print(
            f"{sweep.name}: {len(res.rows)} points ({len(res.computed)} computed {where}, "
            f"{len(res.skipped)} already in {SWEEP_CSV}): "
            + ", ".join(f"{n} {s}" for s, n in sorted(st.items()))
        )
    if res.map_seconds:
        print(
            "map: "
            + ", ".join(f"{m} {s:.2f} s" for m, s in res.map_seconds.items())
            + f" ({len(sweep.map.r_c)} x {len(sweep.map.mu_s)} points each)"
        )
    for p in res.written:
        print(f"wrote {p}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The ``ctrt-sim`` argument parser (every command and option)."""
    p = argparse.ArgumentParser(
        prog="ctrt-sim",
        description="Coin-through-the-rubber trick: equilibrium, slip and ejection.",
    )
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("solve", help="one equilibrium state (r_c, T_ext) and its R(r) plot")
    s.add_argument("r_c", type=float, help="material radius on the coin edge (0 < r_c < 1)")
    s.add_argument("T_ext", type=float, nargs="?", default=0.0, help="edge tension in T0")
    s.add_argument("--material", default="neo-hookean")
    s.add_argument("--r-m", dest="r_m", type=float, default=1.2)
    s.add_argument("--rtol", type=float, default=1e-8)
    s.add_argument("--out", default=None, help="folder for profile.png")
    s.set_defaults(func=_cmd_solve)

    r = sub.add_parser(
        "run",
        help="simulate a push scene; writes summary.json, the time series"
        " and the outputs the scene asks for",
    )
    r.add_argument("scene", help="scene file (TOML)")
    r.add_argument("--out", default=None, help="output folder (default outputs/<scene name>)")
    r.set_defaults(func=_cmd_run)

    v = sub.add_parser("validate", help="check a scene file without running it")
    v.add_argument("scene")
    v.set_defaults(func=_cmd_validate)

    f = sub.add_parser("figures", help="reproduce the paper's figures (and more) as PNG")
    f.add_argument("--out", default="outputs/figures")
    f.set_defaults(func=_cmd_figures)

    b = sub.add_parser("bench", help="work-precision study: what accuracy costs in time")
    b.add_argument("--quick", action="store_true", help="a shorter run (under 2 minutes)")
    b.add_argument("--out", default="outputs/bench")
    b.set_defaults(func=_cmd_bench)

    w = sub.add_parser("sweep", help="parameter sweep over a base scene; the 'will it work?' map")
    w.add_argument("sweep", help="sweep file (TOML)")
    w.add_argument("--out", default=None, help="output folder (default outputs/<sweep file name>)")
    w.add_argument("--executor", choices=["local", "dask"], default="local")
    w.add_argument("--address", default=None, help="Dask scheduler address (with --executor dask)")
    w.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    w.set_defaults(func=_cmd_sweep)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``ctrt-sim``; returns the exit status (0 ok, 1 a run failed, 2 bad input)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    _progress.enable(sys.stderr.isatty())
    try:
        return args.func(args)
    except CtrtError as e:
        print(f"ctrt-sim: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # an output folder that cannot be written, a full disk, ...
        where = f" {e.filename}" if getattr(e, "filename", None) else ""
        print(f"ctrt-sim: error: cannot write{where}: {e.strerror or e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ctrt-sim: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
