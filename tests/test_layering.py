"""The house of tiers, held by the import graph of every module of ``qcar_sym``.

Static: every import (module level or inside a function, relative or absolute) of every
module goes to its own tier or a lower one, never a higher one, and the core (``models``
.. ``design``) never imports ``paper``, ``course`` or ``cli``.  Run time: a fresh
interpreter imports every core module and finds none of those in ``sys.modules``.
Also: no import circle between modules.
"""

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PKG = ROOT / "qcar_sym"

#: Tiers, lowest first; a module may import its own tier and the tiers before it.
TIERS = (
    ("errors", "io", "diskcache", "fmt", "formula"),
    ("models",),
    ("road",),
    ("derivation",),
    ("check",),
    ("kernels",),
    ("analysis",),
    ("control",),
    ("simulation",),
    ("design",),
    ("paper",),
    ("course",),
    ("cli", "__main__"),
)
RANK = {name: i for i, names in enumerate(TIERS) for name in names}
RANK["__init__"] = RANK["cli"]  # the package root (lazy re-exports) sits at the top
CORE = tuple(n for names in TIERS[1 : RANK["design"] + 1] for n in names)
ABOVE_CORE = ("paper", "course", "cli")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {_module_name(p): p for p in sorted(PKG.rglob("*.py"))}


def _imports(path: Path, module: str) -> set[str]:
    """Every ``qcar_sym`` module a file imports (relative imports resolved; names that are
    submodules resolved to the submodule)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    pkg = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg[: len(pkg) - node.level + 1]
                target = ".".join([*base, node.module] if node.module else base)
            else:
                target = node.module or ""
            if not target.startswith("qcar_sym"):
                continue
            for a in node.names:
                sub = f"{target}.{a.name}"
                found.add(sub if sub in MODULES else target)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("qcar_sym"))
    return found - {module}


def _tier(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_every_module_belongs_to_a_tier():
    # ``qcar_sym/__init__`` (lazy re-exports for notebook users) stands outside the tiers
    top = {m.split(".")[1] for m in MODULES if m != "qcar_sym"}
    assert top <= set(RANK), sorted(top - set(RANK))
    modules_at_top = sorted(p.name for p in PKG.glob("*.py"))
    assert len(modules_at_top) <= 6, modules_at_top


@pytest.mark.parametrize("module", [m for m in MODULES if m != "qcar_sym"])
def test_no_module_imports_a_higher_tier(module):
    mine = RANK[_tier(module)]
    for imp in _imports(MODULES[module], module):
        tier = _tier(imp)
        assert RANK[tier] <= mine, f"{module} (tier {_tier(module)}) imports {imp} (tier {tier})"
        if _tier(module) in CORE:
            assert tier not in ABOVE_CORE, f"core module {module} imports {imp}"


def test_no_import_circle():
    graph = {m: {i for i in _imports(p, m) if i in MODULES} for m, p in MODULES.items()}
    state: dict[str, int] = {}

    def visit(m, path):
        state[m] = 1
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                pytest.fail("import circle: " + " -> ".join([*path[path.index(n) :], n]))
            if n not in state:
                visit(n, [*path, n])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])


def test_the_scan_sees_relative_lazy_and_submodule_imports():
    found = _imports(MODULES["qcar_sym.cli.analyse"], "qcar_sym.cli.analyse")
    assert "qcar_sym.errors" in found  # relative, module level
    assert any(i.startswith("qcar_sym.analysis.") for i in found)  # inside a function
    assert "qcar_sym.cli._model_options" in found  # ``from ._model_options import ...``


def test_core_never_loads_paper_course_or_cli_at_run_time():
    core = [m for m in MODULES if _tier(m) in CORE]
    code = (
        "import importlib, json, sys\n"
        f"for m in {core!r}:\n"
        "    importlib.import_module(m)\n"
        f"print(json.dumps(sorted(m for m in sys.modules if m.split('.')[:2][-1] in {ABOVE_CORE!r} "
        "and m.startswith('qcar_sym.'))))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert json.loads(out.stdout) == []
