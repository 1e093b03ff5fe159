"""Each default and range that the code and the configuration schema both state is the same in both (the
``dynamics.solver`` section has its own test in test_config.py)."""

import argparse

import pytest

from conftest import ROOT
from elastocap.config import load_schema

SCHEMA = load_schema(ROOT / "workflow/schemas/config.schema.yaml")["properties"]


def test_analysis_defaults_are_the_schema_defaults():
    from elastocap.analysis.measures_row import ANALYSIS_DEFAULTS

    analysis = SCHEMA["analysis"]["properties"]
    assert set(analysis) == set(ANALYSIS_DEFAULTS)
    for name, spec in analysis.items():
        assert spec["default"] == ANALYSIS_DEFAULTS[name], name


def test_collocation_node_range_is_the_schema_range():
    from elastocap.statics.api import COLLOCATION_NODES

    spec = SCHEMA["statics"]["properties"]["collocation"]["properties"]["n_nodes"]
    assert (spec["minimum"], spec["maximum"]) == COLLOCATION_NODES


def _accepts(parse, value):
    try:
        parse(str(value))
    except argparse.ArgumentTypeError:
        return False
    return True


@pytest.mark.parametrize("parse, section", [("node_count", ("statics", "collocation")),
                                            ("dynamic_node_count", ("dynamics", "solver"))])
def test_cli_node_ranges_are_the_schema_ranges(parse, section):
    from elastocap import cli

    parse = getattr(cli, parse)
    spec = SCHEMA[section[0]]["properties"][section[1]]["properties"]["n_nodes"]
    lo, hi = spec["minimum"], spec["maximum"]
    assert [_accepts(parse, v) for v in (lo - 1, lo, hi, hi + 1)] == [False, True, True, False]
