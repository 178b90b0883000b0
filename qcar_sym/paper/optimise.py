"""Design optimisation of eq. 32-33: minimise RMS body acceleration under RMS constraints.

Design variables are the five parameters (:data:`qcar_sym.models.symbols.PARAMETERS` order,
SI).  Constraints (eq. 33): RMS dynamic tyre load / static weight <= a = 0.5, RMS
suspension working space <= b = 0.05 m, and the printed bounds.  :func:`sqp` runs
``scipy.optimize.minimize(method="SLSQP")`` on variables scaled to [0, 1] with the exact
SymPy gradients (:mod:`qcar_sym.kernels.rms`); :func:`ga` runs pymoo's GA (seeded).
Both record a convergence history.  The objective and the constraints can each be the
exact RMS or the paper's printed formula (``"exact"`` / ``"paper"``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from qcar_sym.analysis.rms import GRAVITY
from qcar_sym.errors import InputError
from qcar_sym.models.symbols import PARAMETERS

from . import printed_rms as paper_rms

__all__ = ["BOUNDS", "FEASIBILITY_TOL", "LIMITS", "Problem", "Result", "ga", "kkt", "sqp"]

#: Eq. 33 bounds as printed, [lower, upper] per parameter (SI), in the symbol table's
#: order (:data:`qcar_sym.models.symbols.PARAMETERS`, the order of ``x`` and of every kernel).
BOUNDS: dict[str, tuple[float, float]] = {
    n: (float(paper_rms.EQ33_BOUNDS[n][0]), float(paper_rms.EQ33_BOUNDS[n][1])) for n in PARAMETERS
}
#: Eq. 33 constraint limits: a on the tyre-load ratio [-], b on the working space [m].
LIMITS = {"a": float(paper_rms.EQ33_LIMITS["a"]), "b": float(paper_rms.EQ33_LIMITS["b"])}
_VARIANTS = ("exact", "paper")
#: Accepted violation of a scaled constraint ``c = sigma / limit - 1`` (relative to the limit).
FEASIBILITY_TOL = 1e-8


@dataclass(frozen=True)
class Problem:
    """Eq. 32-33 at white road-velocity intensity q [m^2/s] (default pi R V, R = 6.5e-6, V = 40).

    ``objective`` / ``constraints``: ``"exact"`` or ``"paper"`` (eq. 29-31 as printed).
    ``bounds``: {name: (lower, upper)} for all five parameters.
    """

    objective: str = "exact"
    constraints: str = "exact"
    q: float = field(default_factory=lambda: paper_rms.paper_intensity())
    a: float = LIMITS["a"]
    b: float = LIMITS["b"]
    bounds: dict = field(default_factory=lambda: dict(BOUNDS))
    g: float = GRAVITY

    def __post_init__(self) -> None:
        for name in ("objective", "constraints"):
            if getattr(self, name) not in _VARIANTS:
                raise InputError(
                    f"{name} = {getattr(self, name)!r} is unknown: {name} must be exact or paper"
                )
        if set(self.bounds) != set(PARAMETERS):
            raise InputError(f"bounds must give (lower, upper) for each of {', '.join(PARAMETERS)}")
        for n, (lo, hi) in self.bounds.items():
            if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
                raise InputError(f"bounds of {n} = ({lo}, {hi}) are out of range: need 0 < lower < upper")
        for name in ("q", "a", "b"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise InputError(f"{name} = {v!r} is out of range: {name} must be > 0, finite")

    @property
    def lower(self) -> np.ndarray:
        return np.array([self.bounds[n][0] for n in PARAMETERS])

    @property
    def upper(self) -> np.ndarray:
        return np.array([self.bounds[n][1] for n in PARAMETERS])

    def evaluate(self, p):
        """Objective (...,), constraints (..., 2) as ``(tyre / a - 1, travel / b - 1) <= 0``,
        and their gradients (..., 5) and (..., 2, 5) with respect to the parameters."""
        from qcar_sym.kernels.rms import rms_and_gradient

        p = np.asarray(p, dtype=float)
        args = (*np.moveaxis(p, -1, 0), self.q, self.g)
        fv, fj = rms_and_gradient(self.objective)(*args)
        cv, cj = (fv, fj) if self.constraints == self.objective else rms_and_gradient(self.constraints)(*args)
        lim = np.array([self.a, self.b])
        c = cv[..., [2, 1]] / lim - 1.0
        dc = cj[..., [2, 1], :] / lim[:, None]
        return fv[..., 0], c, fj[..., 0, :], dc

    def value_kernels(self):
        """``(objective, constraints)``: functions of p (..., 5) giving the objective (...,)
        and the constraints (..., 2) of :meth:`evaluate` without gradients.

        They evaluate the values-only kernels (:func:`qcar_sym.kernels.rms.rms`), each only
        the outputs it needs (SLSQP's finite differences call them separately).
        """
        from qcar_sym.kernels.rms import rms

        f_obj = rms(self.objective, ("body_acc",))
        f_con = rms(self.constraints, ("tyre_load_ratio", "suspension_travel"))
        lim = np.array([self.a, self.b])
        q, g = self.q, self.g

        def objective(p):
            p = np.asarray(p, dtype=float)
            return f_obj(*np.moveaxis(p, -1, 0), q, g)[..., 0]

        def constraints(p):
            p = np.asarray(p, dtype=float)
            return f_con(*np.moveaxis(p, -1, 0), q, g) / lim - 1.0

        return objective, constraints

    def rms(self, p) -> dict[str, float]:
        """Exact RMS of all three outputs at one design (for reporting)."""
        from qcar_sym.analysis.rms import rms_batch

        vals = rms_batch(*np.asarray(p, dtype=float), self.q, "exact", self.g)
        return {
            "body_acc": float(vals[0]),
            "suspension_travel": float(vals[1]),
            "tyre_load_ratio": float(vals[2]),
        }


@dataclass
class Result:
    """Outcome of one optimisation run (SI; ``x`` keyed by parameter name)."""

    method: str
    x: dict[str, float]
    objective: float
    constraints: dict[str, float]
    rms: dict[str, float]
    history: list[float]
    nit: int
    nfev: int
    njev: int
    success: bool
    message: str
    seconds: float
    active: list[str] = field(default_factory=list)
    kkt: dict | None = None

    @property
    def feasible(self) -> bool:
        """Every scaled constraint ``sigma / limit - 1`` is <= :data:`FEASIBILITY_TOL`."""
        return bool(max(self.constraints.values()) <= FEASIBILITY_TOL)

    def as_dict(self) -> dict:
        """JSON-ready dict (the CLI's ``optimise --json``); ``feasible`` see :attr:`feasible`."""
        return {
            "method": self.method,
            "x": self.x,
            "objective": self.objective,
            "constraints": self.constraints,
            # the unit-suffixed names of ``analyse --json`` are added beside the old ones
            # (JSON keys are a public contract: add, never rename)
            "rms": {
                **self.rms,
                "body_acc_m_s2": self.rms["body_acc"],
                "suspension_travel_m": self.rms["suspension_travel"],
            },
            "objective_m_s2": self.objective,
            "parameters": dict(self.x),
            "history_length": len(self.history),
            "nit": self.nit,
            "nfev": self.nfev,
            "njev": self.njev,
            "success": self.success,
            "feasible": self.feasible,
            "message": self.message,
            "active": self.active,
            "kkt": self.kkt,
        }


def _constraint_dict(c) -> dict[str, float]:
    return {"tyre_load_ratio/a - 1": float(c[0]), "suspension_travel/b - 1": float(c[1])}


def kkt(problem: Problem, p, tol: float = 1e-6) -> tuple[list[str], dict]:
    """Active set and a KKT check at p (scaled variables, non-negative least squares).

    Active: bounds within ``tol`` of the box (in [0, 1] scaled variables) and constraints
    with ``|c| <= tol`` (``c = sigma / limit - 1``, relative to the limit); a violated
    constraint (``c > tol``) is not active but counted in ``max_violation``.
    Returns ``(active, {"multipliers": {...}, "stationarity": r, "max_violation": v})``
    with r the norm of ``grad f + sum(lambda_i grad g_i)`` over the norm of ``grad f``
    (0 at a KKT point; meaningful only when v <= tol) and ``v = max(c, 0)`` over the two
    constraints, scaled (a fraction of the limit, e.g. 3.8 = 380 % above a).
    """
    from scipy.optimize import nnls

    lo, hi = problem.lower, problem.upper
    span = hi - lo
    z = (np.asarray(p, dtype=float) - lo) / span
    f, c, df, dc = problem.evaluate(p)
    gf = df * span
    names, cols = [], []
    for i, n in enumerate(PARAMETERS):
        if z[i] <= tol:
            names.append(f"{n} >= lower")
            cols.append(-np.eye(5)[i])
        elif z[i] >= 1 - tol:
            names.append(f"{n} <= upper")
            cols.append(np.eye(5)[i])
    for j, n in enumerate(("tyre_load_ratio <= a", "suspension_travel <= b")):
        if abs(c[j]) <= tol:
            names.append(n)
            cols.append(dc[j] * span)
    if cols:
        lam, res = nnls(np.array(cols).T, -gf)
    else:
        lam, res = np.zeros(0), float(np.linalg.norm(gf))
    return names, {
        "multipliers": {n: float(v) for n, v in zip(names, lam, strict=True)},
        "stationarity": float(res / max(np.linalg.norm(gf), 1e-300)),
        "max_violation": float(max(np.max(c), 0.0)),
    }


def sqp(
    problem: Problem,
    x0=None,
    *,
    scaled: bool = True,
    gradient: str = "exact",
    maxiter: int = 200,
    ftol: float = 1e-12,
) -> Result:
    """SLSQP on eq. 32-33 (``scipy.optimize.minimize``).

    ``x0`` in SI, default the middle of the bounds (SLSQP clips a start outside them);
    ``scaled``: variables mapped to [0, 1] (``False``: raw SI variables, which stalls);
    ``gradient``: ``"exact"`` (lambdified SymPy) or ``"fd"`` (SLSQP's finite differences,
    on the values-only kernels of :meth:`Problem.value_kernels`).
    """
    from scipy.optimize import minimize

    if gradient not in ("exact", "fd"):
        raise InputError(f"gradient = {gradient!r} is unknown: gradient must be exact or fd")
    lo, hi = problem.lower, problem.upper
    span = hi - lo if scaled else np.ones(5)
    shift = lo if scaled else np.zeros(5)
    x0 = 0.5 * (lo + hi) if x0 is None else np.asarray(x0, dtype=float)
    to_p = lambda z: shift + span * np.asarray(z)  # noqa: E731
    counts = {"f": 0, "g": 0}
    # Every RMS is proportional to sqrt(q): SLSQP sees the objective normalised to the
    # paper's road (factor exactly 1 there), so its tolerances, and the optimum, do not
    # depend on R V until a constraint binds (at q -> 0 the raw objective is ~ 0).
    norm = float(np.sqrt(paper_rms.paper_intensity() / problem.q))

    if gradient == "exact":

        def value(z):
            return float(problem.evaluate(to_p(z))[0])

        def cfun(z):
            return -problem.evaluate(to_p(z))[1]

    else:  # finite differences need values only: the values-only kernels, no gradients
        f_obj, f_con = problem.value_kernels()

        def value(z):
            return float(f_obj(to_p(z)))

        def cfun(z):
            return -f_con(to_p(z))

    def fun(z):
        counts["f"] += 1
        return value(z) * norm

    def jac(z):
        counts["g"] += 1
        return problem.evaluate(to_p(z))[2] * span * norm

    def cjac(z):
        return -problem.evaluate(to_p(z))[3] * span

    history = [fun((x0 - shift) / span) / norm]
    counts["f"] = 0
    cons = {"type": "ineq", "fun": cfun}
    if gradient == "exact":
        cons["jac"] = cjac
    t0 = time.perf_counter()
    res = minimize(
        fun,
        (x0 - shift) / span,
        method="SLSQP",
        jac=jac if gradient == "exact" else None,
        bounds=list(zip((lo - shift) / span, (hi - shift) / span, strict=True)),
        constraints=[cons],
        callback=lambda zk: history.append(value(zk)),
        options={"maxiter": maxiter, "ftol": ftol},
    )
    seconds = time.perf_counter() - t0
    p = np.clip(to_p(res.x), lo, hi)
    f, c, _, _ = problem.evaluate(p)
    active, check = kkt(problem, p)
    return Result(
        method=f"sqp ({'scaled' if scaled else 'unscaled'}, {gradient} gradient)",
        x={n: float(v) for n, v in zip(PARAMETERS, p, strict=True)},
        objective=float(f),
        constraints=_constraint_dict(c),
        rms=problem.rms(p),
        history=history,
        nit=int(res.nit),
        nfev=int(res.nfev),
        njev=int(res.get("njev", counts["g"])),
        success=bool(res.success),
        message=str(res.message),
        seconds=seconds,
        active=active,
        kkt=check,
    )


def ga(problem: Problem, *, seed: int = 1, pop_size: int = 40, n_gen: int = 60) -> Result:
    """pymoo's single-objective GA (SBX crossover, polynomial mutation, tournament) on eq. 32-33.

    Constraints are handled by pymoo's feasibility-first comparison; the population is
    evaluated in one vectorised kernel call per generation.  ``seed`` is passed to pymoo,
    which seeds its own draws with it; the history is the best objective per generation.
    """
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.callback import Callback
    from pymoo.core.problem import Problem as PymooProblem
    from pymoo.optimize import minimize

    for name, v, least in (("pop_size", pop_size, 2), ("n_gen", n_gen, 1)):
        if int(v) != v or v < least:
            raise InputError(f"{name} = {v!r} is out of range: {name} must be an integer >= {least}")

    class _P(PymooProblem):
        def __init__(self):
            super().__init__(n_var=5, n_obj=1, n_ieq_constr=2, xl=problem.lower, xu=problem.upper)

        def _evaluate(self, x, out, *args, **kwargs):
            f, c, _, _ = problem.evaluate(x)
            out["F"] = f[:, None]
            out["G"] = c

    class _History(Callback):
        def __init__(self):
            super().__init__()
            self.best = []

        def notify(self, algorithm):
            self.best.append(float(algorithm.opt[0].F[0]))

    cb = _History()
    t0 = time.perf_counter()
    res = minimize(
        _P(), GA(pop_size=int(pop_size)), ("n_gen", int(n_gen)), seed=int(seed), callback=cb, verbose=False
    )
    seconds = time.perf_counter() - t0
    # no feasible design: pymoo's res.opt is None; its algorithm keeps the least infeasible
    best = res.opt[0] if res.opt is not None else res.algorithm.opt[0]
    p = np.asarray(best.X, dtype=float)
    f, c, _, _ = problem.evaluate(p)
    active, check = kkt(problem, p, tol=1e-3)
    return Result(
        method=f"ga (pymoo, pop {int(pop_size)}, {int(n_gen)} generations, seed {int(seed)})",
        x={n: float(v) for n, v in zip(PARAMETERS, p, strict=True)},
        objective=float(f),
        constraints=_constraint_dict(c),
        rms=problem.rms(p),
        history=cb.best,
        nit=int(res.algorithm.n_gen),
        nfev=int(res.algorithm.evaluator.n_eval),
        njev=0,
        success=bool(np.all(c <= 0)),
        message="feasible" if np.all(c <= 0) else "no feasible design found (least-infeasible design)",
        seconds=seconds,
        active=active,
        kkt=check,
    )
