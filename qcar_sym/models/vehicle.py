"""A parameter set of any vehicle model, validated (:class:`Vehicle`).

Values are SI, in the model's table order.  Validation refuses only what the model
cannot evaluate (non-positive masses and stiffnesses, negative damping, NaN, inf,
non-numbers, unknown names); the table's ``typical`` ranges are advisory.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from qcar_sym.errors import SMALLEST, InputError, too_small_text
from qcar_sym.io import FileTooLarge, read_regular
from qcar_sym.models import get as get_model
from qcar_sym.models.base import Model

__all__ = ["MAX_PARAMS_BYTES", "Vehicle", "check_model_arrays"]

#: Largest parameter file read [bytes] (a parameter set is a few hundred bytes).
MAX_PARAMS_BYTES = 1 << 20


def _int_or_inf(text: str):
    """JSON integers: digits beyond float range become +/-inf (refused by the range check)."""
    if len(text.lstrip("-")) > 400:
        return -math.inf if text.startswith("-") else math.inf
    v = int(text)
    try:
        float(v)
    except OverflowError:
        return math.inf if v > 0 else -math.inf
    return v


def _read_json(path: str | Path, expected: str, limit: int = MAX_PARAMS_BYTES, empty="", large=""):
    """The JSON value of a parameter file of at most ``limit`` bytes, or one-line InputErrors
    (``empty`` and ``large`` say more where the name is empty or the file too large)."""
    p = Path(path)
    if str(path) == "":
        raise InputError("parameter file name is empty" + empty)
    try:
        raw = read_regular(p, limit)  # a FIFO, device or directory: refused unread
    except FileTooLarge:
        raise InputError(
            f"parameter file {p.as_posix()} is {large or f'larger than {limit} bytes'}"
        ) from None
    except OSError as exc:
        raise InputError(f"cannot read parameter file {p.as_posix()}: {exc.strerror}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"parameter file {p.as_posix()} is not UTF-8 text (JSON expected)") from None
    try:
        return json.loads(text, parse_int=_int_or_inf)
    except json.JSONDecodeError as exc:
        raise InputError(
            f"parameter file {p.as_posix()} is not valid JSON: {exc.msg} (line {exc.lineno}); "
            f"expected an object {expected}"
        ) from None
    except RecursionError:
        raise InputError(f"parameter file {p.as_posix()} is nested too deeply") from None


@dataclass(frozen=True)
class Vehicle:
    """One design of a model: ``values`` in ``model.parameter_names`` order (SI).

    Examples
    --------
    >>> from qcar_sym.models.vehicle import Vehicle
    >>> bus = Vehicle.from_mapping("quarter", {"m1": 2500, "m2": 320, "k1": 80000,
    ...                                       "k2": 500000, "cs": 350, "ct": 15020})
    >>> bus.as_dict()["ct"]
    15020.0
    >>> Vehicle.from_mapping("half", {"ms": -1})
    Traceback (most recent call last):
    ...
    qcar_sym.errors.InputError: ms = -1.0 is out of range: ms must be > 0 kg, finite
    """

    model: Model
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        m = get_model(self.model)
        object.__setattr__(self, "model", m)
        if len(self.values) != len(m.parameters):
            raise InputError(
                f"model {m.name!r} takes {len(m.parameters)} values ({', '.join(m.parameter_names)})"
            )
        vals = tuple(p.check(v) for p, v in zip(m.parameters, self.values, strict=True))
        object.__setattr__(self, "values", vals)

    @classmethod
    def default(cls, model) -> Vehicle:
        """The model's default design (its parameter table's ``default`` column).

        Parameters
        ----------
        model : str or Model
        """
        m = get_model(model)
        return cls(m, tuple(p.default for p in m.parameters))

    @classmethod
    def from_mapping(cls, model, data: Mapping, base: Vehicle | None = None) -> Vehicle:
        """Values for some or all of the model's names; the rest from ``base`` (default: the model's defaults).

        Parameters
        ----------
        model : str or Model
        data : Mapping
            Parameter name -> value [SI].
        base : Vehicle, optional
            Design of the other parameters.
        """
        m = get_model(model)
        if not isinstance(data, Mapping):
            raise InputError(f"parameters must be a mapping of names of model {m.name!r} to numbers")
        unknown = [k for k in data if k not in m.parameter_names]
        if unknown:
            raise InputError(
                f"unknown parameter(s) {', '.join(map(str, unknown))} of model {m.name!r}; "
                f"known: {', '.join(m.parameter_names)}"
            )
        start = (base or cls.default(m)).as_dict()
        for k, v in data.items():
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise InputError(f"{k} must be a number ({m.parameter(k).range_text()}), got {v!r}")
            start[k] = v
        return cls(m, tuple(start[n] for n in m.parameter_names))

    @classmethod
    def from_file(cls, model, path: str | Path, base: Vehicle | None = None) -> Vehicle:
        """Read a JSON object with some or all of the model's parameter names (capped at 1 MiB).

        Parameters
        ----------
        model : str or Model
        path : str or pathlib.Path
        base : Vehicle, optional
            Design of the other parameters.
        """
        m = get_model(model)
        expected = "{" + ", ".join(f'"{n}": ..' for n in m.parameter_names[:3]) + ", ...}"
        return cls.from_mapping(m, _read_json(path, expected), base=base)

    def as_dict(self) -> dict[str, float]:
        return dict(zip(self.model.parameter_names, self.values, strict=True))

    def replace(self, **changes) -> Vehicle:
        """A copy with some parameters changed (validated again).

        Parameters
        ----------
        **changes
            Parameter name -> new value [SI].
        """
        return Vehicle.from_mapping(self.model, changes, base=self)


def check_model_arrays(model, arrays: Mapping) -> tuple[np.ndarray, ...]:
    """Validate arrays of a model's parameters (batch evaluation), in table order.

    Missing names take the model's defaults; ``ValueError`` names the first offending
    field and its range.

    Parameters
    ----------
    model : str or Model
    arrays : Mapping
        Parameter name -> array [SI].
    """
    m = get_model(model)
    unknown = [k for k in arrays if k not in m.parameter_names]
    if unknown:
        raise InputError(f"unknown parameter(s) {', '.join(unknown)} of model {m.name!r}")
    out = []
    for p in m.parameters:
        a = np.asarray(arrays.get(p.name, p.default), dtype=float)
        bad = ~np.isfinite(a) | ((a < p.minimum) if p.zero_allowed else (a <= p.minimum))
        if np.any(bad):
            first = float(a[bad].flat[0])
            raise InputError(f"{p.name} = {first!r} is out of range: {p.name} must be {p.range_text()}")
        tiny = (np.abs(a) < SMALLEST) & (a != 0)
        if np.any(tiny):
            first = float(a[tiny].flat[0])
            raise InputError(too_small_text(p.name, first, p.unit, p.zero_allowed or p.minimum < 0))
        out.append(a)
    return tuple(out)
