"""Check a formula anyone typed against the model's derivation (``python -m qcar_sym check``).

A *quantity* is something the derivation gives: a transfer function (``zk/zr``), an
equation-of-motion residual (``eom.zk``), an entry of M, C or K (``M[1,1]``) or an exact
RMS variance (``var.body_acc``).  :func:`check` parses the user's formula with the
whitelist parser of :mod:`qcar_sym.formula.parser` (nothing is evaluated), checks its dimensions
term by term, decides exact equality with SymPy and evaluates both sides at seeded random
physical parameter points.

The quantity table is a function of a small :class:`QuantitySource` object, so another model
plugs in by building one; :data:`QUARTER` is the 2-DOF quarter car of
:mod:`qcar_sym.derivation`.

Equality is exact: a formula that differs from the model's by a constant factor is *not*
equal (for an equation residual an overall sign or scale is a different residual), and
the factor is reported as ``constant_factor``.  A dimensionally inconsistent formula is
never equal.
"""

from __future__ import annotations

import math
import signal as _signal
import threading
from collections.abc import Callable, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from fractions import Fraction
from functools import cache

import mpmath
import numpy as np
import sympy as sp

from qcar_sym import derivation as D
from qcar_sym.derivation import rms as DR
from qcar_sym.errors import InputError
from qcar_sym.formula.dimensions import (
    DIMENSIONS,
    Dim,
    dim,
    dimension,
    format_dimension,
    plus,
    unit_dimension,
)
from qcar_sym.formula.parser import FormulaError, Name, check_dimensions, parse
from qcar_sym.models.symbols import PARAMETERS, info, sym

__all__ = [
    "formula_text",
    "DEFAULT_POINTS",
    "DEFAULT_SEED",
    "KINDS",
    "MODELS",
    "NUMERIC_TOLERANCE",
    "QUARTER",
    "TIME_LIMIT",
    "FormulaError",
    "QuantitySource",
    "Quantity",
    "check",
    "get_model",
    "list_quantities",
    "name_table",
    "quantities",
    "verdict_text",
]

#: Random parameter points of the numeric check, and the seed of ``numpy.random.default_rng``.
DEFAULT_POINTS = 16
DEFAULT_SEED = 0
#: Largest relative difference the numeric check calls agreement (DIGITS-digit arithmetic).
NUMERIC_TOLERANCE = 1e-40
#: Seconds SymPy may spend simplifying the difference it shows (the verdict never waits for it).
TIME_LIMIT = 3.0

KINDS = {
    "transfer_function": "transfer functions",
    "equation": "equations of motion",
    "matrix_entry": "entries of M, C, K",
    "variance": "RMS variances",
}


@dataclass(frozen=True, eq=False)
class QuantitySource:
    """A model as the check engine sees it: where :func:`quantities` takes its quantities from.

    The derivation's quantities (equations of motion, M, C, K, transfer functions, output
    definitions, variances) and the names a formula may use with their dimensions and
    sampling ranges.  Not a :class:`qcar_sym.models.base.Model` (a model of the registry):
    :func:`from_registry` builds the source of one.

    Parameters and road symbols are positive and sampled log-uniformly in ``ranges``;
    coordinates and inputs are signals of time (written ``zk``, ``zk_d``, ``zk_dd`` in a
    formula); ``dimensions`` gives the (kg, m, s) exponents of every name.
    """

    name: str
    description: str
    parameters: tuple[str, ...]
    coordinates: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: Mapping[str, str]
    road: tuple[str, ...]
    dimensions: Mapping[str, tuple[int, int, int]]
    ranges: Mapping[str, tuple[float, float]]
    equations_of_motion: Callable[[], Sequence[sp.Expr]]
    matrices: Callable[[], Mapping[str, sp.Matrix]]
    transfer_function: Callable[[str], tuple[sp.Poly, sp.Poly]]
    output_definitions: Callable[[], Mapping[str, sp.Expr]]
    variances: Mapping[str, Callable[[], sp.Expr]]
    variance_meanings: Mapping[str, str]
    identities: Callable[[], Mapping[sp.Symbol, sp.Expr]]
    #: name -> SymPy symbol, name -> (meaning, unit); default: the paper's symbol table
    symbol: Callable[[str], sp.Symbol] | None = None
    describe: Callable[[str], tuple[str, str]] | None = None
    #: further signal names a formula may use (road velocities ``zr_d`` with tyre damping)
    extra_signals: tuple[str, ...] = ()

    def sym(self, name: str) -> sp.Symbol:
        """The SymPy symbol of quantity ``name``.

        Parameters
        ----------
        name : str
            Quantity name.
        """
        if self.symbol is not None:
            return self.symbol(name)
        return (
            sym(name)
            if name in self.parameters
            or name in self.coordinates
            or name in self.inputs
            or name in (*self.road, "s", "t")
            else sp.Symbol(name)
        )

    def meaning(self, name: str) -> str:
        """What quantity ``name`` means.

        Parameters
        ----------
        name : str
            Quantity name.
        """
        return self.describe(name)[0] if self.describe is not None else info(name).meaning

    def unit(self, name: str) -> str:
        """The unit of quantity ``name``.

        Parameters
        ----------
        name : str
            Quantity name.
        """
        return self.describe(name)[1] if self.describe is not None else info(name).unit


