"""Lines of the package, per tier: total, code and docstring lines (issue 17, item 7).

Usage: ``python scripts/count_lines.py [FOLDER] [--at REV]`` (default ``qcar_sym``; with
``--at`` the files of that git revision, read with ``git show``).  "Code" is a non-blank line
that is neither a comment nor part of a docstring (of a module, class or function);
"total" counts every line of every ``*.py`` and ``*.toml`` file.
"""

import argparse
import ast
import subprocess
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def count(text: str, python: bool) -> Counter:
    """``total``, ``code`` and ``docstring`` lines of one file's text."""
    lines = text.splitlines()
    doc = set()
    if python:
        for node in ast.walk(ast.parse(text)):
            body = getattr(node, "body", None)
            if (
                isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef)
                and body
                and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)
            ):
                doc.update(range(body[0].lineno, body[0].end_lineno + 1))
    c = Counter(total=len(lines), docstring=len(doc))
    c["code"] = sum(
        1
        for i, ln in enumerate(lines, 1)
        if i not in doc and ln.strip() and not (python and ln.strip().startswith("#"))
    )
    return c


def files(folder: str, rev: str | None) -> dict[str, str]:
    """Path -> text of every ``*.py`` and ``*.toml`` under ``folder`` (at ``rev`` if given)."""
    if rev is None:
        return {
            p.relative_to(ROOT).as_posix(): p.read_text(encoding="utf-8")
            for p in sorted((ROOT / folder).rglob("*"))
            if p.suffix in (".py", ".toml") and "__pycache__" not in p.parts
        }
    git = ["git", "-C", str(ROOT)]
    names = subprocess.run(
        [*git, "ls-tree", "-r", "--name-only", rev, folder], capture_output=True, text=True
    )
    return {
        n: subprocess.run([*git, "show", f"{rev}:{n}"], capture_output=True, text=True).stdout
        for n in names.stdout.split()
        if n.endswith((".py", ".toml"))
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", default="qcar_sym")
    ap.add_argument("--at", metavar="REV", help="a git revision (default: the working tree)")
    a = ap.parse_args()
    tiers: dict[str, Counter] = {}
    for path, text in files(a.folder, a.at).items():
        parts = Path(path).relative_to(a.folder).parts
        tier = parts[0] if len(parts) > 1 else "(top level)"
        tiers.setdefault(tier, Counter()).update(count(text, path.endswith(".py")))
    print(f"{'tier':<14} {'total':>7} {'code':>7} {'docstring':>9}")
    for tier, c in sorted(tiers.items()):
        print(f"{tier:<14} {c['total']:7d} {c['code']:7d} {c['docstring']:9d}")
    s = sum(tiers.values(), Counter())
    print(f"{'all':<14} {s['total']:7d} {s['code']:7d} {s['docstring']:9d}")


if __name__ == "__main__":
    main()
