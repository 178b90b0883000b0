"""``analyse``: analysis of one car as text or one JSON object (``--json``).

The JSON keys are a public contract (README): add, never rename.  ``rms`` holds the
stationary RMS responses on a random road (sec. 10): ``{"exact": {...}, "paper": {...}}``
with keys ``body_acc_m_s2``, ``suspension_travel_m``, ``tyre_load_ratio``, at the road
of ``--road-coefficient R`` (default 6.5e-6, the paper's) or ``--road iso8608:A..H`` and
``--speed V`` (default 40 m/s); ``road`` states that road (intensity q = pi R V [m^2/s]).
An undamped car (cs = 0) has no stationary RMS: ``rms`` is null, or an error (exit 2)
when a road was asked for explicitly.
"""

from __future__ import annotations

import json

from ..errors import InputError
from ._model_options import add_model_options, uses_model_path, vehicle_from_args
from .common import add_car_options, car_from_args, check_finite, model_range, positive

ORDER = 20


def _road(args) -> dict:
    from qcar_sym.analysis.rms import intensity
    from qcar_sym.paper import printed_rms as paper_rms
    from qcar_sym.road import psd as road

    if args.road is not None and args.road_coefficient is not None:
        raise InputError("give either --road or --road-coefficient, not both")
    if args.road is not None:
        gq = road.parse_road(args.road)
        q = intensity(args.speed, gq_n0=gq)
        return {"q_m2_s": q, "speed_m_s": args.speed, "road": args.road, "gq_n0_m3": gq}
    r = paper_rms.PAPER_R if args.road_coefficient is None else args.road_coefficient
    q = intensity(args.speed, road_coefficient=r)
    return {
        "q_m2_s": q,
        "speed_m_s": args.speed,
        "road_coefficient_m": r,
        "gq_n0_m3": road.gq_from_coefficient(r),
    }


def _run_model(args) -> int:
    """Any model (``--model``, ``--param``, ``--ct``): the generic analysis."""
    road_info = _road(args)  # the flags first, then the model
    vehicle = vehicle_from_args(args)
    from qcar_sym.analysis.model_summary import analyse_model

    out = analyse_model(vehicle, road_info["q_m2_s"], args.speed, args.tracks)
    if out["rms"] is None and (args.road is not None or args.road_coefficient is not None):
        raise InputError("the car has no stationary RMS (zero damping): an RMS needs damping > 0")
    if out["rms"] is not None and vehicle.model.name == "quarter" and vehicle.as_dict()["ct"] == 0:
        from qcar_sym.analysis.rms import rms_json
        from qcar_sym.models.params import QuarterCar

        # the paper's car: its symbolic closed-form RMS (the same numbers as without --model)
        # and the printed eq. 29-31 beside it
        d = vehicle.as_dict()
        car = QuarterCar(**{k: d[k] for k in QuarterCar.__dataclass_fields__})
        out["rms"].update(rms_json(car, road_info["q_m2_s"]))
    out["road"] = road_info
    check_finite(out)
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    m = vehicle.model
    print(f"model {m.name}: {m.title}")
    print("parameters: " + ", ".join(f"{k} = {v:g}" for k, v in out["parameters"].items()))
    print("natural frequencies [rad/s]: " + ", ".join(f"{w:.4f}" for w in out["natural_frequencies_rad_s"]))
    print("damping ratios (per mode):   " + ", ".join(f"{z:.4f}" for z in out["damping_ratios"]))
    print(
        f"asymptotically stable: {out['asymptotically_stable']}; controllable: {out['controllable']}; "
        f"observable from {', '.join(m.observe_from)}: {out['observable']}"
    )
    if out["rms"] is not None:
        print(
            f"RMS on the random road (q = {road_info['q_m2_s']:.4g} m^2/s, V = {args.speed:g} m/s, tracks {args.tracks}):"
        )
        for k, v in out["rms"]["exact"].items():
            print(f"  {k:<28} " + (f"{v:.6g}" if v is not None else "infinite: " + out["rms"]["infinite"][k]))
    return 0


def run(args) -> int:
    if uses_model_path(args):
        return _run_model(args)
    road_info = _road(args)  # validates --road, --road-coefficient and --speed in both modes
    car = car_from_args(args)
    from qcar_sym.analysis.rms import rms_json
    from qcar_sym.analysis.summary import analyse

    asked = args.road is not None or args.road_coefficient is not None
    if car.cs > 0:
        with model_range(car, "the RMS is"):
            rms = rms_json(car, road_info["q_m2_s"])
    elif asked:
        raise InputError("cs = 0 is out of range: an RMS needs damping, cs must be > 0 N s/m")
    else:
        rms = None  # no stationary variance without damping
    if args.json:
        with model_range(car, "the analysis is"):
            out = analyse(car)
        out["rms"] = rms
        out["road"] = road_info
        check_finite(out, "result", car)
        print(json.dumps(out, indent=2))
        return 0
    from .report import run as report

    if asked:
        check_finite(rms, "rms", car)  # before anything is printed
    code = report(args)  # text: the same report as `report`, then the RMS if a road was asked for
    if asked:
        where = args.road if args.road is not None else f"R = {road_info['road_coefficient_m']:g} m"
        print(f"\nStationary RMS on the random road ({where}, V = {args.speed:g} m/s):")
        for variant in ("exact", "paper"):
            vals = ", ".join(f"{k} {v:.6g}" for k, v in rms[variant].items())
            print(f"  {variant:<5}: {vals}")
    return code


def register(sub) -> None:
    p = sub.add_parser(
        "analyse",
        help="analysis of one car, as text or one JSON object",
        description="Analysis of one car; --json prints one JSON object (with RMS on a random road).",
        epilog="example: python -m qcar_sym analyse --json --road iso8608:C --speed 20",
    )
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
    p.set_defaults(func=run)
