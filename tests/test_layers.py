"""The layering symbolic <- planning <- analysis, checked by parsing every import."""

import ast
import importlib.metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = {
    "symbolic": {"planning", "analysis", "matplotlib", "tests", "examples", "scipy"},
    "planning": {"analysis", "matplotlib", "tests", "examples", "scipy"},
    "analysis": {"tests", "examples", "scipy"},
}


def imported_top_names(path: Path) -> set[str]:
    tree = ast.parse(path.read_text("utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_follow_the_layers(package):
    files = sorted((ROOT / package).rglob("*.py"))
    assert files
    for path in files:
        bad = imported_top_names(path) & FORBIDDEN[package]
        assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


def test_the_layer_check_sees_a_violation(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("import numpy\nfrom analysis.cli import main\n")
    assert imported_top_names(bad) & FORBIDDEN["symbolic"] == {"analysis"}


def test_generic_package_names_are_ours():
    dists = importlib.metadata.packages_distributions()
    for package in ("symbolic", "planning", "analysis"):
        assert set(dists.get(package, [])) == {"hoistcable"}, (package, dists.get(package))
