"""Controllers of the closed loop: passive, fuzzy (sec. 12), skyhook and LQR baselines.

Every controller is called once per sample as ``ctrl(x, zr, acc) -> fa`` [N] with the
state ``x = (zk, zp, zk', zp')`` [m, m, m/s, m/s], the road elevation zr [m] and the
measured body acceleration zk'' [m/s^2] (the sensor sees the acceleration just before the
new command, i.e. with the previous force held).  fa acts + on the body, - on the wheel.

* ``passive``: fa = 0 (the passive car of Tab. 1).
* ``fuzzy``: the paper's FLC (:class:`qcar_sym.control.flc.FuzzyController`) on
  (zk'', zk', zk' - zp').
* ``skyhook``: fa = -c_sky zk', c_sky = 2 sqrt(k1 m1) (critical damping of the body on
  its suspension spring, 2683 N s/m for Tab. 1), saturated at +-4000 N (the FLC universe).
* ``lqr``: full-state feedback from ``control.lqr`` on the relative state
  xi = (zk - zp, zp - zr, zk', zp') minimising
  ``J = int (zk''/a0)^2 + ((zk - zp)/s0)^2 + ((zp - zr)/t0)^2 + (fa/f0)^2 dt`` (Bryson's
  rule): a0 = 1 m/s^2, s0 = 0.05 m (the paper's travel bound b, eq. 33),
  t0 = (m1 + m2) g / k2 (the static tyre deflection, 11.4 mm), f0 = 4000 N; saturated at
  +-4000 N.  The tyre deflection is taken as measured (a simulation idealisation).
"""

from __future__ import annotations

import math

import numpy as np

from qcar_sym import kernels
from qcar_sym.analysis import linear
from qcar_sym.analysis.metrics import G
from qcar_sym.errors import InputError
from qcar_sym.models.params import QuarterCar

__all__ = ["CONTROLLERS", "FORCE_LIMIT", "Fuzzy", "LQR", "Passive", "Skyhook", "make_controller"]

CONTROLLERS = ("passive", "fuzzy", "skyhook", "lqr")
#: Actuator limit of the baselines [N] (the FLC output universe, Fig. 8).
FORCE_LIMIT = 4000.0


class Passive:
    """fa = 0."""

    name = "passive"

    def __call__(self, x, zr, acc) -> float:
        return 0.0


class Fuzzy:
    """The FLC of sec. 12 fed with (zk'', zk', zk' - zp')."""

    name = "fuzzy"

    def __init__(self, flc=None):
        from .flc import FuzzyController

        self.flc = FuzzyController() if flc is None else flc

    def __call__(self, x, zr, acc) -> float:
        return self.flc(acc, x[2], x[2] - x[3])


class Skyhook:
    """fa = -c_sky zk' (ideal skyhook damper), saturated at ``limit`` [N]."""

    name = "skyhook"

    def __init__(self, car: QuarterCar, c_sky: float | None = None, limit: float = FORCE_LIMIT):
        self.c_sky = 2.0 * math.sqrt(car.k1 * car.m1) if c_sky is None else float(c_sky)
        if not (math.isfinite(self.c_sky) and self.c_sky >= 0):
            raise InputError(f"c_sky must be >= 0 N s/m and finite, got {c_sky!r}")
        self.limit = float(limit)

    def __call__(self, x, zr, acc) -> float:
        return min(max(-self.c_sky * x[2], -self.limit), self.limit)


def relative_model(car: QuarterCar):
    """(A_xi, B_xi, T) of the relative state xi = T x + (0, -zr, 0, 0) (road-free plant)."""
    A, B = linear.state_space(car)
    T = np.array([[1.0, -1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    Ti = np.linalg.inv(T)
    return T @ A @ Ti, T @ B[:, :1], T


class LQR:
    """LQR state feedback on the relative state (weights in the module docstring)."""

    name = "lqr"

    def __init__(self, car: QuarterCar, a0=1.0, s0=0.05, t0=None, f0=FORCE_LIMIT, limit=FORCE_LIMIT):
        import control

        Ax, Bx, T = relative_model(car)
        Ti = np.linalg.inv(T)
        t0 = (car.m1 + car.m2) * G / car.k2 if t0 is None else float(t0)
        for name, v in (("a0", a0), ("s0", s0), ("t0", t0), ("f0", f0)):
            if not (math.isfinite(v) and v > 0):
                raise InputError(f"{name} must be > 0 and finite, got {v!r}")
        Ca, Da = kernels.output_matrices("body_acc")(*car.as_tuple())
        ca, da = Ca[0] @ Ti, float(Da[0, 0])  # zk'' = ca xi + da fa (the zr terms cancel)
        Q = np.outer(ca, ca) / a0**2
        Q[0, 0] += 1 / s0**2
        Q[1, 1] += 1 / t0**2
        N = (ca * da / a0**2)[:, None]
        R = np.array([[1 / f0**2 + da**2 / a0**2]])
        K, _, _ = control.lqr(Ax, Bx, Q, R, N)
        self.K = np.asarray(K)[0]
        self.weights = {"a0": a0, "s0": s0, "t0": t0, "f0": f0}
        self.limit = float(limit)
        self._k = self.K.tolist()

    def __call__(self, x, zr, acc) -> float:
        k = self._k
        f = -(k[0] * (x[0] - x[1]) + k[1] * (x[1] - zr) + k[2] * x[2] + k[3] * x[3])
        return min(max(f, -self.limit), self.limit)


def make_controller(name: str, car: QuarterCar, **options):
    """Controller by name (one of :data:`CONTROLLERS`); ValueError otherwise."""
    key = str(name).strip().lower()
    if key == "passive":
        return Passive()
    if key == "fuzzy":
        from .flc import FuzzyController

        return Fuzzy(FuzzyController(**options))
    if key == "skyhook":
        return Skyhook(car, **options)
    if key == "lqr":
        return LQR(car, **options)
    raise InputError(f"controller {name!r} is unknown: controller must be one of {', '.join(CONTROLLERS)}")
