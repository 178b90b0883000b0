"""Numeric kernels: the only tier that lambdifies (NumPy, ``cse=True``); the code generator.

The model family's kernels are :mod:`qcar_sym.kernels.model` (matrices, outputs, transfer
functions) and :mod:`qcar_sym.kernels.rms` (the quarter car's closed-form RMS).  Every
kernel takes a model's parameters in its table order (SI units) as scalars or arrays
that broadcast together, and returns float arrays of shape ``batch_shape +
result_shape``.  One call on arrays of 10^6 designs gives the same numbers as 10^6
scalar calls.

Kernels are built by :func:`compiled`: the generated source comes from the on-disk
cache (:mod:`qcar_sym.diskcache`) when the deriving source is unchanged, and is
derived, lambdified and stored otherwise.  SymPy and the derivation are imported
only on a cache miss.
"""

from __future__ import annotations

import ast
import builtins
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cache
from typing import TYPE_CHECKING

import numpy as np

from .. import diskcache as disk

if TYPE_CHECKING:
    import sympy as sp

__all__ = [
    "Spec",
    "UnsafeSource",
    "check_source",
    "compiled",
    "lambdify_array",
    "polynomial_pairs_kernel",
]


@dataclass(frozen=True)
class Spec:
    """What a kernel is made of: flat expressions, result shape per design, arguments.

    ``meta`` holds the JSON-serialisable sizes the kernel's wrapper needs to split its
    result (stored with the source, so a cached kernel needs no derivation).
    """

    exprs: Sequence
    shape: tuple[int, ...]
    args: Sequence | None = None  # default: the parameter symbols in table order
    cheapest: bool = False
    meta: dict = field(default_factory=dict)


def _pair_sums(expr: sp.Expr) -> list[sp.Expr]:
    """Sums of two symbols appearing in ``expr`` (e.g. ``m1 + m2``), in a fixed order."""
    import sympy as sp

    found = {
        a
        for a in sp.preorder_traversal(expr)
        if a.is_Add and len(a.args) == 2 and all(x.is_Symbol for x in a.args)
    }
    return sorted(found, key=str)


def _cheapest_polynomial(expr: sp.Expr, sums=()) -> sp.Expr:
    """Fewest operations among expanded, factored and Horner forms of a polynomial.

    For each two-symbol sum ``x + y`` in ``sums`` the polynomial is also rewritten in
    ``S = x + y`` (eliminating y) before Horner's scheme; ``S`` is one shared
    subexpression for ``cse``, so it is counted once.
    """
    import sympy as sp

    syms = sorted(expr.free_symbols, key=str)
    forms = [(sp.count_ops(expr), expr), (sp.count_ops(sp.factor(expr)), sp.factor(expr))]
    if syms and expr.is_polynomial(*syms):
        expanded = sp.expand(expr)
        for h in [sp.horner(expanded), *(sp.horner(expanded, wrt=x) for x in syms)]:
            forms.append((sp.count_ops(h), h))
        for total in sums:
            x, y = total.args
            S = sp.Dummy("S")
            e2 = sp.expand(expanded.subs(y, S - x))
            for h in [sp.horner(e2), *(sp.horner(e2, wrt=v) for v in sorted(e2.free_symbols, key=str))]:
                forms.append((sp.count_ops(h) + 1, h.subs(S, total)))
    return min(forms, key=lambda f: f[0])[1]


def _cheapest(expr: sp.Expr) -> sp.Expr:
    """An equivalent form with few operations (polynomials and rational functions).

    Rational functions are put over one denominator and numerator and denominator are
    minimised separately; ``sqrt`` of such a function stays one square root (SymPy
    would otherwise split it over the positive symbols into several).
    """
    import sympy as sp

    if not expr.free_symbols:
        return expr
    syms = sorted(expr.free_symbols, key=str)
    sums = _pair_sums(expr)
    if expr.is_polynomial(*syms):
        return _cheapest_polynomial(expr, sums)
    if expr.is_rational_function(*syms):
        num, den = sp.fraction(sp.together(expr))
        cand = _cheapest_polynomial(num, sums) / _cheapest_polynomial(den, sums)
        return min([expr, sp.factor(expr), cand], key=sp.count_ops)
    if isinstance(expr, sp.Pow) and expr.exp == sp.S.Half and expr.base.is_rational_function(*syms):
        # UnevaluatedExpr: cse rebuilds expressions, which would split the square root of
        # a product of positive symbols into one square root per factor (one pass each)
        return sp.Pow(sp.UnevaluatedExpr(_cheapest(expr.base)), sp.S.Half, evaluate=False)
    return expr


