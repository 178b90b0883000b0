"""What a vehicle model is: plain data plus one SymPy builder (no SymPy at import).

A :class:`Model` lists its generalised coordinates, actuators, road contacts, named
outputs and a parameter table (symbol, meaning, SI unit, LaTeX, default, advisory
physical range, published source of the default).  Its ``build`` function receives a
:class:`Symbols` namespace and returns the kinetic energy T, potential energy V,
Rayleigh dissipation D, the virtual displacement of each actuator and the output
expressions (:class:`Definition`).  Everything else (equations of motion, matrices,
state space, transfer functions, RMS, simulation) is derived from that, generically,
in :mod:`qcar_sym.derivation.model` and the layers above it.

Conventions: SI units; displacements up positive from static equilibrium; the road
elevation under contact ``j`` is ``r[j]`` and its velocity ``rd[j]``; a force ``u``
does virtual work ``u * d(work)`` where ``work`` is the actuator's displacement.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import SMALLEST, InputError, UnknownName, too_small_text

#: Largest model (coordinates) whose Hurwitz minors are expanded symbolically: the half
#: car's degree-8 minors in 14 symbols do not finish in minutes.
HURWITZ_SYMBOLIC_MAX_DOF = 3

__all__ = [
    "HURWITZ_SYMBOLIC_MAX_DOF",
    "Actuator",
    "Coordinate",
    "Definition",
    "Model",
    "Output",
    "Parameter",
    "Road",
    "Symbols",
]


@dataclass(frozen=True)
class Parameter:
    """One row of a model's parameter table.

    ``typical`` is the advisory physical range (for sweeps, plots and warnings);
    input validation refuses only what the model cannot evaluate: values below
    ``minimum`` (or equal to it unless ``zero_allowed``), NaN and infinity.
    """

    name: str
    meaning: str
    unit: str
    latex: str
    default: float
    typical: tuple[float, float]
    source: str
    minimum: float = 0.0
    zero_allowed: bool = False

    def range_text(self) -> str:
        """The hard range as text, e.g. ``'> 0 kg, finite'``."""
        op = ">=" if self.zero_allowed else ">"
        return f"{op} {self.minimum:g} {self.unit}, finite"

    def check(self, value) -> float:
        """``value`` as a float, or ``ValueError`` naming the field and the range.

        Parameters
        ----------
        value : float
            The value [unit].
        """
        if isinstance(value, bool):
            raise InputError(f"{self.name} must be a number ({self.range_text()}), got {value!r}")
        try:
            x = float(value)
        except (TypeError, ValueError, OverflowError):
            raise InputError(f"{self.name} must be a number ({self.range_text()}), got {value!r}") from None
        ok = math.isfinite(x) and (x >= self.minimum if self.zero_allowed else x > self.minimum)
        if not ok:
            raise InputError(f"{self.name} = {x!r} is out of range: {self.name} must be {self.range_text()}")
        if x != 0 and abs(x) < SMALLEST:  # subnormal or nearly: not resolved (params.SMALLEST)
            raise InputError(too_small_text(self.name, x, self.unit, self.zero_allowed or self.minimum < 0))
        return x


@dataclass(frozen=True)
class Coordinate:
    """A generalised coordinate (displacement [m] or angle [rad])."""

    name: str
    meaning: str
    unit: str
    latex: str


@dataclass(frozen=True)
class Actuator:
    """A force (or moment) source between two bodies [N]."""

    name: str
    meaning: str
    latex: str
    unit: str = "N"


@dataclass(frozen=True)
class Road:
    """A road contact: elevation input [m] with its longitudinal position.

    ``position`` is ``((parameter, factor), ...)``: x = sum(factor * value) [m] from the
    centre of mass, forward positive (empty: x = 0).  ``track`` names the wheel track
    (``"centre"``, ``"left"``, ``"right"``); contacts of one track see the same profile,
    delayed by (x_front - x) / V.
    """

    name: str
    meaning: str
    latex: str
    position: tuple[tuple[str, float], ...] = ()
    track: str = "centre"

    def x(self, values: Mapping[str, float]) -> float:
        """Longitudinal position [m] for the given parameter values.

        Parameters
        ----------
        values : Mapping
            Parameter name -> value [SI].
        """
        return float(sum(f * values[p] for p, f in self.position))


@dataclass(frozen=True)
class Output:
    """A named output with its unit; ``kind`` groups outputs (``"acceleration"``, ...)."""

    name: str
    meaning: str
    unit: str
    kind: str


@dataclass
class Symbols:
    """SymPy symbols handed to a model's ``build``: parameters ``p``, coordinates ``q``,
    velocities ``v``, accelerations ``a``, road elevations ``r`` and velocities ``rd``,
    actuator forces ``u`` and gravity ``g``; each a dict keyed by name."""

    p: dict[str, Any]
    q: dict[str, Any]
    v: dict[str, Any]
    a: dict[str, Any]
    r: dict[str, Any]
    rd: dict[str, Any]
    u: dict[str, Any]
    g: Any

    @classmethod
    def of(cls, params, coords, roads, acts) -> Symbols:
        """The one recipe of a model's symbols (SymPy imported here, on first use).

        Parameters positive; ``zk_d`` is zk', ``zk_dd`` zk''; coordinates, roads and
        actuator forces real.

        Parameters
        ----------
        params : sequence of Parameter
            The parameter table.
        coords : sequence of str
            Coordinate names.
        roads : sequence of str
            Road input names.
        acts : sequence of str
            Actuator names.

        Examples
        --------
        >>> Symbols.of([], ["z"], ["zr"], []).v
        {'z': z_d}
        """
        import sympy as sp

        real = {c: sp.Symbol(c, real=True) for c in (*coords, *roads, *acts)}
        return cls(
            p={x.name: sp.Symbol(x.name, positive=True) for x in params},
            q={c: real[c] for c in coords},
            v={c: sp.Symbol(f"{c}_d", real=True) for c in coords},
            a={c: sp.Symbol(f"{c}_dd", real=True) for c in coords},
            r={c: real[c] for c in roads},
            rd={c: sp.Symbol(f"{c}_d", real=True) for c in roads},
            u={c: real[c] for c in acts},
            g=sp.Symbol("g", positive=True),
        )


@dataclass(frozen=True)
class Definition:
    """What ``build`` returns: energies, actuator displacements, output expressions, and
    (optional) the body point above each actuator, which corner controllers sense
    (skyhook: its velocity; the paper's FLC: its acceleration and velocity)."""

    T: Any
    V: Any
    D: Any
    works: dict[str, Any]
    outputs: dict[str, Any]
    body_points: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Model:
    """A vehicle model as data (see the module docstring).

    ``rms_outputs`` are the outputs reported on a random road; ``observe_from`` the
    outputs used for the observability check; ``symbolic_limit`` whether transfer
    functions and Routh-Hurwitz conditions are derived symbolically (small models) or
    evaluated numerically (the full car: det Z(s) of degree 14 is too large to expand).
    ``basis`` says whether values are per corner, per side or per axle.
    """

    name: str
    title: str
    description: str
    parameters: tuple[Parameter, ...]
    coordinates: tuple[Coordinate, ...]
    actuators: tuple[Actuator, ...]
    roads: tuple[Road, ...]
    outputs: tuple[Output, ...]
    build: Callable[[Symbols], Definition] = field(repr=False, compare=False)
    rms_outputs: tuple[str, ...] = ()
    observe_from: tuple[str, ...] = ()
    symbolic: bool = True
    basis: str = ""
    source: str = ""
    #: the data file of a model read from TOML (:mod:`qcar_sym.models.files`); the
    #: derivation cache keys on its content
    file: str = ""

    # names in kernel argument order
    @property
    def parameter_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    @property
    def coordinate_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.coordinates)

    @property
    def actuator_names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.actuators)

    @property
    def road_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.roads)

    @property
    def output_names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.outputs)

    @property
    def input_names(self) -> tuple[str, ...]:
        """Transfer-function inputs: actuators, then road elevations."""
        return self.actuator_names + self.road_names

    @property
    def defaults(self) -> dict[str, float]:
        return {p.name: p.default for p in self.parameters}

    def parameter(self, name: str) -> Parameter:
        """The table row of ``name``; ``KeyError`` listing the model's parameters otherwise.

        Parameters
        ----------
        name : str
            Parameter name.
        """
        for p in self.parameters:
            if p.name == name:
                return p
        raise UnknownName(
            f"unknown parameter {name!r} of model {self.name!r}; known: {', '.join(self.parameter_names)}"
        )

    def output(self, name: str) -> Output:
        """The output called ``name``.

        Parameters
        ----------
        name : str
            Output name.
        """
        for o in self.outputs:
            if o.name == name:
                return o
        raise UnknownName(
            f"unknown output {name!r} of model {self.name!r}; known: {', '.join(self.output_names)}"
        )