@dataclass(frozen=True, eq=False)
class Quantity:
    """One row of ``check --list``: a key, what it is, the names a formula may use."""

    key: str
    kind: str
    meaning: str
    dimension: Dim
    names: Mapping[str, Name]
    convention: str
    reference: Callable[[], sp.Expr]


def _quarter_matrices() -> dict[str, sp.Matrix]:
    M, C, K, _ = D.mck()
    return {"M": M, "C": C, "K": K}


def _pi_rv() -> dict:
    return {sym("q"): sp.pi * sym("R") * sym("V")}


#: The 2-DOF quarter car of :mod:`qcar_sym.derivation` (Tab. 1 symbols).
QUARTER = QuantitySource(
    name="quarter",
    description="2-DOF quarter car (paper eq. 1-25 and sec. 10; qcar_sym.derivation)",
    parameters=PARAMETERS,
    coordinates=D.COORDINATES,
    inputs=D.INPUTS,
    outputs=D.OUTPUTS,
    road=("q", "R", "V", "g"),
    dimensions=DIMENSIONS,
    # physically plausible ranges (SI), passenger cars to light trucks; road as sec. 10-11
    ranges={
        "m1": (50.0, 2000.0),
        "m2": (10.0, 200.0),
        "cs": (50.0, 2e4),
        "k1": (1e3, 1e6),
        "k2": (1e4, 5e6),
        "R": (1e-7, 1e-4),
        "V": (1.0, 60.0),
        "g": (9.78, 9.83),
    },
    equations_of_motion=D.equations_of_motion,
    matrices=_quarter_matrices,
    transfer_function=D.transfer_function,
    output_definitions=D.output_definitions,
    variances={name: (lambda n=name: DR.variance(n)) for name in DR.RMS_OUTPUTS},
    variance_meanings={
        "body_acc": "variance of the body acceleration zk''",
        "suspension_travel": "variance of the suspension travel zk - zp",
        "tyre_load_ratio": "variance of the dynamic tyre load over the static weight, k2 (zr - zp) / ((m1 + m2) g)",
    },
    identities=_pi_rv,
)


def from_registry(name: str) -> QuantitySource:
    """A :class:`QuantitySource` of the check engine for a symbolic model of :mod:`qcar_sym.models`.

    Its quantities are the transfer functions, equation-of-motion rows and M, C, K entries
    of :mod:`qcar_sym.derivation.model` (no RMS variances: those are in closed form for
    the paper's quarter car only).  Parameters are sampled in their advisory ranges.
    """
    from qcar_sym.derivation import model as DM
    from qcar_sym.models import get

    m = get(name)
    if not m.symbolic:
        raise InputError(f"model {m.name!r} is evaluated numerically: check needs a symbolic model")
    S = DM.symbols(m)
    symbols = {**S.p, **S.q, **S.r, **S.u, "g": S.g, "s": DM.s, "t": sp.Symbol("t", real=True)}
    for c in m.coordinate_names:
        symbols[_deriv_name(c, 1)] = S.v[c]
        symbols[_deriv_name(c, 2)] = S.a[c]
    table = {p.name: (p.meaning, p.unit) for p in m.parameters}
    table.update({c.name: (c.meaning, c.unit) for c in m.coordinates})
    table.update({a.name: (a.meaning, a.unit) for a in m.actuators})
    table.update({r.name: (r.meaning, "m") for r in m.roads})
    table.update({_deriv_name(r.name, 1): ("velocity of " + r.meaning, "m/s") for r in m.roads})
    symbols.update({_deriv_name(r, 1): S.rd[r] for r in m.road_names})
    table.update(
        {"g": ("gravitational acceleration", "m/s^2"), "s": ("Laplace variable", "1/s"), "t": ("time", "s")}
    )
    dims = {n: unit_dimension(u.replace("1/s", "s^-1")) for n, (_, u) in table.items()}
    dims["s"], dims["t"] = (0, 0, -1), (0, 0, 1)
    ranges = {
        p.name: (p.typical[0] if p.typical[0] > 0 else p.typical[1] / 100, p.typical[1]) for p in m.parameters
    }
    ranges["g"] = (9.78, 9.83)
    X = DM.matrices(m)
    return QuantitySource(
        name=m.name,
        description=f"{m.title} (qcar_sym.models.{m.name}; qcar_sym.derivation.model)",
        parameters=m.parameter_names,
        coordinates=m.coordinate_names,
        inputs=m.input_names,
        outputs={o.name: o.meaning for o in m.outputs},
        road=("g",),
        dimensions=dims,
        ranges=ranges,
        equations_of_motion=lambda: DM.equations_of_motion(m),
        matrices=lambda: {"M": X.M, "C": X.C, "K": X.K},
        transfer_function=lambda key: DM.transfer_function(m, key),
        output_definitions=lambda: DM.definition(m).outputs,
        variances={},
        variance_meanings={},
        identities=dict,
        symbol=lambda n: symbols.get(n) or sp.Symbol(n),
        describe=lambda n: table[n],
        extra_signals=tuple(_deriv_name(r, 1) for r in m.road_names),
    )