def _generate(spec: Spec) -> dict:
    """Lambdify a spec (SymPy imported here) into the payload of a cache entry."""
    import inspect

    import sympy as sp

    from qcar_sym.models.symbols import parameter_symbols

    args = parameter_symbols() if spec.args is None else tuple(spec.args)
    exprs = [_cheapest(sp.sympify(e)) if spec.cheapest else sp.sympify(e) for e in spec.exprs]
    if int(np.prod(spec.shape)) != len(exprs):
        raise ValueError("shape does not match the number of expressions")
    f = sp.lambdify(args, exprs, modules="numpy", cse=True)
    return {
        "source": inspect.getsource(f),
        "args": [str(a) for a in args],
        "shape": list(spec.shape),
        "meta": spec.meta,
    }


@cache
def _namespace() -> dict:
    """The globals SymPy's lambdify gives NumPy-printed code (``modules="numpy"``)."""
    ns: dict = {"I": 1j}
    exec("import numpy; from numpy import *; from numpy.linalg import *", ns)  # noqa: S102 (fixed text)
    ns.update({"builtins": builtins, "range": range})
    return ns


class UnsafeSource(ValueError):
    """Kernel source that is not one function of arithmetic and allowed NumPy functions."""


#: NumPy names (functions and constants) that kernel source read from the cache may use,
#: bare (``sqrt``, as lambdify prints them after ``from numpy import *``) or as ``numpy.NAME``.
NUMPY_NAMES = frozenset(
    """sqrt cbrt square exp exp2 expm1 log log2 log10 log1p sin cos tan arcsin arccos arctan
    arctan2 sinh cosh tanh arcsinh arccosh arctanh abs absolute sign real imag conjugate conj
    angle hypot power maximum minimum amax amin fmax fmin floor ceil heaviside select where
    logical_and logical_or logical_not logical_xor isnan isinf isfinite array asarray
    pi e inf nan euler_gamma""".split()
)
_ALLOWED_NODES = (
    ast.Expr, ast.Name, ast.Load, ast.Store, ast.Constant, ast.BinOp, ast.UnaryOp, ast.Call,
    ast.keyword, ast.List, ast.Tuple, ast.Compare, ast.Attribute, ast.IfExp, ast.BoolOp,
    ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow, ast.USub, ast.UAdd, ast.Not,
    ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.And, ast.Or,
)  # fmt: skip
_MAX_LITERAL_EXPONENT = 1000
_MAX_SOURCE_CHARS = 1_000_000  # the largest library kernel has about 13000


def _literal(node) -> float | None:
    """The number a literal (``2``, ``-1.0``, ``3/2``) stands for, else None."""
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return node.value
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        v = _literal(node.operand)
        return None if v is None else -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div):
        a, b = _literal(node.left), _literal(node.right)
        return None if a is None or not b else a / b
    return None


