"""Copy docs/*.md into README.md between <!-- BEGIN name --> and <!-- END name --> markers (make docs)."""

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def splice(readme: str, name: str, body: str) -> str:
    pattern = re.compile(rf"(<!-- BEGIN {name} -->\n).*?(<!-- END {name} -->)", re.S)
    if not pattern.search(readme):
        sys.exit(f"README.md has no <!-- BEGIN {name} --> ... <!-- END {name} --> block")
    return pattern.sub(lambda m: m.group(1) + body.rstrip("\n") + "\n" + m.group(2), readme)


if __name__ == "__main__":
    path = ROOT / "README.md"
    text = path.read_text()
    for name in ("paper_comparison", "dynamics_summary", "analysis_summary"):
        text = splice(text, name, (ROOT / "docs" / f"{name}.md").read_text())
    path.write_text(text)
