"""Specs for sec. 1, 2, 5, 6: Tab. 1 and the printed equations (evidence: notebook 01)."""

from __future__ import annotations

from functools import cache

import sympy as sp

from qcar_sym import derivation as D
from qcar_sym.analysis.lti import linear_model
from qcar_sym.formula.dimensions import format_dimension, term_dimensions
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.symbols import s, signal, sym, t
from qcar_sym.paper import printed as paper
from qcar_sym.paper import routes

from . import GIVEN, NOT_REPRODUCIBLE, Rounds, Same, Spec, Zero, math_text
from .edit_search import column_orders, digit_deletions, overdots, search

ORDER = 10
NB = "01-equations-of-motion.ipynb"
NB2 = "02-modes-and-poles.ipynb"
NB3 = "03-stability-controllability-observability.ipynb"
NB10 = "10-paper-errata.ipynb"


def _fmt(coeffs) -> str:
    return "[" + ", ".join(f"{c:.4g}" for c in coeffs) + "]"


def _dims(expr) -> list[str]:
    return sorted({format_dimension(d) for _, d in term_dimensions(sp.expand(expr))})


def listing_rows(matrix: str) -> tuple[int, ...]:
    """Entries per row of a MATLAB matrix literal ``[a b; c d]`` as typed.

    Parameters
    ----------
    matrix : str
        A MATLAB matrix literal as printed.
    """
    return tuple(len(r.split()) for r in matrix.strip().strip("[]").split(";"))


def _edits(tokens: list[str]):
    """Every single-token edit of a token list: (description, edited tokens)."""
    for i, tok in enumerate(tokens):
        yield f"delete '{tok}' (token {i + 1})", tokens[:i] + tokens[i + 1 :]
    for i in range(len(tokens) + 1):
        for new in ("0", ";"):
            yield f"insert '{new}' before token {i + 1}", tokens[:i] + [new] + tokens[i:]


def matrix_edits(matrix: str, expected: tuple[int, ...], most: int = 2) -> tuple[str, ...]:
    """The fewest token edits (delete a token, insert a 0 or a row break) that make a MATLAB
    matrix literal have ``expected`` entries per row, found by search (empty: none within ``most``).

    Parameters
    ----------
    matrix : str
        A MATLAB matrix literal as printed.
    expected : tuple of int
        Entries per row wanted.
    most : int
        Most edits tried.
    """
    start = matrix.strip().strip("[]").replace(";", " ; ").split()
    level = [((), start)]
    for _ in range(most):
        level = [(done + (what,), t) for done, toks in level for what, t in _edits(toks)]
        hits = [done for done, t in level if listing_rows("[" + " ".join(t) + "]") == expected]
        if hits:
            return hits[0]
    return ()


def matrix_search(matrix: str, expected: str, most: int = 2) -> dict:
    """Every sequence of up to ``most`` token edits (delete a token, insert a ``0`` or a row break) of a
    printed MATLAB matrix literal, kept when the edited literal IS ``expected`` (same entries, same rows).

    Returns ``tried`` (distinct edited literals), ``hits`` (the distinct literals equal to ``expected``, at
    the fewest edits, each with the first edit sequence found) and ``edit`` (that sequence, or ``()``).

    Parameters
    ----------
    matrix : str
        A MATLAB matrix literal as printed.
    expected : str
        The literal the printout needs, e.g. ``"[1 0 0 0; 0 1 0 0]"``.
    most : int
        Most edits tried.

    Examples
    --------
    >>> r = matrix_search("[1 0 0; 0 1 0 0]", "[1 0 0 0; 0 1 0 0]")
    >>> r["edit"], len(r["hits"])
    (("insert '0' before token 2",), 1)
    """
    norm = lambda toks: " ".join(toks).replace(" ; ", ";")  # noqa: E731
    want = norm(expected.strip().strip("[]").replace(";", " ; ").split())
    start = matrix.strip().strip("[]").replace(";", " ; ").split()
    level, seen = [((), start)], {norm(start)}
    for _ in range(most):
        nxt = [(done + (what,), toks) for done, old in level for what, toks in _edits(old)]
        level = []
        for done, toks in nxt:
            if norm(toks) not in seen:
                seen.add(norm(toks))
                level.append((done, toks))
        hits = [done for done, toks in level if norm(toks) == want]
        if hits:
            return {"tried": len(seen) - 1, "hits": hits, "edit": hits[0]}
    return {"tried": len(seen) - 1, "hits": [], "edit": ()}


