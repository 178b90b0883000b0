"""What the paper prints, transcribed verbatim (data only, never used to compute).

Each item names its place in the paper.  Expressions are built in the paper's own
form (including its errors) so that notebooks and tests can compare them with the
derivation symbolically.  Numbers are as printed (4-5 significant digits).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from qcar_sym.models.symbols import s, signal, sym, t

__all__ = [
    "EQ34",
    "FIG9_DEFL_AT_REST",
    "EQUATION_NUMBERS",
    "SEC4_K",
    "SEC12_UNIVERSES",
    "TAB1_LABELS",
    "eq2_forcing",
    "eq22",
    "eq23",
    "eq3_5",
    "eq6_road",
    "matlab_short",
    "SEC3_MODE_SHAPES",
    "SEC3_NATURAL_FREQUENCIES",
    "SEC5_TF_FA",
    "SEC6_MATLAB_TF",
    "TAB1",
    "TAB2_POLES",
    "eq1",
    "eq21_first_form",
    "eq24",
    "eq25",
    "sec6_laplace_denominator",
]

#: Tab. 1 (SI).
TAB1 = {"m1": 200.0, "m2": 33.0, "cs": 1600.0, "k1": 9000.0, "k2": 200000.0}
#: Tab. 1 descriptions and units as printed.
TAB1_LABELS = {
    "m1": ("Body mass", "kg"),
    "m2": ("Wheel mass", "kg"),
    "cs": ("Damping ratio", "Ns/m"),
    "k1": ("Spring constant", "N/m"),
    "k2": ("Spring constant", "N/m"),
}
#: Equation numbers as printed, in order (the paper's numbering).
EQUATION_NUMBERS = (*range(1, 13), *range(14, 18), *range(19, 36))  # as printed: 1-12, 14-17, 19-35
#: sec. 1: what the natural frequencies are computed for; sec. 3 listing's parameters.
INTRO_NATURAL_FREQUENCIES = (
    "comparison of the natural frequencies which have been obtained for the optimised model with the "
    "natural frequencies defined by the laws of the vibration theory"
)
SEC3_LISTING_PARAMETERS = "m1=200; m2=33; cs=1600; k1=9000; k2=200000;"

#: Tab. 2 and the three MATLAB approaches of sec. 3 (rad/s).
TAB2_POLES = (-24.3582 + 73.2172j, -24.3582 - 73.2172j, -3.8842 + 5.5424j, -3.8842 - 5.5424j)
#: sec. 3, ``w = sqrt(lamda)`` (rad/s).
SEC3_NATURAL_FREQUENCIES = (6.5612, 79.5945)
#: sec. 3, MATLAB ``u`` (columns = modes, MATLAB's sign choice).
SEC3_MODE_SHAPES = ((-0.0707, -0.0012), (-0.0031, 0.1741))
#: sec. 3, first approach: ``C = conv(a, b)`` (x 1e9), ``e = conv(d, d)``, ``f`` (x 1e9).
SEC3_CONV = {
    "C": ("0.0000", "0.0004", "0.0447", "0.3488", "1.8810"),
    "e": ("2560000", "28800000", "81000000"),
    "f": ("0.0000", "0.0004", "0.0421", "0.3200", "1.8000"),
}
#: sec. 3, second approach: ``[r, p, k] = residue(num, den)``.
SEC3_RESIDUE = {
    "r": (-7.1146 - 15.0873j, -7.1146 + 15.0873j, 0.0009 + 0.0011j, 0.0009 - 0.0011j),
    "p": (-24.3582 + 73.2172j, -24.3582 - 73.2172j, -3.8842 + 5.5424j, -3.8842 - 5.5424j),
    "k": (0.0050, -0.3127),
}
#: sec. 3, third approach: ``[v, s] = eig(A, B)`` (columns = eigenvectors, as printed).
SEC3_EIG_V = (
    (-0.0011 + 0.0008j, -0.0011 - 0.0008j, -0.0991 - 0.0395j, -0.0991 + 0.0395j),
    (-0.0042 - 0.0120j, -0.0042 + 0.0120j, -0.0002 - 0.0049j, -0.0002 + 0.0049j),
    (-0.0317 - 0.0984j, -0.0317 + 0.0984j, -0.6039 - 0.3961j, -0.6039 + 0.3961j),
    (0.9834 - 0.0166j, 0.9834 + 0.0166j, 0.0264 + 0.0200j, 0.0264 - 0.0200j),
)
SEC3_EIG_S = (-24.3582 + 73.2172j, -24.3582 - 73.2172j, -3.8842 + 5.5424j, -3.8842 - 5.5424j)
#: eq. 10-17 as printed (strings keep the printed digits).
EQ10_17 = {
    "eq10_zeta1": "0.592",
    "eq10_zeta2": "0.306",
    "eq10_wd1": "5.28792",
    "eq11_re1": "-3.8842",
    "eq11_re2": "-24.3582",
    "eq12_wn1": "6.5612",
    "eq12_wn2": "79.602",
    "eq14_f1": "1.04425",
    "eq14_f2": "12.66786",
    "eq15_wn1": "6.708",
    "eq15_wn2": "77.845",
    "eq15_wn2_formula": "sqrt(k2/m1)",
    "eq15_wn2_evaluated": ("200000", "33"),
    "eq16_zeta1": "0.5963",
    "eq16_zeta2": "0.3113996",
    "eq17_f1": "1.0676",
    "eq17_f2": "12.389",
}
#: sec. 4 text and listing: "Matrix A must be definite"; eq. 19 ``A Q + Q A^T = -C``; the
#: listing's ``A(3,1)``, ``Q`` and the line computing C; the state-feedback gain K.
SEC4_A_DEFINITE = "Matrix A must be definite"
SEC4_EQ19_SIGN = -1  # eq. 19: A Q + Q A^T = -C
SEC4_LISTING_C_SIGN = +1  # listing: A*Q+Q*transpose(A) (printed as C)
SEC4_LISTING_A31 = "k1/m1"
SEC4_LISTING_Q = "[1 0 0; 0 1 0; 0; 0 0 1 0; 0 0 0 1]"
SEC4_K = ("0.01", "1", "0.01", "0.1")
SEC4_ROOTS_CLAIM = "all real roots of conjugate pairs are negative"
#: sec. 3 (second approach) and sec. 5 listings: the output matrix C as typed.
SEC3_LISTING_C = "[1 0 0 0; 0 1 0 0]"
SEC5_LISTING_C = "[1 0 0; 0 1 0 0]"
#: sec. 9: the observability matrix as printed.
SEC9_QO_FORMULA = "[C, CA, CA^2, ..., CA^(n-1)]^T"
#: sec. 4: ``eig(A - B*K)`` with K = [0.01 1 0.01 0.1], the printed "C" (x 1e3) and "ans".
SEC4 = {
    "closed_loop": (-24.3567 + 73.2176j, -24.3567 - 73.2176j, -3.8842 + 5.5424j, -3.8842 - 5.5424j),
    "C": (
        ("0", "0", "-0.0440", "0.2727"),
        ("0", "0", "0.0450", "-6.3323"),
        ("-0.0440", "0.0450", "-0.0160", "0.0565"),
        ("0.2727", "-6.3323", "0.0565", "-0.0970"),
    ),
    "ans": "7.0942e+10",
}
#: sec. 6 ``ssdata(G)`` and sec. 8-9 ``ctrb``/``obsv`` printouts (ctrb x 1e8, obsv x 1e7).
SEC6_SSDATA = {
    "A0": ("-56.4848", "-99.6686", "-23.6742", "-8.3230"),
    "subdiag": ("64.0000", "32.0000", "16.0000"),
    "B0": "512",
    "C": ("0", "0", "416.1488", "0.0163"),
}
SEC8_QC = (
    ("0.0000", "-0.0003", "-0.0163", "2.5186"),
    ("0", "0.0003", "-0.0185", "-1.0447"),
    ("0", "0", "0.0105", "-0.5923"),
    ("0", "0", "0", "0.1678"),
)
SEC9_QO = (
    ("0", "0", "0.0000", "0.0000"),
    ("0", "0.0013", "0.0000", "0"),
    ("0.0852", "0.0000", "0", "0"),
    ("-4.8140", "-8.4945", "-2.0177", "-0.7093"),
)
#: sec. 5, ``tf(sys)`` of the state space with input fa: numerators (zk, zp) and
#: the common monic denominator, as printed.
SEC5_TF_FA = {
    "zk/fa": (0.005, 7.821e-16, 30.3),
    "zp/fa": (-0.0303, -3.553e-17, 1.699e-16),
    "den": (1.0, 56.48, 6378.0, 4.848e04, 2.727e05),
}
#: sec. 6, MATLAB ``sF = tf([k2*k1*cs k2*k1], [...])`` and its printout.
SEC6_MATLAB_TF = {
    "num_code": ("k2*k1*cs", "k2*k1"),
    "num": (2.88e12, 1.8e09),
    "den": (6600.0, 372800.0, 4.21e07, 3.2e08, 1.8e09),
}
#: sec. 6: the variable the listing assigns (``sF=tf(...)``) and the one it displays (``>> F``).
SEC6_LISTING_NAMES = {"assigned": "sF", "displayed": "F"}
#: sec. 6: the first listing's line as our copy runs it together, and the second listing's syms line.
SEC6_SYMS_LINE = "syms t sF=tf("
SEC6_SECOND_SYMS = "syms t s"
#: sec. 6 ``laplace(F)`` printout: denominator coefficients by power of s, as printed.
SEC6_LAPLACE_DEN = {6: "6600", 5: "372800", 2: "42097000", 1: "32000000", 0: "180000000"}
#: sec. 12, eq. 35 legend: universes (lo, hi) of zb - zt, zb', zb'' and fa.
#: sec. 12: the linguistic labels listed for the membership functions.
SEC12_LABELS = ("NV", "NB", "NM", "NS", "N", "ZE", "P", "PS", "PM", "PB", "PV")
#: sec. 12: input order of the eq. 35 legend (A_i, B_i, C_i) and of Fig. 9's columns.
EQ35_LEGEND_ORDER = ("defl", "vel", "acc")
FIG9_COLUMN_ORDER = ("acc", "vel", "defl")
#: sec. 12-13: the FLC claims (Fig. 19 and the conclusions).
SEC13_FLC_CLAIMS = {
    "acceleration": "Active suspension systems using FL Controllers can reduce vertical accelerations, as shown in Fig. 19",
    "road_holding": "the main properties; ride comfort and road holding were achieved",
}
#: sec. 12, eq. 34: the defuzzification as printed in our copy (integration domains "a" and "f_a").
EQ34 = "f_a = int_a f* mu_D(f) df / int_{f_a} mu_D(f) df"
#: sec. 12, Fig. 9: consequents of zk' - zp' = P / N at zk'' = ZE, zk' = ZE (rows 4 and 6 of the table).
FIG9_DEFL_AT_REST = ("PS", "NS")
SEC12_UNIVERSES = {"defl": ("-1", "1"), "vel": ("-1", "1"), "acc": ("-4", "4"), "fa": ("-4000", "4000")}


def matlab_short(x: float) -> str:
    """A printed MATLAB number as text with its printed digits (``tf`` displays 4 significant).

    Parameters
    ----------
    x : float
    """
    return f"{x:.4g}"


def _p():
    return tuple(sym(n) for n in ("m1", "m2", "cs", "k1", "k2"))


@cache
def eq1() -> tuple[sp.Expr, sp.Expr]:
    """Eq. 1 as printed, as residuals ``lhs - rhs`` (body, wheel)."""
    m1, m2, cs, k1, k2 = _p()
    zk, zp, zr, fa = (signal(n) for n in ("zk", "zp", "zr", "fa"))
    d = sp.Derivative
    body = m1 * d(zk, (t, 2)) - (fa - k1 * (zk - zp) - cs * (d(zp, t) - d(zk, t)))
    wheel = m2 * d(zp, (t, 2)) - (-fa + k1 * (zk - zp) + cs * (d(zk, t) - d(zp, t)) - k2 * (zp - zr))
    return sp.expand(body.doit()), sp.expand(wheel.doit())


@cache
def eq21_first_form() -> tuple[sp.Expr, sp.Expr]:
    """Eq. 21 as printed in our copy: x3', x4' with positions where velocities belong."""
    m1, m2, cs, k1, k2 = _p()
    zk, zp, zr, fa = (signal(n) for n in ("zk", "zp", "zr", "fa"))
    x3d = fa / m1 - k1 / m1 * zk + k1 / m1 * zp - cs / m1 * zk + cs / m1 * zp
    x4d = -fa / m2 + k1 / m2 * zk - k1 / m2 * zp + cs / m2 * zk - cs / m2 * zp - k2 / m2 * zp + k2 / m2 * zr
    return x3d, x4d


@cache
def eq2_forcing() -> sp.Matrix:
    """Eq. 2 as printed: ``M z'' + C z' + K z = fa`` (the right side, per row)."""
    fa = signal("fa")
    return sp.Matrix([fa, fa])


