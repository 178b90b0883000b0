"""Rows added by a line-by-line read of the paper: checkable statements no other row judged.

Each is computed like every other row (the printed text from :mod:`qcar_sym.paper.printed`,
the derivation from :mod:`qcar_sym.derivation`, edits of the printed text found by
:mod:`~.edit_search`).  The report places them by their ``where``.
"""

from __future__ import annotations

import itertools
import re
from functools import cache

import numpy as np
import sympy as sp

from qcar_sym import derivation as D
from qcar_sym.derivation import rms as DR
from qcar_sym.models.symbols import sym
from qcar_sym.paper import printed as paper
from qcar_sym.paper import printed_rms as paper_rms

from . import AtMost, Same, Spec, Zero, half_unit, math_text
from .edit_search import search_fewest
from .equations import _first_form, _state_definition

ORDER = 70
NB01 = "01-equations-of-motion.ipynb"
NB02 = "02-modes-and-poles.ipynb"
NB03 = "03-stability-controllability-observability.ipynb"
NB06 = "06-random-road-and-rms.ipynb"
NB07 = "notebooks/07-design-optimisation.ipynb"

_NAME = re.compile(r"([+-]?)([A-Za-z]\w*|\d+(?:\.\d*)?)")


def matlab_elements(row: str) -> list[str]:
    """The elements of one row of a MATLAB matrix literal, split as MATLAB splits them: by blanks,
    except that a ``+``/``-`` with blanks on both sides (or none after) is a binary operator.

    Parameters
    ----------
    row : str
        One row of a literal, e.g. ``"k1 - k1"``.

    Examples
    --------
    >>> matlab_elements("k1 - k1"), matlab_elements("k1 -k1"), matlab_elements("-k1 k1 + k2")
    (['k1 - k1'], ['k1', '-k1'], ['-k1', 'k1 + k2'])
    """
    out: list[str] = []
    join = False
    for tok in row.split():
        if out and (join or tok in "+-"):
            out[-1] += " " + tok
        else:
            out.append(tok)
        join = tok[-1] in "+-"
    return out


def matlab_matrix(literal: str):
    """A MATLAB matrix literal of symbols as a SymPy matrix, or None when MATLAB would reject it
    (rows of different length, a name that is not a parameter).

    Parameters
    ----------
    literal : str
        The literal as printed, e.g. ``"[k1 -k1; -k1 k1 + k2]"``.

    Examples
    --------
    >>> matlab_matrix("[k1 -k1; -k1 k1 + k2]")
    Matrix([
    [ k1,     -k1],
    [-k1, k1 + k2]])
    >>> matlab_matrix("[k1 - k1; -k1 k1 + k2]") is None
    True
    """
    rows = [matlab_elements(r) for r in literal.strip().strip("[]").split(";")]
    if len({len(r) for r in rows}) != 1:
        return None
    names = {n: sym(n) for n in ("m1", "m2", "cs", "k1", "k2")}

    def value(el: str):
        terms = _NAME.findall(el.replace(" ", ""))
        if "".join(a + b for a, b in terms) != el.replace(" ", ""):
            return None
        vals = [names.get(b) if b[0].isalpha() else sp.Float(b) for _, b in terms]
        if any(v is None for v in vals):
            return None
        return sum((-v if a == "-" else v for (a, _), v in zip(terms, vals, strict=True)), sp.S.Zero)

    entries = [[value(e) for e in r] for r in rows]
    return None if any(v is None for r in entries for v in r) else sp.Matrix(entries)


