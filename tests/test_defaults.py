"""Each default and range that the code and the configuration schema both state is the same in both (the
``dynamics.solver`` section has its own test in test_config.py)."""

import argparse
import dataclasses

import pytest

from elastocap.model import CONTACT_MODELS

from conftest import ROOT
from elastocap.config import load_schema

SCHEMA = load_schema(ROOT / "workflow/schemas/config.schema.yaml")["properties"]


def test_analysis_defaults_are_the_schema_defaults():
    """The schema's analysis section describes exactly AnalysisOptions, with the same defaults."""
    from elastocap.analysis.options import DEFAULT_ANALYSIS, FINAL_VALUES, POWER_LAW_STAGES, AnalysisOptions

    analysis = SCHEMA["analysis"]["properties"]
    assert set(analysis) == set(AnalysisOptions.names())
    defaults = DEFAULT_ANALYSIS.as_dict()
    for name, spec in analysis.items():
        assert spec["default"] == defaults[name], name
    assert analysis["final_value"]["enum"] == list(FINAL_VALUES)
    assert analysis["power_law_windows"]["propertyNames"]["enum"] == list(POWER_LAW_STAGES)
    assert AnalysisOptions.from_section({name: spec["default"] for name, spec in analysis.items()}) == DEFAULT_ANALYSIS


def test_analysis_options_are_built_once_from_the_section():
    from elastocap.analysis.options import DEFAULT_ANALYSIS, AnalysisOptions

    options = AnalysisOptions.from_section({"t_prime_departure": 0.1, "fits": {"late": [0.3, 3.0]},
                                            "contact_gap": None, "plateau_exponent": None})
    assert options.t_prime_departure == 0.1 and dict(options.fits) == {"late": (0.3, 3.0)}
    assert options.plateau_exponent == DEFAULT_ANALYSIS.plateau_exponent and options.contact_gap is None
    assert AnalysisOptions.from_section(options) is options and AnalysisOptions.from_section(None) == DEFAULT_ANALYSIS
    with pytest.raises(ValueError, match=r"analysis\.t_star_fractoin"):
        AnalysisOptions.from_section({"t_star_fractoin": 0.9})
    with pytest.raises(ValueError, match="final_value"):
        AnalysisOptions.from_section({"final_value": "first_row"})
    with pytest.raises(dataclasses.FrozenInstanceError):
        options.t_star_fraction = 0.5
    hash(options)


def test_collocation_node_range_and_default_are_the_schema_ones():
    from elastocap.statics.api import COLLOCATION_NODES
    from elastocap.statics.collocation import DEFAULT_NODES

    spec = SCHEMA["statics"]["properties"]["collocation"]["properties"]["n_nodes"]
    assert (spec["minimum"], spec["maximum"]) == COLLOCATION_NODES
    assert spec["default"] == DEFAULT_NODES


def _accepts(parse, value):
    try:
        parse(str(value))
    except argparse.ArgumentTypeError:
        return False
    return True


@pytest.mark.parametrize("domains, section", [("STATICS", ("statics", "collocation")),
                                              ("DYNAMICS", ("dynamics", "solver"))])
def test_cli_node_ranges_are_the_schema_ranges(domains, section):
    from elastocap import cli, inputs

    parse = cli.checked(getattr(inputs, domains)["n_nodes"])
    spec = SCHEMA[section[0]]["properties"][section[1]]["properties"]["n_nodes"]
    lo, hi = spec["minimum"], spec["maximum"]
    assert [_accepts(parse, v) for v in (lo - 1, lo, hi, hi + 1)] == [False, True, True, False]


def test_map_and_boundary_defaults_are_the_schema_defaults():
    """dynamics.map and its boundaries in the schema describe exactly MapOptions and BoundaryOptions, with the
    same defaults; the map's contact physics defaults are dynamics.contact_model's."""
    from elastocap.dynamics import contact_model
    from elastocap.studies.options import DEFAULT_MAP, BoundaryOptions, MapOptions

    section = SCHEMA["dynamics"]["properties"]["map"]
    spec = section["properties"]
    assert set(spec) == set(f.name for f in dataclasses.fields(MapOptions))
    defaults = DEFAULT_MAP.as_dict()
    for name, value in spec.items():
        if name != "boundaries":
            assert value["default"] == defaults[name], name
    assert (DEFAULT_MAP.contact, DEFAULT_MAP.delta) == (contact_model.DEFAULT_CONTACT, contact_model.DEFAULT_DELTA)
    assert spec["contact"]["enum"] == list(CONTACT_MODELS)
    boundaries = spec["boundaries"]["properties"]
    assert set(boundaries) == set(f.name for f in dataclasses.fields(BoundaryOptions))
    for name, value in boundaries.items():
        assert value["default"] == defaults["boundaries"][name], name
    assert MapOptions.from_section(section["default"]) == DEFAULT_MAP
    assert MapOptions.from_section({"boundaries": spec["boundaries"]["default"]}) == DEFAULT_MAP


