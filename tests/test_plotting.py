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


# ---------------------------------------------------------------- every artist explained, titles in words

CAPTION_LABEL = "_caption:"
"""An artist whose label starts with this is explained by the caption, not a legend: the rest of its label is a
phrase the figure's caption must contain (checked below)."""


def _signature(artist):
    """What a reader tells a line by: (line style, line colour) and (marker, edge colour, face colour), each None
    where the line has no line or no marker; None for other artists."""
    from matplotlib.colors import to_rgba

    def colour(c):
        try:
            return tuple(round(v, 3) for v in to_rgba(c))
        except (ValueError, TypeError):
            return str(c)

    if not (hasattr(artist, "get_linestyle") and hasattr(artist, "get_marker")):
        return None
    ls = artist.get_linestyle()
    line = (ls, colour(artist.get_color())) if ls not in ("None", "", " ", "none") and artist.get_linewidth() > 0 \
        else None
    marker = artist.get_marker()
    mark = (str(marker), colour(artist.get_markeredgecolor()), colour(artist.get_markerfacecolor())) \
        if marker not in (None, "None", "", " ", "none") else None
    return line, mark


def _explained_by(signature, handles):
    """A line is explained by a legend handle that looks the same, or by a style key and a colour key: one handle
    with its line style (or marker) and one with its colour (a regime's colour, 'dashed: unstable')."""
    if signature in handles:
        return True
    line, mark = signature
    styles = {(h[0][0] if h[0] else None, h[1][0] if h[1] else None) for h in handles}
    colours = {c for h in handles for c in ((h[0][1],) if h[0] else ()) + ((h[1][1], h[1][2]) if h[1] else ())}
    own_style = (line[0] if line else None, mark[0] if mark else None)
    own_colours = ({line[1]} if line else set()) | ({mark[1]} if mark else set())
    return own_style in styles and bool(own_colours & colours)


def _visible(artist):
    from matplotlib.collections import PathCollection
    from matplotlib.lines import Line2D

    if not artist.get_visible():
        return False
    if isinstance(artist, Line2D):
        if len(artist.get_xdata()) == 0:
            return False
        has_line = artist.get_linestyle() not in ("None", "", " ", "none") and artist.get_linewidth() > 0
        has_marker = artist.get_marker() not in (None, "None", "", " ", "none")
        return has_line or has_marker
    if isinstance(artist, PathCollection):
        return len(artist.get_offsets()) > 0
    return False


def unexplained_artists(fig, caption):
    """Every visible Line2D and PathCollection of ``fig``'s axes that no legend names (by label, or by a legend
    handle that looks the same) and whose label does not send the reader to the caption (or whose caption phrase
    is missing from ``caption``); colour-mapped scatters also need a colour bar of their colour map and norm."""
    from matplotlib.collections import PathCollection
    from matplotlib.lines import Line2D

    legends = [lg for lg in [*fig.legends, *(ax.get_legend() for ax in fig.axes)] if lg is not None]
    legends += [a for ax in fig.axes for a in ax.artists if a.__class__.__name__ == "Legend"]
    texts = {t.get_text() for lg in legends for t in lg.get_texts()}
    handles = {_signature(h) for lg in legends for h in lg.legend_handles if _signature(h) is not None}
    bars = [ax._colorbar for ax in fig.axes if getattr(ax, "_colorbar", None) is not None]
    missing = []
    for ax in fig.axes:
        if getattr(ax, "_colorbar", None) is not None:
            continue
        for artist in [*ax.lines, *ax.collections]:
            if not isinstance(artist, (Line2D, PathCollection)) or not _visible(artist):
                continue
            label = artist.get_label() or ""
            where = f"{ax.get_title() or 'untitled axes'}: {label or type(artist).__name__} {_signature(artist)}"
            if isinstance(artist, PathCollection) and artist.get_array() is not None:
                if not any(b.mappable.cmap.name == artist.get_cmap().name and
                           (b.mappable.norm.vmin, b.mappable.norm.vmax) == (artist.norm.vmin, artist.norm.vmax)
                           for b in bars):
                    missing.append(f"{where} (colour-mapped, no colour bar)")
            if label.startswith(CAPTION_LABEL):
                if label[len(CAPTION_LABEL):] not in caption:
                    missing.append(f"{where} (the caption lacks {label[len(CAPTION_LABEL):]!r})")
                continue
            if not label.startswith("_") and label in texts:
                continue
            if _signature(artist) is not None and _explained_by(_signature(artist), handles):
                continue
            if isinstance(artist, PathCollection) and not label.startswith("_") and label in texts:
                continue
            missing.append(where)
    return missing


