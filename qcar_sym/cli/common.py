"""Shared pieces of the subcommands: the one-line-error parser, checked flag types and car options."""

from __future__ import annotations

import argparse
import contextlib
import math
import re
import sys

from qcar_sym.models.params import QuarterCar, check_parameter, range_text
from qcar_sym.models.symbols import PARAMETERS, info

from ..errors import SMALLEST, InputError, too_small_text

__all__ = [
    "MAX_SEED",
    "Parser",
    "add_car_options",
    "ascii_float",
    "ascii_int",
    "car_from_args",
    "check_evaluable",
    "check_finite",
    "check_writable",
    "vehicle_out_of_range",
    "out_of_model_range",
    "choice",
    "finite_float",
    "int_in_range",
    "model_range",
    "positive",
    "seed_type",
]

#: Largest accepted ``--seed`` (NumPy and pymoo seeds are unsigned 32-bit integers).
MAX_SEED = 2**32 - 1


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message):
        """Print ``message`` and exit 2 (argparse's error, without the usage text).

        Parameters
        ----------
        message : str
        """
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def check_writable(path, make_folders: bool = True) -> None:
    """Fail now, before any work, if the file ``path`` could not be written later.

    ``make_folders=False`` (a file flag: ``--out FILE.csv``, ``--plot FILE.png``): a missing
    parent folder is refused as well (only a folder flag, ``--out DIR``, creates its folder).

    Creates the missing parent folders and a temporary file beside ``path``, as
    :func:`qcar_sym.io.write_text_atomic` will, then removes all of them again (nothing
    is left behind).  Raises :class:`qcar_sym.io.WriteError` naming ``path``, with the
    error the real write would give (the CLI shows it as ``cannot write PATH: ...``,
    exit 2).

    Parameters
    ----------
    path : str or pathlib.Path
    make_folders : bool
        Create missing parent folders (folder flags) or refuse them (file flags).
    """
    import errno
    import os
    import tempfile
    from pathlib import Path

    from ..io import WriteError

    path = Path(path)
    if path.is_dir():
        raise WriteError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
    if path.parent.exists() and not path.parent.is_dir():
        raise WriteError(errno.ENOTDIR, "a parent folder is a file", str(path))
    if not make_folders and not path.parent.is_dir():
        raise WriteError(errno.ENOENT, "no such folder (create it first)", str(path))
    made = []
    try:
        missing = [d for d in (path.parent, *path.parent.parents) if not d.exists()]
        for d in reversed(missing):
            d.mkdir()
            made.append(d)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        os.close(fd)
        os.unlink(tmp)
    except FileExistsError as exc:  # a parent folder exists as a file
        raise WriteError(errno.ENOTDIR, "a parent folder is a file", str(path)) from exc
    except OSError as exc:
        raise WriteError(exc.errno, exc.strerror, str(path)) from exc
    finally:
        for d in reversed(made):
            with contextlib.suppress(OSError):
                d.rmdir()


#: A number as a user types it: ASCII decimal digits only (no other scripts' digits, no
#: full-width forms, no ``_`` separators, which Python's ``float`` accepts), as ``check`` reads them.
_NUMBER = re.compile(r"[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|inf|infinity|nan)", re.I)


def ascii_float(text: str) -> float:
    """``float`` of ASCII decimal text only (``1e5``, ``-.5``, ``inf``); ``ValueError`` otherwise.

    Parameters
    ----------
    text : str
        The value as typed on the command line.

    Examples
    --------
    >>> ascii_float(" 2e5 "), ascii_float("-.5")
    (200000.0, -0.5)
    >>> ascii_float("1_000")
    Traceback (most recent call last):
    ValueError: invalid float value: '1_000' (ASCII decimal digits only)
    """
    if not isinstance(text, str) or not _NUMBER.fullmatch(text.strip()):
        raise ValueError(f"invalid float value: {text!r} (ASCII decimal digits only)")
    return float(text)


def ascii_int(text: str) -> int:
    """``int`` of ASCII decimal digits with an optional sign; ``ValueError`` otherwise.

    Parameters
    ----------
    text : str
        The value as typed on the command line.

    Examples
    --------
    >>> ascii_int("+42")
    42
    """
    if not isinstance(text, str) or not re.fullmatch(r"[+-]?[0-9]+", text.strip()):
        raise ValueError(f"invalid int value: {text!r} (ASCII decimal digits only)")
    return int(text)


