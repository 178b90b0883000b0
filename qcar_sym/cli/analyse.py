"""``analyse``: analysis of one car as text or one JSON object (``--json``).

The JSON keys are a public contract (README): add, never rename.
"""

from __future__ import annotations

import json

from .common import add_car_options, car_from_args

ORDER = 20


def run(args) -> int:
    from ..summary import analyse, report_text

    car = car_from_args(args)
    if args.json:
        print(json.dumps(analyse(car), indent=2))
    else:
        print(report_text(car))
    return 0


def register(sub) -> None:
    p = sub.add_parser(
        "analyse",
        help="analysis of one car (text, or one JSON object with --json)",
        description="Analysis of one car; --json prints one JSON object.",
        epilog="example: python -m qcar_sym analyse --json --m1 250",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_car_options(p)
    p.set_defaults(func=run)