def token_edit_classes(edits) -> list[tuple[str, str]]:
    """``(class, description)`` of each token edit of :func:`matrix_edits` (a ``0`` is a digit, a
    ``;`` a separator).

    Parameters
    ----------
    edits : sequence of str
        Edits found by :func:`matrix_edits`.
    """
    return [("digit" if "'0'" in e else "separator", e) for e in edits]


def _digit_search(printed, derived):
    """Every one-digit deletion of every symbol name of ``printed`` that names another symbol:
    the ones whose substitution makes ``printed`` equal ``derived``."""
    known = {str(x): x for x in derived.free_symbols | printed.free_symbols}
    cands = [
        (what, printed.subs(x, known[new]))
        for x in sorted(printed.free_symbols, key=str)
        for what, new in digit_deletions(str(x))
        if new in known
    ]
    return search("digit", cands, lambda e: (e - derived).applyfunc(sp.expand).is_zero_matrix)


@cache
def _ctx() -> dict:
    car = QuarterCar.paper()
    eom = D.equations_of_motion()
    M, C, K, E = D.mck()
    A, B = D.state_space()
    Z, _ = D.laplace_matrix()
    num_zr, den = D.transfer_function("zk/zr")
    return dict(car=car, eom=eom, M=M, C=C, K=K, E=E, A=A, B=B, Z=Z, num_zr=num_zr, den=den)


def _p():
    return tuple(sym(n) for n in ("m1", "m2", "cs", "k1", "k2"))


def _tab1():
    car = _ctx()["car"]
    return dict(
        value=tuple(car.as_dict().values()), ours=", ".join(f"{n}={v:g}" for n, v in car.as_dict().items())
    )


def _cs_label():
    m1, m2, cs, k1, k2 = _p()
    dim = format_dimension(term_dimensions(cs)[0][1])
    return dict(value=dim, ours=f"cs has dimension {dim}")


def _eq1(i):
    def f():
        d = paper.eq1()[i] - _ctx()["eom"][i]
        d = sp.factor(d) if i == 0 else sp.simplify(d)
        return dict(value=d, ours=f"printed - derived = {math_text(d)}")

    return f


def _eq2():
    c = _ctx()
    fa, zr = signal("fa"), signal("zr")
    derived = c["E"] * sp.Matrix([fa, zr])
    d = paper.eq2_forcing() - derived  # judged by Zero (is_zero)
    return dict(value=d, derived=derived, ours=f"right side {list(derived)}")


def _mat(i, name):
    def f():
        printed = paper.eq3_5()[i]
        d = printed - _ctx()[name]  # judged by Zero (is_zero)
        found = _digit_search(printed, _ctx()[name])
        return dict(value=d, printed=printed, found=found, ours=math_text(_ctx()[name]))

    return f


def _eq6():
    road = _ctx()["E"][:, 1]
    return dict(value=paper.eq6_road() - road, ours=math_text(road))


def _eq7():
    A_, B_, v = sp.symbols("A B v", commutative=False)
    lam = sp.Symbol("lambda")
    z = v * sp.exp(lam * t)
    printed = A_ * z - B_ * z  # eq. 7 as printed in our copy: A z - B z
    want = (A_ - lam * B_) * v  # eq. 9
    found = search("overdot", overdots(printed), lambda e: sp.expand(e * sp.exp(-lam * t) - want) == 0)
    d_printed = sp.expand(printed * sp.exp(-lam * t) - want)
    return dict(value=d_printed, found=found, ours="A x = B x' with x = (z, z')")


def _state_definition(name: str, ours: str):
    """Eq. 20's ``x_i = x_(i+2)`` as printed in our copy, ``name - name'`` (the derivation: row i of
    A is ``x_i' = x_(i+2)``, so ``x_i' - x_(i+2) = 0`` identically), and the overdot search."""

    def f():
        z = signal(name)
        printed = z - sp.diff(z, t)
        found = search("overdot", overdots(printed), lambda e: sp.simplify(e) == 0)
        return dict(value=printed, found=found, ours=ours)

    return f


def _first_form(i: int):
    """Eq. 21's printed x3' (``i = 0``) or x4' (``i = 1``), the derived one, and the overdot search."""
    printed = paper.eq21_first_form()[i]
    derived = sp.solve(_ctx()["eom"][i], sp.diff(signal(("zk", "zp")[i]), (t, 2)))[0]
    return printed, derived, search("overdot", overdots(printed), lambda e: sp.simplify(e - derived) == 0)


