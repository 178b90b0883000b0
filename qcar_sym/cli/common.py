"""Shared pieces of the subcommands: the one-line-error parser, checked flag types and car options."""

from __future__ import annotations

import argparse
import math
import sys

from ..params import QuarterCar
from ..symbols import PARAMETERS, info

__all__ = [
    "MAX_SEED",
    "Parser",
    "add_car_options",
    "car_from_args",
    "check_finite",
    "finite_float",
    "int_in_range",
    "positive",
    "positive_float",
    "seed_type",
]

#: Largest accepted ``--seed`` (NumPy and pymoo seeds are unsigned 32-bit integers).
MAX_SEED = 2**32 - 1


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _float(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid float value: {text!r}") from None


def finite_float(text: str) -> float:
    """argparse type: any finite float (``1e400`` parses to inf and is refused)."""
    v = _float(text)
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return v


def positive(name: str, unit: str):
    """argparse type factory: a float > 0 and finite; the error names ``name`` and the range."""

    def parse(text: str) -> float:
        v = _float(text)
        if not (math.isfinite(v) and v > 0):
            raise argparse.ArgumentTypeError(f"{name} = {v!r} is out of range: must be > 0 {unit}, finite")
        return v

    parse.__name__ = "float"
    return parse


def positive_float(text: str) -> float:
    """argparse type: a float > 0 and finite."""
    v = _float(text)
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be > 0 and finite, got {text!r}")
    return v


def int_in_range(lo: int, hi: int, name: str = "value"):
    """argparse type factory: an integer in ``lo .. hi`` (the error states the range)."""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"invalid int value: {text!r} (must be an integer {lo}..{hi})"
            ) from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{name} = {v} is out of range: must be an integer {lo}..{hi}")
        return v

    parse.__name__ = "int"
    return parse


#: argparse type of ``--seed``: an integer 0 .. 2**32 - 1.
seed_type = int_in_range(0, MAX_SEED, "seed")


def check_finite(obj, where: str = "result") -> None:
    """Raise ``ValueError`` naming the first NaN/inf number in a JSON-like result.

    Extreme (but valid) inputs can overflow the model's arithmetic; the CLI reports that
    instead of printing NaN or Infinity (which is not JSON either).
    """
    if isinstance(obj, bool) or obj is None or isinstance(obj, str | int):
        return
    if isinstance(obj, float):
        if not math.isfinite(obj):
            raise ValueError(
                f"{where} = {obj!r} is not finite: the inputs are outside the range the model "
                "can evaluate in floating point (numerical overflow)"
            )
        return
    if isinstance(obj, dict):
        for k, v in obj.items():
            check_finite(v, f"{where}.{k}")
        return
    if isinstance(obj, list | tuple):
        for i, v in enumerate(obj):
            check_finite(v, f"{where}[{i}]")
        return
    try:  # numpy scalars
        check_finite(float(obj), where)
    except (TypeError, ValueError) as exc:
        if "not finite" in str(exc):
            raise


def add_car_options(p: argparse.ArgumentParser) -> None:
    """``--params FILE`` and ``--m1 .. --k2`` (default: paper Tab. 1)."""
    g = p.add_argument_group("car parameters (default: paper Tab. 1)")
    g.add_argument("--params", metavar="FILE", help="JSON file with m1, m2, cs, k1, k2")
    for name in PARAMETERS:
        row = info(name)
        g.add_argument(f"--{name}", type=float, metavar=name.upper(), help=f"{row.meaning} [{row.unit}]")


def _car_from_file(path: str) -> QuarterCar:
    """``QuarterCar.from_file``; its one-line errors are prefixed with the flag."""
    try:
        return QuarterCar.from_file(path)
    except ValueError as exc:
        raise ValueError(f"--params: {exc}") from None


def car_from_args(args) -> QuarterCar:
    """The car given by ``--params`` and the parameter flags (validated)."""
    car = _car_from_file(args.params) if args.params else QuarterCar.paper()
    changes = {n: getattr(args, n) for n in PARAMETERS if getattr(args, n) is not None}
    return car.replace(**changes) if changes else car
