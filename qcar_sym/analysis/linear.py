"""Numeric linear model of one car: matrices, transfer functions, poles, modes.

Thin layer over :mod:`qcar_sym.kernels` for a single :class:`QuarterCar`
(SI units throughout).  Paper sec. 3 (modes, poles) and sec. 5 (eq. 25).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from qcar_sym import kernels
from qcar_sym.models import quarter_names as D
from qcar_sym.models.params import QuarterCar

from .lti import sort_poles

__all__ = [
    "characteristic_polynomial",
    "matrices",
    "modes",
    "poles",
    "state_space",
    "transfer_function",
    "transfer_functions",
]


def matrices(car: QuarterCar) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Numeric M, C, K and input matrix E of ``M z'' + C z' + K z = E (fa, zr)``."""
    return kernels.mck()(*car.as_tuple())


def state_space(car: QuarterCar) -> tuple[np.ndarray, np.ndarray]:
    """Numeric (A, B) with state (zk, zp, zk', zp') and inputs (fa, zr)."""
    return kernels.state_space()(*car.as_tuple())


def transfer_function(car: QuarterCar, key: str) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (num, den) of ``"output/input"``, descending powers of s."""
    return kernels.transfer_function(key)(*car.as_tuple())


def transfer_functions(car: QuarterCar, keys=D.TRANSFER_FUNCTIONS) -> dict[str, dict[str, list[float]]]:
    """``{key: {"num": [...], "den": [...]}}`` for the given transfer functions."""
    out = {}
    for key in keys:
        num, den = transfer_function(car, key)
        out[key] = {"num": num.tolist(), "den": den.tolist()}
    return out


def characteristic_polynomial(car: QuarterCar) -> np.ndarray:
    """Coefficients of det(M s^2 + C s + K), descending (the denominator of eq. 25)."""
    return kernels.characteristic_polynomial()(*car.as_tuple())


def poles(car: QuarterCar) -> np.ndarray:
    """Eigenvalues of A (rad/s), sorted by :func:`qcar_sym.analysis.lti.sort_poles`.

    Without damping (cs = 0) the poles are exactly +/- j w of :func:`modes`
    (``M s^2 + K = 0``); they are returned as such, free of eigensolver round-off.
    """
    if car.cs == 0:
        w, _ = modes(car)
        return sort_poles(np.concatenate([1j * w, -1j * w]))
    A, _ = state_space(car)
    return sort_poles(np.linalg.eigvals(A))


def modes(car: QuarterCar) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies [rad/s] and mass-normalised mode shapes (sec. 3).

    Solves ``K u = w^2 M u`` (MATLAB's ``eig(k, m)``).  Columns of the mode matrix
    are modes, low mode first, normalised to ``u^T M u = 1``; sign convention: the
    entry of largest magnitude in each column is positive.
    """
    M, _, K, _ = matrices(car)
    w2, u = sla.eigh(K, M)
    idx = np.argmax(np.abs(u), axis=0)
    u = u * np.sign(u[idx, np.arange(u.shape[1])])
    return np.sqrt(w2), u
