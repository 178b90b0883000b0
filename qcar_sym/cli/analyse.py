"""``analyse``: analysis of one car as text or one JSON object (``--json``).

One object for the flags (:func:`_analysis_object`) whose keys depend on the model only,
computed by :func:`qcar_sym.analysis.model_summary.analyse_model` and printed as JSON or
as :func:`~qcar_sym.analysis.model_summary.summary_text`.  ``rms`` holds the stationary
RMS responses on a random road (sec. 10) at q = pi R V [m^2/s] (``--road-coefficient R``,
default 6.5e-6 m, or ``--road iso8608:A..H``; ``--speed V``, default 40 m/s); ``road``
states that road.  The JSON keys are a public contract (docs/reference.md): add, never rename.
"""

from __future__ import annotations

import contextlib
import json

from ..errors import InputError
from ._model_options import add_model_options, uses_model_path, vehicle_from_args
from .common import add_car_options, car_from_args, check_finite, model_range, positive

ORDER = 20
HELP = "analysis of one car, as text or one JSON object"
DESCRIPTION = "Analysis of one car; --json prints one JSON object (with RMS on a random road)."
EPILOG = "example: python -m qcar_sym analyse --json --road iso8608:C --speed 20"


def _road_flag(args, q: float | None = None, unit_variance: float | None = None) -> InputError:
    """The error naming the road flag the user typed, when the road's intensity ``q`` (or
    Gq(n0)) or the RMS it gives (the largest variance at q = 1 is ``unit_variance``)
    overflows floating point; the range is the largest value that keeps them finite."""
    import math

    from qcar_sym.road.psd import N0

    if unit_variance is None:  # the intensity itself overflows: the design's RMS at q = 1 sets the range
        from qcar_sym.analysis.model_summary import analyse_model

        unit = analyse_model(_design(args)[0], 1.0, args.speed, args.tracks)["rms"]
        unit_variance = max(v * v for v in unit["exact"].values() if v is not None) if unit else 1.0
    q_max = 1e300 / max(unit_variance, 1.0)  # the variances are linear in q
    r = args.road_coefficient
    if args.speed != 40.0 or r is None:  # the speed was typed (or only a class was given)
        flag, value, unit = "--speed", args.speed, "m/s"
        limit = value * (q_max / q) if q else q_max / (math.pi * (6.5e-6 if r is None else r))
    else:
        flag, value, unit = "--road-coefficient", r, "m"
        limit = min(q_max * 2 * math.pi * N0**2, q_max / (math.pi * args.speed))
    return InputError(
        f"{flag} = {value:g} {unit} is out of range: the road intensity q = pi R V or the RMS it gives "
        f"overflows floating point; {flag} must be <= {limit:.3g} {unit} here"
    )


def _road(args) -> dict:
    """The random road of the flags; every key present, null where it does not apply."""
    import math

    from qcar_sym.paper.printed_rms import PAPER_R
    from qcar_sym.road import psd

    if args.road is None:
        r = PAPER_R if args.road_coefficient is None else args.road_coefficient
        if not math.isfinite(math.pi * r * args.speed * max(1.0, 1 / (2 * math.pi**2 * psd.N0**2))):
            raise _road_flag(args)  # Gq(n0) = R / (2 pi n0^2) or q = pi R V overflows
    elif not math.isfinite(math.pi * 2 * math.pi * psd.N0**2 * args.speed):
        raise _road_flag(args)
    if args.road is not None and args.road_coefficient is not None:
        raise InputError("give either --road or --road-coefficient, not both")
    if args.road is not None:
        gq, r = psd.parse_road(args.road), None
        q = psd.intensity(args.speed, gq_n0=gq)
    else:
        q, gq = psd.intensity(args.speed, road_coefficient=r), psd.gq_from_coefficient(r)
    return {"q_m2_s": q, "speed_m_s": args.speed, "road": args.road, "road_coefficient_m": r, "gq_n0_m3": gq}


def _design(args):
    """``(vehicle, car)``: the design of the flags; ``car`` is its :class:`QuarterCar` (ct
    dropped) for the quarter model, which names the field of an out-of-range error, else None.

    Without ``--model``/``--param``/``--ct`` the quarter car's flags are validated as
    ``report`` validates them (:func:`~qcar_sym.cli.common.car_from_args`).
    """
    from qcar_sym.models.params import QuarterCar
    from qcar_sym.models.vehicle import Vehicle

    if not uses_model_path(args):
        car = car_from_args(args)
        return Vehicle.from_mapping("quarter", car.as_dict()), car
    vehicle = vehicle_from_args(args)
    if vehicle.model.name != "quarter":
        return vehicle, None
    d = vehicle.as_dict()
    return vehicle, QuarterCar(**{k: d[k] for k in QuarterCar.__dataclass_fields__})


