"""Controllability and observability (eq. 26-27) of the physical realisation.

The paper's ``ctrb``/``obsv`` printouts come from MATLAB's ``ssdata(tf(num, den))``
realisation of eq. 25 (:func:`qcar_sym.paper.routes.matlab_ssdata`), not from the
physical state (zk, zp, zk', zp'): realisations are related by a similarity transform,
so ranks, poles and the transfer function agree while the entries differ.
"""

from __future__ import annotations

import numpy as np

from qcar_sym.kernels import analysis as KA
from qcar_sym.kernels import output_matrices
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.quarter_names import INPUTS

from . import linear

__all__ = ["ctrb", "obsv", "physical", "rank"]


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