def _eq21():
    x3p, derived, found = _first_form(0)
    dims = _dims(sp.diff(x3p, signal("zk")))
    return dict(value=x3p - derived, found=found, dims=dims, ours=f"d(x3')/d(zk) printed mixes {dims}")


def _eq22():
    A, B = _ctx()["A"], _ctx()["B"]
    x = sp.Matrix(sp.symbols("x1:5"))
    u = sp.Matrix(sp.symbols("fa zr"))
    derived = (A[3, :] * x + B[3, :] * u)[0]
    return dict(value=paper.eq22() - derived, ours=f"{list(A[3, :])} + {list(B[3, :])}")


def _eq23():
    Z = _ctx()["Z"]
    x1, x2, xr = sp.symbols("x1 x2 xr")
    k2 = sym("k2")
    derived = Z * sp.Matrix([x1, x2]) - sp.Matrix([0, k2 * xr])
    printed = sp.Matrix(paper.eq23())
    return dict(value=(printed - derived).applyfunc(sp.expand), ours=math_text(Z))


def _eq24():
    Z = _ctx()["Z"]
    Zp, _ = paper.eq24()
    found = search("column order", column_orders(Zp), lambda e: (e - Z).applyfunc(sp.expand).is_zero_matrix)
    return dict(value=(Zp - Z).applyfunc(sp.expand), found=found, ours=math_text(Z))


def _eq25():
    c = _ctx()
    derived = c["num_zr"].as_expr() / c["den"].as_expr()
    return dict(
        value=paper.eq25() - derived,
        ours=f"{math_text(sp.factor(c['num_zr'].as_expr()))}/({math_text(c['den'].as_expr())})",
    )


def _eq25_label():
    Z = _ctx()["Z"]
    x1, x2, xr = sp.symbols("x1 x2 xr")
    sol = sp.solve(list(Z * sp.Matrix([x1, x2]) - sp.Matrix([0, sym("k2") * xr])), [x1, x2])
    x1_over_x2 = sp.factor(sp.cancel(sol[x1] / sol[x2]))
    return dict(
        value=paper.eq25() - x1_over_x2,
        x1_over_x2=x1_over_x2,
        ours="x1(s)/xr(s) = zk/zr",
    )


def _num_at_tab1():
    return linear_model(_ctx()["car"]).transfer_function("zk/zr")


def _sec6_num():
    m1, m2, cs, k1, k2 = _p()
    num_n, _ = _num_at_tab1()
    return dict(
        value=tuple(num_n),
        typed=_dims(k2 * k1 * cs),
        right=_dims(_ctx()["den"].coeff_monomial(s)),
        ours=_fmt(num_n),
    )


def _sec6_den():
    _, den_n = _num_at_tab1()
    return dict(value=tuple(den_n), ours=_fmt(den_n))


def _sec6_laplace():
    tab = {sym(k): v for k, v in paper.TAB1.items()}
    lap = sp.Poly(sp.expand(paper.sec6_laplace_denominator().subs(tab)), s)
    powers = sorted(paper.SEC6_LAPLACE_DEN, reverse=True)
    coeffs = tuple(float(lap.coeff_monomial(s**k)) for k in powers)
    _, den_n = _num_at_tab1()
    return dict(
        value=coeffs,
        powers=powers,
        degree=lap.degree(),
        right=tuple(den_n),
        ours=math_text(sp.nsimplify(lap.as_expr())),
    )


def _ssdata():
    Am, _, Cm, _ = routes.matlab_ssdata(paper.SEC6_MATLAB_TF["num"], paper.SEC6_MATLAB_TF["den"])
    return dict(value=(*Am[0], *Cm[0]), ours=f"A(1,:) = {_fmt(Am[0])}, C = {_fmt(Cm[0])}")


def _sec5_tf():
    car = _ctx()["car"]
    n_k, dn = linear_model(car).transfer_function("zk/fa")
    n_p, _ = linear_model(car).transfer_function("zp/fa")
    # the exact zeros (MATLAB's e-16/e-17 round-off) are not compared
    value = (n_k[0] / dn[0], n_k[2] / dn[0], n_p[0] / dn[0], *(dn / dn[0]))
    return dict(value=value, ours=f"{_fmt(n_k / dn[0])}, {_fmt(n_p / dn[0])} / {_fmt(dn / dn[0])}")