INTERNAL_NAME = r"(?<![\w\\])[A-Za-z]+\d*_[A-Za-z0-9_]+|\bfig\d+[a-z]*\b"
"""An identifier (fig6_touching, t_star) or a case name such as fig4b where the paper writes Fig. 4(b)."""


def internal_titles(fig):
    """Axes titles (outside mathtext) holding an identifier such as fig6_touching, t_star or fig4b."""
    import re

    titles = [t for ax in fig.axes for t in (ax.get_title(loc) for loc in ("left", "center", "right")) if t]
    return [t for t in titles if re.search(INTERNAL_NAME, re.sub(r"\$[^$]*\$", "", t))]


@pytest.fixture
def drawn(monkeypatch):
    """The Figure each figure function saves (style.save intercepted, the files still written)."""
    saved = []
    real = style.save

    def keep(fig, *args, **kwargs):
        saved.append(fig)
        return real(fig, *args, **kwargs)

    monkeypatch.setattr(style, "save", keep)
    return saved


def test_the_coverage_check_can_fail(tmp_path, drawn):
    with style.context():
        fig = style.figure()
        ax = fig.add_subplot()
        ax.plot([1, 2], [1, 2], "k--", label="shown")
        ax.plot([1, 2], [2, 1], "r:")                              # in no legend
        ax.plot([1, 2], [1, 1], "b-", label=CAPTION_LABEL + "blue line: the mean")
        ax.scatter([1, 2], [1, 2], c=[1.0, 2.0])                      # colour-mapped, no colour bar
        ax.legend()
        ax.set_title("fig6_touching: E = 12")
    missing = unexplained_artists(fig, "caption without the phrase")
    assert len(missing) == 4 and internal_titles(fig) == ["fig6_touching: E = 12"], missing
    assert len(unexplained_artists(fig, "blue line: the mean")) == 3
    ax.set_title(r"$\tau_{ve}$ and $t_{ve}$, Fig. 4(b): E = 12")
    assert internal_titles(fig) == []
    ax.set_title("fig4b: E = 12")
    assert internal_titles(fig) == ["fig4b: E = 12"]