def blank_edits(literal: str, k: int):
    """Every distinct literal made by deleting or inserting exactly ``k`` blanks (MATLAB's separator).

    Parameters
    ----------
    literal : str
        A MATLAB matrix literal as printed.
    k : int
        Number of blanks deleted or inserted.

    Examples
    --------
    >>> [d for d, _ in blank_edits("[a -b]", 1)][:2]
    ["'[a-b]'", "'[a - b]'"]
    """
    inner = literal.strip()[1:-1]
    singles = [("delete", i) for i, ch in enumerate(inner) if ch == " "]
    singles += [("insert", i) for i in range(1, len(inner)) if inner[i - 1] != " " and inner[i] != " "]
    seen = set()
    for combo in itertools.combinations(singles, k):
        text = inner
        for what, i in sorted(combo, key=lambda e: -e[1]):  # right to left keeps positions
            text = text[:i] + text[i + 1 :] if what == "delete" else text[:i] + " " + text[i:]
        if text not in seen:
            seen.add(text)
            yield f"'[{text}]'", "[" + text + "]"


@cache
def _listing(literal: str, name: str) -> dict:
    M, C, K, _ = D.mck()
    want = {"K": K, "C": C}[name]
    ok = lambda text: (m := matlab_matrix(text)) is not None and m.shape == want.shape and m == want  # noqa: E731
    found = search_fewest("separator", [blank_edits(literal, k) for k in (1, 2)], ok)
    rows = [matlab_elements(r) for r in literal.strip("[]").split(";")]
    ours = "MATLAB reads rows of " + " and ".join(str(len(r)) for r in rows) + " elements"
    return dict(value=ok(literal), found=found, rows=rows, ours=ours)


def _listing_reason(literal: str, name: str):
    def f(c) -> str:
        rows = " / ".join(", ".join(r) for r in c["rows"])
        return (
            f"As printed in our copy MATLAB splits {literal} into rows of elements {rows} (a minus with blanks on "
            f"both sides subtracts), which it rejects or reads as another matrix; deleting or inserting the fewest "
            f"blanks (one, else two), {c['found'].text()} to the derived {name} = {math_text(D.mck()[2 if name == 'K' else 1])}: "
            "blanks shifted in our copy (the printed eig and poles need the derived matrix)."
        )

    return f


def _states_row(i: int) -> dict:
    A, B = D.state_space()
    x = sp.Matrix(sp.symbols("x1:5"))
    fa = sp.Symbol("fa")
    derived = (A[i, :] * x)[0] + B[i, 0] * fa
    return dict(value=sp.simplify(paper.eq21_states() - derived), ours=math_text(derived))


def _eq21_x4() -> dict:
    x4p, derived, found = _first_form(1)
    return dict(value=sp.simplify(x4p - derived), found=found, ours=f"x4' = {math_text(sp.expand(derived))}")


def _realises_g() -> dict:
    """The printed ssdata matrices as a transfer function, coefficient by coefficient against G,
    in units of the printed rounding (half a unit of the entry each coefficient is made of)."""
    a0 = [float(x) for x in paper.SEC6_SSDATA["A0"]]
    sub = [float(x) for x in paper.SEC6_SSDATA["subdiag"]]
    b0, c = float(paper.SEC6_SSDATA["B0"]), [float(x) for x in paper.SEC6_SSDATA["C"]]
    num, den = (np.array(v, float) for v in (paper.SEC6_MATLAB_TF["num"], paper.SEC6_MATLAB_TF["den"]))
    num, den = num / den[0], den / den[0]
    prod = np.cumprod([1.0, *sub])  # companion chain: x_{k+1} = sub_k x_k / s
    den_p = np.array([1.0, *(-a * p for a, p in zip(a0, prod, strict=True))])
    num_p = np.array([b0 * ci * p for ci, p in zip(c, prod, strict=True)])  # descending from s^3
    err_den = [
        abs(dp - d) / (half_unit(a) * p)
        for dp, d, a, p in zip(den_p[1:], den[1:], paper.SEC6_SSDATA["A0"], prod, strict=True)
    ]
    tail = num_p[-len(num) :]
    err_num = [
        abs(n_p - n) / (half_unit(ci) * b0 * p)
        for n_p, n, ci, p in zip(
            tail, num, paper.SEC6_SSDATA["C"][-len(num) :], prod[-len(num) :], strict=True
        )
    ]
    lead_zero = all(x == 0 for x in num_p[: -len(num)])
    value = max(err_den + err_num) if lead_zero else float("inf")
    return dict(value=value, ours=f"largest coefficient error {value:.2f} half-units of the printed entry")


