"""The layering symbolic <- planning <- analysis, checked by parsing every import, and the
one installed package that holds the layers."""

import ast
import importlib.metadata
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = {
    "symbolic": {"planning", "analysis", "matplotlib", "tests", "examples", "scipy"},
    "planning": {"analysis", "matplotlib", "tests", "examples", "scipy"},
    "analysis": {"tests", "examples", "scipy"},
}


def _layer(module: str) -> str:
    """The layer (or outside package) of a dotted module name: hoistcable.planning.x -> planning."""
    parts = module.split(".")
    return parts[1] if parts[0] == "hoistcable" and len(parts) > 1 else parts[0]


def imported_top_names(path: Path) -> set[str]:
    tree = ast.parse(path.read_text("utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(_layer(alias.name) for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(_layer(node.module))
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
    bad.write_text("import numpy\nfrom hoistcable.analysis.cli.commands import main\n")
    assert imported_top_names(bad) & FORBIDDEN["symbolic"] == {"analysis"}


def test_the_installed_distribution_has_one_top_level_package():
    dists = importlib.metadata.packages_distributions()
    assert "hoistcable" in dists.get("hoistcable", [])
    for package in FORBIDDEN:
        assert "hoistcable" not in dists.get(package, []), (package, dists.get(package))


@pytest.mark.slow
def test_the_wheel_installs_the_layers_inside_hoistcable(tmp_path):
    # what `pip install .` puts into an environment: every file of the wheel lies under
    # hoistcable/ (or its metadata), the three layers and the built-in cases among them;
    # built from a copy of the sources, since setuptools would reuse a stale build/ folder
    source = tmp_path / "source"
    top = {".venv", ".git", "build", "report", "hoistcable.egg-info"}

    def ignore(folder: str, names: list[str]) -> set[str]:
        skip = top if Path(folder) == ROOT else set()
        return {name for name in names if name in skip or name == "__pycache__"}

    shutil.copytree(ROOT, source, ignore=ignore)
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--quiet",
            "--no-deps",
            "-w",
            str(tmp_path),
            str(source),
        ],
        check=True,
        capture_output=True,
    )
    (wheel,) = tmp_path.glob("hoistcable-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    tops = {name.split("/")[0] for name in names}
    assert {t for t in tops if not t.endswith((".dist-info", ".data"))} == {"hoistcable"}
    for layer in FORBIDDEN:
        # every module of the layer's folder and its sub-packages, none left out
        for path in (ROOT / layer).rglob("*.py"):
            assert f"hoistcable/{path.relative_to(ROOT).as_posix()}" in names, path
    assert "hoistcable/symbolic/data/prototype.toml" in names
    assert "hoistcable/__main__.py" in names