def check_source(source: str) -> None:
    """Raise :class:`UnsafeSource` unless ``source`` is what lambdify writes for our kernels.
    Accepted: one ``def _lambdifygenerated(<plain arguments>):`` whose body assigns
    names and returns, using only the arguments, names it assigned, numeric constants,
    arithmetic, comparisons and calls of :data:`NUMPY_NAMES` (bare or ``numpy.NAME``);
    a list or tuple only as the returned value; a power's exponent is an expression or a
    literal of magnitude <= 1000.  No imports, no other attributes, names, subscripts,
    strings, lambdas, loops or definitions: text read from the cache directory can
    compute (wrong numbers at worst), never act.  (It bounds what the code can do, not
    how long it may take: the cache directory is as trusted as any file read.)

    Parameters
    ----------
    source : str
        Python source of one kernel, as stored.
    """
    if not isinstance(source, str) or len(source) > _MAX_SOURCE_CHARS:
        raise UnsafeSource("not a string of kernel source, or too long")
    try:
        tree = ast.parse(source, mode="exec")
    except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
        raise UnsafeSource(f"not Python: {exc}") from None
    if len(tree.body) != 1 or not isinstance(tree.body[0], ast.FunctionDef):
        raise UnsafeSource("not one function definition")
    fn = tree.body[0]
    a = fn.args
    if (
        fn.name != "_lambdifygenerated"
        or fn.decorator_list
        or fn.returns is not None
        or a.posonlyargs
        or a.vararg
        or a.kwonlyargs
        or a.kwarg
        or a.defaults
        or a.kw_defaults
        or any(x.annotation is not None for x in a.args)
        or not fn.body
    ):
        raise UnsafeSource("not a plain _lambdifygenerated(...) function")
    known = {x.arg for x in a.args}
    for i, stmt in enumerate(fn.body):
        last = i == len(fn.body) - 1
        if last and isinstance(stmt, ast.Return) and stmt.value is not None:
            exprs = [stmt.value]
        elif not last and isinstance(stmt, ast.Assign) and len(stmt.targets) == 1:
            if not isinstance(stmt.targets[0], ast.Name):
                raise UnsafeSource("an assignment to something other than a name")
            exprs = [stmt.value]
        elif not last and isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant) and i == 0:
            continue  # a docstring
        else:
            raise UnsafeSource(f"statement {i + 1} is not an assignment or the final return")
        for e in exprs:
            top = e.elts if isinstance(e, ast.List | ast.Tuple) and isinstance(stmt, ast.Return) else [e]
            for node in (n for t in top for n in ast.walk(t)):
                if not isinstance(node, _ALLOWED_NODES) or isinstance(node, ast.List | ast.Tuple):
                    raise UnsafeSource(f"{type(node).__name__} is not allowed")
                if isinstance(node, ast.Constant) and type(node.value) not in (int, float, complex, bool):
                    raise UnsafeSource("a constant other than a number")
                if isinstance(node, ast.Attribute) and not (
                    isinstance(node.value, ast.Name) and node.value.id == "numpy" and node.attr in NUMPY_NAMES
                ):
                    raise UnsafeSource(f"attribute {node.attr!r} is not allowed")
                if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load):
                    if node.id not in known and node.id not in NUMPY_NAMES and node.id not in ("numpy", "I"):
                        raise UnsafeSource(f"name {node.id!r} is not allowed")
                if isinstance(node, ast.Call) and not (
                    (isinstance(node.func, ast.Name) and node.func.id in NUMPY_NAMES)
                    or isinstance(node.func, ast.Attribute)
                ):
                    raise UnsafeSource("a call of something other than a NumPy function")
                if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
                    v = _literal(node.right)
                    if v is not None and abs(v) > _MAX_LITERAL_EXPONENT:
                        raise UnsafeSource(f"exponent {v} is out of range")
                    if v is None and _literal(node.left) is not None:
                        raise UnsafeSource("a number raised to a computed power")
        if isinstance(stmt, ast.Assign):
            known.add(stmt.targets[0].id)


def _kernel(payload: dict) -> Callable:
    """The broadcasting kernel of a payload (its source compiled in lambdify's namespace)."""
    ns = dict(_namespace())
    exec(compile(payload["source"], "<qcar_sym kernel>", "exec"), ns)  # noqa: S102 (our own generated source)
    f = ns["_lambdifygenerated"]
    args = tuple(payload["args"])
    shape = tuple(payload["shape"])
    n = int(np.prod(shape))

    def kernel(*values):
        if len(values) != len(args):
            raise TypeError(f"kernel takes {len(args)} arguments ({', '.join(args)})")
        # Scalars stay scalars (NumPy broadcasts inside the generated code), so a
        # scalar argument costs no array operations; results are broadcast on writing.
        arrays = [np.asarray(v, dtype=float) for v in values]
        batch = np.broadcast_shapes(*(a.shape for a in arrays))
        values = f(*arrays)
        if n == 1:  # one result: returned as computed (no copy) when it has the batch shape
            v = np.asarray(values[0], dtype=float)
            if v.shape != batch or any(np.may_share_memory(v, a) for a in arrays):
                v = np.broadcast_to(v, batch).copy()  # never hand back (a view of) an input
            return v.reshape(batch + shape)
        out = np.empty((n, *batch))
        for i, v in enumerate(values):
            out[i] = v
        return np.moveaxis(out, 0, -1).reshape(batch + shape)

    kernel.__doc__ = f"Lambdified kernel of {n} expression(s) in ({', '.join(args)})."
    return kernel