def test_map_options_are_built_once_from_the_section():
    from elastocap.studies.options import DEFAULT_MAP, MapOptions

    options = MapOptions.from_section({"grid": {"E": {"min": 2.0, "max": 60.0, "n": 3},
                                                "B": {"min": 1.5, "max": 4.0, "n": 2, "spacing": "linear"}},
                                       "n_nodes": 21, "boundaries": {"extra_B": [3.0], "rel_tol": 0.01}})
    E, B = options.grid.points()
    assert E.size == 6 and B[-1] == 4.0 and options.boundaries.extra_B == (3.0,)
    assert options.boundaries.chunks == DEFAULT_MAP.boundaries.chunks and options.rtol == DEFAULT_MAP.rtol
    solver = options.solver_options({"rtol": 1e-6, "max_steps": 7, "contact": "sharp", "delta": 0.02})
    assert (solver.n_nodes, solver.rtol, solver.max_steps) == (21, DEFAULT_MAP.rtol, 7)
    for section, key in (({"gird": {}}, "dynamics.map.gird"),
                         ({"boundaries": {"reltol": 0.1}}, "dynamics.map.boundaries.reltol"),
                         ({"grid": {"E": {"min": 1, "max": 2, "n": 2, "spcing": "log"}}}, "dynamics.map.grid.E.spcing")):
        with pytest.raises(ValueError, match=key.replace(".", r"\.")):
            MapOptions.from_section(section)
    with pytest.raises(dataclasses.FrozenInstanceError):
        options.n_nodes = 81
    hash(options)


def test_contact_threshold_defaults_are_the_schema_defaults():
    """dynamics.contact_threshold in the schema describes exactly ContactThresholdOptions (its check
    subsection ThresholdCheck), with the same defaults."""
    from elastocap.studies.options import ContactThresholdOptions, ThresholdCheck

    section = SCHEMA["dynamics"]["properties"]["contact_threshold"]
    spec = section["properties"]
    assert set(spec) == set(f.name for f in dataclasses.fields(ContactThresholdOptions))
    assert set(spec["check"]["properties"]) == set(f.name for f in dataclasses.fields(ThresholdCheck))
    defaults = ContactThresholdOptions().as_dict()
    for name, value in spec.items():
        if name != "check":
            assert value["default"] == defaults[name], name
    for name, value in spec["check"]["properties"].items():
        assert value["default"] == defaults["check"][name], name
    assert ContactThresholdOptions.from_section(section["default"]) == ContactThresholdOptions()
    options = ContactThresholdOptions.from_section({"check": {"B": []}, "E_range": [6.0, 30.0]})
    assert options.check.B == () and options.E_range == (6.0, 30.0) and options.check.n_nodes == 81
    assert options.solver_options({"n_nodes": 81, "rtol": 1e-3}).n_nodes == options.n_nodes
    for section, key in (({"t_end": 5.0}, "dynamics.contact_threshold.t_end"),
                         ({"check": {"nodes": 81}}, "dynamics.contact_threshold.check.nodes")):
        with pytest.raises(ValueError, match=key.replace(".", r"\.")):
            ContactThresholdOptions.from_section(section)


def _n_nodes_specs(node, path=()):
    """Every n_nodes of the schema's dynamics section (items of arrays included), with its path."""
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "n_nodes" and isinstance(value, dict):
                yield path + (key,), value.get("items", value)
            else:
                yield from _n_nodes_specs(value, path + (key,))


def test_every_dynamic_node_range_is_the_solver_range():
    from elastocap.dynamics.options import NODE_COUNTS

    root = load_schema(ROOT / "workflow/schemas/config.schema.yaml")
    specs = list(_n_nodes_specs(root["properties"]["dynamics"])) + list(_n_nodes_specs(root["$defs"]["case"]))
    assert len(specs) >= 6
    for path, spec in specs:
        assert (spec["minimum"], spec["maximum"]) == NODE_COUNTS, path


