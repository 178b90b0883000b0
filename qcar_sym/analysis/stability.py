"""Stability: Lyapunov equation, state feedback eig(A - BK), Routh-Hurwitz (sec. 4).

Lyapunov (continuous time): the car ``x' = A x`` is asymptotically stable iff for a
symmetric positive definite Q the solution P of ``A^T P + P A = -Q`` is positive
definite; ``V(x) = x^T P x`` is then a Lyapunov function.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from qcar_sym.kernels import analysis as KA
from qcar_sym.models.params import QuarterCar

from . import linear
from .lti import sort_poles

__all__ = [
    "closed_loop_poles",
    "is_positive_definite",
    "lyapunov",
    "routh_hurwitz",
]


def is_positive_definite(P: np.ndarray) -> bool:
    """Symmetric and all eigenvalues > 0 (Cholesky succeeds)."""
    P = np.asarray(P, dtype=float)
    if not np.allclose(P, P.T, rtol=1e-10, atol=0):
        return False
    try:
        np.linalg.cholesky(P)
    except np.linalg.LinAlgError:
        return False
    return True


def lyapunov(car: QuarterCar, Q: np.ndarray | None = None) -> dict:
    """Solve ``A^T P + P A = -Q`` (default Q = I); report P, its eigenvalues and the verdict."""
    A, _ = linear.state_space(car)
    Q = np.eye(4) if Q is None else np.asarray(Q, dtype=float)
    if Q.shape != (4, 4) or not is_positive_definite(Q):
        raise ValueError("Q must be a symmetric positive definite 4x4 matrix")
    P = sla.solve_continuous_lyapunov(A.T, -Q)
    P = (P + P.T) / 2
    residual = np.abs(A.T @ P + P @ A + Q).max() / np.abs(Q).max()
    eig = np.linalg.eigvalsh(P)
    return {"P": P, "eigenvalues": eig, "residual": float(residual), "positive_definite": bool(eig.min() > 0)}


def closed_loop_poles(car: QuarterCar, K: np.ndarray) -> np.ndarray:
    """Eigenvalues of ``A - B_fa K`` (state feedback K, 1x4, through the actuator force)."""
    A, B = linear.state_space(car)
    return sort_poles(np.linalg.eigvals(A - B[:, [0]] @ np.atleast_2d(K)))


def routh_hurwitz(car: QuarterCar) -> dict:
    """Coefficients and Hurwitz minors H1..H4 of det Z(s) at this car, and the verdict."""
    coeffs = linear.characteristic_polynomial(car)
    H = KA.hurwitz()(*car.as_tuple())
    return {
        "coefficients": coeffs,
        "hurwitz": H,
        "asymptotically_stable": bool(np.all(coeffs > 0) and np.all(H > 0)),
    }
