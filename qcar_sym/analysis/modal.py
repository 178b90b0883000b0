"""Poles three ways, eigenvectors and damping (paper sec. 3, Tab. 2, eq. 10-17).

SI units: frequencies in rad/s (Hz where named ``*_hz``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from qcar_sym.models.params import QuarterCar

from . import linear

__all__ = [
    "DampingRow",
    "pole_set_distance",
    "damping_table",
    "matlab_normalise",
    "modal_damping",
    "poles_by_convolution",
    "poles_by_generalised_eig",
    "poles_by_residue",
    "residues",
]


def poles_by_convolution(car: QuarterCar) -> dict[str, np.ndarray]:
    """Approach 1 of sec. 3: ``C = conv(a, b)``, ``e = conv(d, d)``, ``f = C - [0 0 e]``.

    ``a = [m1 cs k1]`` and ``b = [m2 cs k1+k2]`` are the diagonal entries of
    ``M s^2 + C s + K``, ``d = [-cs -k1]`` the off-diagonal one, so ``f`` is
    ``det Z(s)`` and its roots are the poles.
    """
    a = np.array([car.m1, car.cs, car.k1])
    b = np.array([car.m2, car.cs, car.k1 + car.k2])
    d = np.array([-car.cs, -car.k1])
    C = np.convolve(a, b)
    e = np.convolve(d, d)
    f = C - np.concatenate([[0.0, 0.0], e])
    return {"C": C, "e": e, "f": f, "poles": linear.sort_poles(np.roots(f))}


def residues(car: QuarterCar, key: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Partial fractions ``num/den = sum r_i/(s - p_i) + k(s)`` of one transfer function."""
    num, den = linear.transfer_function(car, key)
    import scipy.signal as sig  # imported when used (it costs 0.7 s)

    return sig.residue(num, den)


def ss2tf(A: np.ndarray, b: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Transfer functions ``C (sI - A)^-1 b`` of one input: numerator rows and det(sI - A).

    MATLAB's and SciPy's ``ss2tf`` algorithm (D = 0): ``den = poly(A)`` and row i of the
    numerator ``poly(A - b c_i) - den``.  Here so that the paper's route needs no
    ``scipy.signal`` import (0.7 s); ``tests/test_analysis.py`` checks it against SciPy's.

    Examples
    --------
    >>> import numpy as np
    >>> num, den = ss2tf(np.array([[0.0, 1.0], [-2.0, -3.0]]), np.array([0.0, 1.0]), np.eye(2))
    >>> num.round(12).tolist(), den.tolist()
    ([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]], [1.0, 3.0, 2.0])
    """
    den = np.poly(A)
    num = np.array([np.poly(A - np.outer(b, c)) - den for c in np.atleast_2d(C)])
    return num, den


def residue(b, a) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Partial fractions ``b/a = sum r_i / (s - p_i) + k(s)`` for simple poles (MATLAB's ``residue``).

    ``k`` is the quotient of ``polydiv(b, a)`` (empty if deg b < deg a) and
    ``r_i = rem(p_i) / a'(p_i)``.  Poles closer than 1e-3 (relative; SciPy's grouping
    tolerance: ``np.roots`` spreads a triple root by about eps^(1/3)) are handed to
    :func:`scipy.signal.residue`.

    Examples
    --------
    >>> r, p, k = residue([1.0, 0.0, 0.0], [1.0, 3.0, 2.0])  # s^2 / ((s + 1)(s + 2))
    >>> sorted(np.round(r.real, 12).tolist()), k.tolist()
    ([-4.0, 1.0], [1.0])
    """
    b = np.trim_zeros(np.atleast_1d(np.asarray(b, dtype=float)), "f")
    a = np.trim_zeros(np.atleast_1d(np.asarray(a, dtype=float)), "f")
    p = np.roots(a)
    gaps = np.abs(p[:, None] - p[None, :])
    np.fill_diagonal(gaps, np.inf)
    if len(p) > 1 and np.min(gaps) <= 1e-3 * np.max(np.abs(p)):
        import scipy.signal as sig  # repeated poles need its grouping

        return sig.residue(b, a)
    if len(b) < len(a):
        k, rem = np.empty(0), b
    else:
        k, rem = np.polydiv(b, a)
    r = np.polyval(rem, p) / np.polyval(np.polyder(a), p)
    return r, p, k


def poles_by_residue(car: QuarterCar) -> dict[str, np.ndarray]:
    """Approach 2 of sec. 3: state space -> ``ss2tf`` -> ``residue`` (the poles p).

    As in the paper (:func:`ss2tf`, :func:`residue`), input fa and outputs (zk, zp).  ``paper_r, paper_k`` reproduce the
    paper's printout: MATLAB's ``residue(num, den)`` with the 2-row ``num`` of ``ss2tf``
    reads the matrix column by column as *one* polynomial of degree 5, a polynomial
    without meaning (hence a direct term of two entries).  ``r_zk``, ``r_zp`` are the
    residues of zk/fa and zp/fa taken one at a time.
    """
    A, B = linear.state_space(car)
    C = np.eye(4)[:2]
    num, den = ss2tf(A, B[:, 0], C)
    num = np.where(np.abs(num) < 1e-9 * np.abs(num).max(), 0.0, num)  # round-off of exact zeros
    flat = np.trim_zeros(num.flatten(order="F"), "f")
    r, p, k = residue(flat, den)
    r_zk, p_zk, _ = residue(num[0], den)
    r_zp, _, _ = residue(num[1], den)
    order = _order(p)
    order_zk = _order(p_zk)
    return {
        "num": num,
        "den": den,
        "paper_r": r[order],
        "paper_k": k,
        "poles": p[order],
        "r_zk": r_zk[order_zk],
        "r_zp": r_zp[order_zk],
    }


