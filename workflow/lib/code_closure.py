"""The code a workflow script runs, found from its import statements: the script, the workflow modules beside it
that it imports, every module of the package it reaches (transitively), and the data files those modules declare.

A rule's ``code`` param is the hash of that closure (``script_closure(...).digest``), so that a change of any file
the script can execute or read reruns the rule, and a change of any other file does not. Nothing is kept by hand:

* imports are read with :mod:`ast` from every statement, wherever it is (module level, inside functions or
  ``try``), absolute or relative; ``import a.b.c`` runs ``a``, ``a.b`` and ``a.b.c``, so every parent package's
  ``__init__`` is in the closure too;
* ``from pkg import name`` where ``name`` is not a module is resolved through a lazy-export table of ``pkg``, if it
  has one: a module-level dict literal of str -> str whose values name modules of the package (``elastocap``'s
  ``_HOME``, read by its ``__getattr__``); without one the name is an attribute of ``pkg`` itself;
* ``importlib.import_module("literal")`` and ``__import__("literal")`` count as imports;
* ``DATA_FILES = ("newton.c", ...)`` at module level declares the files the module reads, relative to its
  directory (a literal tuple or list of str); each must exist.

Imports outside the package and the script's directory (numpy, casadi, ...) are not followed: their versions are
pinned by ``requirements.lock``. An import of a package module that does not exist is an error, not a gap.

Snakemake glue, kept beside the workflow (``workflow/rules/common.smk`` imports it from this directory).
"""

from __future__ import annotations

import ast
import hashlib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

DATA_FILES = "DATA_FILES"
"""The module-level name that declares the non-Python files a module reads."""


@dataclass(frozen=True)
class Closure:
    """What a script runs: ``modules`` (dotted names of package and script-directory modules, the script itself
    excluded), ``files`` (every file hashed: the script, the modules' sources, declared data files) and ``digest``
    (SHA-256 of the files' contents and their paths relative to the package's parent or the script directory)."""

    script: Path
    modules: tuple[str, ...]
    files: tuple[Path, ...]
    data_files: tuple[Path, ...]
    digest: str


