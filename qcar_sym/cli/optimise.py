"""``optimise``: eq. 32-33 design optimisation by SQP (SLSQP) or a GA (pymoo), as JSON.

Prints one JSON object whose keys do not depend on the flags (:mod:`._optimise_json`,
docs/reference.md).  Exit 0 for a feasible optimum; 1 when no design meets the constraints
(``INFEASIBLE`` on stderr; the JSON, or the text, of the least-infeasible design is still printed)."""

from __future__ import annotations

from ..errors import InputError
from ._model_commands import add_optimise_options, run_optimise
from .common import MAX_SEED, choice, int_in_range, positive, seed_type

ORDER = 40
HELP = "optimise the design (eq. 32-33) by SQP or a genetic algorithm"
DESCRIPTION = (
    "Minimise RMS body acceleration subject to the eq. 33 constraints and bounds. The GA "
    "defaults to population 40 x 60 generations (the reproduction table and notebook 07 run "
    "30 x 40, seed 1). Exit 1 (INFEASIBLE on stderr, the least-infeasible design still "
    "printed) when no design meets the constraints, e.g. --constraints paper."
)
EPILOG = "example: python -m qcar_sym optimise --method ga --seed 3 --json"

METHODS = ("sqp", "ga")
VARIANTS = ("exact", "paper")
#: Accepted GA sizes (a typo must not run for hours): population and generations.
POP_SIZE_RANGE = (2, 1000)
GENERATIONS_RANGE = (1, 1000)


def run(args) -> int:
    """Run ``qcar_sym optimise``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
    """
    import math

    from qcar_sym.road.psd import intensity

    q = intensity(args.speed, road_coefficient=args.road_coefficient)  # pi R V
    if not (math.isfinite(q) and q > 0):
        raise InputError(
            f"--road-coefficient {args.road_coefficient:g} and --speed {args.speed:g} give q = pi R V = {q:g} "
            "m^2/s, out of range: q must be > 0 and finite"
        )
    return run_optimise(args, q)


def add_flags(p) -> None:
    """Add the flags of the ``optimise`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    p.add_argument(
        "--method",
        type=choice("--method", METHODS),
        metavar="{sqp,ga}",
        required=True,
        help="sqp (SLSQP, scaled, exact gradients) or ga (pymoo); any case",
    )
    for flag, printed in (("--objective", "eq. 32"), ("--constraints", "eq. 30-31")):
        p.add_argument(
            flag,
            type=choice(flag, VARIANTS),
            metavar="{exact,paper}",
            default="exact",
            help=f"exact (the exact RMS) or paper ({printed} as printed); default exact",
        )
    p.add_argument("--seed", type=seed_type, help=f"GA seed, 0..{MAX_SEED} (default 1)")
    p.add_argument(
        "--pop-size",
        type=int_in_range(*POP_SIZE_RANGE, "pop_size"),
        help="GA population, {}..{} (default 40; the reproduction table uses 30)".format(*POP_SIZE_RANGE),
    )
    p.add_argument(
        "--generations",
        type=int_in_range(*GENERATIONS_RANGE, "n_gen"),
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
