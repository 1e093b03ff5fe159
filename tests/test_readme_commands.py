"""Every `python -m elastocap ...` line in the README's code blocks runs, in a temporary directory, to the end the
README states beside it: a trailing `# ... -> END (exit N)`. END is the version for `--version`, the figures
`params` prints (to the digits quoted), the regimes of the branches `equilibria` finds, the status `simulate`
prints (then its three tables are written beside `--out`), or `error` for a refused argument. The lines are read
from README.md, so the test follows the README; the snakemake commands are not run here."""

import json
import os
import re
import shlex
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ROOT, subprocess_env
from helpers import rounds_to

EXPECTED = re.compile(r"#(?:[^#]*?)->\s*(?P<end>.+?)\s*\(exit (?P<code>\d+)\)\s*$")
SECONDS = 30.0
"""Most a README example may take here (each takes 1-2 s alone; the bound leaves room for a loaded machine)."""


def code_blocks(text: str) -> list[str]:
    return re.findall(r"^\s*```\w*\n(.*?)^\s*```", text, re.S | re.M)


def examples(text: str) -> list[dict]:
    """(line, argv after `python -m elastocap`, expected end, expected exit code) of every command line."""
    out = []
    for block in code_blocks(text):
        for line in block.splitlines():
            line = line.strip()
            if not line.startswith("python -m elastocap"):
                continue
            command, _, _ = line.partition("#")
            m = EXPECTED.search(line)
            out.append(dict(line=line, argv=shlex.split(command)[3:], end=m and m.group("end"),
                            code=m and int(m.group("code"))))
    return out


README_EXAMPLES = examples((ROOT / "README.md").read_text())


def test_the_readme_has_command_lines_each_with_its_expected_end():
    assert len(README_EXAMPLES) >= 6
    assert [e["line"] for e in README_EXAMPLES if e["end"] is None] == []
    subcommands = {e["argv"][0] for e in README_EXAMPLES}
    assert {"--version", "params", "equilibria", "simulate"} <= subcommands
    assert {e["code"] for e in README_EXAMPLES if e["argv"][0] == "simulate"} >= {0, 1, 2}


def test_the_parser_reads_a_line_as_the_readme_writes_it():
    text = "x\n```\npython -m elastocap simulate --E 1 --out a.csv   # film, to rest -> equilibrium (exit 0)\n```\n"
    (e,) = examples(text)
    assert e["argv"] == ["simulate", "--E", "1", "--out", "a.csv"] and (e["end"], e["code"]) == ("equilibrium", 0)
    (bare,) = examples("```\npython -m elastocap params --h0 1   # E, B\n```\n")
    assert bare["end"] is None


def printed_numbers(argv, stdout) -> dict:
    if "--json" in argv:
        return json.loads(stdout)
    return {m.group(1): float(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\S+)\s", stdout, re.M)}


def printed_regimes(argv, stdout) -> list[str]:
    if "--json" in argv:
        return [row["regime"] for row in json.loads(stdout)]
    if stdout.startswith("no admissible equilibrium"):
        return []
    header, *rows = stdout.strip().splitlines()
    assert header.split()[0] == "regime", header
    return [row.split()[0] for row in rows]


def tables_beside(out: Path) -> list[Path]:
    return [out, out.with_name(out.stem + ".profiles" + out.suffix), out.with_name(out.stem + ".events" + out.suffix)]


@pytest.mark.parametrize("example", README_EXAMPLES, ids=lambda e: " ".join(e["argv"])[:60])
def test_readme_command_ends_as_the_readme_says(example, tmp_path):
    argv, end, code = example["argv"], example["end"], example["code"]
    assert end is not None, f"no '# -> END (exit N)' on: {example['line']}"
    env = subprocess_env()
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in [env.get("PYTHONPATH")] if p])
    start = time.monotonic()
    proc = subprocess.run([sys.executable, "-m", "elastocap", *argv], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=300)
    elapsed = time.monotonic() - start
    said = f"{example['line']}\nstdout: {proc.stdout}\nstderr: {proc.stderr}"
    assert proc.returncode == code, said
    assert elapsed < SECONDS, f"{elapsed:.1f} s: {example['line']}"
    if end == "error":
        lines = proc.stderr.strip().splitlines()
        assert proc.stdout == "" and len(lines) == 1 and f"elastocap {argv[0]}: error: " in lines[0], said
        return
    if argv[0] == "--version":
        assert proc.stdout.startswith(end + " ") or proc.stdout.strip() == end, said
    elif argv[0] == "params":
        numbers = printed_numbers(argv, proc.stdout)
        for name, quoted in re.findall(r"(\w+) = (\S+?)(?:,|$)", end):
            assert rounds_to(numbers[name], quoted), (name, numbers[name], quoted)
    elif argv[0] == "equilibria":
        expected = [] if end == "none" else [r.strip() for r in end.split(",")]
        assert printed_regimes(argv, proc.stdout) == expected, said
    elif argv[0] == "simulate":
        last = proc.stdout.strip().splitlines()[-1]
        assert last.split(":")[0] == end, said
        out = tmp_path / argv[argv.index("--out") + 1]
        assert [p.name for p in tables_beside(out) if not p.is_file()] == [], said
        assert f"-> {out.name})" in last, said
    else:
        pytest.fail(f"no check for {argv[0]!r}: {example['line']}")
