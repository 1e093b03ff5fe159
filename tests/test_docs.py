"""The README's generated blocks and figures are the committed docs/ assets (refreshed by `make docs`)."""

import re

import pytest

from conftest import ROOT


@pytest.mark.parametrize("name", ["paper_comparison", "dynamics_summary", "analysis_summary"])
def test_readme_block_is_the_docs_file(name):
    readme = (ROOT / "README.md").read_text()
    block = re.search(rf"<!-- BEGIN {name} -->\n(.*?)<!-- END {name} -->", readme, re.S)
    assert block, f"README.md lacks the {name} block"
    assert block.group(1).rstrip("\n") == (ROOT / "docs" / f"{name}.md").read_text().rstrip("\n")


def test_every_readme_image_exists():
    readme = (ROOT / "README.md").read_text()
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", readme)
    assert images
    for path in images:
        assert (ROOT / path).is_file(), path


def test_docs_figures_are_the_rule_outputs():
    rule = (ROOT / "workflow" / "rules" / "docs.smk").read_text()
    stems = re.search(r"DOC_FIGURES = \[(.*?)\]", rule, re.S).group(1)
    for stem in re.findall(r'"([^"]+)"', stems):
        assert (ROOT / "docs" / "figures" / f"{stem}.png").is_file(), stem
