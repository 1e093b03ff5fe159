"""The robustness sweep (studies/robustness.py): its points cover the documented domain, the same on any machine,
and each run ends verified, filled or with a named status and its reason."""

import numpy as np
import pytest

from elastocap import inputs
from elastocap.studies.robustness import (COLUMNS, SWEEP_RANGES, RobustnessOptions, run_chunk, summary,
                                          sweep_points)


def test_the_sweep_covers_the_documented_domain_with_both_models():
    points = sweep_points(RobustnessOptions(n_points=512))
    assert len(points) == 1024 and points["point"].nunique() == 512
    for contact in ("film", "sharp"):  # both models over the whole box
        runs = points[points["contact"] == contact]
        assert len(runs) == 512 and (runs["B"] > 1).mean() == pytest.approx(np.log(50) / np.log(5e4), abs=0.02)
    for name, (lo, hi) in SWEEP_RANGES.items():
        values = points[name].dropna().to_numpy()
        assert np.all((values >= lo) & (values <= hi)), name
        inputs.DYNAMICS[name].check(lo), inputs.DYNAMICS[name].check(hi)
        # log-uniform: each decade of the range holds its share of the points (Sobol balance), within 25 %
        decades = np.floor(np.log10(values / lo) / np.log10(hi / lo) * 4)
        counts = np.bincount(decades.astype(int).clip(0, 3), minlength=4)
        assert counts.min() > 0.75 * len(values) / 4, (name, counts)
    assert points["delta"][points["contact"] == "sharp"].isna().all()
    assert sweep_points(RobustnessOptions(n_points=512)).equals(points)


def test_a_chunk_of_the_sweep_ends_every_run_verified_filled_or_named():
    options = RobustnessOptions(n_points=4, max_cpu_s=30.0)
    table = run_chunk(sweep_points(options), options)
    assert list(table.columns) == COLUMNS and len(table) == 8
    assert "exception" not in set(table["status"])
    for row in table.to_dict("records"):
        if row["status"] == "equilibrium" or row["status"] == "stalled_sealed":
            assert row["verified"] and row["static_residual"] <= 1e-4 and row["static_distance"] <= 1e-4
        elif row["status"] != "filled":
            assert row["reason"], row
    counts = dict(summary(table, options.max_cpu_s).itertuples(index=False))
    assert counts["success_not_verified"] == 0 and counts["cpu_beyond_budget"] == 0


def test_the_options_refuse_an_unknown_key():
    with pytest.raises(ValueError, match="robustness.n_point"):
        RobustnessOptions.from_section({"n_point": 3})


def test_the_schema_section_is_the_options():
    from dataclasses import fields

    import yaml

    from conftest import ROOT

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    section = schema["properties"]["robustness"]["properties"]
    assert {name: spec["default"] for name, spec in section.items()} == {
        f.name: f.default for f in fields(RobustnessOptions)}