@cache
def eq3_5() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Eq. 3-5 as printed: M = diag[mk, mp], C, K (with the printed ``k21``)."""
    m1, m2, cs, k1, _ = _p()
    k21 = sp.Symbol("k21", positive=True)
    M = sp.diag(m1, m2)
    C = sp.Matrix([[cs, -cs], [-cs, cs]])
    K = sp.Matrix([[k1, -k1], [-k1, k1 + k21]])
    return M, C, K


@cache
def eq6_road() -> sp.Matrix:
    """Eq. 6: the road column, ``... - [0; k2] zr = 0`` (moved to the right: + [0; k2] zr)."""
    return sp.Matrix([0, sym("k2")])


@cache
def eq22() -> sp.Expr:
    """Eq. 22 as printed: x4' in the states x1..x4, fa and zr."""
    m1, m2, cs, k1, k2 = _p()
    x1, x2, x3, x4 = sp.symbols("x1:5")
    fa, zr = sp.symbols("fa zr")
    return -fa / m2 + k1 / m2 * x1 - (k2 + k1) / m2 * x2 + cs / m2 * x3 - cs / m2 * x4 + k2 / m2 * zr


@cache
def eq23() -> tuple[sp.Expr, sp.Expr]:
    """Eq. 23 as printed (left sides, = 0), in x1(s), x2(s), xr(s)."""
    m1, m2, cs, k1, k2 = _p()
    x1, x2, xr = sp.symbols("x1 x2 xr")
    a = m1 * s**2 * x1 - k1 * x2 + k1 * x1 - cs * s * x2 + cs * s * x1
    b = m2 * s**2 * x2 + k2 * x2 - k2 * xr + k1 * x2 - k1 * x1 + cs * s * x2 - cs * s * x1
    return a, b


