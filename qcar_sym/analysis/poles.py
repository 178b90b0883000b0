"""Poles of any linear model: the one pole sorter, the one damping record, Hurwitz minors.

Frequencies in rad/s.  :class:`qcar_sym.analysis.lti.LinearModel` reports its poles,
modes and damping with these; the paper's routes (:mod:`qcar_sym.paper.routes`) sort
and pair their poles with them too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "DampingRow",
    "PoleDamping",
    "damping_of_poles",
    "exact_rank",
    "hurwitz_matrix",
    "hurwitz_minors",
    "pair_rank",
    "pole_order",
    "sort_poles",
    "stability_verdict",
]


@dataclass(frozen=True)
class DampingRow:
    """One mode: natural frequency ``wn`` [rad/s], damping ratio ``zeta``, damped ``wd`` [rad/s].

    A complex pair p, p* gives |p|, -Re p/|p|, Im p; an overdamped mode (two real poles
    p1, p2) the equivalent sqrt(p1 p2), -(p1 + p2)/(2 wn) >= 1 and wd = 0.  ``pole``
    [rad/s] is the pole of the pair with Im p > 0, or of an overdamped mode the real
    pole of smaller magnitude.
    """

    mode: int
    wn: float
    zeta: float
    wd: float
    pole: complex


@dataclass(frozen=True)
class PoleDamping:
    """Per pole, as python-control's ``damp`` reports it: wn = |p|, zeta = -Re p / |p|."""

    pole: complex
    wn: float
    zeta: float


def pole_order(p) -> np.ndarray:
    """Indices that sort poles by modulus (rounded to 9 decimals; low mode first), Im p > 0 first.

    Parameters
    ----------
    p : array_like
        Poles [rad/s].

    Examples
    --------
    >>> pole_order([-1 - 2j, -3.0, -1 + 2j]).tolist()
    [2, 0, 1]
    """
    p = np.asarray(p, dtype=complex)
    return np.lexsort((-p.imag, np.round(np.abs(p), 9)))


def sort_poles(p) -> np.ndarray:
    """Poles [rad/s] in the order of :func:`pole_order` (the one pole sorter).

    Parameters
    ----------
    p : array_like
        Poles [rad/s].

    Examples
    --------
    >>> sort_poles([-1 - 2j, -1 + 2j]).tolist()
    [(-1+2j), (-1-2j)]
    """
    p = np.asarray(p, dtype=complex)
    return p[pole_order(p)]


def damping_of_poles(p) -> list[DampingRow]:
    """Modes from poles [rad/s]: complex pairs and size-ordered pairs of real poles, low mode first.

    Parameters
    ----------
    p : array_like
        Poles [rad/s].

    Examples
    --------
    >>> [(r.mode, r.wn, r.zeta, r.wd) for r in damping_of_poles([-3 + 4j, -3 - 4j])]
    [(1, 5.0, 0.6, 4.0)]
    """
    p = np.asarray(p, dtype=complex)
    tol = 1e-9 * max(np.abs(p).max(), 1e-300)
    pairs = [(q, np.conj(q)) for q in p if q.imag > tol]
    real = np.sort(p.real[np.abs(p.imag) <= tol])[::-1]  # -small first
    pairs += [(complex(real[i]), complex(real[i + 1])) for i in range(0, len(real) - 1, 2)]
    rows = []
    for a, b in pairs:
        wn = float(np.sqrt((a * b).real))
        zeta = float(-(a + b).real / (2 * wn)) + 0.0 if wn > 0 else float("nan")  # + 0.0: no -0.0
        rows.append((wn, zeta, float(abs(a.imag)), complex(a)))
    rows.sort(key=lambda r: r[0])
    return [DampingRow(i + 1, *r) for i, r in enumerate(rows)]