def _sec5_listing():
    rows = listing_rows(paper.SEC5_LISTING_C)
    found = matrix_search(paper.SEC5_LISTING_C, paper.SEC3_LISTING_C)
    return dict(
        value=rows,
        sec3=listing_rows(paper.SEC3_LISTING_C),
        edit=found["edit"],
        found=found,
        ours=f"entries per row {list(rows)}",
    )


def _line_break_edit(line: str, displayed: str, other: str) -> dict:
    """Search every single line break inserted into ``line`` for one that makes the listing
    assign ``displayed`` (``X=...`` after the break) with the line before it equal to ``other``."""
    found = [
        i for i in range(1, len(line)) if line[i:].startswith(displayed + "=") and line[:i].strip() == other
    ]
    return {
        "value": bool(found),
        "tried": len(line) - 1,
        "at": found,
        "ours": f"line break after '{line[: found[0]]}'" if found else "no single line break",
    }


def _numbering():
    printed = tuple(paper.EQUATION_NUMBERS)
    missing = sorted(set(range(1, max(printed) + 1)) - set(printed))
    return dict(value=printed, missing=missing, ours=f"missing {missing}" if missing else "consecutive")


def _intro_optimised():
    listed = dict(
        kv.split("=") for kv in paper.SEC3_LISTING_PARAMETERS.replace(" ", "").strip(";").split(";")
    )
    used = {k: float(v) for k, v in listed.items()}
    return dict(value=used == paper.TAB1, used=used, ours="sec. 3 uses Tab. 1 (the original car)")


_SF = paper.SEC6_MATLAB_TF
_tf = paper.SEC5_TF_FA
_SEC5_PRINTED = (
    paper.matlab_short(_tf["zk/fa"][0]),
    paper.matlab_short(_tf["zk/fa"][2]),
    paper.matlab_short(_tf["zp/fa"][0]),
    *(paper.matlab_short(x) for x in _tf["den"]),
)


def _poly(coeffs) -> str:
    """A printed polynomial in s, descending powers, MATLAB's 4 significant digits."""
    n = len(coeffs) - 1
    return "(" + " + ".join(f"{paper.matlab_short(c)} s^{n - i}" for i, c in enumerate(coeffs)) + ")"


