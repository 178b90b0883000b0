"""A whitelist parser for formulas a user types, and a term-by-term dimension check.

The text is read with Python's :mod:`ast` (``mode="eval"``) and the syntax tree is
walked node by node: only numbers, the names the caller allows, ``pi``, ``sqrt(...)``,
``+ - * / **``, unary minus and parentheses are accepted; everything else (calls,
attribute access, subscripts, lambdas, comprehensions, ...) is refused with a one-line
:class:`FormulaError`.  Nothing of the text is ever evaluated, sympified or handed to
``parse_expr``: the SymPy expression is built here from the checked tree.

Sizes are bounded so that no input can hang the parser or what follows it: the length
of the text, the nesting depth, the size of integer literals, each exponent (a constant
rational number ``p/q`` with ``|p|, q <= MAX_EXPONENT``), the product of nested
exponents, and a bound on the polynomial degree of the result.

:func:`check_dimensions` reads the same tree with the one dimension engine,
:class:`qcar_sym.formula.dimensions.Walker` (SI base dimensions kg, m, s; the names carry
theirs): every sum must add terms of one dimension, and the whole formula must have the
dimension the caller expects.  The first offending additive term is named as the user typed it.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction

import sympy as sp

from qcar_sym.errors import InputError

from .dimensions import ANY, ZERO, Dim, Walker, format_dimension

__all__ = [
    "BUILTINS",
    "MAX_DEGREE",
    "MAX_DEPTH",
    "MAX_DIGITS",
    "MAX_EXPONENT",
    "MAX_LENGTH",
    "MAX_POWER_PRODUCT",
    "DimensionReport",
    "Formula",
    "FormulaError",
    "Name",
    "check_dimensions",
    "parse",
]

#: Longest accepted formula (characters). 20000 admits every half-car quantity of ``check`` typed in
#: expanded form (the longest, tyre_load_ratio_front/zrf, is 15302 characters; zs/zrf 6767), far below
#: one command-line argument (128 KiB on Linux). Measured (2-core machine): parsing that 15302-character
#: formula takes about 1.8 s with a 4.5 MB peak (tracemalloc); 20000-character hostile sums parse in
#: under 1.5 s and 6.4 MB or are refused as too complex; nothing of this length reaches 10 MB.
MAX_LENGTH = 20000
#: Deepest accepted nesting of the syntax tree.
MAX_DEPTH = 100
#: Most digits of an integer literal.
MAX_DIGITS = 50
#: Largest |numerator| and denominator of an exponent ``p/q``.
MAX_EXPONENT = 32
#: Largest product of the exponents of nested powers (``((x**a)**b)**c``: a*b*c).
MAX_POWER_PRODUCT = 256
#: Largest bound on the polynomial degree of the formula (numerator plus denominator).
MAX_DEGREE = 64
#: Names every formula may use besides the caller's: the constant and the one function.
BUILTINS = ("pi", "sqrt")


class FormulaError(InputError):
    """A formula that is refused; the message is one line and says what to change."""


@dataclass(frozen=True)
class Name:
    """A name a formula may use: its SymPy symbol, its dimension and its meaning."""

    symbol: sp.Expr
    dimension: Dim
    meaning: str = ""


@dataclass(frozen=True)
class Formula:
    """A parsed formula: the text (on one line), the checked syntax tree and the SymPy expression."""

    text: str
    tree: ast.expr
    expr: sp.Expr
    names: Mapping[str, Name]


@dataclass(frozen=True)
class DimensionReport:
    """Result of :func:`check_dimensions`.

    ``consistent`` is true when every sum adds terms of one dimension and the formula has
    the expected dimension.  Otherwise ``term`` is the first offending additive term (as
    typed), ``term_dimension`` its dimension and ``expected_dimension`` the one it needs.
    """

    consistent: bool
    dimension: Dim | None
    term: str | None = None
    term_dimension: Dim | None = None
    expected_dimension: Dim | None = None

    def message(self) -> str:
        """One line: ``'dimensionally consistent'`` or what is wrong.

        Examples
        --------
        >>> import sympy as sp
        >>> from qcar_sym.formula.dimensions import dim
        >>> names = {"k": Name(sp.Symbol("k"), dim(1, 0, -2)), "m": Name(sp.Symbol("m"), dim(1))}
        >>> check_dimensions(parse("k + m", names)).message()
        'dimensionally inconsistent: term m has [kg] where [kg s^-2] is required'
        """
        if self.consistent:
            return "dimensionally consistent"
        return (
            f"dimensionally inconsistent: term {self.term} has "
            f"[{format_dimension(self.term_dimension)}] where "
            f"[{format_dimension(self.expected_dimension)}] is required"
        )


# ---------------------------------------------------------------- parsing

_CONSTRUCTS = {
    ast.Attribute: "attribute access (.)",
    ast.Subscript: "subscripts ([...])",
    ast.Lambda: "lambda",
    ast.ListComp: "comprehensions",
    ast.SetComp: "comprehensions",
    ast.DictComp: "comprehensions",
    ast.GeneratorExp: "comprehensions",
    ast.Tuple: "tuples (a comma)",
    ast.List: "lists",
    ast.Set: "sets",
    ast.Dict: "dicts",
    ast.IfExp: "conditional expressions (if/else)",
    ast.Compare: "comparisons (write an equation as lhs - rhs)",
    ast.BoolOp: "and/or",
    ast.NamedExpr: "assignments (:=)",
    ast.Starred: "starred arguments",
    ast.JoinedStr: "strings",
    ast.Await: "await",
    ast.Slice: "slices",
}
_OPERATORS = {
    ast.FloorDiv: "//",
    ast.Mod: "%",
    ast.MatMult: "@",
    ast.LShift: "<<",
    ast.RShift: ">>",
    ast.BitOr: "|",
    ast.BitAnd: "&",
    ast.BitXor: "^",
}
_ALLOWED = "numbers, names, + - * / **, parentheses and sqrt(...)"


def _allowed_names(names: Mapping[str, Name]) -> str:
    return ", ".join([*sorted(names), *BUILTINS])


def _refuse(node: ast.AST, what: str) -> FormulaError:
    col = getattr(node, "col_offset", None)
    where = f" (column {col + 1})" if col is not None else ""
    return FormulaError(f"{what}: not allowed in a formula{where}; use only {_ALLOWED}")


def _literal(node: ast.Constant, text: str | None) -> str:
    """The digits of a number as typed (``1.00000000000000001`` keeps every digit)."""
    seg = ast.get_source_segment(text, node) if text is not None else None
    return (seg or repr(node.value)).replace("_", "")


def _number(node: ast.Constant, text: str | None = None) -> sp.Rational:
    v = node.value
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise _refuse(node, f"the constant {v!r}")
    if isinstance(v, int):
        if len(str(abs(v))) > MAX_DIGITS:
            raise FormulaError(f"integer literal with more than {MAX_DIGITS} digits")
        return sp.Integer(v)
    if not math.isfinite(v):
        raise FormulaError(f"the number {v!r} is not finite")
    return sp.Rational(_literal(node, text))  # exact decimal value as typed: 0.1 -> 1/10


def _check_fraction(x: Fraction) -> Fraction:
    if abs(x.numerator) > 10**6 or x.denominator > 10**6:
        raise FormulaError("exponent arithmetic gives too large numbers")
    return x


def _exponent(node: ast.expr, depth: int = 0, text: str | None = None) -> Fraction:
    """A constant exponent as an exact fraction (numbers and + - * / ** only, bounded)."""
    if depth > 8:
        raise FormulaError("exponent nested too deeply")
    if isinstance(node, ast.Constant):
        v = node.value
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise _refuse(node, f"the constant {v!r}")
        if isinstance(v, float) and not math.isfinite(v):
            raise FormulaError(f"the exponent {v!r} is not finite")
        if isinstance(v, int) and len(str(abs(v))) > MAX_DIGITS:
            raise FormulaError(f"integer literal with more than {MAX_DIGITS} digits")
        return _check_fraction(Fraction(_literal(node, text)) if isinstance(v, float) else Fraction(v))
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        x = _exponent(node.operand, depth + 1, text)
        return -x if isinstance(node.op, ast.USub) else x
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add | ast.Sub | ast.Mult | ast.Div | ast.Pow):
        a = _exponent(node.left, depth + 1, text)
        b = _exponent(node.right, depth + 1, text)
        if isinstance(node.op, ast.Add):
            return _check_fraction(a + b)
        if isinstance(node.op, ast.Sub):
            return _check_fraction(a - b)
        if isinstance(node.op, ast.Mult):
            return _check_fraction(a * b)
        if isinstance(node.op, ast.Div):
            if b == 0:
                raise FormulaError("division by zero in an exponent")
            return _check_fraction(a / b)
        if b.denominator != 1 or abs(b) > MAX_EXPONENT:
            raise FormulaError(
                f"exponent {b} in an exponent is not allowed: it must be an integer of at most {MAX_EXPONENT}"
            )
        if a == 0 and b < 0:
            raise FormulaError("division by zero in an exponent")
        return _check_fraction(a ** int(b))
    raise FormulaError(
        "an exponent must be a constant number such as 2, -1 or (1/2) "
        f"(column {getattr(node, 'col_offset', 0) + 1})"
    )


def _check_exponent(e: Fraction) -> Fraction:
    if abs(e.numerator) > MAX_EXPONENT or e.denominator > MAX_EXPONENT:
        raise FormulaError(
            f"exponent {e} is too large: exponents are rational numbers p/q with |p| and q at most "
            f"{MAX_EXPONENT}"
        )
    return e


class _Builder:
    def __init__(self, names: Mapping[str, Name], text: str | None = None):
        self.names, self.text = names, text

    def build(self, node: ast.expr, depth: int = 0, power: int = 1) -> tuple[sp.Expr, int]:
        """(SymPy expression, bound on its polynomial degree) of a checked node."""
        if depth > MAX_DEPTH:
            raise FormulaError(f"formula nested too deeply (more than {MAX_DEPTH} levels)")
        if isinstance(node, ast.Constant):
            return _number(node, self.text), 0
        if isinstance(node, ast.Name):
            if node.id in self.names:
                return self.names[node.id].symbol, 1
            if node.id == "pi":
                return sp.pi, 0
            if node.id == "sqrt":
                raise FormulaError("sqrt is a function: write sqrt(x)")
            raise FormulaError(f"unknown name {node.id!r}; allowed names: {_allowed_names(self.names)}")
        if isinstance(node, ast.UnaryOp):
            if not isinstance(node.op, ast.USub | ast.UAdd):
                op = "not" if isinstance(node.op, ast.Not) else "~"
                raise _refuse(node, f"the operator {op!r}")
            x, d = self.build(node.operand, depth + 1, power)
            return (-x if isinstance(node.op, ast.USub) else x), d
        if isinstance(node, ast.BinOp):
            return self._binop(node, depth, power)
        if isinstance(node, ast.Call):
            return self._call(node, depth, power)
        what = _CONSTRUCTS.get(type(node), type(node).__name__)
        raise _refuse(node, what)

    def _binop(self, node: ast.BinOp, depth: int, power: int) -> tuple[sp.Expr, int]:
        op = node.op
        if type(op) in _OPERATORS:
            if isinstance(op, ast.BitXor):
                raise FormulaError("'^' is not a power here: write ** (e.g. s**2 instead of s^2)")
            raise _refuse(node, f"the operator {_OPERATORS[type(op)]!r}")
        if isinstance(op, ast.Pow):
            e = _check_exponent(_exponent(node.right, text=self.text))
            total = power * max(1, abs(e.numerator))
            if total > MAX_POWER_PRODUCT:
                raise FormulaError(
                    f"nested exponents multiply to {total}, more than {MAX_POWER_PRODUCT}: formula too large"
                )
            base, d = self.build(node.left, depth + 1, total)
            if base == 0 and e < 0:
                raise FormulaError("division by zero (0 to a negative power)")
            return base ** sp.Rational(e.numerator, e.denominator), math.ceil(d * abs(e))
        if isinstance(op, ast.Add | ast.Sub):  # a flat sum is one level, however many terms
            terms, n = [], node
            while isinstance(n, ast.BinOp) and isinstance(n.op, ast.Add | ast.Sub):
                terms.append((n.op, n.right))
                n = n.left
            x, d = self.build(n, depth + 1, power)
            for o, right in reversed(terms):
                b, db = self.build(right, depth + 1, power)
                x, d = (x + b if isinstance(o, ast.Add) else x - b), max(d, db)
            return x, d
        a, da = self.build(node.left, depth + 1, power)
        b, db = self.build(node.right, depth + 1, power)
        if isinstance(op, ast.Add):
            return a + b, max(da, db)
        if isinstance(op, ast.Sub):
            return a - b, max(da, db)
        if isinstance(op, ast.Mult):
            return a * b, da + db
        if isinstance(op, ast.Div):
            if b == 0:
                raise FormulaError("division by zero")
            return a / b, da + db
        raise _refuse(node, f"the operator {type(op).__name__}")

    def _call(self, node: ast.Call, depth: int, power: int) -> tuple[sp.Expr, int]:
        if not (isinstance(node.func, ast.Name) and node.func.id == "sqrt"):
            raise _refuse(node, "a function call other than sqrt(...)")
        if len(node.args) != 1 or node.keywords or isinstance(node.args[0], ast.Starred):
            raise FormulaError("sqrt takes exactly one argument: sqrt(x)")
        x, d = self.build(node.args[0], depth + 1, power)
        return sp.sqrt(x), math.ceil(d / 2)


def parse(text: str, names: Mapping[str, Name]) -> Formula:
    """Parse a formula over a whitelist of names into a SymPy expression (never evaluated).

    Parameters
    ----------
    text : str
        The formula in Python syntax, e.g. ``"k2*(k1 + cs*s)/(m1*m2*s**4 + 1)"``.
    names : mapping of str to Name
        The names the formula may use (``pi`` and ``sqrt`` are always allowed).

    Returns
    -------
    Formula
        The text, the checked tree and the SymPy expression.

    Raises
    ------
    FormulaError
        A one-line message for anything outside the whitelist or the size limits.

    Examples
    --------
    >>> import sympy as sp
    >>> from qcar_sym.formula.dimensions import dim
    >>> x = sp.Symbol("x")
    >>> names = {"x": Name(x, dim(0, 1, 0))}
    >>> parse("2*x**2 - x/4 + sqrt(pi)", names).expr == 2 * x**2 - x / 4 + sp.sqrt(sp.pi)
    True
    >>> parse("x^2", names)
    Traceback (most recent call last):
    ...
    qcar_sym.formula.parser.FormulaError: '^' is not a power here: write ** (e.g. s**2 instead of s^2)
    >>> parse("__import__('os')", names)
    Traceback (most recent call last):
    ...
    qcar_sym.formula.parser.FormulaError: a function call other than sqrt(...): not allowed in a formula (column 1); use only numbers, names, + - * / **, parentheses and sqrt(...)
    """
    if not isinstance(text, str):
        raise FormulaError(f"a formula must be text, got {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise FormulaError(f"formula too long: {len(text)} characters, at most {MAX_LENGTH}")
    if not text.isascii():
        bad = next(c for c in text if not c.isascii())
        raise FormulaError(f"non-ASCII character {bad!r}: write formulas in plain ASCII (e.g. pi, sqrt)")
    if not text.strip():
        raise FormulaError("empty formula")
    if "^" in text:
        raise FormulaError("'^' is not a power here: write ** (e.g. s**2 instead of s^2)")
    if "#" in text:
        raise FormulaError("comments (#) are not allowed in a formula")
    text = " ".join(text.split())  # one line: a formula pasted over several lines reads as one
    try:
        tree = ast.parse(text, mode="eval").body
    except SyntaxError as exc:
        if "=" in text:
            raise FormulaError("write an equation as one expression lhs - rhs, without '='") from None
        col = f" at column {exc.offset}" if exc.offset else ""
        raise FormulaError(f"not a valid formula{col}: {exc.msg} (write products with *, e.g. 2*s)") from None
    except (RecursionError, MemoryError, ValueError):
        raise FormulaError("formula too complex to read") from None
    try:
        expr, degree = _Builder(names, text).build(tree)
    except RecursionError:
        raise FormulaError("formula too complex to read") from None
    if degree > MAX_DEGREE:
        raise FormulaError(f"formula too large: its degree may reach {degree}, at most {MAX_DEGREE}")
    if expr.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise FormulaError("the formula is undefined (it divides by zero)")
    return Formula(text=text, tree=tree, expr=expr, names=names)


# ---------------------------------------------------------------- dimensions


def _is_sum(node: ast.expr) -> bool:
    return isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add | ast.Sub)


def _strip_signs(node: ast.expr) -> ast.expr:
    while isinstance(node, ast.UnaryOp):
        node = node.operand
    return node


def _terms(node: ast.expr) -> list[ast.expr]:
    """The additive terms of a node, in typed order, through nested sums and unary signs."""
    out, stack = [], [node]
    while stack:
        n = stack.pop()
        if _is_sum(n):
            stack += [n.right, n.left]
        elif isinstance(n, ast.UnaryOp) and _is_sum(_strip_signs(n)):
            stack.append(_strip_signs(n))
        else:
            out.append(n)
    return out


def _factors(node: ast.expr) -> list[tuple[ast.expr, int]]:
    """The factors of a product/quotient with exponent +1 (numerator) or -1 (denominator)."""
    out, stack = [], [(node, 1)]
    while stack:
        n, sign = stack.pop()
        if isinstance(n, ast.BinOp) and isinstance(n.op, ast.Mult):
            stack += [(n.right, sign), (n.left, sign)]
        elif isinstance(n, ast.BinOp) and isinstance(n.op, ast.Div):
            stack += [(n.right, -sign), (n.left, sign)]
        else:
            out.append((n, sign))
    return out


def _split(names: Mapping[str, Name]):
    """What a node of a checked tree is, for the dimension walker of :mod:`.dimensions`."""

    def split(node: ast.expr) -> tuple:
        if isinstance(node, ast.Constant):
            return ("leaf", ANY if node.value == 0 else ZERO)
        if isinstance(node, ast.Name):
            n = names.get(node.id)
            return ("leaf", ZERO if n is None else n.dimension)  # pi
        if _is_sum(node) or (isinstance(node, ast.UnaryOp) and _is_sum(_strip_signs(node))):
            return ("sum", _terms(node))
        if isinstance(node, ast.UnaryOp):
            return ("power", node.operand, Fraction(1))
        if isinstance(node, ast.Call):  # sqrt
            return ("power", node.args[0], Fraction(1, 2))
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            return ("power", node.left, _exponent(node.right))
        return ("product", _factors(node))

    return split


def check_dimensions(formula: Formula, expected: Dim | None = None) -> DimensionReport:
    """Check that every sum in a formula adds terms of one dimension (and the total's).

    Parameters
    ----------
    formula : Formula
        A formula from :func:`parse` (its names carry the dimensions).
    expected : Dim, optional
        The dimension the whole formula must have; ``None`` checks homogeneity only.

    Returns
    -------
    DimensionReport
        Consistency, the formula's dimension and the first offending additive term.

    Examples
    --------
    >>> import sympy as sp
    >>> from qcar_sym.formula.dimensions import dim, format_dimension
    >>> names = {"k": Name(sp.Symbol("k"), dim(1, 0, -2)), "c": Name(sp.Symbol("c"), dim(1, 0, -1)),
    ...          "s": Name(sp.Symbol("s"), dim(0, 0, -1))}
    >>> check_dimensions(parse("k + c*s", names), dim(1, 0, -2)).consistent
    True
    >>> r = check_dimensions(parse("(k*c*s + k)/(k + c*s)", names), dim())
    >>> r.consistent, r.term, format_dimension(r.term_dimension), format_dimension(r.expected_dimension)
    (False, 'k*c*s', 'kg^2 s^-4', 'kg s^-2')
    """
    walker = Walker(_split(formula.names))
    found = walker.locate(formula.tree, expected)
    total = walker.free(formula.tree)
    if found is None:
        return DimensionReport(True, expected if total is ANY else total)
    term, d, e = found
    seg = ast.get_source_segment(formula.text, term)
    return DimensionReport(False, total, " ".join((seg or ast.unparse(term)).split()), d, e)
