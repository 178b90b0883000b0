"""Design optimisation of any model over any subset of its parameters (eq. 32-33, generic).

Minimise the exact random-road RMS of one output (default: the model's first RMS output,
body or seat acceleration) subject to ``RMS(output) <= limit`` for chosen outputs, over
the chosen parameters within their bounds; the others stay at the design given.  Every
RMS scales with sqrt(q), so the objective is divided by its value at the start and each
constraint is written ``1 - RMS / limit >= 0`` scaled the same way: the optimum does not
depend on the road intensity until a constraint binds, and SLSQP sees numbers of order one.

* ``method="sqp"``: SLSQP on variables scaled to [0, 1]; gradients by central differences
  evaluated as one batch of 2k + 1 designs (:func:`qcar_sym.analysis.road_rms.rms_batch`);
* ``method="ga"``: pymoo's GA, seeded, the whole population in one batch per generation.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from qcar_sym.analysis.rms import GRAVITY
from qcar_sym.analysis.road_rms import TRACKS, rms_batch
from qcar_sym.errors import InputError
from qcar_sym.models.vehicle import Vehicle

__all__ = ["ModelOptimum", "optimise_model"]


@dataclass(frozen=True)
class ModelOptimum:
    """Result of :func:`optimise_model` (SI; RMS values in each output's unit)."""

    model: str
    method: str
    parameters: dict[str, float]
    varied: tuple[str, ...]
    objective: str
    objective_value: float
    constraints: dict[str, dict[str, float]]
    feasible: bool
    max_violation: float  # largest RMS / limit - 1 over the constraints (0 when feasible)
    success: bool
    message: str
    iterations: int
    evaluations: int
    seconds: float
    history: list[float] = field(default_factory=list)


class _Problem:
    def __init__(self, vehicle, vary, objective, limits, q, speed, tracks, g):
        m = vehicle.model
        self.vehicle, self.model = vehicle, m
        if not vary:
            raise InputError("vary: give at least one parameter to optimise, NAME=(lo, hi)")
        self.names = tuple(vary)
        lo, hi = [], []
        for name, bounds in vary.items():
            p = m.parameter(name)
            try:
                a, b = (float(x) for x in bounds)
            except (TypeError, ValueError):
                raise InputError(f"vary {name}: bounds must be two numbers (lo, hi)") from None
            p.check(a)
            p.check(b)
            if not a < b:
                raise InputError(f"vary {name}: lower bound {a:g} must be below upper bound {b:g}")
            lo.append(a)
            hi.append(b)
        self.lo, self.hi = np.array(lo), np.array(hi)
        self.objective = objective or m.rms_outputs[0]
        m.output(self.objective)
        self.limits = dict(limits)
        for k, v in self.limits.items():
            m.output(k)
            if not (math.isfinite(v) and v > 0):
                raise InputError(f"limit of {k} = {v!r} is out of range: must be > 0, finite")
        if tracks not in TRACKS:
            raise InputError(f"tracks must be one of {', '.join(TRACKS)}, got {tracks!r}")
        self.outputs = (self.objective, *self.limits)
        self.q, self.speed, self.tracks, self.g = q, speed, tracks, g
        self.base = vehicle.as_dict()
        self.evaluations = 0
        self.scale = 1.0

    def to_params(self, z):
        z = np.atleast_2d(z)
        p = {k: np.full(z.shape[0], v) for k, v in self.base.items()}
        for i, name in enumerate(self.names):
            p[name] = self.lo[i] + np.clip(z[:, i], 0.0, 1.0) * (self.hi[i] - self.lo[i])
        return p

    def rms(self, z) -> np.ndarray:
        z = np.atleast_2d(z)
        self.evaluations += z.shape[0]
        return rms_batch(self.model, self.to_params(z), self.q, self.speed, self.tracks, self.outputs, self.g)

    def scaled(self, z):
        """(objective / scale, constraints 1 - rms/limit) for rows of z."""
        r = self.rms(z)
        if np.any(~np.isfinite(r[:, 0])):
            raise InputError(
                f"objective {self.objective} has no stationary RMS (infinite): choose another output"
            )
        c = (
            1.0 - r[:, 1:] / np.array([self.limits[k] for k in self.limits])
            if self.limits
            else np.zeros((len(r), 0))
        )
        return r[:, 0] / self.scale, c, r


def optimise_model(
    vehicle: Vehicle,
    vary: Mapping[str, tuple[float, float]],
    objective: str | None = None,
    limits: Mapping[str, float] | None = None,
    *,
    q: float,
    speed: float,
    tracks: str = "independent",
    method: str = "sqp",
    seed: int = 1,
    pop_size: int = 40,
    n_gen: int = 60,
    g: float = GRAVITY,
) -> ModelOptimum:
    """Optimise the design; see the module docstring.

    Examples
    --------
    >>> from qcar_sym.design.model_optimise import optimise_model
    >>> from qcar_sym.models.vehicle import Vehicle
    >>> r = optimise_model(Vehicle.default("half"), {"csf": (500, 6000), "csr": (500, 6000)},
    ...                    limits={"suspension_travel_front": 0.008}, q=8e-4, speed=20.0)
    >>> r.success, r.feasible, sorted(r.varied)
    (True, True, ['csf', 'csr'])
    """
    P = _Problem(vehicle, dict(vary), objective, limits or {}, q, speed, tracks, g)
    z0 = np.clip((np.array([P.base[n] for n in P.names]) - P.lo) / (P.hi - P.lo), 0.0, 1.0)
    P.scale = float(P.scaled(z0)[0][0])
    t0 = time.perf_counter()
    if method == "sqp":
        z, nit, success, message, history = _sqp(P, z0)
    elif method == "ga":
        z, nit, success, message, history = _ga(P, seed, pop_size, n_gen)
    else:
        raise InputError(f"method {method!r} is unknown: method must be sqp or ga")
    seconds = time.perf_counter() - t0
    f, c, r = P.scaled(z)
    viol = float(max(0.0, -c.min())) if c.size else 0.0
    params = {k: float(v[0]) for k, v in P.to_params(z).items()}
    cons = {k: {"rms": float(r[0, i + 1]), "limit": float(P.limits[k])} for i, k in enumerate(P.limits)}
    return ModelOptimum(
        model=P.model.name,
        method=method,
        parameters=params,
        varied=P.names,
        objective=P.objective,
        objective_value=float(r[0, 0]),
        constraints=cons,
        feasible=viol <= 1e-6,
        max_violation=viol,
        success=bool(success and viol <= 1e-6),
        message=message
        if viol <= 1e-6
        else f"{message}; infeasible: an RMS reaches {1 + viol:.3g} x its limit",
        iterations=nit,
        evaluations=P.evaluations,
        seconds=seconds,
        history=[h * P.scale for h in history],
    )


def _fd(P, z, h=1e-6):
    k = z.size
    Z = np.vstack([z, z + h * np.eye(k), z - h * np.eye(k)])
    f, c, _ = P.scaled(Z)
    gf = (f[1 : k + 1] - f[k + 1 :]) / (2 * h)
    gc = ((c[1 : k + 1] - c[k + 1 :]) / (2 * h)).T
    return f[0], c[0], gf, gc


def _sqp(P, z0):
    from scipy.optimize import minimize

    cache = {}

    def ev(z):
        key = tuple(np.round(z, 15))
        if key not in cache:
            cache.clear()
            cache[key] = _fd(P, np.clip(z, 0.0, 1.0))
        return cache[key]

    history = []
    cons = [{"type": "ineq", "fun": lambda z: ev(z)[1], "jac": lambda z: ev(z)[3]}] if P.limits else []
    res = minimize(
        lambda z: ev(z)[0],
        z0,
        jac=lambda z: ev(z)[2],
        method="SLSQP",
        bounds=[(0.0, 1.0)] * z0.size,
        constraints=cons,
        callback=lambda z: history.append(float(ev(z)[0])),
        options={"maxiter": 200, "ftol": 1e-10},
    )
    return np.clip(res.x, 0.0, 1.0), int(res.nit), bool(res.success), str(res.message), history


def _ga(P, seed, pop_size, n_gen):
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.callback import Callback
    from pymoo.core.problem import Problem as PymooProblem
    from pymoo.optimize import minimize

    for name, v, least in (("pop_size", pop_size, 2), ("n_gen", n_gen, 1)):
        if int(v) != v or v < least:
            raise InputError(f"{name} = {v!r} is out of range: {name} must be an integer >= {least}")
    nc = len(P.limits)

    class _Pm(PymooProblem):
        def __init__(self):
            super().__init__(n_var=len(P.names), n_obj=1, n_ieq_constr=nc, xl=0.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            f, c, _ = P.scaled(x)
            out["F"] = f[:, None]
            if nc:
                out["G"] = -c

    class _History(Callback):
        def __init__(self):
            super().__init__()
            self.best = []

        def notify(self, algorithm):
            opt = algorithm.opt
            if opt is not None and len(opt):
                self.best.append(float(opt[0].F[0]))

    cb = _History()
    res = minimize(
        _Pm(), GA(pop_size=int(pop_size)), ("n_gen", int(n_gen)), seed=int(seed), callback=cb, verbose=False
    )
    pop = res.pop
    if res.X is not None:
        z = np.asarray(res.X, dtype=float)
        return z, int(res.algorithm.n_gen), True, "feasible design found", cb.best
    # no feasible design: the least infeasible member of the final population
    G = np.atleast_2d(pop.get("G"))
    worst = np.max(np.clip(G, 0, None), axis=1)
    z = np.asarray(pop.get("X")[int(np.argmin(worst))], dtype=float)
    return z, int(res.algorithm.n_gen), False, "no feasible design found", cb.best
