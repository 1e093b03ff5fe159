"""Command line: ``python -m elastocap {params,equilibria,simulate} ...``.

Each command checks its arguments with the Python API's own checks (``elastocap.inputs``: the same limits and
messages), calls the API, and prints or writes what it returns. A refused argument is one line on stderr and
exit status 2; a run that ends without a verified equilibrium exits 1; an interrupted run (Ctrl-C, SIGTERM)
writes its rows so far and exits 130.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import time

from . import __version__, inputs, params
from .dynamics.api import simulate
from .dynamics.contact_model import DEFAULT_CONTACT, DEFAULT_DELTA
from .model import CONTACT_MODELS
from .dynamics.options import DEFAULT_SOLVER
from .params import parameters
from .statics.api import equilibria

EXIT_INTERRUPTED = 130


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def checked(domain: inputs.Domain):
    """An argparse type: the text as a number, checked by ``domain`` (``inputs``: the API's check and message)."""
    def parse(text: str):
        try:
            value = int(text) if domain.integer else float(text)
        except ValueError:
            kind = "an integer" if domain.integer else "a number"
            raise argparse.ArgumentTypeError(f"{domain.name} must be {kind} {domain.describe()}, got {text!r}") \
                from None
        try:
            return domain.check(value)
        except (TypeError, ValueError) as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    return parse


def positive(text: str) -> float:
    """An argparse type: a positive finite number (lengths and ratios the API checks again)."""
    return checked(inputs.Domain("value", 0.0, math.inf, "positive", lo_open=True))(text)


def _version() -> str:
    """The package version, and the commit where the package runs from a git checkout."""
    import subprocess
    from pathlib import Path

    root = Path(sys.modules[__package__].__path__[0]).resolve().parent
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, timeout=5).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = ""
    return f"elastocap {__version__}" + (f" (commit {commit})" if commit else "")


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
    try:
        d = parameters(args.length, args.h0, stiffness=args.stiffness, tanner_gamma=args.tanner_gamma, **liquid)
    except (TypeError, ValueError) as exc:
        return _fail(args, _as_argument_error(exc))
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
    rows = equilibria(args.E, args.B, allow_tensile=args.allow_tensile, collocation_only=args.collocation_only,
                      n_nodes=args.n_nodes).to_dict("records")
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    if not rows:
        print(f"no admissible equilibrium at E = {args.E:g}, B = {args.B:g}")
        return 0
    from .statics.summary import equilibria_table

    print(equilibria_table(rows))
    return 0


def simulate_arguments(args) -> dict:
    """The keyword arguments of ``elastocap.simulate`` for the parsed ``simulate`` command (``--gamma`` with
    ``--aspect`` gives ``k = Gamma h0 / (3 E l)``), checked by ``inputs.check_run``: ValueError or TypeError with
    the API's message."""
    from .params import tanner_constant

    if args.no_tanner:
        k = 0.0
    elif args.k is not None:
        k = args.k
    elif args.aspect is None:
        raise ValueError("--gamma needs --aspect (h0 / l), to give k = Gamma h0 / (3 E l)")
    else:
        k = tanner_constant(args.E, args.aspect, args.gamma)
    settings = {"t_end": args.t_end, "n_nodes": args.n_nodes, "rtol": args.rtol, "max_steps": args.max_steps,
                "steady_tol": args.steady_tol, "zm0": args.zm0, "max_cpu_s": args.max_cpu_s}
    inputs.check_run(args.E, args.B, k, args.contact, args.delta, None, settings)
    return {"E": args.E, "B": args.B, "k": k, "contact": args.contact, "delta": args.delta, **settings}


class _Progress:
    """The run's monitor: a progress line on a terminal (T, steps, regime; rewritten at most 5 times a second),
    and the stop request of SIGINT or SIGTERM, which ends the run as ``interrupted``."""

    def __init__(self, show: bool):
        self.show = show
        self.stop = False
        self._shown = 0.0

    def request_stop(self, signum, frame):
        self.stop = True

    def __call__(self, T, n_steps, regime) -> bool:
        now = time.monotonic()
        if self.show and now - self._shown > 0.2:
            self._shown = now
            sys.stderr.write(f"\r  T = {T:.4g}  steps {n_steps}  regime {regime}   ")
            sys.stderr.flush()
        return self.stop

    def close(self):
        if self.show and self._shown:
            sys.stderr.write("\r" + " " * 60 + "\r")
            sys.stderr.flush()