def hurwitz_matrix(c) -> np.ndarray:
    """The n x n Hurwitz matrix of the polynomial ``c`` (descending powers, degree n).

    Entry (i, j) (1-based) is ``c[2j - i]`` (zero outside 0..n).

    Parameters
    ----------
    c : sequence of float
        Polynomial coefficients, descending powers.

    Examples
    --------
    >>> hurwitz_matrix([1.0, 2.0, 3.0]).tolist()
    [[2.0, 0.0], [1.0, 3.0]]
    """
    c = np.asarray(c, dtype=float)
    n = len(c) - 1
    H = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            k = 2 * (j + 1) - (i + 1)
            if 0 <= k <= n:
                H[i, j] = c[k]
    return H


def hurwitz_minors(c) -> list[float]:
    """Leading principal minors of the Hurwitz matrix of the polynomial ``c`` (descending, c[0] > 0).

    Computed on the polynomial scaled to a unit root radius, so that the minors are
    of order one; their signs are those of the unscaled minors.

    Parameters
    ----------
    c : sequence of float
        Polynomial coefficients, descending powers.

    Examples
    --------
    >>> [m > 0 for m in hurwitz_minors([1.0, 3.0, 2.0])]
    [True, True]
    """
    c = np.asarray(c, dtype=float)
    n = len(c) - 1
    rho = abs(c[-1] / c[0]) ** (1.0 / n)
    H = hurwitz_matrix(c / c[0] / rho ** np.arange(n + 1))
    return [float(np.linalg.det(H[:k, :k])) for k in range(1, n + 1)]