def demo_figures(tmp_path):
    """Every figure function of elastocap.plotting on small inputs: name -> a call returning its caption."""
    from elastocap.analysis.collapse import alpha_curve
    from elastocap.analysis.film_thickness import effective_thickness
    from elastocap.plotting import branch_diagrams, cases, dynamic_map, film, power_laws, robustness, threshold

    rmap, eq = demo_regime_map()
    finals = pd.DataFrame({"E": [5.0, 12.0, 200.0], "B": [2.0, 2.0, 3.0], "final_regime": ["I", "II", "III"],
                           "run_status": ["equilibrium", "equilibrium", "max_steps"]})
    profiles = {(7.2, 1.7): demo_profile(0.55, 0.1, "I"),
                (12.0, 1.9): pd.concat([demo_profile(0.6, 0.4, "I"), demo_profile(0.7, 1.0, "II")])}
    rows = [dict(fluid=f, length=length, h0=1.8e-4, E=(length / 0.01) ** 6 / 4, B=2.0, B2E=(length / 0.01) ** 6,
                 t_star_over_tau_r=max(3.6, (length / 0.01) ** 6), t_star_s=40 * max(3.6, (length / 0.01) ** 6),
                 t_star_reason="", contact="film", delta=d)
            for f in ("V10", "V100") for length in (0.01, 0.02, 0.03) for d in (0.01, 0.001, 0.1)]
    rows.append({**rows[0], "contact": "sharp", "delta": math.nan, "t_star_s": 99.0})
    measures = pd.DataFrame(rows)
    trajectories = {k: demo_case(E, B) for k, E, B in (("fig4a", 6.8, 1.8), ("fig4b", 11.4, 2.0))}
    rigid = {k: pd.DataFrame({"T": tr["T"], "zm": np.minimum(np.sqrt(2 * p["E"] * tr["T"]), 1 / p["B"])})
             for k, (tr, p) in trajectories.items()}
    case_profiles = {k: demo_profiles_long([0.1, 0.2, 0.3]) for k in trajectories}

    def fig5(Es):
        runs = {f"E{E:g}": (demo_speed(demo_case(E, 2.0)[0]), demo_case(E, 2.0)[1]) for E in Es}
        collapse = pd.DataFrame({"case": list(runs), "T_leave": 1e-4, "cause": "gravity", "t_prime": 0.5,
                                 "zm": 0.01})
        thresholds = pd.DataFrame({"case": list(runs) * 2, "E": list(Es) * 2,
                                   "departure": [0.01] * len(Es) + [0.05] * len(Es),
                                   "T_prime": 0.25 * np.array(list(Es) * 2) ** -1.5})
        fits = pd.DataFrame({"departure": [0.01, 0.05], "prefactor": [0.25, 0.3], "ci_low": [0.2, 0.2],
                             "ci_high": [0.3, 0.4]})
        return power_laws.fig5_collapse(runs, alpha_curve(np.geomspace(1e-3, 1e3, 40)), collapse, thresholds,
                                        fits, tmp_path / f"fig5_{len(Es)}", formats=("png",), dpi=60)

    laws = pd.DataFrame({"case": ["fig4b"] * 3 + ["touching"] * 2, "stage": ["capped", "wedge", "rest", "early", "late"],
                         "exponent": [1.0, np.nan, 0.0, 0.5, 0.077], "prefactor": [60.0, np.nan, 0.12, 0.65, 0.11],
                         "T_from": [1e-8, np.nan, 1.0, 1e-4, 0.1], "T_to": [1e-6, np.nan, 5.0, 1e-3, 1.0],
                         "status": ["plateau", "no_plateau", "plateau", "plateau", "plateau"],
                         "reason": ["", "n sweeps", "", "", ""]})
    fig6_cases = {"fig4b": (demo_speed(trajectories["fig4b"][0]), trajectories["fig4b"][1], math.nan),
                  "touching": (demo_speed(demo_case(12.0, 2.0)[0]), demo_case(12.0, 2.0)[1], 0.1)}
    delta = np.array([1e-3, 1e-2, 1e-1])
    study = pd.concat([pd.DataFrame({"case": [f"{n}_{d:g}" for d in delta], "E": E, "B": 2.0, "k": 0.01,
                                     "delta": delta, "t_star": s * delta ** -2.0, "t_contact": 0.01})
                       for n, E, s in (("a", 20.0, 1e-2), ("b", 40.0, 1e-4))])
    thickness = effective_thickness(study, target=1.0, h0=1.8e-4)

    E = np.geomspace(1.0, 30.0, 12)
    diagrams = pd.concat([pd.DataFrame({"B": B, "regime": r, "branch": 0, "zm": np.linspace(0.2, 0.6, 12) + 0.1 * i,
                                        "zc": 0.0, "E": E, "h_tip": np.linspace(0.5, -0.2, 12), "tip_force": 0.0,
                                        "slope_tip": 0.0, "stable": E < 10, "admissible": E < 20})
                          for B in (2.0, 8.0) for i, r in enumerate(("I", "II"))], ignore_index=True)
    folds = pd.DataFrame({"B": [8.0, 8.0], "E": [12.0, 11.0], "zm": [0.3, 0.4], "zc": 0.0, "regime": ["I", "II"],
                          "h_tip": [0.1, 0.0], "admissible": [True, False]})
    grid_E, grid_B = np.meshgrid(np.geomspace(2.0, 200.0, 4), [2.0, 8.0])
    n = grid_E.size
    dmap = pd.DataFrame({"point": np.arange(n), "E": grid_E.ravel(), "B": grid_B.ravel(),
                         "run_status": ["equilibrium"] * (n - 1) + ["max_steps"],
                         "final_regime": (["I"] * 3 + ["III"]) * 2, "zm_end": 0.5, "h_tip_end": 0.1,
                         "relation": ["same", "selected", "not_static", "same"] * 2,
                         "t_star_over_tau_ve": np.geomspace(0.3, 300.0, n), "tau_wait": [0.0, 1.0] * (n // 2)})
    map_statics = rmap.assign(E=rmap["E"], B=rmap["B"])
    bounds = pd.DataFrame({"B": [2.0, 8.0, 2.0], "kind": ["contact", "contact", "final_I_II"],
                           "E_below": [10.0, 12.0, 17.0], "E_above": [10.5, 12.5, 18.0],
                           "E_boundary": [10.2, 12.2, 17.5], "status": ["ok", "ok", "ok"]})
    edges = pd.DataFrame({"B": [2.0, 8.0], "static_I_upper": [17.8, 12.4], "static_I_upper_status": "ok",
                          "static_II_III": [103.0, 56.0], "static_II_III_status": "ok"})
    scaling = pd.DataFrame({"model": ["sharp"] * 3 + ["film_1e-2"] * 3, "n_nodes": 21, "E_c": 11.9,
                            "side": ["below"] * 3 + ["above"] * 3, "eps": [-0.01, -0.1, -0.3, 0.01, 0.1, 0.3],
                            "t_star": [3.0, 1.0, 0.3, 30.0, 10.0, 3.0], "h_tip_min": [0.04, 0.2, 0.5, 0.007, 0.005, 0.003],
                            "t_contact": [np.nan] * 3 + [0.2, 0.1, 0.05]})
    scaling_laws = pd.DataFrame({"model": ["sharp"], "n_nodes": [21], "side": ["below"], "quantity": ["t_star"],
                                 "exponent_min": [-0.5], "exponent_max": [-0.4], "verdict": ["power law"],
                                 "law": ["t* ~ |eps|^-0.45"], "eps_from": [0.01], "eps_to": [0.3]})
    case_table = pd.DataFrame({"case": ["fig4a", "rigid"], "E": [6.8, 0.001], "B": [1.8, 2.0]})
    sweep = pd.DataFrame({"E": [1.0, 10.0, 100.0, 1.0, 10.0, 100.0], "B": [2.0, 0.5, 5.0, 2.0, 0.5, 5.0],
                          "k": 0.01, "delta": [0.01, 0.01, 1e-4, np.nan, np.nan, np.nan],
                          "contact": ["film"] * 3 + ["sharp"] * 3,
                          "status": ["equilibrium", "filled", "max_cpu", "equilibrium", "filled", "interior_contact"],
                          "verified": [True, False, False, True, False, False]})
    png = dict(formats=("png",), dpi=60)
    return {
        "fig2_regime_map": lambda: figures.fig2_regime_map(rmap, tmp_path / "fig2", equilibria=eq,
                                                           dynamic_finals=finals, **png),
        "fig2_profiles": lambda: figures.fig2_profiles(profiles, tmp_path / "prof", **png),
        "fig3": lambda: figures.fig3(measures, tmp_path / "fig3", default_contact="film", default_delta=0.01, **png),
        "fig4": lambda: figures.fig4(trajectories, rigid, case_profiles, tmp_path / "fig4", **png),
        "fig5_collapse": lambda: fig5((2.0, 6.8, 43.9)),
        "fig5_collapse, one case": lambda: fig5((6.94,)),
        "fig6_power_laws": lambda: power_laws.fig6_power_laws(fig6_cases, laws, tmp_path / "fig6", **png),
        "film_thickness": lambda: film.film_thickness(study, thickness, tmp_path / "film", **png),
        "cases_plane": lambda: cases.cases_plane(case_table, [tmp_path / "cases.png"], dpi=60) or "",
        "branch_diagrams": lambda: branch_diagrams.branch_diagrams(diagrams, folds, tmp_path / "bd",
                                                                   dynamic_map=dmap, **png),
        "dynamic_regime_map": lambda: dynamic_map.dynamic_regime_map(dmap, map_statics, eq, tmp_path / "dmap",
                                                                     boundaries=bounds, edges=edges, **png),
        "threshold_scaling": lambda: threshold.threshold_scaling(scaling, scaling_laws, tmp_path / "ts", **png),
        "robustness_map": lambda: robustness.robustness_map(sweep, tmp_path / "robust", **png),
    }


FIGURE_CALLS = ["fig2_regime_map", "fig2_profiles", "fig3", "fig4", "fig5_collapse", "fig5_collapse, one case",
                "fig6_power_laws", "film_thickness", "cases_plane", "branch_diagrams", "dynamic_regime_map",
                "threshold_scaling", "robustness_map"]


def test_every_figure_function_is_exercised():
    import inspect

    import importlib
    import pkgutil

    import elastocap.plotting

    modules = [importlib.import_module(f"elastocap.plotting.{m.name}")
               for m in pkgutil.iter_modules(elastocap.plotting.__path__)]
    public = {name for module in modules
              for name, f in vars(module).items()
              if inspect.isfunction(f) and f.__module__ == module.__name__ and not name.startswith("_")
              and ("out_stem" in inspect.signature(f).parameters or "outputs" in inspect.signature(f).parameters)}
    assert len(public) == 12, public
    assert public <= {c.split(",")[0] for c in FIGURE_CALLS}, public


@pytest.mark.parametrize("name", FIGURE_CALLS)
def test_every_artist_is_in_a_legend_or_the_caption_and_titles_are_words(tmp_path, drawn, name):
    caption = demo_figures(tmp_path)[name]()
    (fig,) = drawn
    assert unexplained_artists(fig, caption or "") == []
    assert internal_titles(fig) == []