class _Source:
    """One file's imports and declared data files, read once."""

    def __init__(self, path: Path, name: str, is_package: bool):
        self.path, self.name, self.is_package = path, name, is_package
        self.tree = ast.parse(path.read_bytes(), filename=str(path))
        self._imports = None

    def _base(self, module: str | None, level: int) -> str:
        if level == 0:
            return module or ""
        parts = self.name.split(".") if self.is_package else self.name.split(".")[:-1]
        if level - 1 > len(parts) or (level - 1 == len(parts) and not module):
            raise ImportError(f"{self.path}: relative import beyond the top-level package")
        parts = parts[:len(parts) - (level - 1)]
        return ".".join([*parts, module] if module else parts)

    def imports(self) -> list[tuple[str, tuple[str, ...]]]:
        """(module, names) for every import: ``import a.b`` -> ("a.b", ()), ``from a import b, c`` ->
        ("a", ("b", "c")), ``importlib.import_module("a.b")`` -> ("a.b", ())."""
        if self._imports is None:
            self._imports = self._find_imports()
        return self._imports

    def _find_imports(self) -> list[tuple[str, tuple[str, ...]]]:
        found = []
        for node in ast.walk(self.tree):
            if isinstance(node, ast.Import):
                found += [(alias.name, ()) for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                found.append((self._base(node.module, node.level), tuple(a.name for a in node.names)))
            elif isinstance(node, ast.Call) and _is_import_call(node.func):
                if node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
                    found.append((node.args[0].value, ()))
        return found

    def lazy_exports(self) -> dict[str, str]:
        """name -> module from module-level dict literals mapping str to str (a package's lazy-export table)."""
        table = {}
        for node in self.tree.body:
            value = node.value if isinstance(node, (ast.Assign, ast.AnnAssign)) else None
            if isinstance(value, ast.Dict) and value.keys and all(
                    isinstance(k, ast.Constant) and isinstance(k.value, str) and isinstance(v, ast.Constant)
                    and isinstance(v.value, str) for k, v in zip(value.keys, value.values)):
                table.update({k.value: v.value for k, v in zip(value.keys, value.values)})
        return table

    def data_files(self) -> list[Path]:
        for node in self.tree.body:
            targets = node.targets if isinstance(node, ast.Assign) else \
                [node.target] if isinstance(node, ast.AnnAssign) and node.value is not None else []
            if any(isinstance(t, ast.Name) and t.id == DATA_FILES for t in targets):
                names = ast.literal_eval(node.value)
                if not (isinstance(names, (tuple, list)) and all(isinstance(n, str) for n in names)):
                    raise ValueError(f"{self.path}: {DATA_FILES} must be a literal tuple or list of str")
                files = [self.path.parent / n for n in names]
                missing = [str(f) for f in files if not f.is_file()]
                if missing:
                    raise FileNotFoundError(f"{self.path}: declared {DATA_FILES} missing: {missing}")
                return files
        return []


def _is_import_call(func) -> bool:
    if isinstance(func, ast.Name):
        return func.id in ("__import__", "import_module")
    return isinstance(func, ast.Attribute) and func.attr == "import_module"


@lru_cache(maxsize=None)
def _source(path: Path, name: str, is_package: bool, stamp) -> _Source:
    return _Source(path, name, is_package)


def _read(path: Path, name: str, is_package: bool) -> _Source:
    stat = path.stat()
    return _source(path, name, is_package, (stat.st_mtime_ns, stat.st_size))


class _Resolver:
    def __init__(self, package_dir: Path, script_dir: Path):
        self.package_dir, self.script_dir = Path(package_dir).resolve(), Path(script_dir).resolve()
        self.package = self.package_dir.name

    def is_ours(self, name: str) -> bool:
        return name == self.package or name.startswith(self.package + ".")

    def file_of(self, name: str) -> tuple[Path, bool] | None:
        """The source of module `name` and whether it is a package, or None if it is not one of ours."""
        if self.is_ours(name):
            rel = Path(*name.split(".")[1:]) if "." in name else Path()
            package = self.package_dir / rel / "__init__.py"
            if package.is_file():
                return package, True
            module = (self.package_dir / rel).with_suffix(".py") if rel.parts else None
            return (module, False) if module is not None and module.is_file() else None
        if "." not in name and (self.script_dir / f"{name}.py").is_file():
            return self.script_dir / f"{name}.py", False
        return None

    def label(self, path: Path) -> str:
        path = path.resolve()
        if path.is_relative_to(self.package_dir):
            return str(Path(self.package) / path.relative_to(self.package_dir))
        return str(Path(self.script_dir.name) / path.relative_to(self.script_dir))


def script_closure(script, package_dir) -> Closure:
    """The closure of `script` (a workflow script) over the package at `package_dir` (``elastocap/``) and the
    modules in the script's own directory."""
    script = Path(script).resolve()
    resolver = _Resolver(package_dir, script.parent)
    modules: dict[str, Path] = {}
    data: set[Path] = set()
    pending = [_read(script, "__main__", False)]

    def need(name: str, source: _Source) -> None:
        parts = name.split(".")
        for i in range(1, len(parts) + 1):
            head = ".".join(parts[:i])
            if head in modules:
                continue
            found = resolver.file_of(head)
            if found is None:
                if resolver.is_ours(head):
                    raise ImportError(f"{source.path}: imports {name!r}, which is not a module of "
                                      f"{resolver.package_dir}")
                return
            modules[head] = found[0]
            pending.append(_read(found[0], head, found[1]))

    while pending:
        source = pending.pop()
        data.update(source.data_files())
        for module, names in source.imports():
            if resolver.file_of(module) is None and not resolver.is_ours(module):
                continue
            need(module, source)
            for name in names:
                if name == "*":
                    continue
                child = f"{module}.{name}"
                if resolver.file_of(child) is not None:
                    need(child, source)
                    continue
                found = resolver.file_of(module)
                if found and found[1]:
                    lazy = _read(found[0], module, True).lazy_exports().get(name)
                    if lazy is not None and resolver.is_ours(lazy):
                        need(lazy, source)

    files = sorted({script, *modules.values(), *data}, key=resolver.label)
    digest = hashlib.sha256()
    for path in files:
        label = resolver.label(path).encode()
        content = path.read_bytes()
        digest.update(len(label).to_bytes(8, "little") + label + len(content).to_bytes(8, "little") + content)
    return Closure(script=script, modules=tuple(sorted(modules)), files=tuple(files),
                   data_files=tuple(sorted(data, key=resolver.label)), digest=digest.hexdigest()[:16])


def closure_table(rule_scripts: dict, scripts_dir: Path, package_dir: Path) -> str:
    """The markdown table of docs/development.md: for each script the rules that run it (``rule_scripts``: rule ->
    script file name), its package and workflow modules, the files hashed and the data files, largest first."""
    rules_of: dict[str, list[str]] = {}
    for rule, script in rule_scripts.items():
        rules_of.setdefault(script, []).append(rule)
    rows = []
    for script, rules in rules_of.items():
        c = script_closure(scripts_dir / script, package_dir)
        ours = [m for m in c.modules if m.split(".")[0] == package_dir.name]
        data = ", ".join(p.name for p in c.data_files) or "—"
        rows.append((len(c.files), script, ", ".join(f"`{r}`" for r in sorted(rules)), len(ours),
                     len(c.modules) - len(ours), data))
    lines = ["| rules | script | package modules | workflow modules | files hashed | data files |",
             "| --- | --- | --- | --- | --- | --- |"]
    for files, script, rules, ours, theirs, data in sorted(rows, key=lambda r: (-r[0], r[1])):
        lines.append(f"| {rules} | `{script}` | {ours} | {theirs} | {files} | {data} |")
    return "\n".join(lines)
