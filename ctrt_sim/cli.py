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
    return 0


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
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except CtrtError as e:
        print(f"ctrt-sim: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ctrt-sim: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