def _eq29_subject() -> dict:
    M, C, K, E = D.mck()
    sprung = [i for i in range(2) if not K[i, :].has(sym("k2")) and not E[i, 1] != 0]
    exact = set(sp.Add.make_args(sp.expand(DR.unit_variance("body_acc"))))
    printed = set(sp.Add.make_args(sp.expand(paper_rms.bracket(29))))
    shared = printed & exact
    index = str(sprung[0] + 1) if sprung else "none"
    return dict(
        value=index,
        sprung=sprung,
        shared=shared,
        ours=f"the sprung mass is coordinate {index} (m{index}, {paper.TAB1_LABELS[f'm{index}'][0]})",
    )


def _five() -> dict:
    free = {str(x) for x in paper_rms.bracket(32).free_symbols}
    bounded = set(paper_rms.EQ33_BOUNDS)
    return dict(
        value=len(free | bounded), free=sorted(free), bounded=sorted(bounded), ours=f"{len(free | bounded)}"
    )


def _original() -> dict:
    used = {k: float(v) for k, v in paper_rms.TAB3["original"].items()}
    return dict(value=used == paper.TAB1, ours=", ".join(f"{k}={v:g}" for k, v in used.items()))


def _equation_specs() -> list[Spec]:
    return [
        Spec(
            "eq20-zp",
            "eq. 20",
            "state definition, second line",
            paper.EQ20_ZP,
            _state_definition("zp", "x2' = x4"),
            Zero(),
            "x2 = x4 holds.",
            lambda c: (
                f"As printed in our copy x2 = x4 equates zp and zp' (x2 - x4 = {math_text(c['value'])}); row 2 of the "
                f"derived A is x2' = x4: putting overdots on the terms of x2 - x4, {c['found'].text()}."
            ),
            f"{NB01} sec. 5",
            checks="formula",
        ),
        Spec(
            "eq21-x3-states",
            "eq. 21",
            "x3' in states (second line)",
            "x3' = fa/mk - k1/mk x1 + k1/mk x2 - cs/mk x3 + cs/mk x4",
            lambda: _states_row(2),
            Zero(),
            "Equals row 3 of the derived A and B (fa column).",
            lambda c: f"Differs from row 3 of the derived A, B by {math_text(c['value'])}.",
            f"{NB01} sec. 5",
            checks="formula",
        ),
        Spec(
            "eq21-x4",
            "eq. 21",
            "x4' first form",
            "... + cs/mp zk - cs/mp zp - k2/mp zp + k2/mp zr",
            _eq21_x4,
            Zero(),
            "Equals the derived x4'.",
            lambda c: (
                f"As printed in our copy the damper terms multiply zk, zp (printed - derived = "
                f"{math_text(c['value'])}); putting overdots on one or two of its terms, {c['found'].text()}: "
                "lost overdots, as in x3'."
            ),
            f"{NB01} sec. 5",
            checks="formula",
        ),
    ]


