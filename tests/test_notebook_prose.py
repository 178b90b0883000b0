"""Every number in a notebook's prose comes from a computed output (nbval cannot see markdown).

A decimal number in a markdown cell (``0.3046``, ``6.5e-6``; integers such as equation
numbers are not checked) must be, to the digits it is written with, one of

* a number in the notebook's stored outputs (either sign; ``12.5 %`` may match ``0.125``),
* a numeric literal of the notebook's own code cells (an input the reader can see), or
* a value the paper prints (:mod:`qcar_sym.paper.printed`, :mod:`qcar_sym.paper.printed_rms`): prose that
  quotes the paper quotes data.

So a sentence typed by hand that disagrees with the cell below it (notebook 02 once said
0.3044 where the cell printed 0.3046) fails here.
"""

import ast
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]-*.ipynb"))

PROSE_NUMBER = re.compile(r"(?<![\w.])\d+\.\d+(?:e[-+]?\d+)?(?![\w.]*\d)(\s*%)?")
ANY_NUMBER = re.compile(r"\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def _paper_values() -> list[float]:
    from qcar_sym.paper import printed as paper
    from qcar_sym.paper import printed_rms as paper_rms

    out = []

    def walk(v):
        if isinstance(v, bool):
            return
        if isinstance(v, int | float):
            out.append(float(v))
        elif isinstance(v, complex):
            out.extend([v.real, v.imag])
        elif isinstance(v, str):
            out.extend(float(m.group()) for m in ANY_NUMBER.finditer(v))
        elif isinstance(v, dict):
            for x in v.values():
                walk(x)
        elif isinstance(v, list | tuple):
            for x in v:
                walk(x)

    for mod in (paper, paper_rms):
        for name in dir(mod):
            if name.isupper():
                walk(getattr(mod, name))
    return out


def _output_text(cell) -> str:
    parts = []
    for o in cell.get("outputs", []):
        if o["output_type"] == "stream":
            parts.append("".join(o["text"]))
        elif "text/plain" in o.get("data", {}):
            parts.append("".join(o["data"]["text/plain"]))
    return "\n".join(parts)


def _code_literals(src: str) -> list[float]:
    src = "\n".join(ln for ln in src.splitlines() if not ln.lstrip().startswith(("%", "!")))
    try:
        tree = ast.parse(src)
    except SyntaxError:
        return []
    return [
        float(n.value)
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, int | float) and not isinstance(n.value, bool)
    ]


def unmatched_numbers(path: Path, paper_values: list[float]) -> list[str]:
    """The prose numbers of notebook ``path`` that no output, code literal or paper value gives."""
    nb = json.loads(path.read_text())
    known = list(paper_values)
    for c in nb["cells"]:
        if c["cell_type"] == "code":
            known += [float(m.group()) for m in ANY_NUMBER.finditer(_output_text(c))]
            known += _code_literals("".join(c["source"]))
    missing = []
    for c in nb["cells"]:
        if c["cell_type"] != "markdown":
            continue
        for m in PROSE_NUMBER.finditer("".join(c["source"])):
            text = m.group().rstrip(" %")
            mantissa, _, exp = text.partition("e")
            tol = 0.5 * 10.0 ** (int(exp or 0) - len(mantissa.split(".")[1])) * (1 + 1e-9)
            x = float(text)
            targets = [x, x / 100] if m.group(1) else [x]
            tols = [tol, tol / 100] if m.group(1) else [tol]
            if not any(abs(abs(y) - t) <= d for t, d in zip(targets, tols, strict=True) for y in known):
                missing.append(text)
    return missing


@pytest.fixture(scope="module")
def paper_values():
    return _paper_values()


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_every_number_in_prose_is_computed(path, paper_values):
    missing = unmatched_numbers(path, paper_values)
    assert not missing, f"{path.name}: numbers in markdown that no output shows: {missing}"


def test_the_check_catches_a_hand_typed_number(tmp_path, paper_values):
    nb = {
        "cells": [
            {"cell_type": "code", "source": "x = 2\nprint(0.3046)", "outputs": [
                {"output_type": "stream", "name": "stdout", "text": "0.3046 and 1.25e-01\n"}]},
            {"cell_type": "markdown", "source": "zeta2 = 0.3044, a gap of 12.5 %, x = 2.0, R = 6.5e-6"},
        ]
    }  # fmt: skip
    p = tmp_path / "nb.ipynb"
    p.write_text(json.dumps(nb))
    assert unmatched_numbers(p, paper_values) == [
        "0.3044"
    ]  # 12.5 % = 0.125, 2.0 is code, 6.5e-6 the paper's R