@cache
def eq24() -> tuple[sp.Matrix, sp.Matrix]:
    """Eq. 24 as printed: ``Z_paper (x1, x2) + e zr = 0`` (returns Z_paper, e)."""
    m1, m2, cs, k1, k2 = _p()
    Z = sp.Matrix(
        [
            [-(k1 + cs * s), m1 * s**2 + k1 + cs * s],
            [m2 * s**2 + k2 + k1 + cs * s, -(k1 + cs * s)],
        ]
    )
    return Z, sp.Matrix([0, -k2])


@cache
def eq25() -> sp.Expr:
    """Eq. 25 as printed (labelled ``x1(s)/x2(s)`` in the paper)."""
    m1, m2, cs, k1, k2 = _p()
    den = m2 * m1 * s**4 + (m1 + m2) * cs * s**3 + (k2 * m1 + (m1 + m2) * k1) * s**2 + k2 * cs * s + k2 * k1
    return k2 * (k1 + cs * s) / den


@cache
def sec6_laplace_denominator() -> sp.Expr:
    """The denominator of sec. 6's ``F = [k2*(k1+cs*s)]/[(m2*m1*s^4+...))*s^2+k2*cs*s+k2*k1]``.

    As typed in the paper's MATLAB line: the parenthesis closes after the s^2
    coefficient, so the s^4 and s^3 terms are multiplied by s^2 as well.
    """
    m1, m2, cs, k1, k2 = _p()
    return (
        (m2 * m1 * s**4 + (m1 + m2) * cs * s**3 + (k2 * m1 + (m2 + m1) * k1)) * s**2 + k2 * cs * s + k2 * k1
    )


