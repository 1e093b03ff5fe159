"""Copy the generated docs/*.md tables into docs/results.md between <!-- BEGIN name --> and <!-- END name -->
markers (`make docs`, after the `docs` rule). The README itself has no generated block: its headline table
links to docs/results.md."""

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TARGET = ROOT / "docs" / "results.md"
BLOCKS = ("dynamics_summary", "analysis_summary", "paper_comparison")


def splice(text: str, name: str, body: str) -> str:
    pattern = re.compile(rf"(<!-- BEGIN {name} -->\n).*?(<!-- END {name} -->)", re.S)
    if not pattern.search(text):
        sys.exit(f"{TARGET.relative_to(ROOT)} has no <!-- BEGIN {name} --> ... <!-- END {name} --> block")
    return pattern.sub(lambda m: m.group(1) + body.rstrip("\n") + "\n" + m.group(2), text)


if __name__ == "__main__":
    text = TARGET.read_text()
    for name in BLOCKS:
        text = splice(text, name, (ROOT / "docs" / f"{name}.md").read_text())
    TARGET.write_text(text)
