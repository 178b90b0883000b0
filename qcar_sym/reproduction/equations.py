"""Rows for sec. 2, 5, 6: Tab. 1 and the printed equations (evidence: notebook 01)."""

from __future__ import annotations

import sympy as sp

from .. import derivation as D
from .. import linear, paper
from ..controllability import matlab_ssdata
from ..dimensions import format_dimension, term_dimensions
from ..params import QuarterCar
from ..symbols import s, signal, sym
from . import row, within_printed

ORDER = 10
NB = "01-equations-of-motion.ipynb"


def _fmt(coeffs) -> str:
    return "[" + ", ".join(f"{c:.4g}" for c in coeffs) + "]"


def rows() -> list[dict]:
    car = QuarterCar.paper()
    cs, k1, k2 = (sym(n) for n in ("cs", "k1", "k2"))
    zk = signal("zk")
    eom = D.equations_of_motion()
    printed = paper.eq1()
    d1 = sp.factor(printed[0] - eom[0])
    d2 = sp.simplify(printed[1] - eom[1])
    M, C, K, E = D.mck()
    A, B = D.state_space()
    Z, _ = D.laplace_matrix()
    Zp, e = paper.eq24()
    num_zr, den = D.transfer_function("zk/zr")
    n_k, dn = linear.transfer_function(car, "zk/fa")
    n_p, _ = linear.transfer_function(car, "zp/fa")
    num_n, den_n = linear.transfer_function(car, "zk/zr")
    x3p, _ = paper.eq21_first_form()
    dims21 = sorted({format_dimension(d) for _, d in term_dimensions(sp.expand(sp.diff(x3p, zk)))})
    dim_paper = {format_dimension(d) for _, d in term_dimensions(k2 * k1 * cs)}
    dim_right = {format_dimension(d) for _, d in term_dimensions(den.coeff_monomial(s))}
    lap = sp.Poly(
        sp.expand(paper.sec6_laplace_denominator().subs({sym(k): v for k, v in paper.TAB1.items()})), s
    )
    Am, Bm, Cm, _ = matlab_ssdata(paper.SEC6_MATLAB_TF["num"], paper.SEC6_MATLAB_TF["den"])
    ss_ok = all(within_printed(p_, v) for p_, v in zip(paper.SEC6_SSDATA["A0"], Am[0], strict=True)) and all(
        within_printed(p_, v) for p_, v in zip(paper.SEC6_SSDATA["C"], Cm[0], strict=True)
    )
    sec5_ok = (
        within_printed("0.005", n_k[0] / dn[0])
        and within_printed("30.3", n_k[2] / dn[0])
        and within_printed("-0.0303", n_p[0] / dn[0])
        and all(
            within_printed(p_, v)
            for p_, v in zip(("56.48", "6378", "4.848e04", "2.727e05"), dn[1:] / dn[0], strict=True)
        )
    )
    tab1 = ", ".join(f"{n}={v:g}" for n, v in car.as_dict().items())
    return [
        row(
            "tab1",
            "Tab. 1",
            "parameters (SI)",
            "m1=200, m2=33, cs=1600, k1=9000, k2=200000",
            tab1,
            "reproduced",
            "QuarterCar.paper() is Tab. 1 in SI units; cs is a damping coefficient (N s/m), not a ratio as labelled.",
            f"{NB} sec. 1",
        ),
        row(
            "eq1-body",
            "eq. 1",
            "body equation of motion",
            "m1 zk'' = fa - k1(zk - zp) - cs(zp' - zk')",
            f"printed - derived = {d1}",
            "paper-error",
            "The damper term has the wrong sign: Lagrange and Newton both give -cs(zk' - zp').",
            f"{NB} sec. 3",
        ),
        row(
            "eq1-wheel",
            "eq. 1",
            "wheel equation of motion",
            "m2 zp'' = -fa + k1(zk - zp) + cs(zk' - zp') - k2(zp - zr)",
            f"printed - derived = {d2}",
            "reproduced" if d2 == 0 else "paper-error",
            "Identical to the derived wheel equation.",
            f"{NB} sec. 3",
        ),
        row(
            "eq3",
            "eq. 3",
            "mass matrix",
            "diag[mk, mp]",
            str(M.tolist()),
            "reproduced",
            "mk, mp are the paper's other names for m1, m2.",
            f"{NB} sec. 4",
        ),
        row(
            "eq4",
            "eq. 4",
            "damping matrix",
            "[cs -cs; -cs cs]",
            str(C.tolist()),
            "reproduced",
            "Read off the derived equations as a Jacobian.",
            f"{NB} sec. 4",
        ),
        row(
            "eq5",
            "eq. 5",
            "stiffness matrix",
            "[k1 -k1; -k1 k1 + k21]",
            str(K.tolist()),
            "paper-error",
            "k21 is a typo for k2 (eq. 6 prints k1 + k2).",
            f"{NB} sec. 4",
        ),
        row(
            "eq6",
            "eq. 6",
            "second-order matrix form with road input",
            "... - [0; k2] zr = 0",
            str(E[:, 1].tolist()),
            "reproduced",
            "The road enters the wheel row through k2, as derived.",
            f"{NB} sec. 4",
        ),
        row(
            "eq7",
            "eq. 7",
            "first-order form for free vibration",
            "A z - B z = 0",
            "A x = B x' with x = (z, z') (eq. 9 follows from x = v exp(lambda t))",
            "paper-error",
            "As printed both terms multiply z; the eigenproblem (A - lambda B) v = 0 needs A x - B x' = 0.",
            "02-modes-and-poles.ipynb sec. 4",
        ),
        row(
            "eq20",
            "eq. 20",
            "state definition",
            "dzk/dt = x1 = x3",
            "x1' = x3, x2' = x4",
            "paper-error",
            "x1 = x3 would equate displacement and velocity; the derivative of x1 is x3 (possibly lost overdots).",
            f"{NB} sec. 5",
        ),
        row(
            "eq21",
            "eq. 21",
            "x3' first form",
            "... - cs/mk zk + cs/mk zp",
            f"d(x3')/d(zk) printed mixes {dims21}",
            "paper-error",
            "Damper terms multiply positions instead of velocities; dimensionally inconsistent as printed.",
            f"{NB} sec. 5",
        ),
        row(
            "eq22",
            "eq. 22",
            "x4' in states",
            "x4' = -fa/mp + k1/mp x1 - (k2+k1)/mp x2 + cs/mp x3 - cs/mp x4 + k2/mp zr",
            str(list(A[3, :])) + " + " + str(list(B[3, :])),
            "reproduced",
            "Equals row 4 of the derived A and B.",
            f"{NB} sec. 5",
        ),
        row(
            "sec5-tf",
            "sec. 5",
            "tf(sys) of the fa input, monic",
            "(0.005 s^2 + 7.821e-16 s + 30.3), (-0.0303 s^2 - 3.553e-17 s + 1.699e-16) / (s^4 + 56.48 s^3 + 6378 s^2 + 4.848e04 s + 2.727e05)",
            f"{_fmt(n_k / dn[0])}, {_fmt(n_p / dn[0])} / {_fmt(dn / dn[0])}",
            "reproduced" if sec5_ok else "paper-error",
            "Agrees to the printed digits; the e-16/e-17 terms are MATLAB round-off of exact zeros.",
            f"{NB} sec. 9",
        ),
        row(
            "eq23",
            "eq. 23",
            "Laplace transform of the homogeneous equations",
            "m1 s^2 x1 - k1 x2 + k1 x1 - cs s x2 + cs s x1 = 0; ...",
            str(Z.tolist()),
            "reproduced",
            "Both lines equal Z(s) q = 0 with zr = 0.",
            f"{NB} sec. 7",
        ),
        row(
            "eq24",
            "eq. 24",
            "Laplace-domain matrix",
            str(Zp.tolist()),
            str(Z.tolist()),
            "paper-error",
            "The printed matrix has its two columns swapped; with the columns exchanged it equals M s^2 + C s + K.",
            f"{NB} sec. 7",
        ),
        row(
            "eq25",
            "eq. 25",
            "transfer function body/road",
            "k2(k1 + cs s)/(m2 m1 s^4 + (m1+m2) cs s^3 + [k2 m1 + (m1+m2) k1] s^2 + k2 cs s + k2 k1)",
            f"{sp.factor(num_zr.as_expr())}/({den.as_expr()})",
            "reproduced",
            "Symbolically equal to the derived zk/zr.",
            f"{NB} sec. 8",
        ),
        row(
            "eq25-label",
            "eq. 25",
            "what eq. 25 is the ratio of",
            "F(s) = x1(s)/x2(s)",
            "x1(s)/xr(s) = zk/zr",
            "paper-error",
            "The expression is body over road displacement, not body over wheel.",
            f"{NB} sec. 8",
        ),
        row(
            "sec6-num",
            "sec. 6",
            "MATLAB numerator of eq. 25 at Tab. 1",
            "2.88e12 s + 1.8e09",
            _fmt(num_n),
            "paper-error",
            f"The listing types [k2*k1*cs k2*k1] for [k2*cs k2*k1]; k2 k1 cs has {sorted(dim_paper)} where {sorted(dim_right)} is required.",
            f"{NB} sec. 9",
        ),
        row(
            "sec6-den",
            "sec. 6",
            "MATLAB denominator at Tab. 1",
            "6600 s^4 + 372800 s^3 + 4.21e07 s^2 + 3.2e08 s + 1.8e09",
            _fmt(den_n),
            "reproduced",
            "4.21e07 is 42097000 rounded.",
            f"{NB} sec. 9",
        ),
        row(
            "sec6-laplace",
            "sec. 6",
            "laplace(F) printout",
            "6600 s^6 + 372800 s^5 + 42097000 s^2 + 32000000 s + 180000000",
            str(lap.as_expr()),
            "paper-error",
            "A parenthesis closes after the s^2 coefficient, giving s^6 and s^5 terms; 3.2e7 and 1.8e8 are also a factor 10 low.",
            f"{NB} sec. 9",
        ),
        row(
            "sec6-ssdata",
            "sec. 6",
            "ssdata(G): A row 1 and C",
            "A(1,:) = [-56.4848 -99.6686 -23.6742 -8.3230], C = [0 0 416.1488 0.0163]",
            f"A(1,:) = {_fmt(Am[0])}, C = {_fmt(Cm[0])}",
            "reproduced" if ss_ok else "paper-error",
            "MATLAB's balanced companion realisation of the typed num/den (with 4.21e07 and the wrong numerator).",
            "03-stability-controllability-observability.ipynb sec. 6",
        ),
    ]
