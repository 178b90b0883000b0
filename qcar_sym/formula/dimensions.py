"""The one dimension engine: SI base dimensions (kg, m, s) of expressions, term by term.

A dimension is a tuple of three exact exponents of (kg, m, s) (:func:`dim`).  One walker,
:class:`Walker`, gives the dimension of every node of an expression tree (``None`` when a
sum inside it adds terms of different dimensions) and finds the first additive term
whose dimension differs from the one required.  It reads a tree through a *split*
function that says what a node is (a leaf with its dimension, a sum of terms, a product
of factors with exponents, or a power), so the same walker reads

- SymPy expressions (:func:`dimension`, :func:`term_dimensions`, :func:`is_homogeneous`):
  the model's quantities in :mod:`qcar_sym.check`, the paper's printed formulas
  (eq. 25, 29-31 in :mod:`qcar_sym.paper`), signals and their time derivatives included;
- the syntax tree of a formula a user typed (:func:`qcar_sym.formula.parser.check_dimensions`),
  which names the offending term as typed.

:data:`DIMENSIONS` is the symbol table of the paper's quarter car; :func:`unit_dimension`
reads the units of a model table (``"N s/m"``).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Mapping
from fractions import Fraction

import sympy as sp

__all__ = [
    "ANY",
    "BASE",
    "DIMENSIONS",
    "ZERO",
    "Dim",
    "Walker",
    "dim",
    "dimension",
    "format_dimension",
    "is_homogeneous",
    "plus",
    "scale",
    "term_dimensions",
    "unit_dimension",
]

BASE = ("kg", "m", "s")
#: (kg, m, s) exponents of each symbol of the table.
DIMENSIONS: dict[str, tuple[int, int, int]] = {
    "m1": (1, 0, 0),
    "m2": (1, 0, 0),
    "cs": (1, 0, -1),  # N s/m
    "k1": (1, 0, -2),  # N/m
    "k2": (1, 0, -2),
    "zk": (0, 1, 0),
    "zp": (0, 1, 0),
    "zr": (0, 1, 0),
    "fa": (1, 1, -2),
    "s": (0, 0, -1),
    "t": (0, 0, 1),
    # road and speed (sec. 10): R in m (the paper prints m^3, see notebook 06), V in m/s,
    # q = pi R V in m^2/s, g in m/s^2
    "R": (0, 1, 0),
    "q": (0, 2, -1),
    "V": (0, 1, -1),
    "g": (0, 1, -2),
}

Dim = tuple[Fraction, Fraction, Fraction]

#: Dimensionless.
ZERO: Dim = (Fraction(0),) * 3
#: The dimension of the number 0 (and of anything times 0): it fits every sum.
ANY = "any"


def dim(kg=0, m=0, s=0) -> Dim:
    """A dimension as a tuple of exact exponents of (kg, m, s).

    Parameters
    ----------
    kg, m, s : int or Fraction
        Exponents of the SI base units kilogram, metre and second.

    Returns
    -------
    Dim
        A tuple of three fractions.

    Examples
    --------
    >>> format_dimension(dim(1, 1, -2))
    'kg m s^-2'
    >>> dim(*DIMENSIONS["k1"]) == dim(1, 0, -2)
    True
    """
    return (Fraction(kg), Fraction(m), Fraction(s))


def plus(a: Dim, b: Dim, k: int | Fraction = 1) -> Dim:
    """The dimension of ``[a] [b]^k`` (exponents add).

    Parameters
    ----------
    a : Dim
        First dimension.
    b : Dim
        Second dimension.
    k : int or Fraction
        Exponent of ``b``.

    Examples
    --------
    >>> format_dimension(plus(dim(1, 1, -2), dim(0, 1, 0), -1))  # N per m
    'kg s^-2'
    """
    return tuple(x + k * y for x, y in zip(a, b, strict=True))


def scale(d: Dim, k: Fraction) -> Dim:
    """The dimension of ``[d]^k``.

    Parameters
    ----------
    d : Dim
    k : Fraction
        Exponent.

    Examples
    --------
    >>> format_dimension(scale(dim(1, 0, -2), Fraction(1, 2)))
    'kg^1/2 s^-1'
    """
    return d if k == 1 else tuple(k * x for x in d)


def format_dimension(d: Dim) -> str:
    """A dimension as text.

    Parameters
    ----------
    d : Dim
        Exponents of (kg, m, s).

    Returns
    -------
    str
        ``"kg s^-2"`` for ``(1, 0, -2)``; ``"1"`` when dimensionless.

    Examples
    --------
    >>> format_dimension((1, 0, -2)), format_dimension(ZERO)
    ('kg s^-2', '1')
    """
    parts = [name if e == 1 else f"{name}^{e}" for name, e in zip(BASE, d, strict=True) if e != 0]
    return " ".join(parts) or "1"


_UNITS = {"kg": (1, 0, 0), "m": (0, 1, 0), "s": (0, 0, 1), "N": (1, 1, -2), "rad": (0, 0, 0), "1": (0, 0, 0)}
_UNITS |= {"J": (1, 2, -2), "W": (1, 2, -3)}


def unit_dimension(unit: str) -> tuple[int, int, int]:
    """(kg, m, s) exponents of a unit of the model tables.

    Parameters
    ----------
    unit : str
        Products of ``kg m s N J W rad 1`` with integer powers ``^k``, at most one ``/``.

    Returns
    -------
    tuple of int

    Examples
    --------
    >>> unit_dimension("N s/m"), unit_dimension("kg m^2"), unit_dimension("rad/s^2")
    ((1, 0, -1), (1, 2, 0), (0, 0, -2))
    """
    total = [0, 0, 0]
    num, _, den = unit.partition("/")
    for sign, part in ((1, num), (-1, den)):
        for factor in part.split():
            base, _, power = factor.partition("^")
            vec = _UNITS[base]
            k = sign * int(power or 1)
            total = [t + k * v for t, v in zip(total, vec, strict=True)]
    return tuple(total)


# ---------------------------------------------------------------- the walker

#: What a node is: ("leaf", Dim or ANY), ("sum", terms), ("product", [(factor, exponent)])
#: or ("power", base, exponent); exponents are exact fractions.
Split = Callable[[object], tuple]


class Walker:
    """Dimensions of the nodes of one expression tree, read through ``split``.

    Parameters
    ----------
    split : callable
        ``split(node)`` says what a node is: ``("leaf", d)`` (``d`` a :data:`Dim`, or
        :data:`ANY` for the number 0), ``("sum", terms)``, ``("product", [(factor, k), ...])``
        (the node is the product of ``factor**k``) or ``("power", base, k)``.

    Examples
    --------
    >>> m, k = sp.symbols("m k")
    >>> w = Walker(sympy_split({"m": (1, 0, 0), "k": (1, 0, -2)}))
    >>> format_dimension(w.free(k / m)), w.free(k + m)
    ('s^-2', None)
    >>> term, d, expected = w.locate(k + m, dim(1, 0, -2))
    >>> term, format_dimension(d)
    (m, 'kg')
    """

    def __init__(self, split: Split):
        self.split = split
        self.memo: dict = {}

    def free(self, node) -> Dim | str | None:
        """Dimension of a node, :data:`ANY` for zero, or None when a sum inside it mixes dimensions.

        Parameters
        ----------
        node : object
            A node of the tree, as ``split`` reads it.
        """
        if node not in self.memo:
            self.memo[node] = self._free(node)
        return self.memo[node]

    def _free(self, node):
        kind, *rest = self.split(node)
        if kind == "leaf":
            return rest[0]
        if kind == "power":
            base, k = rest
            d = self.free(base)
            return d if d is None or d is ANY else scale(d, k)
        if kind == "sum":
            dims = [self.free(t) for t in rest[0]]
            if any(d is None for d in dims):
                return None
            known = {d for d in dims if d is not ANY}
            if len(known) > 1:
                return None
            return known.pop() if known else ANY
        factors = rest[0]
        for f, _ in factors:  # a zero factor: zero has every dimension
            if self.free(f) is ANY:
                return None if any(self.free(g) is None for g, _ in factors) else ANY
        total = ZERO
        for f, k in factors:
            d = self.free(f)
            if d is None:
                return None
            total = plus(total, d, k)
        return total

    def locate(self, node, expected: Dim | None):
        """(term, its dimension, expected dimension) of the first offending term, or None.

        ``expected`` is the dimension the node must have; ``None`` checks that every sum
        inside it is homogeneous (an inner sum is held to the dimension most of its terms have).

        Parameters
        ----------
        node : object
            A node of the tree.
        expected : Dim or None
            Its required dimension.
        """
        kind, *rest = self.split(node)
        if kind != "sum":
            return self._locate_in_term(node, expected)
        terms = rest[0]
        if expected is None:  # an inner sum: the dimension most of its terms have
            dims = [d for t in terms if (d := self.free(t)) is not None and d is not ANY]
            if dims:
                counts = Counter(dims)
                top = max(counts.values())
                expected = next(d for d in dims if counts[d] == top)
        for t in terms:
            d = self.free(t)
            if d is None:
                return self._locate_in_term(t, expected)
            if expected is not None and d is not ANY and d != expected:
                return t, d, expected
        return None

    def _locate_in_term(self, node, expected: Dim | None):
        d = self.free(node)
        if d is not None:
            return None if expected is None or d is ANY or d == expected else (node, d, expected)
        kind, *rest = self.split(node)
        if kind == "sum":
            return self.locate(node, expected)
        if kind == "power":
            base, k = rest
            return self.locate(base, None if expected is None or k == 0 else scale(expected, 1 / k))
        factors = rest[0]
        bad = next(i for i, (f, _) in enumerate(factors) if self.free(f) is None)
        others = [(self.free(f), k) for i, (f, k) in enumerate(factors) if i != bad]
        target = None
        if expected is not None and all(d is not None and d is not ANY for d, _ in others):
            rest_dim = ZERO
            for d, k in others:
                rest_dim = plus(rest_dim, d, k)
            target = scale(plus(expected, rest_dim, -1), 1 / Fraction(factors[bad][1]))
        return self.locate(factors[bad][0], target)


# ---------------------------------------------------------------- SymPy expressions


def sympy_split(table: Mapping[str, tuple]) -> Split:
    """The split of SymPy expressions over a table of (kg, m, s) exponents by name.

    Symbols and undefined functions of time (``zk(t)``) are leaves of the table, numbers
    are dimensionless, a time derivative divides by the dimension of its variable.

    Examples
    --------
    >>> sympy_split(DIMENSIONS)(sp.Symbol("k1"))[1] == dim(1, 0, -2)
    True
    """

    def leaf(name: str):
        if name not in table:
            raise ValueError(f"no dimension known for symbol {name!r}")
        return ("leaf", dim(*table[name]))

    def split(e: sp.Expr) -> tuple:
        if isinstance(e, sp.Symbol):
            return leaf(e.name)
        if isinstance(e, sp.Add):
            return ("sum", e.args)
        if isinstance(e, sp.Mul):
            return ("product", [(a, 1) for a in e.args])
        if isinstance(e, sp.Pow) and e.exp.is_number:
            return ("power", e.base, Fraction(str(sp.nsimplify(e.exp))))
        if isinstance(e, sp.Derivative):
            return ("product", [(e.expr, 1), *((v, -int(n)) for v, n in e.variable_count)])
        if isinstance(e, sp.core.function.AppliedUndef):
            return leaf(e.func.__name__)
        if e.is_number:
            return ("leaf", ZERO)
        raise ValueError(f"no dimension known for {e}")

    return split


def dimension(expr: sp.Expr, extra: Mapping | None = None, *, table: Mapping | None = None) -> Dim:
    """Dimension of a SymPy expression whose every sum is homogeneous.

    Parameters
    ----------
    expr : sympy.Expr
        Products, quotients, sums and rational powers of known symbols, signals of time
        (``zk(t)``) and their derivatives; numbers are dimensionless.
    extra : mapping of str to (kg, m, s), optional
        Symbols added to (or overriding) ``table``.
    table : mapping of str to (kg, m, s), optional
        The symbol table; default :data:`DIMENSIONS` (the paper's quarter car).

    Returns
    -------
    Dim

    Raises
    ------
    ValueError
        A symbol not in the table, or a sum of terms of different dimensions.

    Examples
    --------
    >>> k1, m1, cs = sp.symbols("k1 m1 cs")
    >>> format_dimension(dimension(sp.sqrt(k1 / m1) + cs / m1))
    's^-1'
    >>> format_dimension(dimension(k1 / (cs + m1) + 1 / m1))
    Traceback (most recent call last):
    ...
    ValueError: k1/(cs + m1) + 1/m1 is not dimensionally homogeneous
    """
    d = Walker(sympy_split({**(DIMENSIONS if table is None else table), **(extra or {})})).free(expr)
    if d is None:
        raise ValueError(f"{expr} is not dimensionally homogeneous")
    return d


def term_dimensions(expr: sp.Expr, extra: Mapping | None = None) -> list[tuple[sp.Expr, Dim]]:
    """Every additive term of the expanded expression with its dimension.

    Parameters
    ----------
    expr : sympy.Expr
        An expression in the symbols of :data:`DIMENSIONS` (and ``extra``).
    extra : mapping of str to (kg, m, s), optional
        Further symbols.

    Returns
    -------
    list of (sympy.Expr, Dim)

    Examples
    --------
    >>> k1, m1, cs = sp.symbols("k1 m1 cs")
    >>> [(t, format_dimension(d)) for t, d in term_dimensions(-(k1 + cs) / m1)]
    [(-cs/m1, 's^-1'), (-k1/m1, 's^-2')]
    """
    terms = sp.Add.make_args(sp.expand(expr))
    return [(term, dimension(term, extra)) for term in terms]


def is_homogeneous(expr: sp.Expr, extra: Mapping | None = None) -> bool:
    """True when all additive terms of the expanded expression have one dimension.

    Parameters
    ----------
    expr : sympy.Expr
    extra : Mapping, optional
        Symbol name -> dimension of symbols outside the table.

    Examples
    --------
    >>> k1, m1, cs = sp.symbols("k1 m1 cs")
    >>> is_homogeneous(k1 / m1 + cs**2 / m1**2), is_homogeneous(k1 / m1 + cs / m1)
    (True, False)
    """
    return len({d for _, d in term_dimensions(expr, extra)}) <= 1
