"""Checks shared by the generated results documents' tests: a template types in no number
of its own, and every number in a rendered document is a value of its summary."""

from __future__ import annotations

import ast
import math
import re
from pathlib import Path

NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


def literal_text(path: Path) -> list[str]:
    """Literal strings of a module, without docstrings and f-string format specs."""
    tree = ast.parse(path.read_text())
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.FormattedValue) and node.format_spec is not None:
            skip |= {id(n) for n in ast.walk(node.format_spec)}
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) and isinstance(
                body[0].value, ast.Constant):
            skip.add(id(body[0].value))  # a docstring
    return [n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
            and isinstance(n.value, str) and id(n) not in skip]


def _values(obj, out: set[str]) -> set[str]:
    """Every number in `obj` (values and keys, recursively) as the template may format it,
    and the numbers inside its strings."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            _values(k, out)
            _values(v, out)
    elif isinstance(obj, list | tuple):
        for v in obj:
            _values(v, out)
    elif isinstance(obj, bool) or obj is None:
        pass
    elif isinstance(obj, int | float) and math.isfinite(obj):
        out |= {f"{obj:.{d}f}" for d in range(4)} | {f"{obj:g}", str(obj)}
        out |= {f"{-obj:.{d}f}" for d in range(4)}  # a '-' that is a dash, not a sign
    elif isinstance(obj, str):
        out |= set(NUMBER.findall(obj))
    return out


def stray_numbers(doc: str, summary: dict, reference: re.Pattern) -> list[str]:
    """Numbers in `doc` that are not a formatted value of `summary`."""
    allowed = _values(summary, set())
    text = reference.sub("", doc)
    return [n for n in NUMBER.findall(text) if n not in allowed and n.lstrip("-") not in allowed]
