"""Parametric sensitivity of natural frequencies and damping ratios (sec. 1, 13).

Normalised sensitivities ``S = d ln y / d ln theta`` (dimensionless: a 1 % change of
theta changes y by about S %).  Undamped frequencies from the closed form of
``eig(K, M)``; damped |p| and zeta from the implicit derivative of the poles.
"""

from __future__ import annotations

import numpy as np

from qcar_sym.errors import InputError
from qcar_sym.kernels import analysis as KA
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.symbols import PARAMETERS

from . import linear
from .lti import damping_of_poles

__all__ = ["damped_log_sensitivity", "sweep", "undamped_log_sensitivity"]


def undamped_log_sensitivity(car: QuarterCar) -> np.ndarray:
    """(2, 5) array: d ln w_i / d ln theta, modes x (m1, m2, cs, k1, k2)."""
    return KA.natural_frequency_log_sensitivity()(*car.as_tuple())


def damped_log_sensitivity(car: QuarterCar) -> dict[str, np.ndarray]:
    """(2, 5) arrays of d ln|p| / d ln theta and d ln zeta / d ln theta per mode."""
    theta = np.array(car.as_tuple())
    wn, zeta = np.empty((2, 5)), np.empty((2, 5))
    for i, row in enumerate(damping_of_poles(linear.poles(car))):
        p = row.pole
        dp = KA.pole_sensitivity()(p, *car.as_tuple())  # dp/d theta, 5 entries
        mod = abs(p)
        dmod = (np.conj(p) * dp).real / mod
        dzeta = -(dp.real * mod - p.real * dmod) / mod**2
        wn[i] = theta * dmod / mod
        zeta[i] = theta * dzeta / row.zeta
    return {"wn": wn, "zeta": zeta}


def sweep(car: QuarterCar, name: str, span: float = 0.3, n: int = 13) -> dict[str, np.ndarray]:
    """Vary one parameter by +/- span (fraction) and record w (undamped), |p| and zeta."""
    if name not in PARAMETERS:
        raise KeyError(f"unknown parameter {name!r}; choose one of {', '.join(PARAMETERS)}")
    if not 0 < span < 1:
        raise InputError("span must be in (0, 1)")
    factors = np.linspace(1 - span, 1 + span, n)
    w = np.empty((n, 2))
    wn = np.empty((n, 2))
    zeta = np.empty((n, 2))
    for j, f in enumerate(factors):
        c = car.replace(**{name: getattr(car, name) * f})
        w[j] = linear.modes(c)[0]
        rows = damping_of_poles(linear.poles(c))
        wn[j] = [r.wn for r in rows]
        zeta[j] = [r.zeta for r in rows]
    return {"factor": factors, "w": w, "wn": wn, "zeta": zeta}