def compiled(name: str, build: Callable[[], Spec], files: tuple[str, ...] = ()) -> tuple[Callable, dict]:
    """Kernel ``name`` and its ``meta``: from the disk cache, or ``build()`` and stored.

    ``files`` are extra source files of the key (a model's own file).  A cached entry
    that fails to compile is rebuilt, never raised.

    Parameters
    ----------
    name : str
        Kernel name (the cache key's stem).
    build : callable
        Returns the kernel's Spec on a cache miss.
    files : tuple of str
        Extra source files of the key.
    """
    key = disk.source_key(files)
    payload = disk.load(name, key)
    if payload is not None:
        try:
            check_source(payload["source"])  # before it is compiled (see the trust note of diskcache)
            k = _kernel(payload)
            with np.errstate(all="ignore"):  # a trial call: the stored source must run
                k(*([1.0] * len(payload["args"])))
            disk.STATS.hits += 1
            return k, payload["meta"]
        except Exception:  # a foreign or damaged entry: derive again
            disk.STATS.rebuilt += 1
    disk.STATS.misses += 1
    payload = _generate(build())
    try:
        check_source(payload["source"])
    except UnsafeSource:  # would be refused on reading: derived in every process instead
        disk.STATS.unstored += 1
    else:
        disk.store(name, key, payload, files)
    return _kernel(payload), payload["meta"]


def lambdify_array(exprs: Sequence, shape: tuple[int, ...], args=None, cheapest: bool = False) -> Callable:
    """Compile expressions into one broadcasting NumPy function (not cached on disk).

    Parameters
    ----------
    exprs
        Flat sequence of SymPy expressions (row-major for a matrix result).
    shape
        Shape of the result per design; ``prod(shape) == len(exprs)``.
    args
        Argument symbols; default the parameter symbols in table order.
    cheapest
        Rewrite each expression in its cheapest form first (:func:`_cheapest`).

    Examples
    --------
    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> lambdify_array([x + y, x * y], (2,), args=(x, y))(2.0, [1.0, 3.0]).tolist()
    [[3.0, 2.0], [5.0, 6.0]]
    """
    return _kernel(_generate(Spec(exprs, tuple(shape), args, cheapest)))


def polynomial_pairs_kernel(
    keys, polys, args=None, cheapest: bool = False, name: str | None = None, files=()
) -> Callable:
    """One kernel for several ``(num, den)`` polynomial pairs in s: ``{key: (num, den)}``.

    Coefficients in descending powers; every pair's coefficients are lambdified together
    (``cse`` shares the subexpressions).  ``polys`` is the list of pairs or, with a cache
    ``name``, a function returning it (called only on a cache miss); ``args`` as in
    :func:`lambdify_array`, ``files`` as in :func:`compiled`.

    Parameters
    ----------
    keys : sequence of str
        One key per pair.
    polys : sequence of (Poly, Poly) or callable
        Numerator and denominator pairs in s, or a function returning them.
    args : sequence of Symbol, optional
        Kernel arguments (default: the parameters).
    cheapest : bool
        Pick the cheapest of several printed forms.
    name, files : str, tuple of str
        Cache name and extra key files (as :func:`compiled`).
    """

    def build():
        pairs = polys() if callable(polys) else polys
        sizes = [(len(n.all_coeffs()), len(d.all_coeffs())) for n, d in pairs]
        exprs = [c for n, d in pairs for c in (*n.all_coeffs(), *d.all_coeffs())]
        a = args() if callable(args) else args
        return Spec(exprs, (len(exprs),), a, cheapest=cheapest, meta={"sizes": sizes})

    if name is None:
        spec = build()
        f, sizes = _kernel(_generate(spec)), spec.meta["sizes"]
    else:
        f, meta = compiled(name, build, files)
        sizes = meta["sizes"]

    def kernel(*p):
        v = f(*p)
        out, i = {}, 0
        for key, (nn, nd) in zip(keys, sizes, strict=True):
            out[key] = (v[..., i : i + nn], v[..., i + nn : i + nn + nd])
            i += nn + nd
        return out

    return kernel
