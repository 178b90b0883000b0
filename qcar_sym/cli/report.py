"""``report``: short text report of one car (the default command)."""

from __future__ import annotations

from .common import add_car_options, car_from_args

ORDER = 10


def run(args) -> int:
    from ..summary import report_text

    print(report_text(car_from_args(args)))
    return 0


def register(sub) -> None:
    p = sub.add_parser(
        "report",
        help="short text report of a car (the default)",
        description="Short report: parameters, natural frequencies, poles, transfer functions.",
        epilog="example: python -m qcar_sym report --cs 1800",
    )
    add_car_options(p)
    p.set_defaults(func=run)
