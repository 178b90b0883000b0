"""``optimise --model`` and ``simulate --model``: the generic paths of the two commands.

``optimise --model NAME --vary NAME=LO:HI ... [--limit OUTPUT=MAX ...]`` minimises the
exact random-road RMS of ``--objective-output`` (default: the model's first RMS output)
over the varied parameters; ``--model quarter`` without ``--vary`` uses the eq. 33 box and
limits (passed in from the paper's data here, at the command line, not by the core).
``add_simulate_options`` adds ``simulate``'s model flags (the command itself,
:mod:`qcar_sym.cli.simulate`, runs every model through one path).
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from ..errors import InputError
from ._model_options import add_model_options, name_range, vehicle_from_args

__all__ = ["add_optimise_options", "add_simulate_options", "run_optimise"]


def _limit(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    try:
        v = float(value)
    except ValueError:
        v = math.nan
    if not sep or not name.strip() or not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"expected OUTPUT=MAX with MAX > 0, got {text!r}")
    return name.strip(), v


def add_optimise_options(p: argparse.ArgumentParser) -> None:
    """``--model``, ``--param``, ``--params``, ``--vary``, ``--limit``, ``--objective-output``, ``--tracks``."""
    add_model_options(p)
    g = p.add_argument_group("any model (with --model)")
    g.add_argument(
        "--params", metavar="FILE", help="JSON file with some of the model's parameters (the start design)"
    )
    g.add_argument(
        "--vary",
        type=name_range,
        action="append",
        default=[],
        metavar="NAME=LO:HI",
        help="a parameter to optimise, with bounds (repeatable)",
    )
    g.add_argument(
        "--limit",
        type=_limit,
        action="append",
        default=[],
        metavar="OUTPUT=MAX",
        help="constraint RMS(OUTPUT) <= MAX (repeatable)",
    )
    g.add_argument(
        "--objective-output",
        metavar="OUTPUT",
        help="output whose RMS is minimised (default: the model's first RMS output)",
    )
    g.add_argument(
        "--tracks",
        choices=("independent", "correlated"),
        default="independent",
        help="full car: wheel tracks",
    )


def _paper_quarter_problem():
    """The eq. 33 box and limits of the paper for ``--model quarter`` without ``--vary``."""
    from qcar_sym.paper.optimise import BOUNDS, LIMITS

    return dict(BOUNDS), {"tyre_load_ratio": LIMITS["a"], "suspension_travel": LIMITS["b"]}


def run_optimise(args, q: float) -> int:
    """The generic ``optimise`` (exit 1 when no feasible design is found)."""
    from qcar_sym.design.model_optimise import optimise_model

    if args.objective != "exact" or args.constraints != "exact":
        raise InputError("--objective/--constraints paper apply to the paper's quarter car without --model")
    vehicle = vehicle_from_args(args)
    vary = dict(args.vary)
    limits = dict(args.limit)
    if not vary:
        if vehicle.model.name != "quarter":
            raise InputError(
                f"--vary: give at least one parameter of model {vehicle.model.name!r} to optimise, NAME=LO:HI"
            )
        vary, paper_limits = _paper_quarter_problem()
        limits = limits or paper_limits
    if args.method == "sqp" and args.seed is not None:
        raise InputError("--seed applies to --method ga only (SQP is deterministic)")
    res = optimise_model(
        vehicle,
        vary,
        args.objective_output,
        limits,
        q=q,
        speed=args.speed,
        tracks=args.tracks,
        method=args.method,
        seed=1 if args.seed is None else args.seed,
        pop_size=args.pop_size,
        n_gen=args.generations,
    )
    out = {
        "model": res.model,
        "method": res.method,
        "parameters": res.parameters,
        "varied": {n: list(vary[n]) for n in res.varied},
        "objective": res.objective,
        "objective_value": res.objective_value,
        "constraints": res.constraints,
        "feasible": res.feasible,
        "max_violation": res.max_violation,
        "success": res.success,
        "message": res.message,
        "iterations": res.iterations,
        "evaluations": res.evaluations,
        "problem": {"q_m2_s": q, "speed_m_s": args.speed, "tracks": args.tracks},
    }
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        unit = vehicle.model.output(res.objective).unit
        print(f"{res.method} on model {res.model}: {res.message}")
        for n in res.varied:
            print(f"  {n:<6} = {res.parameters[n]:.6g}")
        print(f"  RMS {res.objective} = {res.objective_value:.6g} {unit}")
        for k, c in res.constraints.items():
            print(f"  RMS {k} = {c['rms']:.6g} (limit {c['limit']:g})")
    if not res.feasible:
        print(
            f"INFEASIBLE: an RMS reaches {1 + res.max_violation:.3g} x its limit at the design above",
            file=sys.stderr if args.json else sys.stdout,
        )
        return 1
    return 0


def add_simulate_options(p: argparse.ArgumentParser) -> None:
    """``--model``, ``--param``, ``--ct`` and ``--tracks`` for ``simulate``."""
    add_model_options(p)
    p.add_argument(
        "--tracks",
        choices=("independent", "correlated"),
        default="independent",
        help="full car: wheel tracks",
    )
