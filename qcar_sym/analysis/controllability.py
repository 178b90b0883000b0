"""Controllability and observability (eq. 26-27), physical and companion realisations.

The paper's ``ctrb``/``obsv`` printouts come from MATLAB's ``ssdata(tf(num, den))``
realisation of eq. 25, not from the physical state (zk, zp, zk', zp'): realisations are
related by a similarity transform, so ranks, poles and the transfer function agree
while the entries differ.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from qcar_sym.kernels import analysis as KA
from qcar_sym.kernels import output_matrices
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.quarter_names import INPUTS

from . import linear

__all__ = ["companion_realisation", "ctrb", "matlab_ssdata", "obsv", "physical", "rank"]


def ctrb(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``[B, AB, ..., A^(n-1) B]`` (eq. 26)."""
    cols = [np.atleast_2d(B.T).T]
    for _ in range(A.shape[0] - 1):
        cols.append(A @ cols[-1])
    return np.hstack(cols)


def obsv(A: np.ndarray, C: np.ndarray) -> np.ndarray:
    """``[C; CA; ...; C A^(n-1)]`` (eq. 27)."""
    rows = [np.atleast_2d(C)]
    for _ in range(A.shape[0] - 1):
        rows.append(rows[-1] @ A)
    return np.vstack(rows)


def rank(X: np.ndarray) -> int:
    """Numerical rank after scaling each row and column to unit max (entries span decades)."""
    X = np.asarray(X, dtype=float)
    X = X / np.maximum(np.abs(X).max(axis=1, keepdims=True), 1e-300)
    X = X / np.maximum(np.abs(X).max(axis=0, keepdims=True), 1e-300)
    return int(np.linalg.matrix_rank(X))


def physical(car: QuarterCar, input_name: str = "fa", output_name: str = "zk") -> dict:
    """Ranks and symbolic determinants for the physical state space of one input/output."""
    A, B = linear.state_space(car)
    C, _ = output_matrices(output_name)(*car.as_tuple())
    Qc = ctrb(A, B[:, [INPUTS.index(input_name)]])
    Qo = obsv(A, C)
    return {
        "Qc": Qc,
        "Qo": Qo,
        "rank_Qc": rank(Qc),
        "rank_Qo": rank(Qo),
        "det_Qc": float(KA.ctrb_det(input_name)(*car.as_tuple())),
        "det_Qo": float(KA.obsv_det(output_name)(*car.as_tuple())),
    }


def companion_realisation(num, den, scaling=None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Controllable-companion realisation of ``num/den`` with a diagonal state scaling.

    ``scaling = (t1, .., tn)``: the state is ``x = diag(t) z`` (default: none).
    MATLAB's ``ssdata(tf(...))`` returns this form balanced; see :func:`matlab_ssdata`.
    """
    num = np.asarray(num, dtype=float)
    den = np.asarray(den, dtype=float)
    n = len(den) - 1
    a = den[1:] / den[0]
    b = np.concatenate([np.zeros(n + 1 - len(num)), num]) / den[0]
    d = b[0]
    c = b[1:] - d * a
    A = np.zeros((n, n))
    A[0] = -a
    A[1:, :-1] = np.eye(n - 1)
    B = np.zeros((n, 1))
    B[0, 0] = 1.0
    C = c[None, :].copy()
    if scaling is not None:
        T = np.diag(np.asarray(scaling, dtype=float))  # x = T z
        Ti = np.linalg.inv(T)
        A, B, C = Ti @ A @ T, Ti @ B, C @ T
    return A, B, C, np.array([[d]])


def matlab_ssdata(num, den) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The realisation MATLAB's ``[A,B,C,D] = ssdata(tf(num, den))`` prints (sec. 6).

    Companion form, then LAPACK ``gebal`` diagonal balancing of A (power-of-two
    scaling, as MATLAB's ``balance``), then B and C scaled by one power of two
    ``2^round(log2(sqrt(|C|/|B|)))`` so that they have comparable size.  The last rule is
    inferred from the printout (it reproduces it exactly); the invariants (poles,
    transfer function, ranks) do not depend on it.
    """
    A, B, C, D = companion_realisation(num, den)
    _, (sc, _) = sla.matrix_balance(A, permute=False, separate=True)
    A, B, C, D = companion_realisation(num, den, sc)
    g = 2.0 ** np.round(np.log2(np.sqrt(np.abs(C).max() / np.abs(B).max())))
    return A, B * g, C / g, D
