"""Figures run on small synthetic tables and write their files; ``style.save`` is byte-deterministic."""

import math

import numpy as np
import pandas as pd
import pytest

from elastocap.plotting import figures, style


def demo_regime_map():
    E, B = np.meshgrid(np.geomspace(0.1, 1000, 18), np.geomspace(1.0, 10.0, 12))
    E, B = E.ravel(), B.ravel()
    rows, eq = [], []
    for e, b in zip(E, B):
        branches = []
        if e * b < 60:
            branches.append("I")
        if 15 < e * b and e < 300:
            branches.append("II")
        if 20 < e < 60 and b > 5:
            branches.append("II")
        if e > 80:
            branches.append("III")
        if b < 1.1 and e < 1:
            branches = ["filled"]
        for r in branches:
            eq.append(dict(E=e, B=b, regime=r, zm=0.5, zc=0.0, h_tip=0.1, stable=r != "II" or e < 100,
                           tip_force=0.0, residual=0.0, status="ok"))
        rows.append(dict(E=e, B=b, has_I="I" in branches, has_II="II" in branches,
                         has_III="III" in branches, n_branches=len(branches),
                         n_stable=len(branches), filled="filled" in branches,
                         combination="+".join(branches) if branches else "none",
                         status="unverified" if (e > 500 and b > 9) else ("ok" if branches else "no_equilibrium")))
    return pd.DataFrame(rows), pd.DataFrame(eq)


def demo_profile(zm, bend, regime=None):
    Z = np.linspace(0, 1, 81)
    H = 1 - bend * (1 - Z) ** 2 * (Z < 0.99)
    table = pd.DataFrame({"Z": Z, "H": np.clip(H, 0, None), "wet": Z <= zm})
    if regime is not None:
        table["regime"] = regime
    return table


def demo_case(E, B, length=0.025, tau_ve=500.0, contact=True):
    T = np.concatenate(([0.0], np.geomspace(1e-6, 5.0, 300)))
    zm = np.minimum(0.65 * np.sqrt(2 * E * T), 0.4 + 0.1 * np.tanh(T))
    regime = np.where((T > 0.1) & contact, "II", "I")
    traj = pd.DataFrame({"T": T, "zm": zm, "regime": regime, "status": "ok"})
    params = {"E": E, "B": B, "k": 0.01, "length": length, "h0": 1.8e-4, "tau_ve": tau_ve,
              "tau_r": tau_ve / (B * B * E), "fluid": "V100"}
    return traj, params


def demo_profiles_long(zm_values):
    frames = []
    for i, zm in enumerate(zm_values):
        p = demo_profile(zm, 0.2 * i)
        p.insert(0, "T", 0.01 * (i + 1))
        frames.append(p)
    return pd.concat(frames, ignore_index=True)


def assert_written(stem, formats=("png", "pdf")):
    for fmt in formats:
        path = stem.parent / f"{stem.name}.{fmt}"
        data = path.read_bytes()
        assert len(data) > 1000
        assert data.startswith(b"\x89PNG" if fmt == "png" else b"%PDF")


def test_fig2_regime_map_with_coexistence_and_dynamic_finals(tmp_path):
    rmap, eq = demo_regime_map()
    finals = pd.DataFrame({"E": [5.0, 12.0, 200.0], "B": [2.0, 2.0, 3.0], "final_regime": ["I", "II", "III"]})
    cap = figures.fig2_regime_map(rmap, tmp_path / "fig2", equilibria=eq, dynamic_finals=finals)
    assert_written(tmp_path / "fig2")
    assert "I+II" in cap and "II+II" in cap and "3 dynamic runs" in cap and "E = 10, 30, 100" in cap
    cap_map_only = figures.fig2_regime_map(rmap, tmp_path / "fig2m", formats=("png",),
                                           examples=[(12.0, 1.9, "II"), (50.0, 2.0, None)])
    assert "I+II" in cap_map_only and "(12, 1.9) II, (50, 2) (not in the paper)" in cap_map_only
    assert_written(tmp_path / "fig2m", ("png",))


def test_regime_labels_count_branches():
    rmap, eq = demo_regime_map()
    labels = figures.regime_labels(rmap, eq)
    from_map = figures.regime_labels(rmap)
    counts = eq.groupby(["E", "B"]).size().reindex(list(zip(rmap["E"], rmap["B"])), fill_value=0).to_numpy()
    n_named = np.array([0 if lab == "none" else len(lab.split("+")) for lab in labels])
    np.testing.assert_array_equal(n_named, counts)
    assert labels.str.contains(r"II\+II").any()  # a regime with two branches
    assert (labels == from_map).all()  # the map's own combination column, the same labels
    assert (labels[rmap["n_branches"] == 0] == "none").all()
    stable = figures.regime_labels(rmap, eq, stable_only=True)
    assert (stable != labels).any()


