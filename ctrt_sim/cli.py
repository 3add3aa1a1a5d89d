"""Command line: ``ctrt-sim run | validate | solve | figures | bench``.

Only this module (and the writers it calls) touches files and the terminal.
Errors a user can fix exit with status 2 and one line on stderr.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .errors import CtrtError


def _cmd_solve(args) -> int:
    from .equilibrium import equilibrium

    e = equilibrium(args.r_c, args.T_ext, material=args.material, r_m=args.r_m, rtol=args.rtol)
    print(e)
    if args.out:
        from .plotting import plot_profile

        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        path = plot_profile(e, out / "profile.png")
        print(f"R(r) plot written to {path}")
    else:
        print("(add --out DIR to save the R(r), tension and thickness plot)")
    return 0


def _cmd_validate(args) -> int:
    from .scene import load_scene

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
    from .outputs import write_run
    from .scene import load_scene
    from .simulate import simulate

    sc = load_scene(args.scene)  # a bad scene stops here: nothing is written
    out = Path(args.out) if args.out else Path("outputs") / Path(args.scene).stem
    res = simulate(sc)
    written = write_run(res, out, progress=sys.stderr.isatty())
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


def _lazy(module: str, args) -> int:
    """Run ``ctrt_sim.<module>.main(args)``; imported only when asked for."""
    import importlib

    return importlib.import_module(f"ctrt_sim.{module}").main(args)


def build_parser() -> argparse.ArgumentParser:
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
    f.set_defaults(func=lambda a: _lazy("figures", a))

    b = sub.add_parser("bench", help="work-precision study: what accuracy costs in time")
    b.add_argument("--quick", action="store_true", help="a shorter run (under 2 minutes)")
    b.add_argument("--out", default="outputs/bench")
    b.set_defaults(func=lambda a: _lazy("bench", a))

    w = sub.add_parser("sweep", help="parameter sweep over a base scene; the 'will it work?' map")
    w.add_argument("sweep", help="sweep file (TOML)")
    w.add_argument("--out", default=None, help="output folder (default outputs/<sweep file name>)")
    w.add_argument("--executor", choices=["local", "dask"], default="local")
    w.add_argument("--address", default=None, help="Dask scheduler address (with --executor dask)")
    w.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    w.set_defaults(func=lambda a: _lazy("sweep", a))
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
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
