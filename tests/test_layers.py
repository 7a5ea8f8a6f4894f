"""Imports flow one way, down the hierarchy (DESIGN section 1): checked on the source."""

import ast
import pathlib

import pytest

SRC = pathlib.Path(__file__).resolve().parents[1] / "src" / "roughdog"

# package -> the packages it must not import
FORBIDDEN = {
    "learning": ("control", "sim", "experiments", "teach"),
    "planning": ("control", "sim", "experiments", "learning", "teach"),
    "terrain": ("control", "sim", "experiments", "learning", "planning", "teach"),
    "robot": ("control", "sim", "experiments", "learning", "planning", "teach"),
    "control": ("sim", "experiments", "learning", "teach"),
    "sim": ("control", "planning", "experiments", "learning", "teach"),
}


def imported_packages(path: pathlib.Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
        elif isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
    return {n.split(".")[1] for n in names if n.startswith("roughdog.") and n.count(".") >= 1}


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_a_package_imports_nothing_above_it(package):
    bad = {
        str(p.relative_to(SRC)): sorted(imported_packages(p) & set(FORBIDDEN[package]))
        for p in (SRC / package).rglob("*.py")
    }
    assert not {k: v for k, v in bad.items() if v}


def test_only_sim_imports_mujoco():
    users = [
        str(p.relative_to(SRC))
        for p in SRC.rglob("*.py")
        if "mujoco" in {n.split(".")[0] for n in _all_imports(p)} and p.parent.name != "sim"
    ]
    assert users == []


def _all_imports(path: pathlib.Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out