def specs() -> list[Spec]:
    tab1 = paper.TAB1
    label, unit = paper.TAB1_LABELS["cs"]
    return [
        Spec(
            "intro-natural-frequencies",
            "sec. 1",
            "natural frequencies compared 'for the optimised model'",
            paper.INTRO_NATURAL_FREQUENCIES,
            _intro_optimised,
            Same(False),
            "The natural frequencies of sec. 3 are those of the optimised model.",
            lambda c: (
                "Sec. 3's listing uses "
                + ", ".join(f"{k}={v:g}" for k, v in c["used"].items())
                + ", which is Tab. 1 (the original car), not an optimised design of Tab. 3."
            ),
            f"{NB2} sec. 1",
            checks="statements",
        ),
        Spec(
            "tab1",
            "Tab. 1",
            "parameters (SI)",
            ", ".join(f"{k}={v:g}" for k, v in tab1.items()),
            _tab1,
            Same(tuple(tab1.values())),
            "QuarterCar.paper() is Tab. 1 in SI units, used as printed.",
            "QuarterCar.paper() differs from Tab. 1.",
            f"{NB} sec. 1",
            on_hold=GIVEN,
            on_fail=NOT_REPRODUCIBLE,
        ),
        Spec(
            "tab1-cs-label",
            "Tab. 1",
            "description of cs",
            f"cs: {label}, {tab1['cs']:g} {unit}",
            _cs_label,
            Same("1"),
            "cs is dimensionless, a ratio.",
            lambda c: (
                f"Tab. 1 calls cs a '{label}' (a ratio is dimensionless) but gives it the unit {unit}: cs is a "
                f"damping coefficient of dimension {c['value']}."
            ),
            f"{NB} sec. 1",
            checks="statements",
            notation=True,
        ),
        Spec(
            "eq1-body",
            "eq. 1",
            "body equation of motion",
            "m1 zk'' = fa - k1(zk - zp) - cs(zp' - zk')",
            _eq1(0),
            Zero(),
            "Identical to the derived body equation.",
            lambda c: (
                f"The damper term has the wrong sign: printed - derived = {math_text(c['value'])}; Lagrange and Newton "
                "both give -cs(zk' - zp')."
            ),
            f"{NB} sec. 3",
            checks="formula",
        ),
        Spec(
            "eq1-wheel",
            "eq. 1",
            "wheel equation of motion",
            "m2 zp'' = -fa + k1(zk - zp) + cs(zk' - zp') - k2(zp - zr)",
            _eq1(1),
            Zero(),
            "Identical to the derived wheel equation.",
            lambda c: f"Differs from the derived wheel equation by {math_text(c['value'])}.",
            f"{NB} sec. 3",
            checks="formula",
        ),
        Spec(
            "eq2",
            "eq. 2",
            "matrix form M z'' + C z' + K z = fa",
            "M z'' + C z' + K z = fa",
            _eq2,
            Zero(),
            "The right side is fa in both rows, as derived.",
            lambda c: (
                f"The right side is {list(c['derived'])}, not fa in both rows: the actuator acts on the two "
                "masses with opposite signs, and the road input (eq. 6) is missing."
            ),
            f"{NB} sec. 4",
            checks="formula",
        ),
        Spec(
            "eq3",
            "eq. 3",
            "mass matrix",
            "diag[mk, mp]",
            _mat(0, "M"),
            Zero(),
            "Equals the derived M (mk, mp are the paper's other names for m1, m2).",
            lambda c: f"Differs from the derived M by {math_text(c['value'])}.",
            f"{NB} sec. 4",
            checks="formula",
        ),
        Spec(
            "eq4",
            "eq. 4",
            "damping matrix",
            "[cs -cs; -cs cs]",
            _mat(1, "C"),
            Zero(),
            "Equals the derived C (the Jacobian of the damper forces).",
            lambda c: f"Differs from the derived C by {math_text(c['value'])}.",
            f"{NB} sec. 4",
            checks="formula",
        ),
        Spec(
            "eq5",
            "eq. 5",
            "stiffness matrix",
            "[k1 -k1; -k1 k1 + k21]",
            _mat(2, "K"),
            Zero(),
            "Equals the derived K.",
            lambda c: (
                f"As printed in our copy K(2,2) is k1 + k21 (printed - derived = {math_text(c['value'][1, 1])}); "
                f"deleting one digit of a symbol name, {c['found'].text()} (eq. 6 prints k1 + k2)."
            ),
            f"{NB} sec. 4",
            checks="formula",
        ),
        Spec(
            "eq6",
            "eq. 6",
            "second-order matrix form with road input",
            "... - [0; k2] zr = 0",
            _eq6,
            Zero(),
            "The road enters the wheel row through k2, as derived.",
            lambda c: f"The road column differs from the derived one by {math_text(c['value'])}.",
            f"{NB} sec. 4",
            checks="formula",
        ),
        Spec(
            "eq7",
            "eq. 7",
            "first-order form for free vibration",
            "A z - B z = 0",
            _eq7,
            Zero(),
            "With z = v exp(lambda t) it gives eq. 9.",
            lambda c: (
                "As printed in our copy both terms multiply z, and z = v exp(lambda t) gives "
                f"(A - B) v, not eq. 9 (difference {math_text(c['value'])}); putting overdots on its terms, "
                f"{c['found'].text()}: a lost overdot."
            ),
            f"{NB2} sec. 4",
            checks="formula",
        ),
        Spec(
            "eq20",
            "eq. 20",
            "state definition",
            "dzk/dt = x1 = x3",
            _state_definition("zk", "x1' = x3, x2' = x4"),
            Zero(),
            "x1 = x3 holds.",
            lambda c: (
                f"As printed in our copy x1 = x3 equates zk and zk' (x1 - x3 = {math_text(c['value'])}); row 1 of the "
                f"derived A is x1' = x3: putting overdots on the terms of x1 - x3, {c['found'].text()}."
            ),
            f"{NB} sec. 5",
            checks="formula",
        ),
        Spec(
            "eq21",
            "eq. 21",
            "x3' first form",
            "... - cs/mk zk + cs/mk zp",
            _eq21,
            Zero(),
            "Equals the derived x3'.",
            lambda c: (
                f"As printed in our copy the damper terms multiply zk, zp (d(x3')/d(zk) mixes {c['dims']}); "
                f"putting overdots on one or two of its terms, {c['found'].text()}: lost overdots."
            ),
            f"{NB} sec. 5",
            checks="formula",
        ),
        Spec(
            "eq22",
            "eq. 22",
            "x4' in states",
            "x4' = -fa/mp + k1/mp x1 - (k2+k1)/mp x2 + cs/mp x3 - cs/mp x4 + k2/mp zr",
            _eq22,
            Zero(),
            "Equals row 4 of the derived A and B.",
            lambda c: f"Differs from row 4 of the derived A, B by {math_text(c['value'])}.",
            f"{NB} sec. 5",
            checks="formula",
        ),
        Spec(
            "sec5-tf",
            "sec. 5",
            "tf(sys) of the fa input, monic",
            ", ".join(_poly(_tf[k]) for k in ("zk/fa", "zp/fa")) + " / " + _poly(_tf["den"]),
            _sec5_tf,
            Rounds(_SEC5_PRINTED),
            "Agrees to the printed digits; the e-16/e-17 terms are MATLAB round-off of exact zeros.",
            "Differs from the derived zk/fa, zp/fa.",
            f"{NB} sec. 9",
            checks="listing",
        ),
        Spec(
            "sec5-C-listing",
            "sec. 5",
            "output matrix C typed in the sec. 5 listing",
            paper.SEC5_LISTING_C,
            _sec5_listing,
            Same((4, 4)),
            "Two rows of four entries.",
            lambda c: (
                f"As printed in our copy rows of {' and '.join(map(str, c['value']))} entries, which MATLAB rejects; "
                f"of the {c['found']['tried']} distinct literals at most {len(c['edit'])} token edit(s) make, "
                f"{len(c['found']['hits'])} is sec. 3's {paper.SEC3_LISTING_C} (rows of "
                f"{' and '.join(map(str, c['sec3']))}), which the printed tf(sys) needs, reached by "
                f"{len(c['edit'])} edit ({'; '.join(c['edit'])}): a token lost in our copy."
            ),
            f"{NB} sec. 9",
            checks="listing",
            edits=lambda c: token_edit_classes(c["edit"]),
        ),
        Spec(
            "eq23",
            "eq. 23",
            "Laplace transform of the homogeneous equations",
            "m1 s^2 x1 - k1 x2 + k1 x1 - cs s x2 + cs s x1 = 0; ...",
            _eq23,
            Zero(),
            "Both lines equal Z(s) q - [0; k2] xr = 0.",
            lambda c: f"Differs from Z(s) q - [0; k2] xr by {math_text(c['value'])}.",
            f"{NB} sec. 7",
            checks="formula",
        ),
        Spec(
            "eq24",
            "eq. 24",
            "Laplace-domain matrix",
            math_text(paper.eq24()[0]),
            _eq24,
            Zero(),
            "Equals M s^2 + C s + K.",
            lambda c: (
                f"As printed in our copy printed - derived = {math_text(c['value'])}; reordering its rows and "
                f"columns, {c['found'].text()}."
            ),
            f"{NB} sec. 7",
            checks="formula",
        ),
        Spec(
            "eq25",
            "eq. 25",
            "transfer function body/road",
            "k2(k1 + cs s)/(m2 m1 s^4 + (m1+m2) cs s^3 + [k2 m1 + (m1+m2) k1] s^2 + k2 cs s + k2 k1)",
            _eq25,
            Zero(),
            "Symbolically equal to the derived zk/zr.",
            lambda c: f"Differs from the derived zk/zr by {math_text(c['value'])}.",
            f"{NB} sec. 8",
            checks="formula",
        ),
        Spec(
            "eq25-label",
            "eq. 25",
            "what eq. 25 is the ratio of",
            "F(s) = x1(s)/x2(s)",
            _eq25_label,
            Zero(),
            "The expression is x1/x2.",
            lambda c: (
                f"The expression is body over road (x1/xr, eq. 24's xr); x1/x2 is {math_text(c['x1_over_x2'])}: "
                "the label names the wrong ratio, the expression is right."
            ),
            f"{NB} sec. 8",
            checks="statements",
            notation=True,
        ),
        Spec(
            "sec6-num",
            "sec. 6",
            "MATLAB numerator of eq. 25 at Tab. 1",
            " s + ".join(paper.matlab_short(x) for x in _SF["num"]),
            _sec6_num,
            Rounds(tuple(paper.matlab_short(x) for x in _SF["num"])),
            "The listing's numerator is eq. 25's at Tab. 1.",
            lambda c: (
                f"The listing types [{' '.join(_SF['num_code'])}] for [k2*cs k2*k1]; k2 k1 cs has {c['typed']} "
                f"where {c['right']} is required."
            ),
            f"{NB} sec. 9",
            checks="listing",
        ),
        Spec(
            "sec6-den",
            "sec. 6",
            "MATLAB denominator at Tab. 1",
            " + ".join(paper.matlab_short(x) for x in _SF["den"]),
            _sec6_den,
            Rounds(tuple(paper.matlab_short(x) for x in _SF["den"])),
            lambda c: (
                f"Rounds to the printed 4 significant digits ({c['value'][2]:.0f} prints as "
                f"{paper.matlab_short(_SF['den'][2])})."
            ),
            "Differs from eq. 25's denominator at Tab. 1.",
            f"{NB} sec. 9",
            checks="listing",
        ),
        Spec(
            "sec6-laplace",
            "sec. 6",
            "laplace(F) printout",
            " + ".join(f"{v} s^{k}" for k, v in paper.SEC6_LAPLACE_DEN.items()),
            _sec6_laplace,
            Rounds(tuple(paper.SEC6_LAPLACE_DEN.values())),
            "The printout expands the listing's F.",
            lambda c: (
                f"The listing's parenthesis closes after the s^2 coefficient, giving a degree-{c['degree']} "
                f"denominator (eq. 25 has degree 4); even so its s^1 and s^0 coefficients are {c['value'][-2]:.3g} and "
                f"{c['value'][-1]:.3g}, the printout {float(paper.SEC6_LAPLACE_DEN[1]):.3g} and "
                f"{float(paper.SEC6_LAPLACE_DEN[0]):.3g}."
            ),
            f"{NB} sec. 9",
            checks="listing",
        ),
        Spec(
            "sec6-names",
            "sec. 6",
            "variable assigned and displayed in the tf listing",
            f"{paper.SEC6_LISTING_NAMES['assigned']}=tf(...); >> {paper.SEC6_LISTING_NAMES['displayed']}",
            lambda: _line_break_edit(
                paper.SEC6_SYMS_LINE, paper.SEC6_LISTING_NAMES["displayed"], paper.SEC6_SECOND_SYMS
            ),
            Same(False),
            "The listing displays the variable it assigns.",
            lambda c: (
                f"As printed in our copy the listing assigns {paper.SEC6_LISTING_NAMES['assigned']} and displays "
                f"{paper.SEC6_LISTING_NAMES['displayed']}; of the {c['tried']} single line breaks one can insert "
                f"into '{paper.SEC6_SYMS_LINE}', the one after '{paper.SEC6_SYMS_LINE[: c['at'][0]]}' gives "
                f"'{paper.SEC6_SECOND_SYMS}' / 'F=tf(', the second listing's own 'syms t s' line: a lost line "
                "break (reading the text as typed, F would be undefined)."
            ),
            f"{NB} sec. 9",
            checks="listing",
            edits=lambda c: [("line break", f"after '{paper.SEC6_SYMS_LINE[:a]}'") for a in c["at"][:1]],
            basis="reading",
        ),
        Spec(
            "sec6-ssdata",
            "sec. 6",
            "ssdata(G): A row 1 and C",
            f"A(1,:) = [{' '.join(paper.SEC6_SSDATA['A0'])}], C = [{' '.join(paper.SEC6_SSDATA['C'])}]",
            _ssdata,
            Rounds((*paper.SEC6_SSDATA["A0"], *paper.SEC6_SSDATA["C"])),
            "Checks consistency with the listing, not the model: MATLAB's balanced companion realisation of the "
            "typed num/den (with the wrong numerator) reproduces the printout.",
            "The printout is not MATLAB's realisation of the typed num/den.",
            f"{NB3} sec. 6",
            checks="listing",
        ),
        Spec(
            "numbering",
            "sec. 3",
            "equation numbers",
            ", ".join(map(str, paper.EQUATION_NUMBERS)),
            _numbering,
            Same(tuple(range(1, max(paper.EQUATION_NUMBERS) + 1))),
            "Consecutive.",
            lambda c: f"As printed in our copy there is no eq. {' or eq. '.join(map(str, c['missing']))}.",
            f"{NB10} sec. 5",
            checks="statements",
            edits=lambda c: [("equation label", f"({n}) lost") for n in c["missing"]],
        ),
    ]
