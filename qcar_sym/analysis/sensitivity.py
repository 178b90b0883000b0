"""Parametric sensitivity of natural frequencies and damping ratios (sec. 1, 13).

Normalised sensitivities ``S = d ln y / d ln theta`` (dimensionless: a 1 % change of
theta changes y by about S %) of the paper's quarter car, as the one generic path of
:func:`qcar_sym.analysis.model_sensitivity.log_sensitivities` gives them for every
model, in the columns (m1, m2, cs, k1, k2); :func:`sweep` varies one parameter of any
model.
"""

from __future__ import annotations

import numpy as np

from qcar_sym.errors import InputError
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.symbols import PARAMETERS

from .lti import linear_model
from .model_sensitivity import log_sensitivities

__all__ = ["damped_log_sensitivity", "sweep", "undamped_log_sensitivity"]


def _columns(car: QuarterCar, field: str) -> np.ndarray:
    """(2, 5) columns (m1, m2, cs, k1, k2) of one generic sensitivity; a zero parameter gives 0."""
    s = log_sensitivities(linear_model(car).vehicle)
    out = np.zeros((2, len(PARAMETERS)))
    for j, name in enumerate(s.parameters):
        out[:, PARAMETERS.index(name)] = getattr(s, field)[:, j]
    return out


def undamped_log_sensitivity(car: QuarterCar) -> np.ndarray:
    """(2, 5) array: d ln w_i / d ln theta, modes x (m1, m2, cs, k1, k2).

    Parameters
    ----------
    car : QuarterCar
        The design.

    Examples
    --------
    >>> [f"{x:+.4f}" for x in undamped_log_sensitivity(QuarterCar.paper())[0]]
    ['-0.4998', '-0.0002', '+0.0000', '+0.4782', '+0.0218']
    """
    return _columns(car, "natural_frequencies")


def damped_log_sensitivity(car: QuarterCar) -> dict[str, np.ndarray]:
    """(2, 5) arrays of d ln|p| / d ln theta (``wn``) and d ln zeta / d ln theta (``zeta``) per mode.

    Parameters
    ----------
    car : QuarterCar
        The design.

    Examples
    --------
    >>> [f"{x:+.4f}" for x in damped_log_sensitivity(QuarterCar.paper())["zeta"][0]]
    ['-0.5310', '-0.0000', '+1.0620', '-0.5722', '+0.0412']
    """
    return {"wn": _columns(car, "pole_moduli"), "zeta": _columns(car, "damping_ratios")}


def sweep(design, name: str, span: float = 0.3, n: int = 13) -> dict[str, np.ndarray]:
    """Vary one parameter by +/- span and record w (undamped), |p| and zeta per mode.

    Parameters
    ----------
    design : Vehicle or QuarterCar
        The design (any model; a ``QuarterCar`` is the quarter model, ct = 0).
    name : str
        A parameter of the model.
    span : float
        Relative half-width of the sweep, in (0, 1) (0.3: -30 % .. +30 %).
    n : int
        Number of values, evenly spaced factors ``1 - span .. 1 + span``.

    Returns
    -------
    dict
        ``factor`` (n,), and ``w``, ``wn`` [rad/s] and ``zeta`` (n, modes), modes as
        :attr:`qcar_sym.analysis.lti.LinearModel.damping`.

    Examples
    --------
    >>> from qcar_sym.models.params import QuarterCar
    >>> res = sweep(QuarterCar.paper(), "cs", 0.3, 3)
    >>> [f"{z:.4f}" for z in res["zeta"][:, 0]]
    ['0.3957', '0.5739', '0.7633']
    """
    vehicle = linear_model(design).vehicle
    if name not in vehicle.model.parameter_names:
        names = ", ".join(vehicle.model.parameter_names)
        raise KeyError(f"unknown parameter {name!r}; choose one of {names}")
    if not 0 < span < 1:
        raise InputError("span must be in (0, 1)")
    factors = np.linspace(1 - span, 1 + span, n)
    modes = len(vehicle.model.coordinates)
    w, wn, zeta = (np.empty((n, modes)) for _ in range(3))
    base = vehicle.as_dict()[name]
    for j, f in enumerate(factors):
        lm = linear_model(vehicle.replace(**{name: base * f}))
        w[j] = lm.natural_frequencies
        rows = lm.damping
        wn[j] = [r.wn for r in rows]
        zeta[j] = [r.zeta for r in rows]
    return {"factor": factors, "w": w, "wn": wn, "zeta": zeta}
