"""Frequency response to road input and its resonance peaks (Fig. 4).

``H(jw)`` from the derived transfer functions; magnitude in the output's SI unit per
metre of road (m/m, (m/s^2)/m, N/m), phase in degrees, w in rad/s.
"""

from __future__ import annotations

import numpy as np

from qcar_sym.errors import InputError
from qcar_sym.models.params import QuarterCar

from . import linear

__all__ = ["ROAD_RESPONSES", "frequency_response", "resonance_peaks"]

#: Outputs of Fig. 4 and beyond, per unit road displacement.
ROAD_RESPONSES = ("zk/zr", "zp/zr", "body_acc/zr", "suspension_travel/zr", "tyre_force/zr")


def frequency_response(car: QuarterCar, key: str, w) -> tuple[np.ndarray, np.ndarray]:
    """Magnitude ``|H(jw)|`` and unwrapped phase [deg] of transfer function ``key``."""
    w = np.asarray(w, dtype=float)
    if np.any(~np.isfinite(w)) or np.any(w < 0):
        raise InputError("w must be finite and >= 0 rad/s")
    num, den = linear.transfer_function(car, key)
    h = np.polyval(num, 1j * w) / np.polyval(den, 1j * w)
    return np.abs(h), np.degrees(np.unwrap(np.angle(h)))


def resonance_peaks(car: QuarterCar, key: str, w_min: float = 0.1, w_max: float = 200.0, n: int = 4000):
    """Local maxima of ``|H(jw)|`` on [w_min, w_max], refined to 1e-9 rad/s.

    Returns a list of ``(w_peak [rad/s], |H| at the peak)``, low frequency first.
    """
    from scipy.optimize import minimize_scalar

    w = np.geomspace(w_min, w_max, n)
    mag, _ = frequency_response(car, key, w)
    peaks = []
    for i in range(1, n - 1):
        if mag[i] > mag[i - 1] and mag[i] >= mag[i + 1]:
            res = minimize_scalar(
                lambda x: -frequency_response(car, key, [x])[0][0],
                bounds=(w[i - 1], w[i + 1]),
                method="bounded",
                options={"xatol": 1e-9},
            )
            peaks.append((float(res.x), float(-res.fun)))
    return peaks
