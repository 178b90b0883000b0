"""The paper's own routes: what its MATLAB lines compute, beside the core's answers.

Like python-control's ``control.matlab``, these reproduce how the paper got a number,
so that the reproduction table and the notebooks can set it beside the derivation.
"""

from __future__ import annotations

import numpy as np

from qcar_sym.analysis import linear
from qcar_sym.models.params import QuarterCar

__all__ = ["paper_k", "paper_lyapunov_check"]


def paper_k() -> np.ndarray:
    """The state-feedback gain of sec. 4 (1x4; N/m, N/m, N s/m, N s/m on zk, zp, zk', zp').

    Examples
    --------
    >>> paper_k().shape
    (1, 4)
    """
    from . import printed

    return np.array([[float(k) for k in printed.SEC4_K]])


def paper_lyapunov_check(car: QuarterCar) -> dict:
    """What the MATLAB lines of sec. 4 compute: ``C = A Q + Q A^T`` with Q = I and det(C).

    With Q = I, ``C = A + A^T``; the paper prints it and ``ans = det(C)`` and concludes
    from ``det(C) > 0`` that C is positive.  The eigenvalues show C is indefinite (and a
    positive determinant of a 4x4 matrix does not imply definiteness).
    """
    A, _ = linear.state_space(car)
    C = A + A.T
    return {"C": C, "det": float(np.linalg.det(C)), "eigenvalues": np.linalg.eigvalsh(C)}