def _listing_specs() -> list[Spec]:
    return [
        Spec(
            "sec3-k-listing",
            "sec. 3",
            "stiffness literal typed in the first and third approach",
            paper.SEC3_LISTING_K,
            lambda: _listing(paper.SEC3_LISTING_K, "K"),
            Same(True),
            "MATLAB reads it as the derived K.",
            _listing_reason(paper.SEC3_LISTING_K, "K"),
            f"{NB02} sec. 1",
            checks="listing",
        ),
        Spec(
            "sec3-C-listing",
            "sec. 3",
            "damping literal typed in the third approach",
            paper.SEC3_LISTING_C3,
            lambda: _listing(paper.SEC3_LISTING_C3, "C"),
            Same(True),
            "MATLAB reads it as the derived C.",
            _listing_reason(paper.SEC3_LISTING_C3, "C"),
            f"{NB02} sec. 4",
            checks="listing",
        ),
        Spec(
            "sec6-ssdata-realises",
            "sec. 6",
            "the printed ssdata(G) matrices (A, B, C, D) realise the printed G",
            "A, B = [512; 0; 0; 0], C, D = 0 as printed",
            _realises_g,
            AtMost(1.0),
            lambda c: (
                "C (sI - A)^-1 B + D of the printed matrices (companion chain with sub-diagonal "
                f"{', '.join(paper.SEC6_SSDATA['subdiag'])}) has G's coefficients to within "
                f"{c['value']:.2f} of half a unit of the printed entry each is made of: the printout is a realisation of "
                "G (of the typed, wrong numerator, row sec6-num)."
            ),
            lambda c: f"The printed matrices do not realise G ({c['value']:.2f} half-units off).",
            f"{NB03} sec. 6",
            checks="listing",
        ),
    ]


def _statement_specs() -> list[Spec]:
    return [
        Spec(
            "sec10-z2-label",
            "sec. 10, eq. 29",
            "which mass eq. 29 is the acceleration RMS of",
            f"'{paper.SEC10_EQ29_SUBJECT['text']}' z''_{paper.SEC10_EQ29_SUBJECT['index']}",
            _eq29_subject,
            Same(paper.SEC10_EQ29_SUBJECT["index"]),
            "The sprung mass is coordinate 2.",
            lambda c: (
                f"The sprung mass (the one not tied to the road through k2) is coordinate {c['value']}, m{c['value']} "
                f"('{paper.TAB1_LABELS['m' + c['value']][0]}' in Tab. 1), and eq. 29 shares its term(s) "
                f"{', '.join(math_text(x) for x in c['shared'])} with the exact body-acceleration variance; the "
                f"subscript {paper.SEC10_EQ29_SUBJECT['index']} is the wheel's (m2), eq. 32 writes z''_"
                f"{paper.SEC10_EQ29_SUBJECT['eq32_index']}: a notation slip."
            ),
            f"{NB06} sec. 3",
            checks="statements",
            notation=True,
        ),
        Spec(
            "sec11-five",
            "sec. 11, eq. 32",
            "number of design parameters (abstract: 'five'; sec. 11: m1, m2, Kt, K, C)",
            str(paper.ABSTRACT_DESIGN_PARAMETERS),
            _five,
            Same(paper.ABSTRACT_DESIGN_PARAMETERS),
            lambda c: (
                f"Eq. 32's objective has the free parameters {', '.join(c['free'])} and eq. 33 bounds "
                f"{', '.join(c['bounded'])}: {c['value']}, as the abstract says (sec. 11 names "
                f"{len(paper.SEC11_DESIGN_VARIABLES)}: {', '.join(paper.SEC11_DESIGN_VARIABLES)})."
            ),
            lambda c: f"Eq. 32 and 33 have {c['value']} design parameters.",
            f"{NB07} section 1",
            checks="statements",
        ),
        Spec(
            "tab3-original",
            "sec. 11, Tab. 3",
            "'Original values' column",
            ", ".join(f"{k}={v}" for k, v in paper_rms.TAB3["original"].items()),
            _original,
            Same(True),
            "The original design of Tab. 3 is Tab. 1.",
            "The original design of Tab. 3 differs from Tab. 1.",
            f"{NB07} section 1",
            checks="statements",
        ),
    ]


def specs() -> list[Spec]:
    """The rows of the read, in paper order within each group."""
    return [*_equation_specs(), *_listing_specs(), *_statement_specs()]


__all__ = ["blank_edits", "matlab_elements", "matlab_matrix", "specs"]
