"""Shared pieces of the subcommands: the one-line-error parser and car options."""

from __future__ import annotations

import argparse
import sys

from ..params import QuarterCar
from ..symbols import PARAMETERS, info

__all__ = ["Parser", "add_car_options", "car_from_args"]


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def add_car_options(p: argparse.ArgumentParser) -> None:
    """``--params FILE`` and ``--m1 .. --k2`` (default: paper Tab. 1)."""
    g = p.add_argument_group("car parameters (default: paper Tab. 1)")
    g.add_argument("--params", metavar="FILE", help="JSON file with m1, m2, cs, k1, k2")
    for name in PARAMETERS:
        row = info(name)
        g.add_argument(f"--{name}", type=float, metavar=name.upper(), help=f"{row.meaning} [{row.unit}]")


def car_from_args(args) -> QuarterCar:
    """The car given by ``--params`` and the parameter flags (validated)."""
    car = QuarterCar.from_file(args.params) if args.params else QuarterCar.paper()
    changes = {n: getattr(args, n) for n in PARAMETERS if getattr(args, n) is not None}
    return car.replace(**changes) if changes else car
