"""The README's "From Python" example runs and prints exactly what the README shows under it."""

import contextlib
import io
import re

from conftest import ROOT


def from_python_section() -> str:
    readme = (ROOT / "README.md").read_text()
    section = re.search(r"^## From Python\n(.*?)(?=^## )", readme, re.S | re.M)
    assert section, "README.md lacks the 'From Python' section"
    return section.group(1)


def blocks(text: str) -> list[tuple[str, str]]:
    """The fenced code blocks of ``text`` as (language, body)."""
    return re.findall(r"^```(\w*)\n(.*?)^```", text, re.S | re.M)


def test_the_section_follows_running_parts_of_it():
    headings = re.findall(r"^## (.+)$", (ROOT / "README.md").read_text(), re.M)
    assert headings[headings.index("Running parts of it") + 1] == "From Python"


def test_readme_python_example_prints_what_the_readme_shows():
    (language, code), (_, shown) = blocks(from_python_section())[:2]
    assert language == "python"
    lines = [line for line in code.splitlines() if line.strip()]
    assert len(lines) <= 10, "the example is ten lines"
    for name in ("parameters", "equilibria", "simulate"):
        assert f"elastocap.{name}(" in code, name
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md (From Python)", "exec"), {"__name__": "readme_example"})
    printed = [line.rstrip() for line in out.getvalue().splitlines()]
    assert printed == [line.rstrip() for line in shown.splitlines()]
