"""The symbol table: every paper symbol with its meaning, SI unit and LaTeX.

This is the single source of truth for names and for the argument order of every
lambdified kernel (:data:`PARAMETERS`).  Paper symbols are the code names (Tab. 1,
eq. 1).  Creating SymPy symbols is cheap and derives nothing; SymPy itself is
imported only when a symbol is first asked for (``s``, ``t``, :func:`sym`, ...), so the
names and the table cost nothing at import.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

__all__ = [
    "GRAVITY",
    "PARAMETERS",
    "SymbolInfo",
    "TABLE",  # noqa: F822 (module __getattr__)
    "info",
    "parameter_symbols",
    "s",  # noqa: F822 (module __getattr__)
    "signal",
    "sym",
    "t",  # noqa: F822 (module __getattr__)
]


@dataclass(frozen=True)
class SymbolInfo:
    """One row of the symbol table."""

    name: str
    meaning: str
    unit: str
    latex: str
    kind: str  # "parameter", "coordinate", "input", "road", "constant" or "variable"


#: The rows the model ``quarter`` does not hold (road, constants, variables).
_OTHERS = (
    SymbolInfo("q", "white road-velocity intensity, q = pi R V (sec. 10)", "m^2/s", r"q", "road"),
    SymbolInfo("R", "road irregularity coefficient (sec. 10-11; m, printed as m^3)", "m", r"R", "road"),
    SymbolInfo("V", "vehicle speed", "m/s", r"V", "road"),
    SymbolInfo("g", "gravitational acceleration", "m/s^2", r"g", "constant"),
    SymbolInfo("s", "Laplace variable", "1/s", r"s", "variable"),
    SymbolInfo("t", "time", "s", r"t", "variable"),
)

#: The one value of g [m/s^2] (static weight in tyre-load ratios, the LQR's tyre weight,
#: the simulation metrics).  The paper states none; 9.81 is the textbook value.
GRAVITY = 9.81

#: Lambdify argument order of every parameter kernel (never ``free_symbols``).
PARAMETERS: tuple[str, ...] = ("m1", "m2", "cs", "k1", "k2")


@cache
def _by_name() -> dict[str, SymbolInfo]:
    """:data:`TABLE` by name, its Tab. 1 and signal rows read from the model ``quarter``."""
    from . import get

    m = get("quarter")
    kinds = ("parameter", m.parameters[:5]), ("coordinate", m.coordinates), ("input", m.roads + m.actuators)
    rows = [SymbolInfo(x.name, x.meaning, getattr(x, "unit", "m"), x.latex, k) for k, xs in kinds for x in xs]
    return {r.name: r for r in (*rows, *_OTHERS)}


def info(name: str) -> SymbolInfo:
    """Table row of ``name``; ``KeyError`` naming the known symbols otherwise.

    Parameters
    ----------
    name : str
        Symbol name.
    """
    try:
        return _by_name()[name]
    except KeyError:
        known = ", ".join(_by_name())
        raise KeyError(f"unknown symbol {name!r}; known symbols: {known}") from None


@cache
def sym(name: str):
    """The SymPy symbol of a name of the table (parameters, road and constants positive).

    Parameters
    ----------
    name : str
        Symbol name.
    """
    import sympy as sp

    row = info(name)
    if row.kind in ("parameter", "road", "constant"):
        return sp.Symbol(name, positive=True)
    if name == "t":
        return sp.Symbol("t", real=True)
    if name == "s":
        return sp.Symbol("s")
    # Constant-valued symbol for a signal (used for Laplace-domain amplitudes).
    return sp.Symbol(name)


@cache
def signal(name: str):
    """A signal as an undefined function of time, e.g. ``zk(t)``.

    Parameters
    ----------
    name : str
        Signal name.
    """
    import sympy as sp

    row = info(name)
    if row.kind not in ("coordinate", "input"):
        raise ValueError(f"{name!r} is a {row.kind}, not a signal")
    return sp.Function(name, real=True)(sym("t"))


def parameter_symbols() -> tuple:
    """The parameter symbols in :data:`PARAMETERS` order (m1, m2, cs, k1, k2)."""
    return tuple(sym(n) for n in PARAMETERS)


def __getattr__(name: str):
    # ``s`` (Laplace variable), ``t`` (time) and the table: created on first use.
    if name in ("s", "t"):
        return sym(name)
    if name == "TABLE":
        return tuple(_by_name().values())
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
