"""The documentation: docs/results.md's generated blocks are the committed docs/ assets (refreshed by
`make docs`), every image and relative link of the README and docs/*.md resolves, and the README stays short."""

import re
import unicodedata

import pytest

from conftest import ROOT

RESULTS = ROOT / "docs" / "results.md"
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCKS = ["paper_comparison", "dynamics_summary", "analysis_summary"]


def slug(heading: str) -> str:
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = heading.strip().lower()
    text = "".join(c for c in text if c in " -_" or unicodedata.category(c)[0] in "LN")
    return text.replace(" ", "-")


def anchors(path) -> set[str]:
    text = re.sub(r"^```.*?^```", "", path.read_text(), flags=re.S | re.M)
    return {slug(h) for h in re.findall(r"^#{1,6} (.+)$", text, re.M)}


@pytest.mark.parametrize("name", BLOCKS)
def test_results_block_is_the_docs_file(name):
    text = RESULTS.read_text()
    block = re.search(rf"<!-- BEGIN {name} -->\n(.*?)<!-- END {name} -->", text, re.S)
    assert block, f"docs/results.md lacks the {name} block"
    assert block.group(1).rstrip("\n") == (ROOT / "docs" / f"{name}.md").read_text().rstrip("\n")


def test_the_readme_has_no_generated_block_and_stays_short():
    readme = (ROOT / "README.md").read_text()
    assert "<!-- BEGIN" not in readme
    assert len(readme.splitlines()) <= 260


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_image_and_relative_link_resolves(page):
    text = re.sub(r"^```.*?^```", "", page.read_text(), flags=re.S | re.M)
    targets = re.findall(r"\]\(([^)\s]+)\)", text)
    broken = []
    for target in targets:
        if re.match(r"[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        file = (page.parent / path).resolve() if path else page
        if not file.exists():
            broken.append(target)
        elif anchor and file.suffix == ".md" and anchor not in anchors(file):
            broken.append(target)
    assert not broken, broken


def test_docs_figures_are_the_rule_outputs():
    rule = (ROOT / "workflow" / "rules" / "docs.smk").read_text()
    stems = re.search(r"DOC_FIGURES = \[(.*?)\]", rule, re.S).group(1)
    figures = re.findall(r'"([^"]+)"', stems)
    assert figures
    for stem in figures:
        assert (ROOT / "docs" / "figures" / f"{stem}.png").is_file(), stem
    shown = "".join(p.read_text() for p in PAGES)
    assert [s for s in figures if f"figures/{s}.png" not in shown] == []


def test_splice_rewrites_results_md_only(tmp_path, monkeypatch):
    """splice_readme.py fills each block of docs/results.md from its docs file and refuses a missing block."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("splice", ROOT / "workflow" / "scripts" / "splice_readme.py")
    splice = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(splice)
    assert splice.TARGET == RESULTS and set(splice.BLOCKS) == set(BLOCKS)
    text = "a\n<!-- BEGIN x -->\nold\n<!-- END x -->\nb\n"
    assert splice.splice(text, "x", "new\n") == "a\n<!-- BEGIN x -->\nnew\n<!-- END x -->\nb\n"
    with pytest.raises(SystemExit):
        splice.splice("no block", "x", "new")


REPORT = ROOT / "workflow" / "report"


def docutils_messages(text: str) -> str:
    """Every docutils system message (INFO and up) from rendering ``text`` to HTML, as Snakemake's report renders
    each caption (``publish_parts(..., writer_name="html")``); empty when it renders clean."""
    import io

    from docutils.core import publish_parts

    stream = io.StringIO()
    publish_parts(text, writer="html", settings_overrides={"warning_stream": stream, "report_level": 1,
                                                                "halt_level": 5})
    return stream.getvalue()


def test_docutils_check_catches_a_substitution():
    """The check below can fail: `|eps|` is reST substitution syntax, the error the report printed eight times."""
    assert "(ERROR/3) Undefined substitution referenced" in docutils_messages("against |eps| = |E - E_c|")
    assert docutils_messages(r"against \|eps\| = \|E - E_c\|") == ""


@pytest.mark.parametrize("caption", sorted(REPORT.glob("*.rst")), ids=lambda p: p.name)
def test_report_caption_renders_without_a_docutils_message(caption):
    text = caption.read_text()
    assert "{{" not in text and "{%" not in text, "a Jinja caption: render it before parsing it here"
    assert docutils_messages(text) == ""


def test_every_report_caption_is_attached_and_exists():
    """Each .rst under workflow/report is some rule's caption and each caption is a file, so the two checks of the
    captions (above, and the smoke report's in test_workflow.py) cover every one."""
    rules = "".join(p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk"))
    named = set(re.findall(r'caption="\.\./report/([^"]+\.rst)"', rules))
    assert named == {p.name for p in REPORT.glob("*.rst")}
