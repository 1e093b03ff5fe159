"""Command line: `python -m elastocap {params,equilibria,simulate} ...` (argument parsing and printing only)."""

from __future__ import annotations

import argparse
import json
import math
import sys

from . import params
from .dynamics.api import simulate
from .dynamics.contact_model import CONTACT_MODELS, DEFAULT_CONTACT, DEFAULT_DELTA
from .dynamics.options import DEFAULTS, NODE_COUNTS
from .params import parameters
from .statics.api import COLLOCATION_NODES, equilibria


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _finite_number(text: str, *, strict: bool) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value) or value < 0 or (strict and value == 0):
        kind = "positive" if strict else "non-negative"
        raise argparse.ArgumentTypeError(f"must be a {kind} finite number, got {text!r}")
    return value


def positive(text: str) -> float:
    return _finite_number(text, strict=True)


def nonnegative(text: str) -> float:
    return _finite_number(text, strict=False)


def integer_between(lo: int, hi: int):
    """An argparse type: an integer in [lo, hi]."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"must be between {lo} and {hi}, got {value}")
        return value
    return parse


node_count = integer_between(*COLLOCATION_NODES)
dynamic_node_count = integer_between(*NODE_COUNTS)
step_count = integer_between(1, 10_000_000)


def _print_table(rows: list[tuple[str, object, str]]) -> None:
    width = max(len(name) for name, _, _ in rows)
    for name, value, note in rows:
        shown = f"{value:.6g}" if isinstance(value, float) else str(value)
        print(f"{name:<{width}}  {shown:>12}  {note}")


def _cmd_params(args) -> int:
    if args.fluid is not None:
        liquid = {"fluid": args.fluid}
    else:
        liquid = {"viscosity": args.viscosity, "density": args.density, "surface_tension": args.surface_tension}
        if None in liquid.values():
            return _fail(args, "argument --fluid: give --fluid or all of --viscosity, "
                               "--density, --surface-tension")
    d = parameters(args.length, args.h0, stiffness=args.stiffness, tanner_gamma=args.tanner_gamma, **liquid)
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


def _cmd_equilibria(args) -> int:
    from .statics.exact import MAX_STATICS_E

    if args.E > MAX_STATICS_E:
        return _fail(args, f"argument --E: {args.E:g} is above the largest supported E ({MAX_STATICS_E:g})")
    rows = equilibria(args.E, args.B, allow_tensile=args.allow_tensile, collocation_only=args.collocation_only,
                      n_nodes=args.n_nodes).to_dict("records")
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    if not rows:
        print(f"no admissible equilibrium at E = {args.E:g}, B = {args.B:g}")
        return 0
    columns = ["regime", "zm", "zc", "h_tip", "tip_force", "stable", "method"]
    print("  ".join(f"{c:>18}" for c in columns))
    for row in rows:
        print("  ".join(f"{row[c]:>18.10g}" if isinstance(row[c], float) else f"{str(row[c]):>18}"
                        for c in columns))
    return 0


def _cmd_simulate(args) -> int:
    from pathlib import Path

    from .io import write_rows_csv, write_table
    from .params import tanner_constant

    if args.no_tanner:
        k = 0.0
    elif args.k is not None:
        k = args.k
    elif args.gamma is not None and args.aspect is not None:
        k = tanner_constant(args.E, args.aspect, args.gamma)
    else:
        return _fail(args, "argument --k: give --k, or --gamma with --aspect, or --no-tanner")
    if args.contact == "sharp" and args.delta is not None:
        return _fail(args, "argument --delta: only with --contact film")
    out = Path(args.out)
    if out.suffix not in (".csv", ".parquet"):
        return _fail(args, f"argument --out: must end in .csv or .parquet, got {args.out!r}")
    result = simulate(args.E, args.B, k=k, contact=args.contact, delta=args.delta, t_end=args.t_end,
                      n_nodes=args.n_nodes, rtol=args.rtol, max_steps=args.max_steps,
                      steady_tol=args.steady_tol)
    for name, path in (("trajectory", out), ("profiles", out.with_name(out.stem + ".profiles" + out.suffix)),
                       ("events", out.with_name(out.stem + ".events" + out.suffix))):
        if out.suffix == ".csv":
            write_rows_csv(*result.table_rows(name), path)
        else:
            write_table(getattr(result, name), path)
    print(f"{result.status}: {result.message} ({len(result.records.rows)} rows -> {out})")
    return 0 if result.success else 1


def _fail(args, message: str) -> int:
    sys.stderr.write(f"{args.prog}: error: {message}\n")
    return 2


def _add_dimensionless_numbers(parser) -> None:
    parser.add_argument("--E", type=positive, required=True, help="elastocapillary number")
    parser.add_argument("--B", type=positive, required=True, help="Bond number")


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

    q = sub.add_parser("equilibria", help="every admissible static equilibrium at one (E, B)",
                       description="Every admissible static equilibrium (regimes I, II, III, filled) at one "
                                   "(E, B): exact polynomial roots verified by CasADi collocation.")
    _add_dimensionless_numbers(q)
    q.add_argument("--json", action="store_true", help="print a JSON list, one object per equilibrium")
    q.add_argument("--collocation-only", action="store_true",
                   help="find the branches by collocation alone, from a sweep of initial guesses")
    q.add_argument("--allow-tensile", action="store_true",
                   help="accept tensile tip/edge contact forces (relaxes the admissibility convention)")
    q.add_argument("--n-nodes", type=node_count, default=None, help="collocation nodes per region")
    q.set_defaults(func=_cmd_equilibria, prog="elastocap equilibria")

    r = sub.add_parser("simulate", help="one dynamic run of the free-boundary problem",
                       description="Integrate the dynamic free-boundary problem (model.md section 3) from "
                                   "Zm = 0.001 to equilibrium or --t-end; write the trajectory.")
    _add_dimensionless_numbers(r)
    tanner = r.add_mutually_exclusive_group()
    tanner.add_argument("--k", type=nonnegative, help="Tanner constant k (theta_d^3 = k dZm/dT)")
    tanner.add_argument("--gamma", type=nonnegative, help="Tanner's Gamma (with --aspect)")
    tanner.add_argument("--no-tanner", action="store_true", help="theta_d = 0")
    r.add_argument("--aspect", type=positive, help="h0 / l (with --gamma)")
    r.add_argument("--contact", choices=list(CONTACT_MODELS), default=DEFAULT_CONTACT,
                   help=f"contact model (default {DEFAULT_CONTACT}: a residual film between touching sheets)")
    r.add_argument("--delta", type=positive, help=f"film thickness in units of h0 (default {DEFAULT_DELTA:g})")
    r.add_argument("--t-end", type=positive, default=DEFAULTS.t_end,
                   help=f"safety bound on the time, units of tau_ve (default {DEFAULTS.t_end:g}; runs stop at rest)")
    r.add_argument("--n-nodes", type=dynamic_node_count, default=DEFAULTS.n_nodes,
                   help=f"grid nodes on the wet part (default {DEFAULTS.n_nodes})")
    r.add_argument("--rtol", type=positive, default=DEFAULTS.rtol,
                   help=f"local error tolerance of the BDF2 stepper (default {DEFAULTS.rtol:g})")
    r.add_argument("--steady-tol", type=positive, default=DEFAULTS.steady_tol,
                   help=f"at rest when T |dZm/dT| stays below this while T doubles (default {DEFAULTS.steady_tol:g})")
    r.add_argument("--max-steps", type=step_count, default=DEFAULTS.max_steps,
                   help=f"stop (exit 1) after this many steps (default {DEFAULTS.max_steps})")
    r.add_argument("--out", required=True, help="trajectory file (.csv or .parquet)")
    r.set_defaults(func=_cmd_simulate, prog="elastocap simulate")
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)
