"""What the paper prints, transcribed verbatim (data only, never used to compute).

Each item names its place in the paper.  Expressions are built in the paper's own
form (including its errors) so that notebooks and tests can compare them with the
derivation symbolically.  Numbers are as printed (4-5 significant digits).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from .symbols import s, signal, sym, t

__all__ = [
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
#: Tab. 2 and the three MATLAB approaches of sec. 3 (rad/s).
TAB2_POLES = (-24.3582 + 73.2172j, -24.3582 - 73.2172j, -3.8842 + 5.5424j, -3.8842 - 5.5424j)
#: sec. 3, ``w = sqrt(lamda)`` (rad/s).
SEC3_NATURAL_FREQUENCIES = (6.5612, 79.5945)
#: sec. 3, MATLAB ``u`` (columns = modes, MATLAB's sign choice).
SEC3_MODE_SHAPES = ((-0.0707, -0.0012), (-0.0031, 0.1741))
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
