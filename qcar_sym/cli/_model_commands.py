"""The generic path of ``optimise --model`` and the model flags of ``simulate``.

``optimise --model NAME --vary NAME=LO:HI ... [--limit OUTPUT=MAX ...]`` minimises the
exact random-road RMS of ``--objective-output`` (default: the model's first RMS output)
over the varied parameters; ``--model quarter`` without ``--vary`` uses the eq. 33 box and
limits (the paper's data, passed in here at the command line, not by the core) plus
``--limit``.  Its JSON is the one object of ``optimise --json`` (:mod:`._optimise_json`).
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from ..errors import InputError
from ._model_options import add_model_options, name_range, vehicle_from_args
from .common import ascii_float

__all__ = ["add_optimise_options", "add_simulate_options", "run_optimise"]

_TRACKS = {
    "choices": ("independent", "correlated"),
    "default": "independent",
    "help": "full car: wheel tracks",
}


def _limit(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    try:
        v = ascii_float(value)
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
    g.add_argument("--tracks", **_TRACKS)


def _eq33_problem(args, q: float) -> dict:
    """The paper's eq. 33 problem for the quarter car without ``--vary`` (its box, limits a
    and b, start and normalisation, passed in from the paper here, at the command line,
    not by the core); ``--limit`` adds to the limits (on a limited output: its value)."""
    from qcar_sym.paper.optimise import Problem, arguments

    kw = arguments(Problem(objective=args.objective, constraints=args.constraints, q=q))
    if args.method == "ga":
        kw["norm"] = 1.0  # the GA compares raw objectives
    kw["limits"] = {**kw["limits"], **dict(args.limit)}
    kw["speed"] = args.speed
    return kw


def run_optimise(args, q: float) -> int:
    """``optimise`` with or without ``--model`` (exit 1 when no feasible design is found)."""
    from qcar_sym.design.model_optimise import optimise_model

    vehicle = vehicle_from_args(args)
    variants = (args.objective, args.constraints)
    if variants != ("exact", "exact") and vehicle.model.name != "quarter":
        raise InputError("--objective/--constraints paper apply to the paper's quarter car only")
    ga = ("--seed", "--pop-size", "--generations")
    ga_only = [f for f in ga if getattr(args, f[2:].replace("-", "_")) is not None]
    if args.method == "sqp" and ga_only:
        raise InputError(f"{ga_only[0]} applies to --method ga only (SQP is deterministic, no population)")
    if args.vary:
        kw = {"vary": dict(args.vary), "limits": dict(args.limit), "q": q, "speed": args.speed}
        kw.update(objective=args.objective_output, variants=variants)
    elif vehicle.model.name == "quarter":
        kw = _eq33_problem(args, q)
        kw["objective"] = args.objective_output or kw["objective"]
    else:
        raise InputError(
            f"--vary: give at least one parameter of model {vehicle.model.name!r} to optimise, NAME=LO:HI"
        )
    res = optimise_model(
        vehicle,
        **kw,
        tracks=args.tracks,
        method=args.method,
        seed=1 if args.seed is None else args.seed,
        pop_size=40 if args.pop_size is None else args.pop_size,
        n_gen=60 if args.generations is None else args.generations,
    )
    out = _model_object(res, vehicle, kw["vary"], q, args)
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


def _model_object(res, vehicle, vary: dict, q: float, args) -> dict:
    """The JSON object (:mod:`qcar_sym.cli._optimise_json`) of a run."""
    from ._optimise_json import optimise_object, rms_at

    best = vehicle.replace(**res.parameters)
    return optimise_object(
        vehicle.model,
        res.constraints,
        {
            "objective": args.objective,
            "constraints": args.constraints,
            "q_m2_s": q,
            "speed_m_s": args.speed,
            "tracks": args.tracks,
        },
        method=res.method,
        x={n: res.parameters[n] for n in res.varied},
        parameters=res.parameters,
        varied={n: list(vary[n]) for n in res.varied},
        objective_value=res.objective_value,
        objective_output=res.objective,
        rms=rms_at(best, q, args.speed, args.tracks),
        feasible=res.feasible,
        success=res.success,
        message=res.message,
        history_length=len(res.history),
        nit=res.iterations,
        nfev=res.evaluations,
        njev=res.njev,
        iterations=res.iterations,
        evaluations=res.evaluations,
        active=res.active,
        kkt=res.kkt,
    )


def add_simulate_options(p: argparse.ArgumentParser) -> None:
    """``--model``, ``--param``, ``--ct`` and ``--tracks`` for ``simulate``."""
    add_model_options(p)
    p.add_argument("--tracks", **_TRACKS)
