"""The quarter car in the paper's coordinates: state space (A, B), transfer functions.

Thin layer over :mod:`qcar_sym.kernels` for a single :class:`QuarterCar` (SI units
throughout): the state (zk, zp, zk', zp') driven by (fa, zr) as eq. 20-22 print it, and
eq. 25.  M, C, K, poles, modes and damping are the model family's
(:class:`qcar_sym.analysis.lti.LinearModel`).
"""

from __future__ import annotations

import numpy as np

from qcar_sym import kernels
from qcar_sym.models.params import QuarterCar

__all__ = [
    "state_space",
    "transfer_function",
]


def state_space(car: QuarterCar) -> tuple[np.ndarray, np.ndarray]:
    """Numeric (A, B) with state (zk, zp, zk', zp') and inputs (fa, zr)."""
    return kernels.state_space()(*car.as_tuple())


def transfer_function(car: QuarterCar, key: str) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (num, den) of ``"output/input"``, descending powers of s."""
    return kernels.transfer_function(key)(*car.as_tuple())
