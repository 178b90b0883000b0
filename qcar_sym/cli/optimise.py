"""``optimise``: eq. 32-33 design optimisation by SQP (SLSQP) or a GA (pymoo), as JSON.

Prints one JSON object whose keys do not depend on the flags (:mod:`._optimise_json`):
the method, the optimum ``x`` (m1, m2, cs, k1, k2; SI) and ``parameters`` (every parameter
of the model), the objective's value (``objective``, also ``objective_m_s2``,
``objective_value``) and output (``objective_output``), the exact RMS at the optimum
(``rms``: ``body_acc``, ``suspension_travel``, ``tyre_load_ratio`` and the unit-suffixed
``body_acc_m_s2``, ``suspension_travel_m``), ``constraints`` (``{output: {"rms",
"limit"}}``) and their ``constraint_margins``, ``feasible``, iteration/evaluation counts
and ``history_length`` (entries of the convergence history).
Exit 0 for a feasible optimum; 1 when no design meets the constraints (``INFEASIBLE`` on
stderr; the JSON, or the text, of the least-infeasible design is still printed)."""

from __future__ import annotations

import json
import sys

from ..errors import InputError
from ._model_commands import add_optimise_options, run_optimise
from ._model_options import uses_model_path
from .common import MAX_SEED, check_finite, choice, int_in_range, positive, seed_type

ORDER = 40

METHODS = ("sqp", "ga")
VARIANTS = ("exact", "paper")
#: Accepted GA sizes (a typo must not run for hours): population and generations.
POP_SIZE_RANGE = (2, 1000)
GENERATIONS_RANGE = (1, 1000)


def run(args) -> int:
    import math

    from qcar_sym.analysis.rms import intensity

    q = intensity(args.speed, road_coefficient=args.road_coefficient)  # pi R V
    if not (math.isfinite(q) and q > 0):
        raise InputError(
            f"--road-coefficient {args.road_coefficient:g} and --speed {args.speed:g} give q = pi R V = {q:g} "
            "m^2/s, out of range: q must be > 0 and finite"
        )
    if uses_model_path(args) or args.vary or args.limit or args.params is not None or args.objective_output:
        return run_optimise(args, q)
    if args.method == "sqp" and args.seed is not None:  # before the problem is built
        raise InputError("--seed applies to --method ga only (SQP is deterministic)")
    from qcar_sym.paper.optimise import Problem, ga, sqp

    problem = Problem(objective=args.objective, constraints=args.constraints, q=q)
    if args.method == "sqp":
        res = sqp(problem)
    else:
        res = ga(
            problem,
            seed=1 if args.seed is None else args.seed,
            pop_size=args.pop_size,
            n_gen=args.generations,
        )
    out = _paper_object(res, problem, args)
    check_finite(out)
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(f"{res.method}: {res.message}")
        for name, v in res.x.items():
            print(f"  {name:<3} = {v:.6g}")
        print(f"  objective = {res.objective:.6g} m/s^2, history length {len(res.history)}")
    if not res.feasible:
        worst = max(res.constraints, key=res.constraints.get)
        line = (
            f"INFEASIBLE: no feasible design found in the eq. 33 box ({worst} = "
            f"{res.constraints[worst]:+.3g} > 0 at the design above)"
        )
        print(line, file=sys.stderr if args.json else sys.stdout)  # stdout stays one JSON object
        return 1
    return 0


def _paper_object(res, problem, args) -> dict:
    """The JSON object (:mod:`qcar_sym.cli._optimise_json`) of an eq. 32-33 run."""
    from qcar_sym.kernels.rms import rms_and_gradient
    from qcar_sym.models.symbols import PARAMETERS
    from qcar_sym.models.vehicle import Vehicle
    from qcar_sym.paper.optimise import BOUNDS

    from ._optimise_json import optimise_object

    vehicle = Vehicle.default("quarter")
    p = [res.x[n] for n in PARAMETERS]
    cv = rms_and_gradient(problem.constraints)(*p, problem.q, problem.g)[0]  # the kernel of the run
    constraints = {
        "tyre_load_ratio": {"rms": cv[2], "limit": problem.a},
        "suspension_travel": {"rms": cv[1], "limit": problem.b},
    }
    d = res.as_dict()
    return optimise_object(
        vehicle.model,
        constraints,
        {
            "objective": args.objective,
            "constraints": args.constraints,
            "q_m2_s": problem.q,
            "speed_m_s": args.speed,
            "tracks": "independent",
        },
        method=res.method,
        x=res.x,
        parameters={**vehicle.as_dict(), **res.x},
        varied={n: list(BOUNDS[n]) for n in PARAMETERS},
        objective_value=res.objective,
        objective_output="body_acc",
        rms=d["rms"],
        feasible=res.feasible,
        success=res.success,
        message=res.message,
        history_length=len(res.history),
        nit=res.nit,
        nfev=res.nfev,
        njev=res.njev,
        iterations=res.nit,
        evaluations=res.nfev,
        active=res.active,
        kkt=res.kkt,
    )


def register(sub) -> None:
    p = sub.add_parser(
        "optimise",
        help="optimise the design (eq. 32-33) by SQP or a genetic algorithm",
        description=(
            "Minimise RMS body acceleration subject to the eq. 33 constraints and bounds. The GA "
            "defaults to population 40 x 60 generations (the reproduction table and notebook 07 run "
            "30 x 40, seed 1). Exit 1 (INFEASIBLE on stderr, the least-infeasible design still "
            "printed) when no design meets the constraints, e.g. --constraints paper."
        ),
        epilog="example: python -m qcar_sym optimise --method ga --seed 3 --json",
    )
    p.add_argument(
        "--method",
        type=choice("--method", METHODS),
        metavar="{sqp,ga}",
        required=True,
        help="sqp (SLSQP, scaled, exact gradients) or ga (pymoo); any case",
    )
    p.add_argument(
        "--objective",
        type=choice("--objective", VARIANTS),
        metavar="{exact,paper}",
        default="exact",
        help="exact (the exact RMS) or paper (eq. 32 as printed); default exact",
    )
    p.add_argument(
        "--constraints",
        type=choice("--constraints", VARIANTS),
        metavar="{exact,paper}",
        default="exact",
        help="exact (the exact RMS) or paper (eq. 30-31 as printed); default exact",
    )
    p.add_argument("--seed", type=seed_type, help=f"GA seed, 0..{MAX_SEED} (default 1)")
    p.add_argument(
        "--pop-size",
        type=int_in_range(*POP_SIZE_RANGE, "pop_size"),
        default=40,
        help="GA population, {}..{} (default 40; the reproduction table uses 30)".format(*POP_SIZE_RANGE),
    )
    p.add_argument(
        "--generations",
        type=int_in_range(*GENERATIONS_RANGE, "n_gen"),
        default=60,
        help="GA generations, {}..{} (default 60; the reproduction table uses 40)".format(*GENERATIONS_RANGE),
    )
    p.add_argument(
        "--speed",
        type=positive("speed", "m/s"),
        default=40.0,
        metavar="V",
        help="speed [m/s] > 0 (default 40)",
    )
    p.add_argument(
        "--road-coefficient",
        type=positive("road coefficient R", "m"),
        default=6.5e-6,
        metavar="R",
        help="road irregularity coefficient R [m] > 0 in q = pi R V (default 6.5e-6); the optimum "
        "does not depend on R V until a constraint binds",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_optimise_options(p)
    p.set_defaults(func=run)
