"""Controllability and observability (eq. 26-27) of the physical realisation.

The paper's ``ctrb``/``obsv`` printouts come from MATLAB's ``ssdata(tf(num, den))``
realisation of eq. 25 (:func:`qcar_sym.paper.routes.matlab_ssdata`), not from the
physical state (zk, zp, zk', zp'): realisations are related by a similarity transform,
so ranks, poles and the transfer function agree while the entries differ.
"""

from __future__ import annotations

import numpy as np

from qcar_sym.errors import UnknownName

from .lti import _linear

__all__ = ["ctrb", "obsv", "physical", "rank"]


def ctrb(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``[B, AB, ..., A^(n-1) B]`` (eq. 26).

    Parameters
    ----------
    A : numpy.ndarray
        State matrix (n, n).
    B : numpy.ndarray
        Input matrix (n, m).
    """
    cols = [np.atleast_2d(B.T).T]
    for _ in range(A.shape[0] - 1):
        cols.append(A @ cols[-1])
    return np.hstack(cols)


def obsv(A: np.ndarray, C: np.ndarray) -> np.ndarray:
    """``[C; CA; ...; C A^(n-1)]`` (eq. 27).

    Parameters
    ----------
    A : numpy.ndarray
        State matrix (n, n).
    C : numpy.ndarray
        Output matrix (p, n).
    """
    rows = [np.atleast_2d(C)]
    for _ in range(A.shape[0] - 1):
        rows.append(rows[-1] @ A)
    return np.vstack(rows)


def rank(X: np.ndarray) -> int:
    """Numerical rank after scaling each row and column to unit max (entries span decades).

    Parameters
    ----------
    X : numpy.ndarray
    """
    X = np.asarray(X, dtype=float)
    X = X / np.maximum(np.abs(X).max(axis=1, keepdims=True), 1e-300)
    X = X / np.maximum(np.abs(X).max(axis=0, keepdims=True), 1e-300)
    return int(np.linalg.matrix_rank(X))


def physical(design, input_name: str = "fa", output_name: str = "zk") -> dict:
    """Controllability from one actuator and observability from one output, physical state.

    Parameters
    ----------
    design : Vehicle, QuarterCar or LinearModel
        The design (any model; the state is that of
        :class:`~qcar_sym.analysis.lti.LinearModel`, for the quarter car (zk, zp, zk', zp')).
    input_name : str
        An actuator of the model (the quarter car: ``"fa"``).
    output_name : str
        An output of the model (e.g. ``"zk"``).

    Returns
    -------
    dict
        ``Qc`` (eq. 26) and ``Qo`` (eq. 27), their ranks ``rank_Qc``, ``rank_Qo``
        (:func:`rank`) and determinants ``det_Qc``, ``det_Qo``.

    Examples
    --------
    >>> from qcar_sym.models.params import QuarterCar
    >>> res = physical(QuarterCar.paper(), "fa", "zk")
    >>> res["rank_Qc"], res["rank_Qo"], float(res["Qc"][0, 1])
    (4, 4, 0.005)
    """
    lm = _linear(design)
    A, Bu, *_ = lm.state_space
    names = lm.model.actuator_names
    if input_name not in names:
        raise UnknownName(
            f"unknown actuator {input_name!r} of model {lm.model.name!r}; known: {', '.join(names)}"
        )
    Qc = ctrb(A, Bu[:, [names.index(input_name)]])
    Qo = obsv(A, lm.outputs((output_name,)).Cx)
    return {
        "Qc": Qc,
        "Qo": Qo,
        "rank_Qc": rank(Qc),
        "rank_Qo": rank(Qo),
        "det_Qc": float(np.linalg.det(Qc)),
        "det_Qo": float(np.linalg.det(Qo)),
    }
