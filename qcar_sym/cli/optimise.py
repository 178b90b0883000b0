"""``optimise``: eq. 32-33 design optimisation by SQP (SLSQP) or a GA (pymoo), as JSON.

Prints one JSON object: the method, the optimum ``x`` (m1, m2, cs, k1, k2; SI), the
objective, the exact RMS at the optimum, the constraint values, iteration/evaluation
counts and ``history_length`` (entries of the convergence history).
"""

from __future__ import annotations

import json

from .common import MAX_SEED, check_finite, int_in_range, positive, seed_type

ORDER = 40

#: Accepted GA sizes (a typo must not run for hours): population and generations.
POP_SIZE_RANGE = (2, 1000)
GENERATIONS_RANGE = (1, 1000)


def run(args) -> int:
    from ..optimise import Problem, ga, sqp
    from ..rms import intensity

    q = intensity(args.speed, road_coefficient=args.road_coefficient)
    problem = Problem(objective=args.objective, constraints=args.constraints, q=q)
    if args.method == "sqp":
        if args.seed is not None:
            raise ValueError("--seed applies to --method ga only (SQP is deterministic)")
        res = sqp(problem)
    else:
        res = ga(
            problem,
            seed=1 if args.seed is None else args.seed,
            pop_size=args.pop_size,
            n_gen=args.generations,
        )
    out = res.as_dict()
    out["problem"] = {
        "objective": args.objective,
        "constraints": args.constraints,
        "q_m2_s": q,
        "speed_m_s": args.speed,
    }
    check_finite(out)
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(f"{res.method}: {res.message}")
        for name, v in res.x.items():
            print(f"  {name:<3} = {v:.6g}")
        print(f"  objective = {res.objective:.6f} m/s^2, history length {len(res.history)}")
    return 0


def register(sub) -> None:
    p = sub.add_parser(
        "optimise",
        help="optimise the design (eq. 32-33) by SQP or a genetic algorithm",
        description="Minimise RMS body acceleration subject to the eq. 33 constraints and bounds.",
        epilog="example: python -m qcar_sym optimise --method ga --seed 3 --json",
    )
    p.add_argument(
        "--method", choices=("sqp", "ga"), required=True, help="SLSQP (scaled, exact gradients) or GA"
    )
    p.add_argument(
        "--objective", choices=("exact", "paper"), default="exact", help="exact RMS or eq. 32 as printed"
    )
    p.add_argument(
        "--constraints", choices=("exact", "paper"), default="exact", help="exact RMS or eq. 30-31 as printed"
    )
    p.add_argument("--seed", type=seed_type, help=f"GA seed, 0..{MAX_SEED} (default 1)")
    p.add_argument(
        "--pop-size",
        type=int_in_range(*POP_SIZE_RANGE, "pop_size"),
        default=40,
        help="GA population, {}..{} (default 40)".format(*POP_SIZE_RANGE),
    )
    p.add_argument(
        "--generations",
        type=int_in_range(*GENERATIONS_RANGE, "n_gen"),
        default=60,
        help="GA generations, {}..{} (default 60)".format(*GENERATIONS_RANGE),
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
        help="R [m] > 0 (default 6.5e-6)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)
