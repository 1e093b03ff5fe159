"""The domain of every input and the one check of it (model.md section 3.8), used by the Python API
(``parameters``, ``equilibria``, ``simulate``) and the command line alike: the same limits, the same messages.

A value outside its domain raises ``ValueError`` naming the argument and its allowed range; a value of the wrong
type (a string, a bool, None where a number is needed) raises ``TypeError``. The command line turns either into
its one-line error and exit status 2. Nothing here imports a solver.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Integral, Real


@dataclass(frozen=True)
class Domain:
    """The allowed values of one input: a closed interval ``[lo, hi]`` (``lo_open``: ``(lo, hi]``), an integer
    where ``integer``, and 0 besides where ``zero`` (Tanner's k = 0: no dynamic angle)."""

    name: str
    lo: float
    hi: float
    meaning: str
    integer: bool = False
    lo_open: bool = False
    zero: bool = False

    def interval(self) -> str:
        return f"{'(' if self.lo_open else '['}{self.lo:g}, {self.hi:g}]"

    def allowed(self) -> str:
        """The allowed values as model.md's table gives them: "[8, 4000], integer", "0 or [1e-06, 10]"."""
        return ("0 or " if self.zero else "") + self.interval() + (", integer" if self.integer else "")

    def describe(self) -> str:
        """The allowed values in words: "in [0.1, 10000]", "an integer in [8, 4000]", "0 or in [1e-06, 10]"."""
        if self.integer:
            return f"an integer in {self.interval()}"
        return f"{'0 or ' if self.zero else ''}in {self.interval()}"

    def check(self, value):
        """``value`` as a float (int where ``integer``), or TypeError / ValueError naming ``name``."""
        if self.integer:
            if isinstance(value, bool) or not isinstance(value, Integral):
                raise TypeError(f"{self.name} must be {self.describe()} ({self.meaning}), got {value!r} "
                                f"of type {type(value).__name__}")
            value = int(value)
        else:
            if isinstance(value, bool) or not isinstance(value, Real):
                raise TypeError(f"{self.name} must be a number {self.describe()} ({self.meaning}), got "
                                f"{value!r} of type {type(value).__name__}")
            value = float(value)
        inside = (self.lo < value if self.lo_open else self.lo <= value) and value <= self.hi
        if not (inside or (self.zero and value == 0)) or (not self.integer and not math.isfinite(value)):
            raise ValueError(f"{self.name} must be {self.describe()} ({self.meaning}), got {value!r}")
        return value


@dataclass(frozen=True)
class Flag:
    """An input that is true or false."""

    name: str
    meaning: str

    def allowed(self) -> str:
        return "true or false"

    def describe(self) -> str:
        return "true or false"

    def check(self, value):
        """``value`` if it is a bool, else TypeError naming ``name``."""
        if not isinstance(value, bool):
            raise TypeError(f"{self.name} must be true or false ({self.meaning}), got {value!r} of type "
                            f"{type(value).__name__}")
        return value


def _domains(*items):
    return {d.name: d for d in items}


DYNAMICS = _domains(
    Domain("E", 1e-6, 1e4, "elastocapillary number (l/l_ec)^4"),
    Domain("B", 1e-3, 50.0, "Bond number l/l_cg"),
    Domain("k", 1e-6, 10.0, "Tanner constant, theta_d^3 = k dZm/dT; 0 for theta_d = 0", zero=True),
    Domain("delta", 1e-5, 0.3, "film thickness in units of h0 (film model only)"),
    Domain("film_amplitude/E", 0.1, 10.0, "film amplitude A over E (default A = E)"),
    Domain("zm0", 1e-6, 0.05, "start height in units of l, below a tenth of the rigid height 1/B"),
    Domain("n_nodes", 8, 4000, "grid nodes on the wet region", integer=True),
    Domain("rtol", 1e-10, 1e-2, "local error tolerance of the stepper"),
    Domain("steady_tol", 1e-12, 1e-3, "rest test: the size of T dZm/dT below this while T doubles"),
    Domain("t_end", 0.0, 1e20, "safety bound on T, units of tau_ve", lo_open=True),
    Domain("max_steps", 1, 100_000_000, "step budget", integer=True),
    Domain("max_cpu_s", 0.0, 1e6, "CPU budget of the run in seconds", lo_open=True),
    Domain("max_switches", 1, 100_000, "regime switches before 'chattering'", integer=True),
    Domain("h_max_rel", 0.0, 1.0, "largest step as a fraction of T", lo_open=True),
    Domain("row_spacing_rel", 0.0, 1.0, "largest gap between trajectory rows as a fraction of T", lo_open=True),
    Domain("profiles_per_decade", 1, 100, "sheet profiles per decade of T", integer=True),
    Domain("film_contact_factor", 1.0, 100.0, "film states touch where H <= this times delta", lo_open=True),
    Domain("atol_rel", 0.0, 1.0, "absolute error tolerance of the stepper as a fraction of rtol", lo_open=True),
    Domain("max_order", 2, 5, "highest order of the variable-order BDF stepper", integer=True),
    Domain("newton_tol", 1e-14, 1e-6, "Newton: every row's residual below this relative to its terms' sizes"),
    Flag("stop_at_contact", "end the run at the first contact of the sheets"),
)
"""The dynamics' domain (``simulate``; the CLI's ``simulate``): the documented input space, every point of which
ends in a verified equilibrium, filled, or a named status with its reason (the robustness sweep,
``studies.robustness``)."""

MAX_STATICS_E = 1e8
"""The largest E the statics accept (API, CLI, ``statics.grid``): beyond it the exact polynomial roots lose their
accuracy in double precision (E ~ 1e11 and up; model.md section 2.4)."""

STATICS = _domains(
    Domain("E", 0.0, MAX_STATICS_E, "elastocapillary number (l/l_ec)^4", lo_open=True),
    Domain("B", 0.0, 1e6, "Bond number l/l_cg", lo_open=True),
    Domain("n_nodes", 4, 200, "collocation nodes per region", integer=True),
)
"""The statics' domain (``equilibria``; the CLI's ``equilibria``)."""

SETUP = _domains(
    Domain("length", 0.0, 1e3, "sheet length l in m", lo_open=True),
    Domain("h0", 0.0, 1.0, "half the clamped gap in m", lo_open=True),
    Domain("stiffness", 0.0, 1e12, "bending stiffness per unit width Bs in N m", lo_open=True),
    Domain("viscosity", 0.0, 1e9, "Pa s", lo_open=True),
    Domain("density", 0.0, 1e5, "kg/m^3", lo_open=True),
    Domain("surface_tension", 0.0, 10.0, "N/m", lo_open=True),
    Domain("tanner_gamma", 0.0, 1e6, "Tanner's Gamma, 0 for no dynamic angle"),
)
"""A dimensional set-up's domain (``parameters``; the CLI's ``params``), SI units."""


def check_choice(name, value, choices):
    """``value`` if it is one of ``choices``, else TypeError (not a string) or ValueError naming ``name``."""
    if not isinstance(value, str):
        raise TypeError(f"{name} must be one of {', '.join(map(repr, choices))}, got {value!r} of type "
                        f"{type(value).__name__}")
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, choices))}, got {value!r}")
    return value