def _cmd_simulate(args) -> int:
    from pathlib import Path

    from .io import write_rows_csv, write_table

    out = Path(args.out)
    if out.suffix not in (".csv", ".parquet"):
        return _fail(args, f"argument --out: must end in .csv or .parquet, got {args.out!r}")
    try:
        kwargs = simulate_arguments(args)
    except (TypeError, ValueError) as exc:
        return _fail(args, _as_argument_error(exc))
    progress = _Progress(show=sys.stderr.isatty() and not args.quiet)
    handlers = {sig: signal.signal(sig, progress.request_stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        result = simulate(**kwargs, monitor=progress)
    finally:
        for sig, handler in handlers.items():
            signal.signal(sig, handler)
        progress.close()
    for name, path in (("trajectory", out), ("profiles", out.with_name(out.stem + ".profiles" + out.suffix)),
                       ("events", out.with_name(out.stem + ".events" + out.suffix))):
        if out.suffix == ".csv":
            write_rows_csv(*result.table_rows(name), path)
        else:
            write_table(getattr(result, name), path)
    print(f"{result.status}: {result.message} ({len(result.records.rows)} rows -> {out})")
    if result.status == "interrupted":
        return EXIT_INTERRUPTED
    return 0 if result.success else 1


def _as_argument_error(exc: Exception) -> str:
    """The API's message for a refused argument, prefixed as argparse's own are ("argument --delta: delta is ...";
    the API's messages begin with the argument's name)."""
    message = str(exc)
    name = message.split()[0]
    return message if name.startswith("--") else f"argument --{name.replace('_', '-')}: {message}"


def _fail(args, message: str) -> int:
    sys.stderr.write(f"{args.prog}: error: {message}\n")
    return 2


def _described(text: str, domains) -> str:
    """A command's description: ``text`` wrapped, then the table of its inputs' allowed values."""
    import textwrap

    return textwrap.fill(text, 100) + "\n\nAllowed values (model.md section 3.8):\n" + _domain_table(domains)


def _domain_table(domains) -> str:
    return "\n".join(f"  {name:<20} {allowed:<24} {meaning}" for name, allowed, meaning in inputs.table(domains))


def _add_params(sub, raw):
    """The ``params`` command: dimensionless numbers of a dimensional set-up."""
    S = inputs.SETUP
    p = sub.add_parser("params", help="dimensionless numbers for a dimensional set-up", formatter_class=raw,
                       description=_described("Dimensionless numbers and scales (SI inputs) of model.md section 1.", S))
    p.add_argument("--length", type=checked(S["length"]), required=True, help="sheet length l in m")
    p.add_argument("--h0", type=checked(S["h0"]), required=True, help="half the clamped gap in m")
    p.add_argument("--stiffness", type=checked(S["stiffness"]), default=params.GLASS.stiffness,
                   help="bending stiffness per unit width Bs in N m (default: the paper's glass, 0.022)")
    p.add_argument("--fluid", choices=sorted(params.FLUIDS), help="silicone-oil preset")
    p.add_argument("--viscosity", type=checked(S["viscosity"]), help="Pa s (instead of --fluid)")
    p.add_argument("--density", type=checked(S["density"]), help="kg/m^3 (instead of --fluid)")
    p.add_argument("--surface-tension", type=checked(S["surface_tension"]), help="N/m (instead of --fluid)")
    p.add_argument("--tanner-gamma", type=checked(S["tanner_gamma"]), default=params.TANNER_GAMMA,
                   help="Tanner's Gamma (default 60; 0 for no dynamic contact angle)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=_cmd_params, prog="elastocap params")


def _add_equilibria(sub, raw):
    """The ``equilibria`` command: the static branches at one (E, B)."""
    D = inputs.STATICS
    q = sub.add_parser("equilibria", help="every admissible static equilibrium at one (E, B)", formatter_class=raw,
                       description=_described("Every admissible static equilibrium (regimes I, II, III, filled) at "
                                                       "one (E, B): exact polynomial roots verified by CasADi "
                                                       "collocation.", D))
    q.add_argument("--E", type=checked(D["E"]), required=True, help="elastocapillary number (l/l_ec)^4")
    q.add_argument("--B", type=checked(D["B"]), required=True, help="Bond number l/l_cg")
    q.add_argument("--json", action="store_true", help="print a JSON list, one object per equilibrium")
    q.add_argument("--collocation-only", action="store_true",
                   help="find the branches by collocation alone, from a sweep of initial guesses")
    q.add_argument("--allow-tensile", action="store_true",
                   help="accept tensile tip/edge contact forces (relaxes the admissibility convention)")
    q.add_argument("--n-nodes", type=checked(D["n_nodes"]), default=None, help="collocation nodes per region")
    q.set_defaults(func=_cmd_equilibria, prog="elastocap equilibria")


def _add_simulate(sub, raw):
    """The ``simulate`` command: one dynamic run."""
    S, P = inputs.SETUP, inputs.DYNAMICS
    r = sub.add_parser(
        "simulate", help="one dynamic run of the free-boundary problem", formatter_class=raw,
        description=_described("Integrate the dynamic free-boundary problem (model.md section 3) from the early-time state "
                    "at Zm = zm0 (the rows before it, from Zm = zm0/1000, are the rigid-sheet rise) to a "
                    "verified equilibrium (exit 0), the clamp (filled, exit 0), or a named stop (exit 1); write "
                    "the trajectory, the profiles and the events. Ctrl-C or SIGTERM ends the run with its rows "
                    "so far (status interrupted, exit 130).", P))
    r.add_argument("--E", type=checked(P["E"]), required=True, help="elastocapillary number (l/l_ec)^4")
    r.add_argument("--B", type=checked(P["B"]), required=True, help="Bond number l/l_cg")
    tanner = r.add_argument_group("Tanner's law, theta_d^3 = k dZm/dT (one of these is required)")
    choice = tanner.add_mutually_exclusive_group(required=True)
    choice.add_argument("--k", type=checked(P["k"]), help="Tanner constant k")
    choice.add_argument("--gamma", type=checked(S["tanner_gamma"]),
                        help="Tanner's Gamma, with --aspect: k = Gamma h0 / (3 E l)")
    choice.add_argument("--no-tanner", action="store_true", help="theta_d = 0 (k = 0)")
    tanner.add_argument("--aspect", type=positive, help="h0 / l (with --gamma)")
    r.add_argument("--contact", choices=list(CONTACT_MODELS), default=DEFAULT_CONTACT,
                   help=f"contact model (default {DEFAULT_CONTACT}: a residual film between touching sheets)")
    r.add_argument("--delta", type=checked(P["delta"]),
                   help=f"film thickness in units of h0 (film model; default {DEFAULT_DELTA:g})")
    r.add_argument("--zm0", type=checked(P["zm0"]), default=None,
                   help="start height in units of l (default 1e-3, lowered to 0.3/E for E > 300 so that the "
                        "early-time profile fits)")
    r.add_argument("--t-end", type=checked(P["t_end"]), default=DEFAULT_SOLVER.t_end,
                   help=f"safety bound on T, units of tau_ve (default {DEFAULT_SOLVER.t_end:g}; runs stop at a "
                        "verified rest)")
    r.add_argument("--n-nodes", type=checked(P["n_nodes"]), default=DEFAULT_SOLVER.n_nodes,
                   help=f"grid nodes on the wet part (default {DEFAULT_SOLVER.n_nodes})")
    r.add_argument("--rtol", type=checked(P["rtol"]), default=DEFAULT_SOLVER.rtol,
                   help=f"local error tolerance of the variable-order BDF stepper (orders 1-5; default "
                        f"{DEFAULT_SOLVER.rtol:g})")
    r.add_argument("--steady-tol", type=checked(P["steady_tol"]), default=DEFAULT_SOLVER.steady_tol,
                   help=f"rest test: T |dZm/dT| below this while T doubles, then the end state is checked "
                        f"against the statics (default {DEFAULT_SOLVER.steady_tol:g})")
    r.add_argument("--max-steps", type=checked(P["max_steps"]), default=DEFAULT_SOLVER.max_steps,
                   help=f"stop (status max_steps, exit 1) after this many steps (default {DEFAULT_SOLVER.max_steps})")
    r.add_argument("--max-cpu-s", type=checked(P["max_cpu_s"]), default=DEFAULT_SOLVER.max_cpu_s,
                   help=f"stop (status max_cpu, exit 1) after this much CPU time in s (default "
                        f"{DEFAULT_SOLVER.max_cpu_s:g})")
    r.add_argument("--quiet", action="store_true", help="no progress line (none is shown off a terminal either)")
    r.add_argument("--out", required=True, help="trajectory file (.csv or .parquet)")
    r.set_defaults(func=_cmd_simulate, prog="elastocap simulate")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="elastocap", description="Elastocapillary rise between two flexible sheets clamped at "
                     "their tops (Duprat, Aristoff & Stone 2011): dimensionless numbers, static equilibria and "
                     "dynamic runs. The equations are in docs/model.md.")
    parser.add_argument("--version", action="version", version=_version())
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    raw = argparse.RawDescriptionHelpFormatter
    _add_params(sub, raw)
    _add_equilibria(sub, raw)
    _add_simulate(sub, raw)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)
