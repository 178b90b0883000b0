"""Dimensional analysis of expressions in the paper's symbols (SI base units).

Each symbol has a dimension vector (kg, m, s).  :func:`dimension` returns the
dimension of a monomial; :func:`term_dimensions` those of every additive term,
so a formula whose terms disagree is found mechanically (used for eq. 25, 29-31).
"""

from __future__ import annotations

from fractions import Fraction

import sympy as sp

__all__ = ["BASE", "DIMENSIONS", "dimension", "format_dimension", "is_homogeneous", "term_dimensions"]

BASE = ("kg", "m", "s")
#: (kg, m, s) exponents of each symbol of the table.
DIMENSIONS: dict[str, tuple[int, int, int]] = {
    "m1": (1, 0, 0),
    "m2": (1, 0, 0),
    "cs": (1, 0, -1),  # N s/m
    "k1": (1, 0, -2),  # N/m
    "k2": (1, 0, -2),
    "zk": (0, 1, 0),
    "zp": (0, 1, 0),
    "zr": (0, 1, 0),
    "fa": (1, 1, -2),
    "s": (0, 0, -1),
    "t": (0, 0, 1),
    # road and speed (sec. 10): R in m (the paper prints m^3, see notebook 06), V in m/s,
    # q = pi R V in m^2/s, g in m/s^2
    "R": (0, 1, 0),
    "q": (0, 2, -1),
    "V": (0, 1, -1),
    "g": (0, 1, -2),
}

Dim = tuple[Fraction, Fraction, Fraction]


def _add(a: Dim, b: Dim, k=1) -> Dim:
    return tuple(x + k * y for x, y in zip(a, b, strict=True))


def dimension(monomial: sp.Expr, extra: dict | None = None) -> Dim:
    """Dimension of a product of powers of known symbols (numbers are dimensionless)."""
    table = {**DIMENSIONS, **(extra or {})}
    dim: Dim = (Fraction(0),) * 3
    for base, exp in sp.sympify(monomial).as_powers_dict().items():
        if base.is_number:
            continue
        name = str(base)
        if name not in table:
            raise ValueError(f"no dimension known for symbol {name!r}")
        e = Fraction(str(sp.nsimplify(exp)))
        dim = _add(dim, tuple(Fraction(x) for x in table[name]), e)
    return dim


def term_dimensions(expr: sp.Expr, extra: dict | None = None) -> list[tuple[sp.Expr, Dim]]:
    """Every additive term of the expanded expression with its dimension."""
    terms = sp.Add.make_args(sp.expand(expr))
    return [(term, dimension(term, extra)) for term in terms]


def is_homogeneous(expr: sp.Expr, extra: dict | None = None) -> bool:
    """True when all additive terms have one dimension."""
    return len({d for _, d in term_dimensions(expr, extra)}) <= 1


def format_dimension(dim: Dim) -> str:
    """``(1, 0, -2)`` -> ``"kg s^-2"``; dimensionless -> ``"1"``."""
    parts = []
    for name, e in zip(BASE, dim, strict=True):
        if e == 0:
            continue
        parts.append(name if e == 1 else f"{name}^{e}")
    return " ".join(parts) or "1"
