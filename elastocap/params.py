"""Dimensional inputs to the paper's dimensionless numbers (Duprat et al. 2011, section 2.1), and the public
:func:`parameters` (``elastocap.parameters``, the CLI's ``params``).

All inputs are SI: lengths in metres, stiffness per unit width ``Bs`` in N·m, viscosity in Pa·s,
density in kg/m^3, surface tension in N/m.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

GRAVITY = 9.81
TANNER_GAMMA = 60.0


@dataclass(frozen=True)
class Fluid:
    viscosity: float
    density: float
    surface_tension: float


@dataclass(frozen=True)
class Sheet:
    stiffness: float
    thickness: float
    width: float


FLUIDS: dict[str, Fluid] = {
    "V100": Fluid(viscosity=0.096, density=963.0, surface_tension=0.021),
    "V50": Fluid(viscosity=0.048, density=960.0, surface_tension=0.021),
    "V10": Fluid(viscosity=0.0093, density=930.0, surface_tension=0.021),
}

GLASS = Sheet(stiffness=2.2e-2, thickness=160e-6, width=5e-3)


def fluid(name: str) -> Fluid:
    """The named silicone-oil preset (paper section 2.1)."""
    try:
        return FLUIDS[name]
    except KeyError:
        raise ValueError(f"unknown fluid {name!r}; known: {', '.join(sorted(FLUIDS))}") from None


_preset = fluid  # for `resolve_fluid`, whose argument of that name shadows it


def resolve_fluid(fluid=None, viscosity=None, density=None, surface_tension=None) -> Fluid:
    """The liquid of a set-up given one of two ways: ``fluid``, a preset name or a ``Fluid``, or all three of
    ``viscosity``, ``density``, ``surface_tension`` (a ValueError for both ways, or for neither)."""
    properties = {"viscosity": viscosity, "density": density, "surface_tension": surface_tension}
    given = [name for name, value in properties.items() if value is not None]
    if fluid is not None:
        if given:
            raise ValueError(f"give fluid or {', '.join(properties)}, not both")
        return fluid if isinstance(fluid, Fluid) else _preset(fluid)
    if len(given) != len(properties):
        missing = [name for name in properties if name not in given]
        raise ValueError(f"give fluid or all of {', '.join(properties)} (missing {', '.join(missing)})")
    return Fluid(**properties)


def capillary_gravity_length(h0, density, surface_tension, g=GRAVITY):
    """l_cg = gamma / (rho g h0): the rigid-plate Jurin height."""
    return surface_tension / (density * g * h0)


def elastocapillary_length(h0, stiffness, surface_tension):
    """l_ec = (Bs h0^2 / gamma)^(1/4)."""
    return (stiffness * h0**2 / surface_tension) ** 0.25


def elastogravity_length(h0, stiffness, density, g=GRAVITY):
    """l_eg = (Bs h0 / (rho g))^(1/5)."""
    return (stiffness * h0 / (density * g)) ** 0.2


def bond_number(length, h0, density, surface_tension, g=GRAVITY):
    """B = l / l_cg."""
    return length / capillary_gravity_length(h0, density, surface_tension, g)


def elastocapillary_number(length, h0, stiffness, surface_tension):
    """E = (l / l_ec)^4 = l^4 gamma / (Bs h0^2)."""
    return length**4 * surface_tension / (stiffness * h0**2)


def rigid_rise_time(h0, viscosity, density, surface_tension, g=GRAVITY):
    """tau_r = 3 mu gamma / (h0^3 (rho g)^2)."""
    return 3.0 * viscosity * surface_tension / (h0**3 * (density * g) ** 2)


def viscoelastic_time(length, h0, stiffness, viscosity):
    """tau_ve = 3 mu l^6 / (Bs h0^3) = B^2 E tau_r."""
    return 3.0 * viscosity * length**6 / (stiffness * h0**3)


def tanner_constant(E, aspect, tanner_gamma=TANNER_GAMMA):
    """k = Gamma h0 / (3 E l), so that theta_d^3 = k dZm/dT (paper eq. 3.3 made dimensionless)."""
    return tanner_gamma * aspect / (3.0 * E)


@dataclass(frozen=True)
class Dimensionless:
    """The dimensionless description of one experiment, with the scales that undo it."""

    E: float
    B: float
    G: float
    k: float
    l_cg: float
    l_ec: float
    l_eg: float
    tau_r: float
    tau_ve: float
    length: float
    h0: float

    def as_dict(self) -> dict:
        return asdict(self)


def dimensionless(length, h0, stiffness, viscosity, density, surface_tension,
                  tanner_gamma=TANNER_GAMMA, g=GRAVITY) -> Dimensionless:
    """All dimensionless numbers and scales of model.md section 1 for one dimensional set-up."""
    from elastocap.inputs import SETUP

    length, h0, stiffness, viscosity, density, surface_tension, tanner_gamma = (
        SETUP[name].check(value) for name, value in (
            ("length", length), ("h0", h0), ("stiffness", stiffness), ("viscosity", viscosity),
            ("density", density), ("surface_tension", surface_tension), ("tanner_gamma", tanner_gamma)))
    E = elastocapillary_number(length, h0, stiffness, surface_tension)
    B = bond_number(length, h0, density, surface_tension, g)
    return Dimensionless(
        E=E, B=B, G=B * E, k=tanner_constant(E, h0 / length, tanner_gamma),
        l_cg=capillary_gravity_length(h0, density, surface_tension, g),
        l_ec=elastocapillary_length(h0, stiffness, surface_tension),
        l_eg=elastogravity_length(h0, stiffness, density, g),
        tau_r=rigid_rise_time(h0, viscosity, density, surface_tension, g),
        tau_ve=viscoelastic_time(length, h0, stiffness, viscosity),
        length=length, h0=h0,
    )


def parameters(length, h0, *, stiffness=None, fluid=None, viscosity=None, density=None, surface_tension=None,
               tanner_gamma=None):
    """The dimensionless numbers and scales of one dimensional set-up (SI units), as a ``Dimensionless``.

    Paper section 2.1, eqs. (2.1)-(2.2), and model.md section 1:
    ``l_cg = gamma/(rho g h0)``, ``l_ec = (Bs h0^2/gamma)^(1/4)``, ``l_eg = (Bs h0/(rho g))^(1/5)``;
    ``B = l/l_cg``, ``E = (l/l_ec)^4``, ``G = B E``; the rigid rise time ``tau_r = 3 mu gamma/(h0^3 (rho g)^2)``
    and the visco-elastic time ``tau_ve = 3 mu l^6/(Bs h0^3) = B^2 E tau_r`` (paper section 2.3); and the
    Tanner constant ``k = Gamma h0/(3 E l)`` of Tanner's law (paper eq. 3.3) made dimensionless,
    ``theta_d^3 = k dZm/dT``.

    ``length`` is the sheet length l, ``h0`` half the clamped gap (m). ``stiffness`` is the bending stiffness
    per unit width Bs (N m; default the paper's glass, ``GLASS``). The liquid is either ``fluid``, a
    preset name (``"V10"``, ``"V50"``, ``"V100"``, paper section 2.1) or a ``Fluid``, or all three of
    ``viscosity`` (Pa s), ``density`` (kg/m^3), ``surface_tension`` (N/m). ``tanner_gamma`` is Tanner's
    Gamma (default ``TANNER_GAMMA`` = 60; 0 for no dynamic contact angle).

    Returns the frozen ``Dimensionless`` record (fields E, B, G, k, l_cg, l_ec, l_eg, tau_r, tau_ve, length,
    h0; ``.as_dict()`` is what ``elastocap params --json`` prints). The inputs are checked as on the command line
    (``elastocap.inputs.SETUP``): ``ValueError`` names one outside its range, an unknown fluid, or a liquid given
    both ways or incompletely; ``TypeError`` one of the wrong type.
    """
    liquid = resolve_fluid(fluid, viscosity, density, surface_tension)
    return dimensionless(
        length, h0, GLASS.stiffness if stiffness is None else stiffness, liquid.viscosity,
        liquid.density, liquid.surface_tension, TANNER_GAMMA if tanner_gamma is None else tanner_gamma)
