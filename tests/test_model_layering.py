"""Layering of the model family, held by the import graph (AST, no imports executed),
and the doctests of its public functions (issue 9)."""

import ast
import doctest
import importlib
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "qcar_sym"

#: module -> the qcar_sym modules it may import (the tiers below it)
ALLOWED = {
    "models": {"models"},
    "derivation.model": {"models", "diskcache"},
    "kernels.model": {"models", "derivation", "kernels", "diskcache"},
    "vehicle": {"models", "io"},  # io: the one non-blocking file reader (a leaf module)
    "lti": {"models", "kernels", "vehicle", "rms"},
    "road_rms": {"models", "kernels", "vehicle", "lti", "rms"},
    "model_summary": {"models", "lti", "road_rms", "vehicle"},
    "model_sensitivity": {"models", "kernels", "vehicle", "lti", "road_rms"},
    "model_optimise": {"models", "vehicle", "road_rms", "rms"},
    "model_simulate": {"models", "kernels", "vehicle", "lti", "baselines", "metrics", "road_inputs", "flc"},
    "batch_simulate": {"models", "vehicle", "metrics", "model_simulate", "baselines", "_batch_numba"},
    "_batch_numba": {"flc"},
    "sweep": {"models", "vehicle", "batch_simulate", "baselines", "model_simulate", "io"},
}
#: what the paper prints, the course and the CLI: never imported by the core above
FORBIDDEN = ("paper", "paper_rms", "reproduction", "course", "book", "notebooks", "cli", "summary")


def _imports(path: Path, module: str) -> set[str]:
    """qcar_sym modules imported by a file (relative imports resolved)."""
    tree = ast.parse(path.read_text())
    pkg = module.split(".")[:-1] if path.name != "__init__.py" else module.split(".")
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg[: len(pkg) - node.level + 1]
                target = ".".join([*base, node.module] if node.module else base)
                names = [target] if node.module else [f"{target}.{a.name}".strip(".") for a in node.names]
                found.update(names)
            elif node.module and node.module.startswith("qcar_sym"):
                found.add(node.module.removeprefix("qcar_sym").strip("."))
        elif isinstance(node, ast.Import):
            found.update(
                a.name.removeprefix("qcar_sym").strip(".")
                for a in node.names
                if a.name.startswith("qcar_sym")
            )
    return {f for f in found if f}


def _files(module: str):
    p = PKG / module.replace(".", "/")
    if p.is_dir():
        return [(f, f"{module}.{f.stem}" if f.stem != "__init__" else module) for f in sorted(p.glob("*.py"))]
    return [(p.with_suffix(".py"), module)]


@pytest.mark.parametrize("module", ALLOWED)
def test_model_core_imports_only_the_tiers_below_it(module):
    for path, name in _files(module):
        for imp in _imports(path, name):
            top = imp.split(".")[0]
            assert top not in FORBIDDEN, f"{name} imports {imp}"
            ok = any(imp == a or imp.startswith(a + ".") for a in (*ALLOWED[module], "errors")) or imp == name
            assert ok, f"{name} imports {imp}, outside {sorted(ALLOWED[module])}"


def test_the_import_scan_sees_relative_imports():
    found = _imports(PKG / "road_rms.py", "road_rms")
    assert {"lti", "vehicle", "kernels"} <= found


@pytest.mark.parametrize(
    "module",
    [
        "qcar_sym.models",
        "qcar_sym.vehicle",
        "qcar_sym.lti",
        "qcar_sym.road_rms",
        "qcar_sym.model_summary",
        "qcar_sym.kernels.model",
    ],
)
def test_doctests(module):
    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0