def _check_result(obj, where: str, args, vehicle, car, q: float) -> None:
    """``check_finite`` that names what the user typed: the road flag when only the RMS is not
    finite and it is at q = 1 (the road overflows it), else the parameter farthest from its
    default (``car``: the quarter car's flags; else ``--param``)."""
    import numpy as np

    from qcar_sym.analysis.model_summary import analyse_model

    from .common import vehicle_out_of_range

    def design_error():
        if car is not None:
            check_finite(obj, where, car)
        raise vehicle_out_of_range(vehicle, "the result is")

    try:  # the parts the road does not scale ("exact" in obj: obj is an RMS object)
        check_finite({} if "exact" in obj else {k: v for k, v in obj.items() if k != "rms"}, where)
    except InputError:
        design_error()
    try:
        check_finite(obj, where)
    except InputError:
        with np.errstate(all="ignore"):
            unit = analyse_model(vehicle, 1.0, args.speed, args.tracks)["rms"]
        values = [] if unit is None else list(unit["exact"].values())
        if values and all(v is not None and np.isfinite(v) for v in values):
            raise _road_flag(args, q, max(v * v for v in values)) from None
        design_error()


def _analysis_object(args) -> dict:
    """The one JSON object of ``analyse --json`` for the flags (README: "Command line").

    Its keys depend on the model only, never on the other flags: ``rms`` is null for a
    car without damping; the values of ``rms.paper`` (the printed eq. 29-31, keyed as
    ``rms.exact``) are null unless the car is the paper's quarter car without tyre
    damping (ct = 0).
    """
    road_info = _road(args)  # the flags first, then the model
    vehicle, car = _design(args)
    from qcar_sym.analysis.model_summary import analyse_model

    closed = None  # the paper's car: its symbolic closed-form RMS and the printed eq. 29-31
    if car is not None and car.cs > 0 and vehicle.as_dict()["ct"] == 0:
        from qcar_sym.paper.printed_rms import rms_json

        with model_range(car, "the RMS is"):
            closed = rms_json(car, road_info["q_m2_s"])
        _check_result(closed, "result.rms", args, vehicle, car, road_info["q_m2_s"])
    guard = model_range(car, "the analysis is") if car is not None else contextlib.nullcontext()
    with guard:
        out = analyse_model(vehicle, road_info["q_m2_s"], args.speed, args.tracks)
    if out["rms"] is None and (args.road is not None or args.road_coefficient is not None):
        if uses_model_path(args):
            raise InputError("the car has no stationary RMS (zero damping): an RMS needs damping > 0")
        raise InputError("cs = 0 is out of range: an RMS needs damping, cs must be > 0 N s/m")
    if out["rms"] is not None:
        out["rms"]["paper"] = dict.fromkeys(out["rms"]["exact"])  # null unless the paper's car
        out["rms"].update(closed or {})  # the same exact numbers as the generic route
    out["road"] = road_info
    _check_result(out, "result", args, vehicle, car, road_info["q_m2_s"])
    return out


def run(args) -> int:
    """Run ``qcar_sym analyse``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
    """
    out = _analysis_object(args)
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        from qcar_sym.analysis.model_summary import summary_text

        print(summary_text(out))
    return 0


def add_flags(p) -> None:
    """Add the flags of the ``analyse`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    p.add_argument("--json", action="store_true", help="print one JSON object")
    g = p.add_argument_group("random road (sec. 10; RMS in the JSON key 'rms')")
    g.add_argument(
        "--road-coefficient",
        type=positive("road coefficient R", "m"),
        metavar="R",
        help="paper's irregularity coefficient R [m] > 0 in pi R V (default 6.5e-6)",
    )
    g.add_argument("--road", metavar="iso8608:C", help="ISO 8608 road class A..H instead of R")
    g.add_argument(
        "--speed",
        type=positive("speed", "m/s"),
        default=40.0,
        metavar="V",
        help="vehicle speed [m/s] > 0 (default 40)",
    )
    g.add_argument(
        "--tracks",
        choices=("independent", "correlated"),
        default="independent",
        help="left and right wheel tracks of the full car: independent (default) or identical",
    )
    add_car_options(p)
    add_model_options(p)
