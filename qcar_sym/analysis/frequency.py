"""Frequency response to road input and its resonance peaks (Fig. 4), for any model.

``H(jw)`` from the model's Laplace matrix (:meth:`qcar_sym.analysis.lti.LinearModel.frequency_response`);
magnitude in the output's SI unit per unit of input (m/m, (m/s^2)/m, N/m for a road
elevation), phase in degrees, w in rad/s.
"""

from __future__ import annotations

import numpy as np

from qcar_sym.errors import InputError

from .lti import _linear

__all__ = ["ROAD_RESPONSES", "frequency_response", "resonance_peaks"]

#: The quarter car's outputs of Fig. 4 and beyond, per unit road displacement.
ROAD_RESPONSES = ("zk/zr", "zp/zr", "body_acc/zr", "suspension_travel/zr", "tyre_force/zr")


def frequency_response(design, key: str, w) -> tuple[np.ndarray, np.ndarray]:
    """Magnitude ``|H(jw)|`` and unwrapped phase [deg] of the transfer function ``key``.

    Parameters
    ----------
    design : Vehicle, QuarterCar or LinearModel
        The design (any model; a :class:`~qcar_sym.models.params.QuarterCar` is the
        quarter model without tyre damping).
    key : str
        ``"output/input"``, e.g. ``"zk/zr"``.
    w : array_like
        Angular frequencies [rad/s], finite and >= 0.

    Returns
    -------
    mag, phase : numpy.ndarray
        ``|H(jw)|`` [output unit per input unit] and the unwrapped phase [deg].

    Examples
    --------
    >>> from qcar_sym.analysis.frequency import frequency_response
    >>> from qcar_sym.models.params import QuarterCar
    >>> mag, _ = frequency_response(QuarterCar.paper(), "zk/zr", [0.0])
    >>> float(mag[0])
    1.0
    """
    w = np.asarray(w, dtype=float)
    if np.any(~np.isfinite(w)) or np.any(w < 0):
        raise InputError("w must be finite and >= 0 rad/s")
    h = _linear(design).frequency_response(key, w)
    return np.abs(h), np.degrees(np.unwrap(np.angle(h)))


def resonance_peaks(design, key: str, w_min: float = 0.1, w_max: float = 200.0, n: int = 4000):
    """Local maxima of ``|H(jw)|`` on [w_min, w_max] [rad/s], refined to 1e-9 rad/s.

    Parameters
    ----------
    design : Vehicle, QuarterCar or LinearModel
        The design, as for :func:`frequency_response`.
    key : str
        ``"output/input"``.
    w_min, w_max : float
        The searched band [rad/s].
    n : int
        Points of the logarithmic grid the maxima are bracketed on.

    Returns
    -------
    list of (float, float)
        ``(w_peak [rad/s], |H| at the peak)``, low frequency first.

    Examples
    --------
    >>> from qcar_sym.analysis.frequency import resonance_peaks
    >>> from qcar_sym.models.params import QuarterCar
    >>> [f"{w:.4f}" for w, _ in resonance_peaks(QuarterCar.paper(), "zk/zr")]
    ['5.7087']
    """
    from scipy.optimize import minimize_scalar

    lm = _linear(design)
    w = np.geomspace(w_min, w_max, n)
    mag, _ = frequency_response(lm, key, w)
    peaks = []
    for i in range(1, n - 1):
        if mag[i] > mag[i - 1] and mag[i] >= mag[i + 1]:
            res = minimize_scalar(
                lambda x: -frequency_response(lm, key, [x])[0][0],
                bounds=(w[i - 1], w[i + 1]),
                method="bounded",
                options={"xatol": 1e-9},
            )
            peaks.append((float(res.x), float(-res.fun)))
    return peaks
