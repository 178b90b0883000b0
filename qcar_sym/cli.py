"""Command line: ``python -m qcar_sym [report|analyse] ...``.

Errors are one line on stderr with exit code 2; no tracebacks for bad input.
"""

from __future__ import annotations

import argparse
import json
import sys

from . import __version__
from .params import QuarterCar
from .symbols import PARAMETERS, info

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _add_car_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("car parameters (default: paper Tab. 1)")
    g.add_argument("--params", metavar="FILE", help="JSON file with m1, m2, cs, k1, k2")
    for name in PARAMETERS:
        row = info(name)
        g.add_argument(f"--{name}", type=float, metavar=name.upper(), help=f"{row.meaning} [{row.unit}]")


def _car(args) -> QuarterCar:
    car = QuarterCar.from_file(args.params) if args.params else QuarterCar.paper()
    changes = {n: getattr(args, n) for n in PARAMETERS if getattr(args, n) is not None}
    return car.replace(**changes) if changes else car


def _cmd_report(args) -> int:
    from .summary import report_text

    print(report_text(_car(args)))
    return 0


def _cmd_analyse(args) -> int:
    from .summary import analyse, report_text

    car = _car(args)
    if args.json:
        print(json.dumps(analyse(car), indent=2))
    else:
        print(report_text(car))
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="qcar_sym",
        description="Quarter-car suspension: symbolic derivation, analysis and paper checks.",
    )
    p.add_argument("--version", action="version", version=f"qcar_sym {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    r = sub.add_parser(
        "report",
        help="short report of a car (the default)",
        description="Short report: parameters, natural frequencies, poles, transfer functions.",
        epilog="example: python -m qcar_sym report --cs 1800",
    )
    _add_car_options(r)
    r.set_defaults(func=_cmd_report)
    a = sub.add_parser(
        "analyse",
        help="analysis of one car (text or --json)",
        description="Analysis of one car; --json prints one JSON object.",
        epilog="example: python -m qcar_sym analyse --json --m1 250",
    )
    a.add_argument("--json", action="store_true", help="print one JSON object")
    _add_car_options(a)
    a.set_defaults(func=_cmd_analyse)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(argv or ["report"])
    try:
        return args.func(args)
    except (ValueError, KeyError) as exc:
        msg = exc.args[0] if exc.args else str(exc)
        sys.stderr.write(f"qcar_sym: error: {msg}\n")
        return 2
