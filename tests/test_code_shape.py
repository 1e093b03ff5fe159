"""Every function in elastocap/ fits on a screen: at most ``MAX_LINES`` lines of body without its docstring.

A function's length counts from its first statement after the docstring to its last line (``end_lineno``),
nested functions included in their parent; a function that is only a docstring counts 0.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "elastocap"
MAX_LINES = 60

def _body_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    body = node.body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
            and isinstance(body[0].value.value, str):
        body = body[1:]
    if not body:
        return 0
    return node.end_lineno - body[0].lineno + 1


def function_lengths() -> dict[str, int]:
    """``path:qualified name`` -> lines without docstring, for every function and method in elastocap/."""
    lengths = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        relative = path.relative_to(PACKAGE.parent).as_posix()

        def visit(node, prefix):
            for child in ast.iter_child_nodes(node):
                if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    name = f"{prefix}{child.name}"
                    lengths[f"{relative}:{name}"] = _body_lines(child)
                    visit(child, f"{name}.")
                elif isinstance(child, ast.ClassDef):
                    visit(child, f"{prefix}{child.name}.")
                else:
                    visit(child, prefix)

        visit(ast.parse(path.read_text(), filename=str(path)), "")
    return lengths


def test_every_function_fits_on_a_screen():
    lengths = function_lengths()
    too_long = {name: n for name, n in lengths.items() if n > MAX_LINES}
    assert not too_long, f"functions over {MAX_LINES} lines without docstring: {too_long}"


def test_length_counts_the_body_without_its_docstring():
    source = 'def f():\n    """Doc\n    string."""\n    a = 1\n\n    return a\n\n\ndef g():\n    """Only a docstring."""\n'
    f, g = ast.parse(source).body
    assert (_body_lines(f), _body_lines(g)) == (3, 0)
