"""Every third-party package the code imports is declared in pyproject.toml."""

from __future__ import annotations

import ast
import importlib.metadata
import importlib.util
import re
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SOURCES = ("optobal", "perception")
FIRST_PARTY = {"optobal", "perception", "run_experiment"}


def _normalise(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _requirement_name(spec: str) -> str:
    return _normalise(re.split(r"[\s\[<>=!~;]", spec, maxsplit=1)[0])


def declared() -> tuple[set[str], set[str]]:
    """(required, optional) distribution names from pyproject.toml."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    required = {_requirement_name(s) for s in project["dependencies"]}
    optional = {
        _requirement_name(s) for extra in project["optional-dependencies"].values() for s in extra
    }
    return required, optional


def imports(root: Path = ROOT) -> dict[str, set[str]]:
    """Top-level module name -> files importing it, for every non-stdlib, non-project import
    (absolute imports anywhere in a module, function bodies included)."""
    found: dict[str, set[str]] = {}
    files = [p for src in SOURCES for p in (root / src).rglob("*.py")]
    files.append(root / "run_experiment.py")
    for path in files:
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top not in sys.stdlib_module_names and top not in FIRST_PARTY:
                    found.setdefault(top, set()).add(str(path.relative_to(root)))
    return found


def _owners_by_files(module: str) -> set[str]:
    """Distributions whose installed files hold `module`'s own file (for packages, such
    as pin's pinocchio, installed under a prefix that top_level metadata does not name)."""
    spec = importlib.util.find_spec(module)
    if spec is None or not spec.origin:
        return set()
    origin = Path(spec.origin).resolve()
    owners = set()
    for dist in importlib.metadata.distributions():
        for entry in dist.files or ():
            if entry.name == origin.name and Path(dist.locate_file(entry)).resolve() == origin:
                owners.add(_normalise(dist.metadata["Name"]))
                break
    return owners


def distributions_of(module: str) -> set[str]:
    """Installed distributions that provide the import name `module`."""
    names = importlib.metadata.packages_distributions().get(module, [])
    return {_normalise(d) for d in names} or _owners_by_files(module)


def test_the_scan_finds_the_packages_we_know_we_import():
    found = imports()
    for module in ("numpy", "mujoco", "cv2", "pyarrow", "scipy", "tqdm"):
        assert module in found, f"the AST scan missed {module}"
    assert "os" not in found and "optobal" not in found


def test_every_imported_third_party_package_is_declared():
    required, optional = declared()
    missing = []
    for module, files in sorted(imports().items()):
        dists = distributions_of(module)
        if not dists:
            missing.append(f"{module} (not installed, imported by {', '.join(sorted(files))})")
        elif not dists & (required | optional):
            missing.append(f"{module} -> {', '.join(sorted(dists))} ({', '.join(sorted(files))})")
    assert not missing, "imported but not declared in pyproject.toml: " + "; ".join(missing)


def test_only_ray_may_come_from_an_extra():
    """Everything but the optional Ray backend is a required dependency."""
    required, _ = declared()
    extra_only = sorted(
        module for module in imports() if not distributions_of(module) & required
    )
    assert extra_only == ["ray"]


def test_a_package_installed_under_another_prefix_is_found_by_its_files():
    assert distributions_of("pinocchio") == {"pin"}


@pytest.mark.parametrize("spec,name", [("pin>=3.0", "pin"), ("ray[default]>=2.9", "ray"),
                                       ("opencv_python.headless", "opencv-python-headless")])
def test_requirement_names_are_parsed(spec, name):
    assert _requirement_name(spec) == name
