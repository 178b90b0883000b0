"""Stability of any model: Lyapunov equation, state feedback eig(A - Bu K), Routh-Hurwitz (sec. 4).

Lyapunov (continuous time): the car ``x' = A x`` is asymptotically stable iff for a
symmetric positive definite Q the solution P of ``A^T P + P A = -Q`` is positive
definite; ``V(x) = x^T P x`` is then a Lyapunov function.  A is the model's
(:class:`qcar_sym.analysis.lti.LinearModel`; for the quarter car the state is
(zk, zp, zk', zp')).  Every function takes a design: a
:class:`~qcar_sym.models.vehicle.Vehicle`, a :class:`~qcar_sym.models.params.QuarterCar`
or a :class:`~qcar_sym.analysis.lti.LinearModel`.
"""

from __future__ import annotations

import numpy as np

from .lti import _linear
from .poles import hurwitz_matrix, sort_poles

__all__ = [
    "closed_loop_poles",
    "lyapunov",
    "routh_hurwitz",
    "verdict",
]


def _is_positive_definite(P: np.ndarray) -> bool:
    """Symmetric and all eigenvalues > 0 (Cholesky succeeds).

    Examples
    --------
    >>> import numpy as np
    >>> _is_positive_definite(np.eye(2)), _is_positive_definite(np.diag([1.0, -1.0]))
    (True, False)
    """
    P = np.asarray(P, dtype=float)
    if not np.allclose(P, P.T, rtol=1e-10, atol=0):
        return False
    try:
        np.linalg.cholesky(P)
    except np.linalg.LinAlgError:
        return False
    return True


def lyapunov(design, Q: np.ndarray | None = None) -> dict:
    """Solve ``A^T P + P A = -Q`` (default Q = I); report P, its eigenvalues and the verdict.

    Parameters
    ----------
    design : Vehicle, QuarterCar or LinearModel
        The design.
    Q : numpy.ndarray, optional
        Symmetric positive definite, one row and column per state (default identity).

    Returns
    -------
    dict
        ``P``, ``eigenvalues`` (of P, ascending), ``residual`` (of the equation,
        relative to max |Q|) and ``positive_definite``.

    Examples
    --------
    >>> from qcar_sym.models.params import QuarterCar
    >>> lyapunov(QuarterCar.paper())["positive_definite"]
    True
    """
    lm = _linear(design)
    A = lm.state_space[0]
    n = A.shape[0]
    Q = np.eye(n) if Q is None else np.asarray(Q, dtype=float)
    if Q.shape != (n, n) or not _is_positive_definite(Q):
        raise ValueError(f"Q must be a symmetric positive definite {n}x{n} matrix")
    P = lm.lyapunov(Q)
    P = (P + P.T) / 2
    residual = np.abs(A.T @ P + P @ A + Q).max() / np.abs(Q).max()
    eig = np.linalg.eigvalsh(P)
    return {"P": P, "eigenvalues": eig, "residual": float(residual), "positive_definite": bool(eig.min() > 0)}


def closed_loop_poles(design, K: np.ndarray) -> np.ndarray:
    """Eigenvalues [rad/s] of ``A - Bu K``: state feedback ``u = -K x`` through the actuators.

    Parameters
    ----------
    design : Vehicle, QuarterCar or LinearModel
        The design.
    K : numpy.ndarray
        Gain, one row per actuator, one column per state (the quarter car: 1x4 on
        zk, zp, zk', zp'; N/m and N s/m).

    Examples
    --------
    >>> import numpy as np
    >>> from qcar_sym.models.params import QuarterCar
    >>> p = closed_loop_poles(QuarterCar.paper(), np.zeros((1, 4)))
    >>> f"{p[0].real:.4f}"
    '-3.8842'
    """
    lm = _linear(design)
    A, Bu, *_ = lm.state_space
    return sort_poles(np.linalg.eigvals(A - Bu @ np.atleast_2d(K)))


def routh_hurwitz(design) -> dict:
    """Coefficients and Hurwitz minors H1..Hn of det Z(s) at this design, and the verdict.

    The minors are the leading principal minors of the Hurwitz matrix of the
    characteristic polynomial (unscaled; for the quarter car H1..H4 of eq. 23-24 at
    the design's values).

    Parameters
    ----------
    design : Vehicle, QuarterCar or LinearModel

    Examples
    --------
    >>> from qcar_sym.models.params import QuarterCar
    >>> rh = routh_hurwitz(QuarterCar.paper())
    >>> f"{rh['hurwitz'][0]:.4e}", rh["asymptotically_stable"]
    ('3.7280e+05', True)
    """
    coeffs = np.asarray(_linear(design).characteristic_polynomial(), dtype=float)
    H = hurwitz_matrix(coeffs)
    minors = np.array([np.linalg.det(H[:k, :k]) for k in range(1, len(coeffs))]) + 0.0  # no -0.0
    return {
        "coefficients": coeffs,
        "hurwitz": minors,
        "asymptotically_stable": bool(np.all(coeffs > 0) and np.all(minors > 0)),
    }


def verdict(design) -> tuple[bool | None, str | None]:
    """Asymptotic stability decided scale-invariantly, or None with the reason it cannot be
    (:func:`qcar_sym.analysis.poles.stability_verdict`; issue 21 S2).

    Parameters
    ----------
    design : Vehicle, QuarterCar or LinearModel
        The design.

    Returns
    -------
    tuple
        ``(stable, reason)``: True, False or None, and why it is None (else None).

    Examples
    --------
    >>> from qcar_sym.models.params import QuarterCar
    >>> verdict(QuarterCar.paper()), verdict(QuarterCar.paper().replace(m1=0.01, m2=2e6))
    ((True, None), (True, None))
    """
    from .poles import stability_verdict

    return stability_verdict(_linear(design))
