"""``report``: short text report of one car (the default command)."""

from __future__ import annotations

from .common import add_car_options, car_from_args, check_finite, model_range

ORDER = 10
HELP = "short text report of a car (the default)"
DESCRIPTION = "Short report: parameters, natural frequencies, poles, transfer functions."
EPILOG = "example: python -m qcar_sym report --cs 1800"


def run(args) -> int:
    """Run ``qcar_sym report``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
    """
    from qcar_sym.analysis.model_summary import analyse_model, report_text
    from qcar_sym.models.vehicle import Vehicle

    car = car_from_args(args)
    vehicle = Vehicle.from_mapping("quarter", car.as_dict())
    with model_range(car, "the report is"):
        check_finite(analyse_model(vehicle), "result", car)  # the report prints the same numbers
        text = report_text(vehicle)
    print(text)
    return 0


def add_flags(p) -> None:
    """Add the flags of the ``report`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    add_car_options(p)