#: sec. 5, eq. 20, second line as printed in our copy: "z_p = x_2, dz_p/dt = x_2 = x_4".
EQ20_ZP = "dzp/dt = x2 = x4"
#: sec. 3, the stiffness literal as typed in the first and the third approach (``k = ...``, ``K = ...``).
SEC3_LISTING_K = "[k1 - k1; -k1 k1 + k2]"
#: sec. 3, third approach: the damping literal as typed.
SEC3_LISTING_C3 = "[cs - cs; -cscs]"
#: sec. 10: the symbol eq. 29 is said to be the RMS of ("the sprung mass acceleration z''_2"), and
#: eq. 32's name for the same quantity.
SEC10_EQ29_SUBJECT = {"text": "sprung mass acceleration", "index": "2", "eq32_index": "k"}
#: Abstract: "for a five chosen design parameters"; sec. 11: "The design variables are m1, m2, Kt, K and C".
ABSTRACT_DESIGN_PARAMETERS = 5
SEC11_DESIGN_VARIABLES = ("m1", "m2", "Kt", "K", "C")


@cache
def eq21_states() -> sp.Expr:
    """Eq. 21, second line ("respectively"): x3' in the states x1..x4 and fa."""
    m1, m2, cs, k1, k2 = _p()
    x1, x2, x3, x4 = sp.symbols("x1:5")
    fa = sp.Symbol("fa")
    return fa / m1 - k1 / m1 * x1 + k1 / m1 * x2 - cs / m1 * x3 + cs / m1 * x4