def check_run(E, B, k, contact, delta, film_amplitude, settings: dict) -> dict:
    """The checked arguments of one dynamic run: E, B, k, contact, delta, film_amplitude and each given setting,
    by ``DYNAMICS`` (``settings`` with None values are left out). Refuses ``delta`` and ``film_amplitude`` with the
    sharp model, and a ``zm0`` not below a tenth of the rigid height 1/B."""
    from elastocap.model import CONTACT_MODELS

    out = {"E": DYNAMICS["E"].check(E), "B": DYNAMICS["B"].check(B)}
    if k is None:
        raise TypeError("k is required: Tanner's constant (theta_d^3 = k dZm/dT), 0 for theta_d = 0; "
                        f"k must be {DYNAMICS['k'].describe()}")
    out["k"] = DYNAMICS["k"].check(k)
    out["contact"] = check_choice("contact", contact, CONTACT_MODELS)
    if contact == "sharp":
        for name, value in (("delta", delta), ("film_amplitude", film_amplitude)):
            if value is not None:
                raise ValueError(f"{name} is a film-model parameter; the sharp model takes none "
                                 f"(got {name}={value!r} with contact='sharp')")
    if delta is not None:
        out["delta"] = DYNAMICS["delta"].check(delta)
    if film_amplitude is not None:
        ratio = DYNAMICS["film_amplitude/E"]
        E = out["E"]
        at_E = Domain("film_amplitude", ratio.lo * E, ratio.hi * E,
                      f"film amplitude A, {ratio.lo:g} E to {ratio.hi:g} E at E = {E:g}")
        film_amplitude = at_E.check(film_amplitude)
        out["film_amplitude"] = film_amplitude
    for name, value in settings.items():
        if value is None:
            continue
        if name not in DYNAMICS:
            raise TypeError(f"unknown setting {name!r}")
        out[name] = DYNAMICS[name].check(value)
    if "zm0" in out and out["zm0"] * out["B"] > 0.1:
        raise ValueError(f"zm0 must be below a tenth of the rigid height 1/B = {1 / out['B']:g}, got {out['zm0']!r}")
    return out


def table(domains: dict) -> list[tuple[str, str, str]]:
    """(name, allowed values, meaning) of each input, for model.md and the CLI's help."""
    return [(d.name, d.allowed(), d.meaning) for d in domains.values()]