def _float(text: str) -> float:
    try:
        return ascii_float(text) + 0.0  # -0.0 is 0.0 (printed "0", not "-0")
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"invalid float value: {text!r} (ASCII decimal digits only)"
        ) from None


def finite_float(text: str) -> float:
    """argparse type: any finite float (``1e400`` parses to inf and is refused).

    Parameters
    ----------
    text : str
    """
    v = _float(text)
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return v


def positive(name: str, unit: str):
    """argparse type factory: a float > 0 (at least :data:`~qcar_sym.errors.SMALLEST`, below
    which floating point loses the digits) and finite; the error names ``name`` and the range.

    Parameters
    ----------
    name : str
        The flag's name, for the error.
    unit : str
        Its unit, for the error.
    """

    def parse(text: str) -> float:
        v = _float(text)
        if not (math.isfinite(v) and v > 0):
            raise argparse.ArgumentTypeError(f"{name} = {v!r} is out of range: must be > 0 {unit}, finite")
        if v < SMALLEST:
            raise argparse.ArgumentTypeError(too_small_text(name, v, unit, zero_allowed=False))
        return v

    parse.__name__ = "float"
    return parse


def int_in_range(lo: int, hi: int, name: str = "value"):
    """argparse type factory: an integer in ``lo .. hi`` (the error states the range).

    Parameters
    ----------
    lo : int
        Smallest allowed value.
    hi : int
        Largest allowed value.
    name : str
        The flag's name, for the error.
    """

    def parse(text: str) -> int:
        try:
            v = ascii_int(text)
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


