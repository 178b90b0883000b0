"""Closed-loop time simulation of the quarter car with a sampled controller (Figs. 13-19).

The controller is sampled at fs [Hz] (default 1 kHz) and its force is held constant
over each sample (zero-order hold).  The road is held first-order (linear between its
samples, exact for a piecewise-linear profile).  The linear plant (A, B from
:func:`qcar_sym.analysis.linear.state_space`) is stepped

* ``method="expm"``: exactly, ``x[k+1] = Phi x[k] + Gf fa[k] + G0 zr[k] + G1 (zr[k+1] - zr[k]) fs``
  from ``scipy.linalg.expm`` of the augmented matrix ``[[A, bf, bz, 0], [0, 0, 0, 0],
  [0, 0, 0, 1], [0, 0, 0, 0]] / fs`` (ZOH on fa, FOH on zr);
* ``method="solver"``: by ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-10, atol 1e-12
  by default) over each sample interval with the same held inputs.

Both give the same samples to solver tolerance (tests/test_simulate.py).

Acceleration fed to the controller (``acc_input``): ``"suspension"`` (default) is the
body acceleration from the spring, damper and road at the sample instant, ``C x + D_zr zr``,
without the actuator's own direct term fa/m1; ``"measured"`` adds fa/m1 of the force held
over the previous sample.  With ``"measured"`` the sampled loop fa -> zk'' -> fa of the FLC
(whose force magnitude rises with |zk''|) has a gain up to about 1.25 at the Nyquist
frequency and sustains a period-2 oscillation of the force (notebook 09), so the default
breaks that algebraic loop.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from qcar_sym import kernels
from qcar_sym.analysis import linear
from qcar_sym.errors import InputError
from qcar_sym.models.params import QuarterCar

__all__ = ["ACC_INPUTS", "METHODS", "Response", "discretise", "simulate", "simulate_road"]

METHODS = ("expm", "solver")
ACC_INPUTS = ("suspension", "measured")
_OUTPUTS = ("zk", "zp", "body_acc", "suspension_travel", "tyre_deflection", "tyre_force")


@dataclass
class Response:
    """Sampled closed-loop response (SI units; outputs with the held force of each sample)."""

    t: np.ndarray
    zr: np.ndarray
    x: np.ndarray  # (n, 4): zk, zp, zk', zp'
    fa: np.ndarray
    outputs: dict = field(default_factory=dict)  # body_acc, wheel_acc, suspension_travel, ...
    car: QuarterCar | None = None
    fs: float = 1000.0
    controller: str = ""
    road: str = ""


def discretise(car: QuarterCar, fs: float):
    """(Phi, Gf, G0, G1) of the exact ZOH-on-fa / FOH-on-zr step of length 1/fs."""
    A, B = linear.state_space(car)
    M = np.zeros((7, 7))
    M[:4, :4] = A
    M[:4, 4] = B[:, 0]
    M[:4, 5] = B[:, 1]
    M[5, 6] = 1.0
    E = sla.expm(M / fs)
    return E[:4, :4], E[:4, 4], E[:4, 5], E[:4, 6]


def _check(fs, method):
    fs = float(fs)
    if not (math.isfinite(fs) and fs > 0):
        raise InputError(f"fs must be > 0 Hz and finite, got {fs!r}")
    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    return fs


def simulate(
    car: QuarterCar,
    zr,
    fs: float,
    controller,
    method="expm",
    rtol=1e-10,
    atol=1e-12,
    x0=None,
    acc_input="suspension",
) -> Response:
    """Run ``controller`` (``ctrl(x, zr, acc) -> fa``) over the road samples ``zr`` [m].

    The car starts at rest at static equilibrium (x0 = 0) unless ``x0`` is given.
    """
    fs = _check(fs, method)
    if acc_input not in ACC_INPUTS:
        raise InputError(f"acc_input must be one of {', '.join(ACC_INPUTS)}, got {acc_input!r}")
    zr = np.asarray(zr, dtype=float)
    if zr.ndim != 1 or zr.size < 2 or not np.all(np.isfinite(zr)):
        raise InputError("zr must be a finite 1-D array of at least 2 samples [m]")
    n = zr.size
    p = car.as_tuple()
    ca, da = kernels.output_matrices("body_acc")(*p)
    ca, daf, daz = ca[0], float(da[0, 0]) if acc_input == "measured" else 0.0, float(da[0, 1])
    slope = np.append(np.diff(zr) * fs, 0.0)
    X = np.empty((n, 4))
    fa = np.empty(n)
    x = np.zeros(4) if x0 is None else np.asarray(x0, dtype=float).copy()
    f_prev = 0.0
    if method == "expm":
        Phi, Gf, G0, G1 = discretise(car, fs)
        road = zr[:, None] * G0 + slope[:, None] * G1
        for k in range(n):
            X[k] = x
            acc = float(ca @ x) + daf * f_prev + daz * zr[k]
            f = float(controller(x, zr[k], acc))
            fa[k] = f
            x = Phi @ x + Gf * f + road[k]
            f_prev = f
    else:
        from scipy.integrate import solve_ivp

        A, B = linear.state_space(car)
        bf, bz = B[:, 0], B[:, 1]
        h = 1.0 / fs
        for k in range(n):
            X[k] = x
            acc = float(ca @ x) + daf * f_prev + daz * zr[k]
            f = float(controller(x, zr[k], acc))
            fa[k] = f
            z0, s0 = zr[k], slope[k]
            sol = solve_ivp(
                lambda t, y, f=f, z0=z0, s0=s0: A @ y + bf * f + bz * (z0 + s0 * t),
                (0.0, h),
                x,
                method="DOP853",
                rtol=rtol,
                atol=atol,
            )
            x = sol.y[:, -1]
            f_prev = f
    u = np.stack([fa, zr], axis=1)
    outputs = {}
    for name in _OUTPUTS:
        C, D = kernels.output_matrices(name)(*p)
        outputs[name] = X @ C[0] + u @ D[0]
    A, B = linear.state_space(car)
    outputs["wheel_acc"] = X @ A[3] + u @ B[3]
    return Response(t=np.arange(n) / fs, zr=zr, x=X, fa=fa, outputs=outputs, car=car, fs=fs)


def simulate_road(
    car: QuarterCar,
    road: str,
    controller: str | object = "passive",
    duration: float = 10.0,
    fs: float = 1000.0,
    speed: float | None = None,
    seed: int = 0,
    method: str = "expm",
    acc_input: str = "suspension",
) -> Response:
    """Named road (:func:`qcar_sym.road.profiles.road_profile`) and controller (name or object).

    ``seed`` seeds ``np.random.default_rng`` for the random road.
    """
    from qcar_sym.control.baselines import make_controller
    from qcar_sym.road.profiles import road_profile

    ctrl = make_controller(controller, car) if isinstance(controller, str) else controller
    _, zr, _ = road_profile(road, duration, fs, speed, np.random.default_rng(seed))
    r = simulate(car, zr, fs, ctrl, method=method, acc_input=acc_input)
    r.controller = getattr(ctrl, "name", str(controller))
    r.road = str(road)
    return r
