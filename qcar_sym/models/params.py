"""Parameter sets of the quarter car (Tab. 1), validated on construction against the
parameter table of the model ``quarter`` (``models/library/quarter.toml``, one source)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from qcar_sym.errors import SMALLEST, InputError, too_small_text

from .symbols import PARAMETERS

__all__ = [
    "MAX_FILE_BYTES",
    "SMALLEST",
    "QuarterCar",
    "check_parameter",
    "range_text",
    "too_small_text",
]

#: Largest parameter file read [bytes] (a JSON object of five numbers is far smaller).
MAX_FILE_BYTES = 1_000_000


def _row(name: str):
    """The row of parameter ``name`` in the table of the model ``quarter`` (the one source of
    its range); ``KeyError`` for a name that is not a Tab. 1 parameter."""
    if name not in PARAMETERS:
        raise KeyError(name)
    from . import get

    return get("quarter").parameter(name)


def range_text(name: str) -> str:
    """Allowed range of parameter ``name`` as text, e.g. ``"> 0 kg, finite"``.

    Parameters
    ----------
    name : str
        Parameter name (m1, m2, cs, k1, k2).
    """
    return _row(name).range_text()


_EXPECTED = "{" + ", ".join(f'"{n}": ..' for n in PARAMETERS) + "}"


def check_parameter(name: str, value) -> float:
    """``value`` as a float in the allowed range of parameter ``name`` (else :class:`InputError`).

    Parameters
    ----------
    name : str
        Parameter name (m1, m2, cs, k1, k2).
    value : float
        Value in SI units.
    """
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number ({range_text(name)}), got {value!r}") from None
    row = _row(name)
    lo, inclusive = row.minimum, row.zero_allowed
    ok = math.isfinite(x) and (x >= lo if inclusive else x > lo)
    if not ok:
        why = " (beyond the floating-point range the model can evaluate)" if math.isinf(x) else ""
        raise InputError(f"{name} = {x!r} is out of range{why}: {name} must be {range_text(name)}")
    if x != 0 and abs(x) < SMALLEST:
        raise InputError(too_small_text(name, x, row.unit, inclusive))
    return x


@dataclass(frozen=True)
class QuarterCar:
    """A passive quarter car in SI units (Tab. 1).

    Parameters
    ----------
    m1 : float
        Body (sprung) mass [kg], > 0.
    m2 : float
        Wheel (unsprung) mass [kg], > 0.
    cs : float
        Damping coefficient [N s/m], >= 0.
    k1 : float
        Suspension stiffness [N/m], > 0.
    k2 : float
        Tyre stiffness [N/m], > 0.
    """

    m1: float
    m2: float
    cs: float
    k1: float
    k2: float

    def __post_init__(self) -> None:
        for name in PARAMETERS:
            object.__setattr__(self, name, check_parameter(name, getattr(self, name)))

    @classmethod
    def paper(cls) -> QuarterCar:
        """Tab. 1: m1 = 200 kg, m2 = 33 kg, cs = 1600 N s/m, k1 = 9000 N/m, k2 = 200000 N/m."""
        return cls(m1=200.0, m2=33.0, cs=1600.0, k1=9000.0, k2=200000.0)

    @classmethod
    def from_mapping(cls, data: Mapping) -> QuarterCar:
        """Build from a mapping with exactly the keys m1, m2, cs, k1, k2.

        Parameters
        ----------
        data : Mapping
            Parameter name -> value [SI].
        """
        if not isinstance(data, Mapping):
            raise InputError(f"parameters must be a mapping of {', '.join(PARAMETERS)}")
        missing = [n for n in PARAMETERS if n not in data]
        extra = sorted(set(data) - set(PARAMETERS))
        if missing:
            raise InputError(f"missing parameter(s) {', '.join(missing)}")
        if extra:
            raise InputError(f"unknown parameter(s) {', '.join(extra)}; known: {', '.join(PARAMETERS)}")
        for name in PARAMETERS:
            if isinstance(data[name], bool) or not isinstance(data[name], int | float):
                raise InputError(f"{name} must be a number ({range_text(name)}), got {data[name]!r}")
        return cls(**{n: data[n] for n in PARAMETERS})

    @classmethod
    def from_file(cls, path: str | Path) -> QuarterCar:
        """Read a JSON object ``{"m1": ..., "m2": ..., "cs": ..., "k1": ..., "k2": ...}``.

        Every malformed file (unreadable, not UTF-8, not JSON, nested too deeply, wrong
        keys or values, numbers beyond float range) raises one ``ValueError``.

        Parameters
        ----------
        path : str or pathlib.Path
            A regular JSON file.
        """
        from .vehicle import _read_json

        large = f"too large: must be <= {MAX_FILE_BYTES} bytes (a JSON object {_EXPECTED})"
        data = _read_json(path, _EXPECTED, MAX_FILE_BYTES, ": give the path of a JSON file", large)
        return cls.from_mapping(data)

    def as_tuple(self) -> tuple[float, ...]:
        """Values in :data:`qcar_sym.models.symbols.PARAMETERS` order (the kernel argument order)."""
        return tuple(getattr(self, n) for n in PARAMETERS)

    def as_dict(self) -> dict[str, float]:
        return asdict(self)

    def replace(self, **changes) -> QuarterCar:
        """A copy with some parameters changed (validated again).

        Parameters
        ----------
        **changes : float
            Parameter name -> new value [SI].
        """
        return replace(self, **changes)