def pole_set_distance(a, b) -> float:
    """Largest relative distance from a pole of one set to the nearest pole of the other."""
    a, b = np.asarray(a, dtype=complex), np.asarray(b, dtype=complex)
    d = np.abs(a[:, None] - b[None, :]) / np.abs(b)[None, :]
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def _order(p):
    p = np.asarray(p)
    return np.lexsort((-p.imag, np.round(np.abs(p), 9)))


def matlab_normalise(v: np.ndarray) -> np.ndarray:
    """Divide each column by its largest component (largest ``|re| + |im|``, as LAPACK).

    An eigenvector is defined up to a complex factor; MATLAB scales the largest
    component to ``|re| + |im| = 1`` with an arbitrary phase.  Dividing by that
    component removes both, so columns from any solver compare entry by entry.
    """
    v = np.asarray(v, dtype=complex)
    idx = np.argmax(np.abs(v.real) + np.abs(v.imag), axis=0)
    return v / v[idx, np.arange(v.shape[1])]


def poles_by_generalised_eig(car: QuarterCar) -> dict[str, np.ndarray]:
    """Approach 3 of sec. 3: ``eig(A, B)`` with ``A = [0 I; -K 0]``, ``B = [I 0; C M]``.

    ``A x = lambda B x`` with ``x = (q, q')`` gives ``q' = lambda q`` and
    ``(M lambda^2 + C lambda + K) q = 0``: the paper's first-order form is right.
    Returns the poles and eigenvectors (columns, each scaled so its largest component
    is 1), both sorted low mode first.
    """
    M, C, K, _ = linear.matrices(car)
    Z, eye = np.zeros((2, 2)), np.eye(2)
    Aa = np.block([[Z, eye], [-K, Z]])
    Bb = np.block([[eye, Z], [C, M]])
    w, v = sla.eig(Aa, Bb)
    order = _order(w)
    return {"A": Aa, "B": Bb, "poles": w[order], "vectors": matlab_normalise(v[:, order])}


@dataclass(frozen=True)
class DampingRow:
    """Damping of one mode from its complex pole pair p = -zeta wn +/- j wd."""

    mode: int
    pole: complex
    wn: float  # |p| [rad/s]
    zeta: float  # -Re(p)/|p|
    wd: float  # Im(p) [rad/s]


def modal_damping(car: QuarterCar) -> list[DampingRow]:
    """wn, zeta and wd of each pole pair, low mode first.

    A complex pair ``p, conj(p)`` gives ``wn = |p|``, ``zeta = -Re(p)/|p|``,
    ``wd = Im(p)``.  Real poles (an overdamped mode) are paired by size and give the
    equivalent ``wn = sqrt(p1 p2)``, ``zeta = -(p1 + p2)/(2 wn) >= 1``, ``wd = 0``; the
    ``pole`` reported is then the one of smaller magnitude.
    """
    p = linear.poles(car)
    tol = 1e-9 * np.abs(p).max()
    pairs = [(q, np.conj(q)) for q in p if q.imag > tol]
    real = np.sort(p.real[np.abs(p.imag) <= tol])[::-1]  # -small first
    pairs += [(complex(real[i]), complex(real[i + 1])) for i in range(0, len(real) - 1, 2)]
    rows = []
    for a, b in pairs:
        wn = float(np.sqrt((a * b).real))
        zeta = float(-(a + b).real / (2 * wn)) + 0.0 if wn > 0 else float("nan")  # + 0.0: no -0.0
        rows.append((wn, complex(a), zeta, float(abs(a.imag))))
    rows.sort(key=lambda r: r[0])
    return [DampingRow(i + 1, r[1], r[0], r[2], r[3]) for i, r in enumerate(rows)]


def damping_table(car: QuarterCar) -> list[dict]:
    """The three routes side by side per mode (eq. 10-17).

    * ``exact``: |p|, zeta = -Re(p)/|p|, wd = Im(p) from the poles;
    * ``paper``: the paper's route, zeta = -Re(p)/w_undamped with w from eig(K, M)
      (eq. 11-12) and wd = w sqrt(1 - zeta^2) (eq. 10);
    * ``sdof``: one-degree-of-freedom estimates (eq. 15-17), sqrt(k1/m1),
      cs/(2 sqrt(k1 m1)) and sqrt(k2/m2), cs/(2 sqrt(k2 m2)).
    """
    w, _ = linear.modes(car)
    rows = modal_damping(car)
    sdof_w = (np.sqrt(car.k1 / car.m1), np.sqrt(car.k2 / car.m2))
    sdof_z = (car.cs / (2 * np.sqrt(car.k1 * car.m1)), car.cs / (2 * np.sqrt(car.k2 * car.m2)))
    out = []
    for i, r in enumerate(rows):
        zeta_paper = -r.pole.real / w[i]
        out.append(
            {
                "mode": r.mode,
                "exact": {"wn": r.wn, "zeta": r.zeta, "wd": r.wd},
                "paper": {
                    "wn": float(w[i]),
                    "zeta": zeta_paper,
                    "wd": float(w[i] * np.sqrt(1 - zeta_paper**2)),
                },
                "sdof": {
                    "wn": float(sdof_w[i]),
                    "zeta": float(sdof_z[i]),
                    "wd": float(sdof_w[i] * np.sqrt(1 - sdof_z[i] ** 2)),
                },
            }
        )
    return out
