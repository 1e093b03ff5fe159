"""What Duprat, Aristoff & Stone (2011) report: the one place its numbers live (model.md section 5).

The comparison (``analysis.comparison``) and the figures read them from here, so that a paper value is typed
once. Each entry is (figure, quantity, value); values are the paper's, never computed ones.
"""

from __future__ import annotations

EXAMPLES = ((7.2, 1.7, "I"), (12.0, 1.9, "II"), (192.0, 3.9, "III"))
"""Fig. 2's example points (E, B) and their regimes."""


def example_regimes(points):
    """(E, B, regime) for each configured example point (E, B): the paper's regime where the point is one of
    Fig. 2's examples, None where it is not."""
    known = {(float(E), float(B)): regime for E, B, regime in EXAMPLES}
    return [(float(E), float(B), known.get((float(E), float(B)))) for E, B in points]

BOUNDARIES = (10.0, 30.0, 100.0)
"""Fig. 2's stated E boundaries: I for E <~ 10, I/II coexistence up to 30, III for E >~ 100."""

STAGES = {"early": (0.5, 0.65), "wedge": (1.0 / 3.0, 0.28), "late": (1.0 / 13.0, 0.11)}
"""Fig. 6 power laws Zm = prefactor sqrt(2E) T^exponent, numerics (the late prefactor is 0.12 in experiments)."""

FIG6 = {"E": 11.4, "B": 2.0, "t_contact": 0.118}
"""Fig. 6: the case and the time at which its sheets touch (T = 1.18e-1)."""

T_STAR_RIGID = 3.6
"""Fig. 3(b): t* = 3.6 tau_r for B^2 E <~ 10."""

T_STAR_VISCOELASTIC = 1.0
"""Fig. 3(b): t* / tau_ve ~ 1 (t*/tau_r = B^2 E) for B^2 E >~ 10."""

ALPHA = 0.65
"""Fig. 5: Zm = alpha sqrt(2 E T) early, alpha ~= 0.65 from the dynamic contact angle."""

T_PRIME_PREFACTOR = 0.25
"""Fig. 5: T' ~= 0.25 E^(-3/2), at zm ~= 0.5 l_ec."""

T_PRIME_EXPONENT = -1.5
"""Fig. 5 inset: the exponent of T' ~ E^(-3/2)."""

TANNER_GAMMA_RANGE = (50.0, 70.0)
"""Section 3: "simulations with 50 < Gamma < 70 give similar results" (Gamma = 60 in the paper's runs)."""

REPORTED = {
    "fig2_points": ("Fig. 2", "number of (E, B) pairs in the map", 120000),
    "fig2_example_I": ("Fig. 2", "regime at (E, B) = (7.2, 1.7)", "I"),
    "fig2_example_II": ("Fig. 2", "regime at (E, B) = (12, 1.9)", "II"),
    "fig2_example_III": ("Fig. 2", "regime at (E, B) = (192, 3.9)", "III"),
    "fig2_I_upper_B2": ("Fig. 2", "upper E of regime I at B = 2 (paper: I for E <~ 10)", BOUNDARIES[0]),
    "fig2_III_lower_B2": ("Fig. 2", "lowest E of regime III at B = 2 (paper: III for E >~ 100)", BOUNDARIES[2]),
    "fig2_coexist_lo_B2": ("Fig. 2", "I/II coexistence, lower E at B = 2", BOUNDARIES[0]),
    "fig2_coexist_hi_B2": ("Fig. 2", "I/II coexistence, upper E at B = 2", BOUNDARIES[1]),
    "fig2_coexist_lowest_B": ("Fig. 2", "lowest B of I/II coexistence (paper: I/II coexistence at B ~= 2, so at "
                              "most 2)", 2.0),
    "fig2_I_fold_cusp_B": ("Fig. 2", "B of the cusp where the regime-I fold curve begins (two I branches merge)",
                           None),
    "fig2_conventions": ("Fig. 2", "admissibility conventions reproducing the three statements", "some"),
    "fig2_edge_small_B": ("Fig. 2", "exponent of the regime-I upper edge E(B), small B", -1.0),
    "fig2_edge_large_B": ("Fig. 2", "exponent of the regime-I upper edge E(B), B >> 1", 1.0),
    "fig3_rigid": ("Fig. 3(b)", "t*/tau_r for B^2 E <~ 10", T_STAR_RIGID),
    "fig3_viscoelastic": ("Fig. 3(b)", "t*/tau_ve for B^2 E >~ 10", T_STAR_VISCOELASTIC),
    "fig5_alpha_t": ("Fig. 5", "t' = T/(k^2 E) at which the exact early prefactor alpha(t') = 0.65", None),
    "fig5_Tprime": ("Fig. 5", "prefactor c of T' = c E^(-3/2)", T_PRIME_PREFACTOR),
    "fig5_zm_prime": ("Fig. 5", "zm / l_ec at T'", 0.5),
    "fig5_Tprime_exponent": ("Fig. 5", "exponent n of T' ~ E^n (free fit of ln T' against ln E)", T_PRIME_EXPONENT),
    "fig5_viscosity_collapse": ("Fig. 5", "largest difference of (zm/l)(2E)^(-1/2) between V10, V50 and V100 at "
                                "equal T (paper: the oils collapse)", None),
    "tanner_gamma_similar": ("Section 3", "results at Gamma = 50, 60, 70 (criterion in the README)", "similar"),
    "fig5_max_E": ("Fig. 5", "largest E whose run reaches equilibrium", 35.0),
    "fig6_early_exponent": ("Fig. 6", "early exponent", STAGES["early"][0]),
    "fig6_early_prefactor": ("Fig. 6", "early prefactor c in Zm = c sqrt(2E) T^n", STAGES["early"][1]),
    "fig6_wedge_exponent": ("Fig. 6", "wedge exponent", STAGES["wedge"][0]),
    "fig6_wedge_prefactor": ("Fig. 6", "wedge prefactor", STAGES["wedge"][1]),
    "fig6_late_exponent": ("Fig. 6", "late exponent", STAGES["late"][0]),
    "fig6_late_prefactor": ("Fig. 6", "late prefactor (numerics)", STAGES["late"][1]),
    "fig6_touching_late": ("Fig. 6", "late exponent after contact, a touching case at B = 2 (E above the threshold)",
                           STAGES["late"][0]),
    "fig6_contact": ("Fig. 6", "time T at which the sheets touch", FIG6["t_contact"]),
    "fig6_touch": ("Fig. 6", "do the tips touch in the E = 11.4, B = 2 run", "yes"),
    "contact_threshold_B2": ("Fig. 4", "smallest E at B = 2 whose run touches (paper: E = 11.4 touches)", FIG6["E"]),
    "fig4a_final": ("Fig. 4(a)", "final regime of the E = 6.8, B = 1.8 run", "I"),
    "fig4b_final": ("Fig. 4(b)", "final regime of the E = 11.4, B = 2 run", "II"),
    "fig4c_final": ("Fig. 4(c)", "final regime of the E = 43.9, B = 2.8 run", "III"),
}
"""Every reported number: id -> (figure, quantity, paper value). None: the paper gives no number (the row
reports a computed quantity that the paper's statement depends on)."""