def test_threshold_scaling_defaults_are_the_schema_defaults():
    """The schema's dynamics.threshold_scaling section describes exactly ThresholdScalingOptions (and its eps,
    models and laws subsections), with the same defaults."""
    from elastocap.studies.options import EpsLadder, LawOptions, ScalingModel, ThresholdScalingOptions

    section = SCHEMA["dynamics"]["properties"]["threshold_scaling"]
    spec = section["properties"]
    defaults = ThresholdScalingOptions().as_dict()
    assert set(spec) == set(ThresholdScalingOptions.names())
    for name, value in spec.items():
        if name not in ("eps", "laws"):
            assert value["default"] == defaults[name], name
    for name, cls in (("eps", EpsLadder), ("laws", LawOptions)):
        sub = spec[name]["properties"]
        assert set(sub) == set(cls.names()), name
        for key, value in sub.items():
            assert value["default"] == defaults[name][key], (name, key)
    model = spec["models"]["items"]
    assert set(model["properties"]) == set(ScalingModel.names())
    assert set(model["required"]) == {f.name for f in dataclasses.fields(ScalingModel)
                                      if f.default is dataclasses.MISSING}
    assert ThresholdScalingOptions.from_section(section["default"]) == ThresholdScalingOptions()
    assert ThresholdScalingOptions.from_section({name: value["default"] for name, value in spec.items()}) \
        == ThresholdScalingOptions()


def test_threshold_scaling_options_are_built_once_from_the_section():
    from elastocap.studies.options import ThresholdScalingOptions

    options = ThresholdScalingOptions.from_section({"B": 3.0, "eps": {"n": 5}, "n_nodes": [21],
                                                    "models": [{"name": "f", "contact": "film", "delta": 0.02,
                                                                "sides": ["above"]}],
                                                    "laws": {"min_points": 3}})
    assert (options.B, options.eps.n, options.eps.min, options.n_nodes) == (3.0, 5, 1.0e-4, (21,))
    assert options.models[0].sides == ("above",) and options.models[0].delta == 0.02
    assert options.laws.min_points == 3 and options.laws.tolerance == 0.05
    assert ThresholdScalingOptions.from_section(options) is options
    solver = options.solver_options({"rtol": 1e-3, "max_steps": 7, "contact": "sharp"})
    assert (solver.rtol, solver.max_steps) == (options.rtol, 7)
    for section, key in (({"eps": {"nn": 3}}, "dynamics.threshold_scaling.eps.nn"),
                         ({"models": [{"name": "s", "contact": "sharp", "sides": ["below"], "delt": 1}]},
                          "dynamics.threshold_scaling.models.0.delt"),
                         ({"law": {}}, "dynamics.threshold_scaling.law")):
        with pytest.raises(ValueError, match=key.replace(".", r"\.") + ": unknown key"):
            ThresholdScalingOptions.from_section(section)


def test_every_options_class_refuses_an_unknown_key_the_same_way():
    """One refusal (sections.known_keys), in the words check_config uses for a key the schema does not know."""
    from elastocap.analysis.options import AnalysisOptions
    from elastocap.dynamics.options import SolverOptions
    from elastocap.studies.options import ContactThresholdOptions, MapOptions, ThresholdScalingOptions
    from elastocap.studies.robustness import RobustnessOptions

    for cls, key, close in ((SolverOptions, "rtoll", "rtol"), (AnalysisOptions, "fit", "fits"),
                            (MapOptions, "aspec", "aspect"), (ContactThresholdOptions, "rel_toll", "rel_tol"),
                            (ThresholdScalingOptions, "E_gues", "E_guess"), (RobustnessOptions, "seeds", "seed")):
        message = f"{cls.SECTION}.{key}: unknown key (did you mean {close!r}?)"
        with pytest.raises(ValueError, match=message.replace(".", r"\.").replace("(", r"\(").replace(")", r"\)")
                           .replace("?", r"\?")):
            cls.from_section({key: 1})
        with pytest.raises(ValueError, match=f"{cls.SECTION}.{key}: unknown key".replace(".", r"\.")):
            cls().updated(**{key: 1})