def test_fig2_profiles(tmp_path):
    by_point = {(7.2, 1.7): demo_profile(0.55, 0.1, "I"),
                (12.0, 1.9): pd.concat([demo_profile(0.6, 0.4, "I"), demo_profile(0.7, 1.0, "II")]),
                (192.0, 3.9): demo_profile(0.8, 1.0)}
    cap = figures.fig2_profiles(by_point, tmp_path / "prof")
    assert_written(tmp_path / "prof")
    assert "Zm = 0.550" in cap


def test_fig3(tmp_path):
    rows = []
    for fluid, mu in (("V10", 0.1), ("V50", 0.5), ("V100", 1.0)):
        for length in (0.01, 0.02, 0.03, 0.04):
            tau_r = 40 * mu
            B2E = (length / 0.01) ** 6
            rows.append(dict(fluid=fluid, length=length, h0=1.8e-4, E=B2E / 4, B=2.0, B2E=B2E,
                             t_star_over_tau_r=max(3.6, B2E), t_star_s=max(3.6, B2E) * tau_r,
                             t_star_reason=""))
    rows.append(dict(fluid="V100", length=0.05, h0=1.8e-4, E=1e3, B=7.0, B2E=4.9e4,
                     t_star_over_tau_r=math.nan, t_star_s=math.nan, t_star_reason="run not settled"))
    cap = figures.fig3(pd.DataFrame(rows), tmp_path / "fig3")
    assert_written(tmp_path / "fig3")
    assert "(b) t*/tau_r against B^2 E (12 cases)" in cap and "1 x run not settled" in cap


def test_fig4(tmp_path):
    trajectories = {k: demo_case(E, B) for k, E, B in (("a", 6.8, 1.8), ("b", 11.4, 2.0), ("c", 43.9, 2.8))}
    rigid = {k: pd.DataFrame({"T": tr["T"], "zm": np.minimum(np.sqrt(2 * p["E"] * tr["T"]), 1 / p["B"])})
             for k, (tr, p) in trajectories.items()}
    profiles = {k: demo_profiles_long([0.1, 0.2, 0.3, 0.35, 0.4, 0.45, 0.5]) for k in trajectories}
    cap = figures.fig4(trajectories, rigid, profiles, tmp_path / "fig4")
    assert_written(tmp_path / "fig4")
    assert "(b) E = 11.4, B = 2, l = 25 mm, final regime II" in cap


def demo_speed(traj):
    T, zm = traj["T"].to_numpy(), traj["zm"].to_numpy()
    return traj.assign(dzm_dT=np.gradient(zm, T))


def test_fig5_collapse(tmp_path):
    from elastocap.analysis.collapse import alpha_curve
    from elastocap.plotting.power_laws import fig5_collapse

    cases = {f"E{E:g}": demo_case(E, 2.0) for E in (2.0, 6.8, 11.4, 43.9)}
    cases = {c: (demo_speed(t), p) for c, (t, p) in cases.items()}
    alpha = alpha_curve(np.geomspace(1e-3, 1e3, 40))
    collapse = pd.DataFrame({"case": list(cases), "T_leave": [1e-4, 2e-4, np.nan, 3e-4], "cause": "gravity",
                             "t_prime": [0.5, 0.6, np.nan, 0.7], "zm": [0.01, 0.02, np.nan, 0.03]})
    thresholds = pd.DataFrame({"case": list(cases) * 2, "E": [2.0, 6.8, 11.4, 43.9] * 2,
                               "departure": [0.01] * 4 + [0.05] * 4,
                               "T_prime": 0.25 * np.array([2.0, 6.8, 11.4, 43.9] * 2) ** -1.5})
    fits = pd.DataFrame({"departure": [0.01, 0.05], "prefactor": [0.25, 0.25], "ci_low": [0.2, 0.2],
                         "ci_high": [0.3, 0.3]})
    cap = fig5_collapse(cases, alpha, collapse, thresholds, fits, tmp_path / "fig5")
    assert_written(tmp_path / "fig5")
    assert "alpha = 0.65 at t' = 0.3731" in cap     # the marked row of the table, not read off the curve
    unmarked = fig5_collapse(cases, alpha.drop(columns="at_paper_alpha"), collapse, thresholds, fits,
                             tmp_path / "fig5u", formats=("png",))
    assert "does not mark the paper's alpha" in unmarked
    assert "c = 0.25 [0.2, 0.3] at 5 %" in cap and "3 gravity" in cap