def model_names() -> tuple[str, ...]:
    """The models ``check --model`` accepts: the paper's quarter car and every symbolic model."""
    from qcar_sym.models import get, names

    return tuple(dict.fromkeys(["quarter", *(n for n in names() if get(n).symbolic)]))


#: The models ``check --model`` accepts, built on first use (``quarter`` is the paper's
#: 5-parameter car with its RMS variances; the others come from :mod:`qcar_sym.models`).
MODELS: dict[str, QuantitySource] = {QUARTER.name: QUARTER}


def get_model(name: str) -> QuantitySource:
    """The model of a name (the ``--model`` of ``check``).

    Parameters
    ----------
    name : str
        A key of :data:`MODELS`.

    Returns
    -------
    QuantitySource

    Raises
    ------
    ValueError
        Naming the known models.

    Examples
    --------
    >>> get_model("quarter").coordinates
    ('zk', 'zp')
    >>> get_model("van")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    qcar_sym.errors.InputError: unknown model 'van'; known models: quarter, ...
    """
    known = model_names()
    key = str(name).strip().lower()
    if key not in known:
        raise InputError(f"unknown model {name!r}; known models: {', '.join(known)}")
    if key not in MODELS:
        MODELS[key] = from_registry(key)
    return MODELS[key]


# ---------------------------------------------------------------- the quantity table


def _deriv_name(name: str, order: int) -> str:
    return name + ("_" + "d" * order if order else "")


def _to_symbols(expr: sp.Expr) -> sp.Expr:
    """Signals and their time derivatives as plain symbols ``zk``, ``zk_d``, ``zk_dd``."""
    subs = {}
    for d in expr.atoms(sp.Derivative):
        order = sum(int(n) for _, n in d.variable_count)
        subs[d] = sp.Symbol(_deriv_name(d.expr.func.__name__, order))
    expr = expr.xreplace(subs)
    return expr.xreplace({f: sp.Symbol(f.func.__name__) for f in expr.atoms(sp.core.function.AppliedUndef)})


def _residual_text(expr: sp.Expr, model: QuantitySource) -> str:
    """A residual grouped by signal order: accelerations, velocities, positions, inputs."""
    groups = [[_deriv_name(c, k) for c in model.coordinates] for k in (2, 1, 0)]
    groups.append(list(model.inputs))
    params = [model.sym(p) for p in model.parameters]
    parts, rest = [], sp.expand(expr)
    for names in groups:
        wanted = {model.sym(n) for n in names}
        part = sp.Add(*[a for a in sp.Add.make_args(rest) if a.free_symbols & wanted])
        rest = sp.expand(rest - part)
        if part != 0:
            parts.append(sp.sstr(sp.collect(part, params)))
    if rest != 0:
        parts.append(sp.sstr(rest))
    return " + ".join(parts).replace("+ -", "- ")


