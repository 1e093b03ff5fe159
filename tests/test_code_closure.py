"""The rules' code hashes (workflow/lib/code_closure.py): the closure of a script over its imports, on a small
package built here whose closure is known by construction, and on the workflow itself (every rule that runs a
script hashes that script's closure; every data file of the package is declared). That the closure holds every
module a job really loads, and that a changed file plans exactly the rules whose closure has it, is tested on the
smoke run (tests/test_workflow.py)."""

import ast
import re
import shutil
from pathlib import Path

import pytest

from conftest import ROOT
from code_closure import DATA_FILES, script_closure

PACKAGE = ROOT / "elastocap"
SCRIPTS = ROOT / "workflow" / "scripts"

FILES = {
    "pkg/__init__.py": '_HOME = {"lazy": "pkg.sub.lazy_home"}\n\ndef __getattr__(name):\n    import importlib\n'
                       '    return getattr(importlib.import_module(_HOME[name]), name)\n',
    "pkg/direct.py": "from .rel import X\n\ndef later():\n    from pkg.sub import inner\n    return inner\n",
    "pkg/rel.py": "X = 1\n",
    "pkg/sub/__init__.py": "",
    "pkg/sub/inner.py": 'import importlib\nDATA_FILES = ("table.txt",)\nmod = importlib.import_module("pkg.dynamic")\n',
    "pkg/sub/table.txt": "1 2 3\n",
    "pkg/sub/lazy_home.py": "from .. import attr_only\nlazy = 2\n",
    "pkg/attr_only.py": "",
    "pkg/dynamic.py": "",
    "pkg/unused.py": "import pkg.direct\n",
    "pkg/unused_data.txt": "not read\n",
    "scripts/_helper.py": "import json\n",
    "scripts/_other.py": "",
    "scripts/job.py": "import numpy as np\nfrom _helper import json\nfrom pkg.direct import later\n"
                      "from pkg import lazy\n",
}
CLOSURE = {"_helper", "pkg", "pkg.direct", "pkg.rel", "pkg.sub", "pkg.sub.inner", "pkg.sub.lazy_home",
           "pkg.attr_only", "pkg.dynamic"}
"""What scripts/job.py runs, by construction: a relative import, an import inside a function, a package's
__init__, a lazy export, an import_module call with a literal, a sibling of the script; not numpy."""


def build(root: Path) -> Path:
    for name, text in FILES.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(text)
    return root


def closure(root: Path):
    return script_closure(root / "scripts/job.py", root / "pkg")


def test_closure_follows_every_kind_of_import_and_the_declared_data(tmp_path):
    c = closure(build(tmp_path))
    assert set(c.modules) == CLOSURE
    assert c.data_files == (tmp_path / "pkg/sub/table.txt",)
    assert {p.relative_to(tmp_path).as_posix() for p in c.files} == (
        {"scripts/job.py", "scripts/_helper.py", "pkg/sub/table.txt"}
        | {f"{m.replace('.', '/')}.py" for m in CLOSURE - {"_helper", "pkg", "pkg.sub"}}
        | {"pkg/__init__.py", "pkg/sub/__init__.py"})


def test_a_change_inside_the_closure_changes_the_hash_and_one_outside_does_not(tmp_path):
    root = build(tmp_path)
    original = closure(root).digest
    inside = {p.relative_to(root).as_posix() for p in closure(root).files}
    for name in FILES:
        path = root / name
        text = path.read_text()
        path.write_text(text + "\n# touched\n")
        assert (closure(root).digest != original) == (name in inside), name
        path.write_text(text)
        assert closure(root).digest == original, name
    (root / "pkg/new_module.py").write_text("")
    assert closure(root).digest == original


def test_the_hash_follows_contents_not_location(tmp_path):
    first, second = build(tmp_path / "a"), build(tmp_path / "b")
    assert closure(first).digest == closure(second).digest
    # the same bytes under another name in the closure are another closure
    (second / "pkg/rel.py").rename(second / "pkg/rel2.py")
    (second / "pkg/direct.py").write_text(FILES["pkg/direct.py"].replace(".rel ", ".rel2 "))
    assert closure(first).digest != closure(second).digest