def test_fig6_power_laws(tmp_path):
    from elastocap.plotting.power_laws import fig6_power_laws

    traj, params = demo_case(11.4, 2.0)
    laws = pd.DataFrame({"case": ["b", "b", "b"], "stage": ["early", "wedge", "late"], "exponent": [0.5, np.nan, 0.0],
                         "prefactor": [0.65, np.nan, 0.1], "T_from": [1e-5, np.nan, 1.0], "T_to": [1e-3, np.nan, 5.0],
                         "status": ["plateau", "no_plateau", "plateau"], "reason": ["", "n sweeps", ""]})
    cap = fig6_power_laws({"b": (demo_speed(traj), params, 0.1)}, laws, tmp_path / "fig6")
    assert_written(tmp_path / "fig6")
    assert "b early: n = 0.500 on [1e-05, 0.001]" in cap and "first contact at T = 0.1" in cap
    assert "b wedge" not in cap


def test_film_thickness_draws_the_cases_with_an_effective_thickness(tmp_path):
    from elastocap.analysis.film_thickness import effective_thickness
    from elastocap.plotting.film import film_thickness

    delta = np.array([1e-3, 1e-2, 1e-1])
    study = pd.concat([pd.DataFrame({"case": [f"{name}_{d:g}" for d in delta], "E": E, "B": 2.0, "k": 0.01,
                                     "delta": delta, "t_star": scale * delta ** -2.0, "t_contact": 0.01})
                       for name, E, scale in (("a", 20.0, 1e-2), ("b", 40.0, 1e-4), ("c", 60.0, np.nan))])
    thickness = effective_thickness(study, target=1.0, h0=1.8e-4)
    cap = film_thickness(study, thickness, tmp_path / "film")
    assert_written(tmp_path / "film")
    assert "E = 20, B = 2: delta_eff = 0.1 h0" in cap and "E = 40, B = 2: delta_eff = 0.01 h0" in cap
    assert "E = 60" not in cap


@pytest.mark.parametrize("fmt", ["png", "pdf", "svg"])
def test_save_is_byte_deterministic(tmp_path, fmt):
    def build():
        with style.context():
            fig = style.figure()
            ax = fig.add_subplot()
            ax.plot([1, 2, 3], [1, 4, 9], label=r"$\mathcal{E}$")
            ax.pcolormesh(np.arange(4.0).reshape(2, 2), rasterized=True)
            ax.legend()
            ax.set_xlabel(style.math("E"))
        return fig
    a = style.save(build(), tmp_path / "a", formats=(fmt,), dpi=80)[0].read_bytes()
    b = style.save(build(), tmp_path / "b", formats=(fmt,), dpi=80)[0].read_bytes()
    assert a == b and len(a) > 500


def test_figure_function_is_deterministic(tmp_path):
    rmap, eq = demo_regime_map()
    figures.fig2_regime_map(rmap, tmp_path / "x", equilibria=eq)
    figures.fig2_regime_map(rmap, tmp_path / "y", equilibria=eq)
    for fmt in ("png", "pdf"):
        assert (tmp_path / f"x.{fmt}").read_bytes() == (tmp_path / f"y.{fmt}").read_bytes()


def test_save_rejects_unknown_format(tmp_path):
    with pytest.raises(ValueError, match="unsupported format"):
        style.save(style.figure(), tmp_path / "z", formats=("gif",))
    assert not list(tmp_path.iterdir())


def test_regime_colours_distinct():
    labels = ["I", "II", "III", "filled", "I+II", "II+II", "II+III", "I+I+II", "I+II+II", "none"]
    colours = {style.regime_colour(lab) for lab in labels}
    assert len(colours) == len(labels)


def test_figures_survive_missing_data(tmp_path):
    empty = pd.DataFrame({"fluid": ["V100"], "length": [0.05], "h0": [1.8e-4], "E": [1e3], "B": [7.0],
                          "t_star_over_tau_r": [math.nan], "t_star_s": [math.nan],
                          "t_star_reason": ["never reaches 99 %"]})
    assert "1 x never reaches 99 %" in figures.fig3(empty, tmp_path / "f3", formats=("png",))
    traj, params = demo_case(11.4, 2.0, contact=False)
    bare = {"E": params["E"], "B": params["B"], "k": params["k"]}
    cap = figures.fig4({"b": (traj, bare)}, {}, {}, tmp_path / "f4", formats=("png",))
    assert "final regime I" in cap and "l =" not in cap
    for stem in ("f3", "f4"):
        assert_written(tmp_path / stem, ("png",))