def _integers(X: np.ndarray) -> list[list[int]]:
    """``X`` times the power of two that makes every entry an integer (floats are dyadic)."""
    ratios = [[float(v).as_integer_ratio() for v in r] for r in np.atleast_2d(X)]
    d = max((q for r in ratios for _, q in r), default=1)
    return [[p * (d // q) for p, q in r] for r in ratios]


def exact_rank(A: np.ndarray, B: np.ndarray) -> int:
    """Exact rank of the controllability matrix of the floats (A, B), in integer arithmetic.

    A and B times powers of two are integer matrices; their Krylov matrix (each block
    scaled by a power of two, which keeps the rank) is eliminated fraction-free (Bareiss).

    Parameters
    ----------
    A : numpy.ndarray
        n x n finite state matrix.
    B : numpy.ndarray
        n x m finite input matrix.

    Examples
    --------
    >>> import numpy as np
    >>> exact_rank(np.array([[0.0, 1.0], [-2e12, -3.0]]), np.array([[0.0], [1.0]]))
    2
    >>> exact_rank(np.diag([0.1, 0.1]), np.array([[1.0], [3.0]]))
    1
    """
    a, block = _integers(A), _integers(B)
    cols = [block]
    for _ in range(len(a) - 1):
        block = [[sum(x * y for x, y in zip(r, c, strict=True)) for c in zip(*block, strict=True)] for r in a]
        cols.append(block)
    rows = [sum((blk[i] for blk in cols), []) for i in range(len(a))]
    r, prev = 0, 1
    for c in range(len(rows[0])):  # Bareiss: every division is exact
        p = next((i for i in range(r, len(rows)) if rows[i][c]), None)
        if p is None:
            continue
        rows[r], rows[p] = rows[p], rows[r]
        for i in range(r + 1, len(rows)):
            rows[i] = [
                (rows[r][c] * x - rows[i][c] * y) // prev for x, y in zip(rows[i], rows[r], strict=True)
            ]
        prev, r = rows[r][c], r + 1
    return r


def pair_rank(A: np.ndarray, B: np.ndarray, tol: float = 1e-10) -> int:
    """Rank of the controllability matrix ``[B AB ... A^(n-1) B]`` of (A, B), scale-invariant.

    The Popov-Belevitch-Hautus measure of each mode, ``|w^H B|`` with w the unit left
    eigenvector of the balanced A (:func:`scipy.linalg.matrix_balance`, B's columns
    normalised), does not change with the units of the states or of time.  Every mode
    above ``tol``: full rank.  Otherwise the rank is that of the exact controllability
    matrix of the floats (:func:`exact_rank`), so a rank is never below what the exact
    determinant proves (issue 21 S1).

    Parameters
    ----------
    A : numpy.ndarray
        n x n state matrix.
    B : numpy.ndarray
        n x m input matrix (for observability pass ``A.T`` and ``C.T``).
    tol : float
        Smallest PBH measure of a mode taken as controllable without the exact test.

    Examples
    --------
    >>> import numpy as np
    >>> A = np.array([[0.0, 1.0], [-2e12, -3.0]])
    >>> pair_rank(A, np.array([[0.0], [1.0]])), pair_rank(np.diag([1.0, 2.0]), np.array([[1.0], [0.0]]))
    (2, 1)
    """
    import scipy.linalg as sla

    n = A.shape[0]
    Ab, (s, _) = sla.matrix_balance(A, permute=False, separate=True)
    Bb = B / s[:, None]
    Bb = Bb / np.maximum(np.linalg.norm(Bb, axis=0), 1e-300)
    _, vl = sla.eig(Ab, left=True, right=False)
    vl = vl / np.linalg.norm(vl, axis=0)
    if np.linalg.norm(vl.conj().T @ Bb, axis=1).min() > tol:
        return n
    return exact_rank(A, B)


def _exact_minors_positive(lm) -> bool:
    """All Hurwitz minors of the symbolic model > 0, evaluated exactly at the floats' values."""
    from fractions import Fraction

    import sympy as sp

    from qcar_sym.derivation.model import hurwitz_minors, parameter_symbols

    values = {
        k: sp.Rational(Fraction(v))
        for k, v in zip(parameter_symbols(lm.model), lm.vehicle.values, strict=True)
    }
    return all(sp.sympify(h).xreplace(values) > 0 for h in hurwitz_minors(lm.model))


def stability_verdict(lm) -> tuple[bool | None, str | None]:
    """Asymptotic stability decided scale-invariantly, or None with the reason it cannot be.

    The poles decide when every real part is farther from 0 than its round-off,
    ``100 eps ||A_bal|| kappa`` (A balanced by :func:`scipy.linalg.matrix_balance`, kappa the
    condition number of the pole), or one is beyond it on the right; a car without
    damping has the exact poles +/- j w (not stable).  Otherwise a symbolic model of at most
    :data:`~qcar_sym.models.base.HURWITZ_SYMBOLIC_MAX_DOF` coordinates is decided by
    its Routh-Hurwitz minors evaluated exactly (rational arithmetic); a larger one is
    undecided (issue 21 S2).

    Parameters
    ----------
    lm : LinearModel
        The linear model of the design (:func:`qcar_sym.analysis.lti.linear_model`).

    Returns
    -------
    tuple
        ``(stable, reason)``: True, False or None, and why it is None (else None).

    Examples
    --------
    >>> from qcar_sym.analysis.lti import linear_model
    >>> from qcar_sym.models.params import QuarterCar
    >>> stability_verdict(linear_model(QuarterCar.paper().replace(cs=0.0)))
    (False, None)
    """
    import scipy.linalg as sla

    from qcar_sym.models.base import HURWITZ_SYMBOLIC_MAX_DOF

    if not np.any(lm.matrices[1]):
        return False, None
    Ab = sla.matrix_balance(lm.state_space[0], permute=False)[0]
    p, yl, xr = sla.eig(Ab, left=True, right=True)
    cond = np.linalg.norm(yl, axis=0) * np.linalg.norm(xr, axis=0) / np.abs(np.sum(yl.conj() * xr, axis=0))
    tol = 100 * np.finfo(float).eps * np.linalg.norm(Ab, 2) * cond  # round-off of each pole
    if np.any(p.real > tol):
        return False, None
    if np.all(p.real < -tol):
        return True, None
    if lm.model.symbolic and len(lm.model.coordinates) <= HURWITZ_SYMBOLIC_MAX_DOF:
        return _exact_minors_positive(lm), None
    k = int(np.argmax(p.real / tol))
    return None, (
        f"the real part of a pole ({p[k].real:.3g} rad/s) is within its floating-point "
        f"round-off ({tol[k]:.3g} rad/s) of 0, and Routh-Hurwitz is evaluated exactly only for models "
        f"of at most {HURWITZ_SYMBOLIC_MAX_DOF} coordinates"
    )