def name_table(model: QuantitySource = QUARTER) -> dict[str, Name]:
    """Every name a formula of the model may use, with its symbol and dimension (derives nothing).

    Parameters, road symbols and ``s``; each coordinate with its derivatives ``_d`` and
    ``_dd``; the inputs.  Each quantity allows a subset (see :func:`list_quantities`).

    Parameters
    ----------
    model : QuantitySource
        The model (default: the quarter car).

    Returns
    -------
    dict of str to Name

    Examples
    --------
    >>> from qcar_sym.formula.dimensions import format_dimension
    >>> table = name_table()
    >>> format_dimension(table["zk_dd"].dimension), table["zk_dd"].meaning
    ('m s^-2', 'acceleration of body vertical displacement')
    """

    def plain(n: str) -> Name:
        return Name(model.sym(n), dim(*model.dimensions[n]), model.meaning(n))

    table = {n: plain(n) for n in (*model.parameters, *model.road, "s")}
    time = dim(*model.dimensions["t"])
    for c in model.coordinates:
        base = dim(*model.dimensions[c])
        for order, what in ((0, ""), (1, "velocity of "), (2, "acceleration of ")):
            n = _deriv_name(c, order)
            table[n] = Name(model.sym(n), plus(base, time, -order), what + model.meaning(c))
    table.update({n: plain(n) for n in (*model.inputs, *model.extra_signals)})
    return table


def _subset(table: Mapping[str, Name], names) -> dict[str, Name]:
    return {n: table[n] for n in names}


def quantities(model: QuantitySource = QUARTER) -> dict[str, Quantity]:
    """Every quantity of a model a formula can be checked against, by key.

    Parameters
    ----------
    model : QuantitySource
        The model (default: the quarter car).

    Returns
    -------
    dict of str to Quantity
        Transfer functions ``output/input``, ``eom.<coordinate>`` residuals,
        ``M[i,j]``/``C[i,j]``/``K[i,j]`` (1-based) and ``var.<output>``.

    Examples
    --------
    >>> table = quantities()
    >>> [k for k in ("zk/zr", "zp/fa", "eom.zk", "M[1,1]", "K[2,2]", "var.body_acc") if k in table]
    ['zk/zr', 'zp/fa', 'eom.zk', 'M[1,1]', 'K[2,2]', 'var.body_acc']
    >>> table["K[2,2]"].reference()
    k1 + k2
    """
    return _quantities(model)


@cache
def _quantities(model: QuantitySource) -> dict[str, Quantity]:
    names = name_table(model)
    dims = {n: dim(*d) for n, d in model.dimensions.items()}
    dims.update({n: v.dimension for n, v in names.items()})
    params = list(model.parameters)
    signals = [n for n in names if n not in (*model.parameters, *model.road, "s")]
    params += ["g"] if "g" in names else []  # gravity wherever a quantity needs it (tyre load ratios)
    out: dict[str, Quantity] = {}

    defs = model.output_definitions
    for o, meaning in model.outputs.items():
        for u in model.inputs:
            key = f"{o}/{u}"

            def ref(key=key):
                num, den = model.transfer_function(key)
                return num.as_expr() / den.as_expr()

            d_out = dimension(defs()[o], table=dims)
            out[key] = Quantity(
                key,
                "transfer_function",
                f"{meaning} per {model.meaning(u)} [{model.unit(u)}]",
                plus(d_out, dims[u], -1),
                _subset(names, [*params, "s"]),
                "Y(s)/U(s) at zero initial conditions, a rational function of s (num/den in any arrangement)",
                cache(ref),
            )

    eom = [
        cache(lambda i=i: sp.expand(_to_symbols(model.equations_of_motion()[i])))
        for i in range(len(model.coordinates))
    ]
    eom_dims = []
    for i, c in enumerate(model.coordinates):
        ref = eom[i]
        d = dimension(ref(), table=dims)
        eom_dims.append(d)
        residual = _residual_text(ref(), model)
        out[f"eom.{c}"] = Quantity(
            f"eom.{c}",
            "equation",
            f"equation of motion of {c} ({model.meaning(c)})",
            d,
            _subset(names, [*params, *signals]),
            f"residual {residual} = 0",
            ref,
        )

    mats = model.matrices
    for letter, order, what in (("M", 2, "mass"), ("C", 1, "damping"), ("K", 0, "stiffness")):
        for i, ci in enumerate(model.coordinates):
            for j, cj in enumerate(model.coordinates):
                key = f"{letter}[{i + 1},{j + 1}]"
                qj = _deriv_name(cj, order)
                out[key] = Quantity(
                    key,
                    "matrix_entry",
                    f"{what} matrix, row {i + 1} ({ci}), column {j + 1} ({cj})",
                    plus(eom_dims[i], names[qj].dimension, -1),
                    _subset(names, params),
                    f"coefficient of {qj} in eom.{ci}",
                    cache(lambda letter=letter, i=i, j=j: mats()[letter][i, j]),
                )

    for v, fn in model.variances.items():
        key = f"var.{v}"
        out[key] = Quantity(
            key,
            "variance",
            model.variance_meanings[v],
            dimension(fn(), table=dims),
            _subset(names, [*params, *model.road]),
            "stationary variance under white road velocity of intensity q [m^2/s]; write q or pi*R*V",
            cache(fn),
        )
    return out


