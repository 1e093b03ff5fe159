"""Command line: `python -m elastocap {params,equilibria,simulate} ...` (argument parsing and printing only)."""

from __future__ import annotations

import argparse
import json
import math
import sys

from . import params


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text!r}")
    return value


def nonnegative(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative finite number, got {text!r}")
    return value


def _print_table(rows: list[tuple[str, object, str]]) -> None:
    width = max(len(name) for name, _, _ in rows)
    for name, value, note in rows:
        shown = f"{value:.6g}" if isinstance(value, float) else str(value)
        print(f"{name:<{width}}  {shown:>12}  {note}")


def _cmd_params(args) -> int:
    if args.fluid is not None:
        fluid = params.fluid(args.fluid)
    else:
        given = [args.viscosity, args.density, args.surface_tension]
        if any(v is None for v in given):
            return _fail(args, "argument --fluid: give --fluid or all of --viscosity, "
                               "--density, --surface-tension")
        fluid = params.Fluid(*given)
    d = params.dimensionless(args.length, args.h0, args.stiffness, fluid.viscosity, fluid.density,
                             fluid.surface_tension, args.tanner_gamma)
    if args.json:
        print(json.dumps(d.as_dict(), indent=2, sort_keys=True))
        return 0
    _print_table([
        ("E", d.E, "elastocapillary number (l/l_ec)^4"),
        ("B", d.B, "Bond number l/l_cg"),
        ("G", d.G, "elastogravity number B E"),
        ("k", d.k, "Tanner constant Gamma h0/(3 E l)"),
        ("l_cg", d.l_cg, "m, capillary-gravity length"),
        ("l_ec", d.l_ec, "m, elastocapillary length"),
        ("l_eg", d.l_eg, "m, elastogravity length"),
        ("tau_r", d.tau_r, "s, rigid rise time"),
        ("tau_ve", d.tau_ve, "s, visco-elastic time"),
    ])
    return 0


def _fail(args, message: str) -> int:
    sys.stderr.write(f"{args.prog}: error: {message}\n")
    return 2


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="elastocap", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("params", help="dimensionless numbers for a dimensional set-up",
                       description="Dimensionless numbers and scales (SI inputs) of model.md section 1.")
    p.add_argument("--length", type=positive, required=True, help="sheet length l in m")
    p.add_argument("--h0", type=positive, required=True, help="half the clamped gap in m")
    p.add_argument("--stiffness", type=positive, default=params.GLASS.stiffness,
                   help="bending stiffness per unit width Bs in N m (default: the paper's glass, 0.022)")
    p.add_argument("--fluid", choices=sorted(params.FLUIDS), help="silicone-oil preset")
    p.add_argument("--viscosity", type=positive, help="Pa s (instead of --fluid)")
    p.add_argument("--density", type=positive, help="kg/m^3 (instead of --fluid)")
    p.add_argument("--surface-tension", type=positive, help="N/m (instead of --fluid)")
    p.add_argument("--tanner-gamma", type=nonnegative, default=params.TANNER_GAMMA,
                   help="Tanner's Gamma (default 60; 0 for no dynamic contact angle)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=_cmd_params, prog="elastocap params")
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)