@pytest.mark.parametrize("name, text, message", [
    ("pkg/direct.py", "from .missing import X\n", "not a module"),
    ("pkg/sub/inner.py", 'DATA_FILES = ("absent.txt",)\n', "missing"),
    ("pkg/sub/inner.py", 'DATA_FILES = "table.txt"\n', "tuple or list"),
])
def test_an_import_or_data_file_that_cannot_be_found_is_an_error(tmp_path, name, text, message):
    root = build(tmp_path)
    (root / name).write_text(text)
    with pytest.raises((ImportError, FileNotFoundError, ValueError), match=message):
        closure(root)


# ---------------------------------------------------------------------------------------------- the workflow


def rule_blocks():
    """(rule, its text) for every rule of workflow/rules/*.smk."""
    for smk in sorted((ROOT / "workflow/rules").glob("*.smk")):
        for block in re.split(r"(?m)^(?=rule \w+:)", smk.read_text()):
            match = re.match(r"rule (\w+):", block)
            if match:
                yield match.group(1), block


def rule_scripts() -> dict:
    """Rule -> the script it runs (a file name in workflow/scripts/), for every rule that runs one."""
    scripts = {}
    for rule, block in rule_blocks():
        script = re.search(r'(?m)^    script:\n        "\.\./scripts/([\w.]+)"', block)
        if script:
            scripts[rule] = script.group(1)
    return scripts


def test_every_rule_that_runs_a_script_hashes_that_scripts_closure():
    with_script = 0
    for rule, block in rule_blocks():
        script = re.search(r'(?m)^    script:\n        "\.\./scripts/([\w.]+)"', block)
        codes = re.findall(r'(?m)^        code=(.*),$', block)
        if script is None:
            assert not codes, rule
            continue
        with_script += 1
        assert codes == [f'script_code("{script.group(1)}")'], (rule, codes)
    assert with_script >= 40


def test_every_workflow_script_has_a_closure_with_its_data():
    """Every script resolves (no import of a package module that does not exist), and a script that runs the
    dynamics has newton.c, which the generated C of the Newton iterations is built from."""
    for script in sorted(SCRIPTS.glob("[!_]*.py")):
        c = script_closure(script, PACKAGE)
        assert c.files[0] == script or script in c.files
        assert (PACKAGE / "dynamics/newton.c" in c.data_files) == ("elastocap.dynamics.codegen" in c.modules), \
            script.name


def package_files():
    return [p for p in PACKAGE.rglob("*") if p.is_file() and "__pycache__" not in p.parts]


def declared(path: Path) -> list:
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == DATA_FILES for t in node.targets):
            return [path.parent / name for name in ast.literal_eval(node.value)]
    return []


def test_every_data_file_of_the_package_is_declared_by_a_module():
    data = {p for p in package_files() if p.suffix != ".py"}
    assert PACKAGE / "dynamics/newton.c" in data
    assert data == {f for p in package_files() if p.suffix == ".py" for f in declared(p)}


def test_every_module_that_finds_files_beside_it_declares_them():
    """A module that locates files by its own path (``__file__``) reads them: it must declare them, so that the
    closure of every script that imports it has them."""
    for path in package_files():
        if path.suffix == ".py" and path.name != "__init__.py" and "__file__" in path.read_text():
            assert declared(path), path.relative_to(ROOT)


def test_the_package_data_is_installed():
    """What a module declares is shipped with the package (pyproject's package-data), or an installed copy
    would not find it."""
    import tomllib

    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]
    for path in package_files():
        for data in (declared(path) if path.suffix == ".py" else []):
            package = ".".join(data.parent.relative_to(ROOT).parts)
            assert any(data.match(p) for p in patterns.get(package, [])), data


def test_the_closure_table_of_development_md_is_the_workflow_s():
    """docs/development.md's table of every rule's closure is what the code finds today (on failure, the table to
    paste is the assertion's message)."""
    from code_closure import closure_table

    table = closure_table(rule_scripts(), SCRIPTS, PACKAGE)
    assert table in (ROOT / "docs" / "development.md").read_text(), "\n" + table