def list_quantities(model: QuantitySource = QUARTER) -> list[dict]:
    """The rows of ``check --list``: key, kind, meaning, dimension, names, convention.
    Parameters
    ----------
    model : str or Model
        The model (or its CLI name).


    Examples
    --------
    >>> row = next(r for r in list_quantities() if r["key"] == "eom.zk")
    >>> row["convention"]
    'residual m1*zk_dd + cs*(zk_d - zp_d) + k1*(zk - zp) - fa = 0'
    >>> row["dimension"]
    'kg m s^-2'
    """
    return [
        {
            "key": q.key,
            "kind": q.kind,
            "meaning": q.meaning,
            "dimension": format_dimension(q.dimension),
            "names": [*q.names, "pi", "sqrt"],
            "convention": q.convention,
        }
        for q in quantities(model).values()
    ]


# ---------------------------------------------------------------- the comparison


class _Timeout(Exception):
    pass


@contextmanager
def _time_limit(seconds: float | None):
    """Raise :class:`_Timeout` after ``seconds`` (main thread with SIGALRM only)."""
    usable = (
        seconds is not None
        and hasattr(_signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return

    def handler(signum, frame):
        raise _Timeout

    old = _signal.signal(_signal.SIGALRM, handler)
    _signal.setitimer(_signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        _signal.setitimer(_signal.ITIMER_REAL, 0)
        _signal.signal(_signal.SIGALRM, old)


def _rational_numbers_only(expr: sp.Expr) -> bool:
    """True for a rational function of symbols with rational coefficients."""
    if any(not a.is_Rational for a in expr.atoms(sp.Number)):
        return False
    for p in expr.atoms(sp.Pow):
        if not p.exp.is_Integer or p.base.is_number:
            return False
    return not any(isinstance(a, sp.NumberSymbol) for a in expr.atoms(sp.NumberSymbol))


def _independent(exprs) -> tuple[list[sp.Expr], dict]:
    """Replace pi by a symbol (transcendental) and each positive p with fractional powers by P**L."""
    fwd: dict = {sp.pi: sp.Dummy("pi", positive=True)}
    back: dict = {fwd[sp.pi]: sp.pi}
    lcm: dict = {}
    for e in exprs:
        for p in e.atoms(sp.Pow):
            if isinstance(p.base, sp.Symbol) and p.base.is_positive and p.exp.is_Rational and p.exp.q != 1:
                lcm[p.base] = math.lcm(lcm.get(p.base, 1), int(p.exp.q))
    for x, n in lcm.items():
        P = sp.Dummy(x.name, positive=True)
        fwd[x] = P**n
        back[P] = x ** sp.Rational(1, n)
    return [e.xreplace(fwd) for e in exprs], back


#: Grid of the exact evaluation: integers 1..GRID per variable (Schwartz-Zippel: a non-zero
#: difference of total degree d vanishes at a random grid point with probability <= d/GRID).
GRID = 2**62
#: Digits of the numeric agreement where no exact route applies (radicals of numbers or sums).
DIGITS = 50


def _degree(e: sp.Expr) -> tuple[int, int]:
    """Bounds (numerator, denominator) on the total degrees of a rational expression."""
    if e.is_Number:
        return 0, 0
    if e.is_Symbol:
        return 1, 0
    parts = [_degree(a) for a in e.args]
    if e.is_Add:
        den = sum(d for _, d in parts)
        return max(n + den - d for n, d in parts), den
    if e.is_Mul:
        return sum(n for n, _ in parts), sum(d for _, d in parts)
    (n, d), k = parts[0], int(e.exp)  # an integer power (the route checks this first)
    return (k * n, k * d) if k >= 0 else (-k * d, -k * n)


def _evaluate(expr: sp.Expr, vals: Mapping, number: Callable):
    """Evaluate a tree of + * ** over numbers, symbols (``vals``) and pi, each shared
    sub-expression once; ``number`` maps a SymPy number (Rational or pi) to the arithmetic's type."""
    memo: dict = {}

    def ev(x):
        if x in memo:
            return memo[x]
        if x.is_Symbol:
            v = vals[x]
        elif x.is_Number or x is sp.pi:
            v = number(x)
        elif x.is_Add or x.is_Mul:
            args = [ev(a) for a in x.args]
            v = args[0]
            for a in args[1:]:
                v = v + a if x.is_Add else v * a
        elif x.is_Pow:
            e = x.exp
            v = ev(x.base) ** (int(e) if e.is_Integer else number(e))
        else:
            raise TypeError(type(x).__name__)
        memo[x] = v
        return v

    return ev(expr)


def _exact_value(expr: sp.Expr, vals: Mapping) -> Fraction | None:
    """The exact rational value of a rational function at integer ``vals`` (None at a pole)."""
    try:
        return _evaluate(expr, vals, lambda r: Fraction(int(r.p), int(r.q)))
    except ZeroDivisionError:
        return None


def _exact(u: sp.Expr, r: sp.Expr, points: int, seed: int) -> dict:
    """Exact rational evaluation of two rational functions at seeded random integer points.

    A point where they differ proves them different; agreement at every point bounds the
    chance of a non-zero difference by ``(d / GRID) ** points`` (Schwartz-Zippel).
    """
    symbols = sorted(u.free_symbols | r.free_symbols, key=lambda x: x.name)
    rng = np.random.default_rng(seed)
    (nu, du), (nr, dr) = _degree(u), _degree(r)
    degree = max(nu + dr, nr + du)
    used = 0
    while used < points:
        vals = {
            x: Fraction(int(v)) for x, v in zip(symbols, rng.integers(1, GRID, len(symbols)), strict=True)
        }
        a, b = _exact_value(u, vals), _exact_value(r, vals)
        if a is None or b is None:  # a pole at this point: draw another
            continue
        used += 1
        if a != b:
            return {"zero": False, "degree": degree}
    return {"zero": True, "degree": degree, "bound": float(min(1.0, degree / GRID) ** points)}


def _factor(u: sp.Expr, r: sp.Expr, points: int, seed: int) -> sp.Expr | None:
    """The constant c with u = c r exactly (c != 0, 1), else None: u/r at one point, then proved."""
    if r == 0:
        return None
    rng = np.random.default_rng(seed + 1)
    symbols = sorted(u.free_symbols | r.free_symbols, key=lambda x: x.name)
    for _ in range(8):
        vals = {
            x: Fraction(int(v)) for x, v in zip(symbols, rng.integers(1, GRID, len(symbols)), strict=True)
        }
        a, b = _exact_value(u, vals), _exact_value(r, vals)
        if a is not None and b:
            c = sp.Rational(a / b)
            return None if c in (0, 1) or not _exact(u, c * r, points, seed + 2)["zero"] else c
    return None


def _sample(symbols: list[sp.Symbol], model: QuantitySource, rng: np.random.Generator) -> dict:
    vals = {}
    for x in symbols:
        name = x.name
        if name == "s":  # on the imaginary axis: the frequency response
            vals[x] = mpmath.mpc(0, math.exp(rng.uniform(math.log(0.1), math.log(1000.0))))
        elif name in model.ranges:
            lo, hi = model.ranges[name]
            vals[x] = mpmath.mpf(math.exp(rng.uniform(math.log(lo), math.log(hi))))
        else:  # signal values and their derivatives
            vals[x] = mpmath.mpf(rng.uniform(-1.0, 1.0))
    return vals


def _mp(x: sp.Expr):
    return mpmath.pi if x is sp.pi else mpmath.mpf(int(x.p)) / int(x.q)


def _numeric(user: sp.Expr, ref: sp.Expr, model: QuantitySource, points: int, seed: int) -> float | None:
    """Max relative difference |u - r| / max(|u|, |r|) at seeded random points (DIGITS digits)."""
    rng = np.random.default_rng(seed)
    symbols = sorted(user.free_symbols | ref.free_symbols, key=lambda x: x.name)
    worst = 0.0
    with mpmath.workdps(DIGITS):
        for _ in range(points):
            vals = _sample(symbols, model, rng)
            try:
                u, r = _evaluate(user, vals, _mp), _evaluate(ref, vals, _mp)
            except ZeroDivisionError:
                return None
            scale = max(abs(u), abs(r))
            if not mpmath.isfinite(scale):
                return None
            worst = max(worst, float(abs(u - r) / scale) if scale > 0 else 0.0)
    return float(worst)


def _json_number(x: sp.Expr):
    """An int, a float that reads back as x, or the exact text (a factor 1 + 1e-28 is not 1.0)."""
    if x.is_Integer:
        return int(x)
    v = complex(x.evalf(17))
    return v.real if v.imag == 0 and v.real != 1.0 else str(x)


def _difference(user: sp.Expr, ref: sp.Expr, time_limit: float | None) -> sp.Expr:
    """Yours minus the model's, simplified if SymPy manages within ``time_limit`` seconds."""
    (u, r), back = _independent([user, ref])
    try:
        with _time_limit(time_limit):
            diff = sp.cancel(sp.together(u - r))
            return (sp.factor(diff) if _rational_numbers_only(diff) else sp.simplify(diff)).xreplace(back)
    except (_Timeout, RecursionError):
        return user - ref


def _decide(user: sp.Expr, ref: sp.Expr, model: QuantitySource, points, seed, time_limit) -> dict:
    """The verdict: ``same`` (True, False or None), ``proof``, ``difference``, ``factor``,
    ``bound``, ``degree`` and ``numeric`` (max relative difference at DIGITS digits).

    Rational functions (after pi and fractional powers of symbols become independent
    symbols) are decided by exact evaluation (:func:`_exact`); anything else gets
    ``same=None`` when the numbers agree within NUMERIC_TOLERANCE, ``False`` when they do not.
    """
    (u, r), _ = _independent([user, ref])
    numeric = _numeric(user, ref, model, points, seed)
    out = {"bound": None, "degree": None, "factor": None}
    if _rational_numbers_only(u) and _rational_numbers_only(r):
        ex = _exact(u, r, points, seed)
        out.update(same=ex["zero"], proof="exact", degree=ex["degree"], bound=ex.get("bound"))
        if not ex["zero"]:
            out["factor"] = _factor(u, r, points, seed)
    else:
        agree = numeric is not None and numeric <= NUMERIC_TOLERANCE
        out.update(same=None if agree else False, proof="numeric")
    out["difference"] = sp.S.Zero if out["same"] else _difference(user, ref, time_limit)
    if out["proof"] == "numeric" and not out["same"] and ref != 0:
        ratio = _difference(user / ref, sp.S.Zero, time_limit)
        if not ratio.free_symbols and ratio.is_number and ratio not in (0, 1):
            out["factor"] = ratio
    out["numeric"] = numeric
    return out


def check(
    key: str,
    text: str,
    model: QuantitySource = QUARTER,
    *,
    points: int = DEFAULT_POINTS,
    seed: int = DEFAULT_SEED,
    time_limit: float | None = TIME_LIMIT,
) -> dict:
    """Check a formula against a quantity of the model.

    Parameters
    ----------
    key : str
        A key of :func:`quantities`, e.g. ``"zk/zr"``, ``"eom.zk"``, ``"M[1,1]"``.
    text : str
        The formula (Python syntax, parsed by :func:`qcar_sym.formula.parser.parse`).
    model : QuantitySource
        The model (default: the quarter car).
    points : int
        Random points of the exact evaluation and of the numeric check.
    seed : int
        Seed of ``numpy.random.default_rng`` for those points.
    time_limit : float or None
        Seconds SymPy may spend simplifying the difference shown (it never decides).

    Returns
    -------
    dict
        ``equal``: True (proved), False (proved different, or dimensionally inconsistent)
        or None (no exact route: radicals of numbers or sums; the numbers agree, see
        ``numeric_agreement``); ``proof`` (``"exact"``: exact rational arithmetic at
        ``exact_points`` random integer points of 1..``grid``, the chance that a non-zero
        difference of total degree <= ``degree_bound`` vanishes at all of them is at most
        ``error_bound`` (Schwartz-Zippel); ``"numeric"``: DIGITS-digit evaluation),
        ``dimensionally_consistent`` with ``first_inconsistent_term``, ``term_dimension``
        and ``expected_dimension`` (null when consistent), ``difference`` (yours minus the
        model's, as text), ``numeric_check`` (max relative difference), ``numeric_points``,
        ``numeric_seed``, and ``constant_factor`` only when yours is a constant multiple
        (other than 1) of the model's (never equal).

    Raises
    ------
    ValueError
        Unknown quantity, or a formula refused by the parser (one-line message).

    Examples
    --------
    >>> r = check("zk/zr", "k2*(k1 + cs*s)/(m1*m2*s**4 + (m1 + m2)*cs*s**3"
    ...           " + (k2*m1 + (m1 + m2)*k1)*s**2 + k2*cs*s + k2*k1)")
    >>> r["equal"], r["proof"], r["dimensionally_consistent"], r["difference"]
    (True, 'exact', True, '0')
    >>> r["error_bound"] < 1e-250
    True
    >>> r = check("eom.zk", "fa - k1*(zk - zp) - cs*(zk_d - zp_d) - m1*zk_dd")
    >>> r["equal"], r["constant_factor"]
    (False, -1)
    """
    table = quantities(model)
    if key not in table:
        examples = ", ".join(k for k in ("zk/zr", "eom.zk", "M[1,1]", "var.body_acc") if k in table)
        raise InputError(f"unknown quantity {key!r}; run 'check --list' for the keys (e.g. {examples})")
    q = table[key]
    formula = parse(text, q.names)
    dims = check_dimensions(formula, q.dimension)
    ident = model.identities()
    user = formula.expr.xreplace(ident)
    ref = sp.sympify(q.reference()).xreplace(ident)  # a SymPy object of the derivation
    v = _decide(user, ref, model, points, seed, time_limit)
    return _result(model, key, text, q, dims, v, points, seed)


def _result(model, key, text, q, dims, v, points, seed) -> dict:
    """The JSON object of :func:`check` from the verdict ``v`` of :func:`_decide`."""
    equal = v["same"] if dims.consistent else False
    out = {
        "model": model.name,
        "quantity": key,
        "expression": text,
        "equal": equal,
        "proof": v["proof"],
        "dimensionally_consistent": dims.consistent,
        "first_inconsistent_term": dims.term,
        "term_dimension": None if dims.consistent else format_dimension(dims.term_dimension),
        "expected_dimension": None if dims.consistent else format_dimension(dims.expected_dimension),
        "quantity_dimension": format_dimension(q.dimension),
        "difference": sp.sstr(v["difference"]),
        "numeric_check": v["numeric"],
        "numeric_points": points,
        "numeric_seed": seed,
    }
    if v["proof"] == "exact":
        out["exact_points"], out["grid"], out["degree_bound"] = points, GRID, v["degree"]
        out["error_bound"] = v["bound"] if v["same"] else 0.0
    elif equal is None:
        out["numeric_agreement"] = {
            "digits": DIGITS,
            "points": points,
            "max_relative_difference": v["numeric"],
        }
    if v["factor"] is not None:
        out["constant_factor"] = _json_number(v["factor"])
    return out


def formula_text(expr: sp.Expr) -> str:
    """A SymPy expression of the derivation's signals as the text a formula is written in.

    ``zk(t)`` becomes ``zk``, its derivatives ``zk_d`` and ``zk_dd``; the text parses with
    :func:`qcar_sym.formula.parser.parse`, so what the paper prints (:mod:`qcar_sym.paper.printed`) goes
    through the same engine as anyone's formula (the errata notebook does this).
    Parameters
    ----------
    expr : sympy.Basic
        The expression.


    Examples
    --------
    >>> from qcar_sym.paper import printed
    >>> formula_text(printed.eq1()[0])  # the body line of eq. 1 as printed
    '-cs*zk_d + cs*zp_d - fa + k1*zk - k1*zp + m1*zk_dd'
    """
    return sp.sstr(_to_symbols(sp.sympify(expr)))


def verdict_text(result: dict) -> str:
    """A short human verdict of a :func:`check` result (the text mode of ``check``).

    Parameters
    ----------
    result : dict
        What :func:`check` returned.

    Returns
    -------
    str
        A few lines: the verdict, dimensions, a constant factor, the difference, the numeric check.

    Examples
    --------
    >>> print(verdict_text(check("K[2,2]", "k2")))
    K[2,2]: NOT equal to the model's (exact decision)
      dimensionally consistent [kg s^-2]
      difference (yours - model's): -k1
      numeric check: max relative difference ... at 16 random parameter points (seed 0)
    """
    key = result["quantity"]
    if result["equal"]:
        head = (
            f"{key}: equal to the model's ({result['proof']} proof, error bound {result['error_bound']:.1e})"
        )
    elif result["equal"] is None:
        head = f"{key}: agrees numerically, NOT proven (no exact route: radicals)"
    else:
        head = f"{key}: NOT equal to the model's ({result['proof']} decision)"
    lines = [head]
    if not result["dimensionally_consistent"]:
        lines.append(
            f"  dimensionally inconsistent: term {result['first_inconsistent_term']} has "
            f"[{result['term_dimension']}] where [{result['expected_dimension']}] is required"
        )
    else:
        lines.append(f"  dimensionally consistent [{result['quantity_dimension']}]")
    if "constant_factor" in result:
        lines.append(f"  yours is {result['constant_factor']} times the model's (equality is exact)")
    if not result["equal"] and result["difference"] != "0":
        lines.append(f"  difference (yours - model's): {result['difference']}")
    n = result["numeric_check"]
    shown = "not finite" if n is None else f"{n:.3g}"
    lines.append(
        f"  numeric check: max relative difference {shown} at {result['numeric_points']} "
        f"random parameter points (seed {result['numeric_seed']})"
    )
    return "\n".join(lines)