def check_finite(obj, where: str = "result", car: QuarterCar | None = None) -> None:
    """Raise :class:`InputError` naming the first NaN/inf number in a JSON-like result.

    Extreme (but valid) inputs can overflow the model's arithmetic; the CLI reports that
    instead of printing NaN or Infinity (which is not JSON either).  With ``car`` the
    error names the input parameter farthest from Tab. 1 (:func:`out_of_model_range`).

    Parameters
    ----------
    obj : dict, list or float
    where : str
        What the result is, for the error.
    car : QuarterCar, optional
    """
    if car is not None:
        try:
            check_finite(obj, where)
        except InputError as exc:
            raise out_of_model_range(car, str(exc).split(" = ", 1)[0] + " is") from None
        return
    if isinstance(obj, bool) or obj is None or isinstance(obj, str | int):
        return
    if isinstance(obj, float):
        if not math.isfinite(obj):
            raise InputError(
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


def choice(flag: str, names):
    """argparse type factory: one of ``names``, case-insensitive (``--road BUMP`` = ``bump``).

    The one rule for names on the command line: every name flag accepts any case; the
    error lists the allowed names.

    Parameters
    ----------
    flag : str
        The flag, for the error.
    names : sequence of str
        The allowed names.
    """
    names = tuple(names)

    def parse(text: str) -> str:
        key = str(text).strip().lower()
        if key not in names:
            raise argparse.ArgumentTypeError(
                f"{flag} {text!r} is unknown: {flag} must be one of {', '.join(names)} (any case)"
            )
        return key

    parse.__name__ = "name"
    return parse


def _parameter_type(name: str):
    """argparse type of the flag ``--NAME`` of a quarter-car parameter, validated by
    :func:`qcar_sym.models.params.check_parameter`."""

    def parse(text: str) -> float:
        v = _float(text)
        try:
            return check_parameter(name, v)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = "float"
    return parse


def add_car_options(p: argparse.ArgumentParser) -> None:
    """``--params FILE`` and ``--m1 .. --k2`` (default: paper Tab. 1), each help with its range.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    g = p.add_argument_group("car parameters (default: paper Tab. 1)")
    g.add_argument("--params", metavar="FILE", help=f"JSON file with {', '.join(PARAMETERS)}")
    for name in PARAMETERS:
        g.add_argument(
            f"--{name}",
            type=_parameter_type(name),
            metavar=name.upper(),
            help=f"{info(name).meaning}, {range_text(name).replace(', finite', '')}",
        )


def _car_from_file(path: str) -> QuarterCar:
    """The car of a ``--params`` file: any subset of the names over Tab. 1 (as with ``--model``);
    its one-line errors are prefixed with the flag."""
    from qcar_sym.models.vehicle import Vehicle

    try:
        d = Vehicle.from_file("quarter", path).as_dict()
    except InputError as exc:
        raise InputError(f"--params: {exc}") from None
    if d["ct"] != 0:
        raise InputError("--params: ct (tyre damping) applies with --model quarter only")
    return QuarterCar(**{n: d[n] for n in PARAMETERS})


def out_of_model_range(car: QuarterCar, what: str) -> InputError:
    """The error for valid but extreme parameters whose ``what`` is not finite in floating point.

    It names the parameter farthest (in decades) from Tab. 1.

    Parameters
    ----------
    car : QuarterCar
    what : str
        What is not finite, for the error.
    """
    ref = QuarterCar.paper()
    # decades as a difference of logarithms: a quotient of the two could underflow to 0
    spread = {
        n: abs(math.log10(getattr(car, n)) - math.log10(getattr(ref, n))) if getattr(car, n) > 0 else math.inf
        for n in PARAMETERS
    }
    name = max(spread, key=spread.get)
    return InputError(
        f"{name} = {getattr(car, name):g} {info(name).unit} is outside the range the model can evaluate "
        f"in floating point ({what} not finite); keep the parameters within a few decades of Tab. 1 "
        f"({name} = {getattr(ref, name):g} {info(name).unit})"
    )


def vehicle_out_of_range(vehicle, what: str, why: str | None = None) -> InputError:
    """:func:`out_of_model_range` of any model: names ``--param NAME``, the parameter farthest
    (in decades) from the model's default.

    Parameters
    ----------
    vehicle : Vehicle
        The design (validated but extreme parameters).
    what : str
        What is not finite (``"the analysis is"``).
    why : str, optional
        Instead of "``what`` not finite", the reason floating point does not resolve the result.
    """
    d = vehicle.as_dict()
    spread = {
        p.name: abs(math.log10(d[p.name]) - math.log10(p.default))
        for p in vehicle.model.parameters
        if p.default > 0 and d[p.name] > 0
    }
    name = max(spread, key=spread.get)
    p = vehicle.model.parameter(name)
    if why is not None:
        return InputError(
            f"{name} = {d[name]:g} {p.unit} is out of range: {why}; keep {name} within a "
            f"few decades of its default {p.default:g} {p.unit}"
        )
    return InputError(
        f"--param {name}={d[name]:g} is outside the range the model can evaluate in "
        f"floating point ({what} not finite); keep --param {name} within a few decades of its default "
        f"{p.default:g} {p.unit}"
    )


@contextlib.contextmanager
def model_range(car: QuarterCar, what: str = "the result"):
    """Turn float overflow and linear-algebra failures inside the block into :func:`out_of_model_range`.

    Only for blocks that evaluate the model at the user's (validated but extreme)
    parameters; ``ZeroDivisionError`` and every other exception still show as bugs.

    Parameters
    ----------
    car : QuarterCar
    what : str
        What is computed, for the error.
    """
    import numpy as np

    try:
        yield
    except (OverflowError, FloatingPointError, np.linalg.LinAlgError) as exc:
        raise out_of_model_range(car, what) from exc


def check_evaluable(car: QuarterCar) -> None:
    """Raise :class:`InputError` when the car's modes, poles or ``A^k B`` (k <= 3, the
    controllability matrix) are not finite in floating point (``--m1 1e-300``, ``--k2 1e300``).

    Parameters
    ----------
    car : QuarterCar
    """
    import numpy as np

    from qcar_sym.analysis.lti import linear_model
    from qcar_sym.models.vehicle import Vehicle

    try:
        with np.errstate(all="ignore"):
            lm = linear_model(Vehicle.from_mapping("quarter", car.as_dict()))
            w, u, p = lm.natural_frequencies, lm.mode_shapes, lm.poles
            a, bu, bw, _ = lm.state_space
            b = np.hstack([bu, bw])
            powers = [np.linalg.matrix_power(a, k) @ b for k in range(4)]
            ok = all(np.all(np.isfinite(v)) for v in (w, u, p, *powers)) and bool(np.all(w > 0))
    except (ArithmeticError, np.linalg.LinAlgError):
        ok = False
    if not ok:
        raise out_of_model_range(car, "modes, poles or state-space powers")


def car_from_args(args) -> QuarterCar:
    """The car given by ``--params`` and the parameter flags (validated, evaluable).

    Parameters
    ----------
    args : argparse.Namespace
    """
    car = _car_from_file(args.params) if args.params is not None else QuarterCar.paper()
    changes = {n: getattr(args, n) for n in PARAMETERS if getattr(args, n) is not None}
    car = car.replace(**changes) if changes else car
    check_evaluable(car)
    return car
