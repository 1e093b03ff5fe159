import math

import pytest

from elastocap import params

# Paper, Fig. 4 caption: h0 = 0.18 mm, V100, glass (Bs = 0.022 N m).
FIG4 = [(0.022, 6.8, 1.8), (0.025, 11.4, 2.0), (0.035, 43.9, 2.8)]


@pytest.mark.parametrize("length, E_paper, B_paper", FIG4)
def test_fig4_cases_reproduce_paper_E_and_B(length, E_paper, B_paper):
    d = params.dimensionless(length, 0.18e-3, params.GLASS.stiffness, **vars(params.fluid("V100")))
    assert d.E == pytest.approx(E_paper, rel=0.02)
    assert d.B == pytest.approx(B_paper, rel=0.02)


def test_elastocapillary_length_of_fig4_matches_caption():
    # Fig. 4 caption: l_ec = 13.4 mm; the inputs give 13.57 mm (Bs is quoted to +-10 %).
    assert params.elastocapillary_length(0.18e-3, 0.022, 0.021) == pytest.approx(13.4e-3, rel=0.02)


def test_scales_are_consistent():
    d = params.dimensionless(0.03, 0.25e-3, 0.022, **vars(params.fluid("V50")))
    assert d.G == pytest.approx(d.B * d.E)
    assert d.tau_ve == pytest.approx(d.B**2 * d.E * d.tau_r, rel=1e-12)
    assert d.E == pytest.approx((d.length / d.l_ec) ** 4, rel=1e-12)
    assert d.G == pytest.approx((d.length / d.l_eg) ** 5, rel=1e-12)
    assert d.B == pytest.approx(d.length / d.l_cg, rel=1e-12)


def test_tanner_constant_of_fig4b_is_model_md_value():
    d = params.dimensionless(0.025, 0.18e-3, 0.022, **vars(params.fluid("V100")))
    assert d.k == pytest.approx(0.0126, rel=0.02)


def test_tanner_constant_does_not_depend_on_viscosity():
    ks = {name: params.dimensionless(0.025, 0.18e-3, 0.022, **vars(f)).k for name, f in params.FLUIDS.items()}
    assert max(ks.values()) == pytest.approx(min(ks.values()), rel=1e-12)


def test_tanner_constant_matches_dimensional_law():
    # theta^3 = (Gamma mu / gamma) dz/dt with dz/dt = (l / tau_ve) dZ/dT  =>  k = Gamma mu l / (gamma tau_ve)
    f = params.fluid("V10")
    d = params.dimensionless(0.04, 0.3e-3, 0.02, **vars(f))
    assert d.k == pytest.approx(60 * f.viscosity * d.length / (f.surface_tension * d.tau_ve), rel=1e-12)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_bad_inputs_are_refused(bad):
    with pytest.raises(ValueError, match="length"):
        params.dimensionless(bad, 0.18e-3, 0.022, 0.1, 960, 0.021)


def test_unknown_fluid():
    with pytest.raises(ValueError, match="unknown fluid 'water'"):
        params.fluid("water")
