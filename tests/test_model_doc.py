"""Every "model.md" citation in the code, the CLI help, the workflow, the tests and the README resolves to a
section of docs/model.md."""

import re

from conftest import ROOT

MODEL = ROOT / "docs" / "model.md"
SOURCES = ["elastocap", "workflow", "tests", "benchmarks", "README.md", "Snakefile", "docs"]
NUMBERED = re.compile(r"model\.md(?:'s)?,?\s+(?:sections?\s+|§\s*)?(\d+(?:\.\d+)?)(?:\s+and\s+(\d+(?:\.\d+)?))?")
NAMED = {"table": "(the table)", "stability": "Stability"}
"""Citations by name: "the model.md table" / "model.md's table" (the admissibility table of section 2), and
"model.md, stability"."""
KEYWORD = re.compile(r"model\.md(?:'s)?,?\s+(table|stability)")


def _files():
    for name in SOURCES:
        path = ROOT / name
        files = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
        for f in files:
            if f.suffix in (".py", ".md", ".smk", ".rst", ".yaml", "") and f != MODEL and "__pycache__" not in f.parts:
                yield f


def citations():
    """(file, cited section number or name) of every citation of model.md outside it."""
    out = []
    for f in _files():
        try:
            text = f.read_text()
        except UnicodeDecodeError:
            continue
        text = re.sub(r"\s+", " ", text)
        for m in NUMBERED.finditer(text):
            out += [(f, n) for n in m.groups() if n]
        out += [(f, m.group(1)) for m in KEYWORD.finditer(text)]
    return out


def headings():
    return re.findall(r"^#{2,3} (.+)$", MODEL.read_text(), re.M)


def test_model_doc_exists_and_is_the_only_model_md():
    assert MODEL.is_file()
    places = [ROOT.glob("model.md")] + [(ROOT / d).rglob("model.md") for d in ("docs", "elastocap", "workflow")]
    others = [p for found in places for p in found if p != MODEL]
    assert others == []


def test_the_scan_finds_the_known_citations():
    found = {(f.relative_to(ROOT).as_posix(), n) for f, n in citations()}
    assert ("elastocap/params.py", "1") in found
    assert ("elastocap/statics/exact.py", "2") in found
    assert ("elastocap/statics/exact.py", "table") in found
    assert ("elastocap/statics/collocation.py", "3") in found


def test_every_cited_section_exists():
    titles = headings()
    numbers = {re.match(r"(\d+(?:\.\d+)?)\.? ", t).group(1) for t in titles if re.match(r"\d", t)}
    missing = []
    for f, cited in citations():
        if cited in NAMED:
            ok = any(NAMED[cited] in t for t in titles)
        else:
            ok = cited in numbers
        if not ok:
            missing.append(f"{f.relative_to(ROOT)}: model.md {cited}")
    assert not missing, missing


def test_named_sections_are_where_the_code_says():
    """"The model.md table" is the admissibility table of section 2 and holds every regime; section 1 is the
    scales, 2 the statics, 3 the dynamics, 5 the paper's numbers (what the citing docstrings describe)."""
    text = MODEL.read_text()
    sections = dict(re.findall(r"^## (\d+)\. (.+)$", text, re.M))
    assert "Scales" in sections["1"] and "Statics" in sections["2"] and "Dynamics" in sections["3"]
    assert "paper reports" in sections["5"]
    table = re.search(r"^### 2\.2 .*\(the table\)\n(.*?)^### ", text, re.S | re.M).group(1)
    names = [line.split("|")[1].strip().split(",")[0] for line in table.splitlines() if line.startswith("| ")]
    assert [n for n in names if n != "---"] == ["regime", "I", "II", "III"]
