"""Paper-reproduction rows: every number and printed equation of the paper, checked.

Each row is a :class:`Spec`: the printed value (a reference into :mod:`qcar_sym.paper.printed`
or :mod:`qcar_sym.paper.printed_rms`, the one place that holds what the paper prints), a
``compute`` function returning the context of the computation (``value`` is what the
rule judges, ``ours`` what the row shows), a comparison :class:`Rule`, and the reasons
for either outcome (functions of the context, so every number in them is computed).
The status follows from the rule: ``holds`` gives ``on_hold`` (``reproduced``, or
``given`` for data used as printed), otherwise ``on_fail`` (``paper-error`` with a
``kind``, or ``not-reproducible``).

Each topic module of this package defines ``specs() -> list[Spec]``; :func:`all_rows`
evaluates them in paper order.  A row is a dict with the keys of :data:`FIELDS`.
"""

from __future__ import annotations

import importlib
import math
import pkgutil
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from typing import Any

import sympy as sp

__all__ = [
    "FIELDS",
    "BASES",
    "KINDS",
    "SEVERITIES",
    "SEVERITY_BASES",
    "STATUSES",
    "Above",
    "AtMost",
    "NonZero",
    "Near",
    "Rounds",
    "Rule",
    "Same",
    "Spec",
    "Zero",
    "all_rows",
    "all_specs",
    "CHECKS",
    "EDIT_CLASSES",
    "as_printed",
    "kind_of",
    "math_text",
    "primes",
    "severity",
    "severity_basis",
    "within_printed",
]

FIELDS = (
    "id",
    "where",
    "quantity",
    "paper",
    "ours",
    "status",
    "reason",
    "evidence",
    "kind",
    "severity",
    "basis",
    "severity_basis",
)
STATUSES = ("reproduced", "given", "paper-error", "not-reproducible")
#: What kind of error a ``paper-error`` row is (JSON key ``kind``; null on other rows).
KINDS = {
    "derivation": "the printed formula or method is wrong",
    "arithmetic": "the printed number does not follow from the printed inputs",
    "listing": "MATLAB code or its printout",
    "typesetting": "what may be lost in our plain-text copy (overdots, minus signs, column order)",
    "inconsistency": "the paper contradicts itself",
    "claim": "a statement the computation does not support",
}
REPRODUCED, GIVEN, PAPER_ERROR, NOT_REPRODUCIBLE = STATUSES
#: What a row checks (``Spec.checks``): the printed object, and the kind it gives when no edit explains it.
CHECKS = {
    "formula": "derivation",
    "value": "arithmetic",
    "listing": "listing",
    "statements": "inconsistency",
    "prose": "claim",
}
#: The classes of edit a plain-text copy of a PDF makes (one glyph or line lost, columns reordered).
EDIT_CLASSES = (
    "overdot",
    "minus sign",
    "digit",
    "subscript",
    "line break",
    "column order",
    "equation label",
    "separator",
)


def kind_of(checks: str, edits=()) -> str:
    """The one kind rule: ``typesetting`` when a search found edits of the printed text that make it
    equal the computation and all are of ONE class in :data:`EDIT_CLASSES` (one lost glyph class:
    overdots, minus signs, a digit, ...); otherwise the kind of what the row checks (:data:`CHECKS`):
    a printed ``formula`` that differs is a ``derivation``, a printed ``value`` that does not follow
    from its printed inputs ``arithmetic``, MATLAB that cannot run or print what is shown ``listing``,
    two printed ``statements`` that contradict ``inconsistency``, ``prose`` tested by experiment ``claim``.

    Parameters
    ----------
    checks : str
        What the row checks, a key of :data:`CHECKS`.
    edits : sequence of (str, str)
        ``(class, description)`` of each edit the row's search found (empty: none explains it).

    Examples
    --------
    >>> kind_of("formula"), kind_of("formula", [("overdot", "zk -> zk'")])
    ('derivation', 'typesetting')
    >>> kind_of("listing", [("separator", "delete ';'"), ("digit", "insert '0'")])
    'listing'
    """
    if checks not in CHECKS:
        raise ValueError(f"checks must be one of {', '.join(CHECKS)}, got {checks!r}")
    classes = {cls for cls, _ in edits}
    if len(classes) == 1 and classes <= set(EDIT_CLASSES):
        return "typesetting"
    return CHECKS[checks]


#: How much a paper-error row matters (JSON key ``severity``; null on other rows), most first.
SEVERITIES = {
    "major": "the corrected statement changes a conclusion, a design or a stability verdict",
    "minor": "a value or formula is wrong but the conclusion holds",
    "cosmetic": "notation, numbering, typesetting",
}
#: What a row's verdict rests on (JSON key ``basis``).
BASES = {
    "computed": "a computation",
    "reading": "how a sentence or listing is read (the reason names the reading and the other one's verdict)",
}


#: How a paper-error row's severity was obtained (JSON key ``severity_basis``; null on other rows).
SEVERITY_BASES = {
    "computed": "the consequence of correcting the row was run (the reason says what changed or did not)",
    "rule": "by rule: typesetting and notation are cosmetic",
    "default": "no consequence can be run: minor (the reason says why, in one clause)",
}


def severity(kind: str | None, consequence: str | None = None, notation: bool = False) -> str | None:
    """The one severity rule: typesetting and notation are cosmetic; otherwise the computed consequence
    (``"major"`` when running the corrected statement changes a conclusion, a design or a
    stability verdict, ``"minor"`` when it does not), else ``"minor"``.

    Parameters
    ----------
    kind : str or None
        The row's kind (None: not a paper-error row, no severity).
    consequence : str or None
        ``"major"``/``"minor"`` computed by the row from running the corrected statement.
    notation : bool
        The row judges a name, label or symbol (cosmetic by rule).

    Examples
    --------
    >>> severity("typesetting", "major"), severity("derivation", "major"), severity("listing"), severity(None)
    ('cosmetic', 'major', 'minor', None)
    >>> severity("inconsistency", notation=True)
    'cosmetic'
    """
    if kind is None:
        return None
    if kind == "typesetting" or notation:
        return "cosmetic"
    return consequence or "minor"


def severity_basis(kind: str | None, consequence: str | None = None, notation: bool = False) -> str | None:
    """How :func:`severity` decided (a key of :data:`SEVERITY_BASES`; None on rows without a kind).

    Parameters
    ----------
    kind : str or None
        The row's kind.
    consequence : str or None
        The computed consequence, if the row runs one.
    notation : bool
        The row judges a name, label or symbol.

    Examples
    --------
    >>> severity_basis("typesetting"), severity_basis("derivation", "minor"), severity_basis("listing")
    ('rule', 'computed', 'default')
    """
    if kind is None:
        return None
    if kind == "typesetting" or notation:
        return "rule"
    return "computed" if consequence else "default"


def within_printed(printed: str, ours: float, rel_floor: float = 0.0) -> bool:
    """True when ``ours`` rounds to the printed number (half a unit of its last digit).

    ``printed`` is the paper's text, e.g. ``"1.2345"`` or ``"6.789e04"``; the stated
    tolerance is half a unit in the last printed digit (the paper prints 4-5 significant
    digits), or ``rel_floor`` relative, whichever is larger.

    Parameters
    ----------
    printed : str
        The paper's printed number, e.g. ``"1.2345"``.
    ours : float
        Our computed value.
    rel_floor : float
        Relative tolerance floor.
    """
    value = float(_clean(printed))
    return math.isfinite(ours) and abs(ours - value) <= half_unit(printed, rel_floor)


def _clean(printed: str) -> str:
    return printed.strip().lower().replace("+", "").rstrip("%")


def half_unit(printed: str, rel_floor: float = 0.0) -> float:
    """Half a unit of the last printed digit of ``printed`` (or ``rel_floor`` relative)."""
    text = _clean(printed)
    mant, _, exp = text.partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    unit = 10.0 ** (-decimals) * 10.0 ** (int(exp) if exp else 0)
    return max(0.5 * unit * (1 + 1e-9), rel_floor * abs(float(text)))


def as_printed(x: float, like: str) -> str:
    """``x`` formatted with as many decimals as the printed number ``like``.

    Parameters
    ----------
    x : float
        The number to format.
    like : str
        A printed number whose decimals are copied.
    """
    mant, _, exp = like.strip().lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    if exp:
        return f"{x:.{decimals}e}"
    return f"{x:.{decimals}f}"


# ----------------------------------------------------------------------------- rules
class Rule:
    """A comparison rule: ``holds(value)``, and ``flip(value)``, a value on the other side.

    Each rule defines ``_holds`` and ``_flip``.
    """

    def holds(self, value) -> bool:
        """True when ``value`` satisfies the rule.

        Parameters
        ----------
        value : object
            The computed value the rule judges.
        """
        return self._holds(value)

    def flip(self, value):
        """A value on the other side of the rule from ``value`` (the tests flip every verdict with it).

        Parameters
        ----------
        value : object
            The computed value the rule judges.
        """
        return self._flip(value)


@dataclass(frozen=True)
class Rounds(Rule):
    """``value`` rounds to the printed number (or each of a sequence of printed numbers)."""

    printed: Any  # str or tuple of str
    scale: float = 1.0  # value / scale is compared (e.g. 1e9 for "1.0e+09 *" printouts)
    rel_floor: float = 0.0

    def _pairs(self, value):
        if isinstance(self.printed, str):
            return [(self.printed, float(value))]
        return list(zip(self.printed, [float(v) for v in value], strict=True))

    def _holds(self, value) -> bool:
        return all(within_printed(p, v / self.scale, self.rel_floor) for p, v in self._pairs(value))

    def _flip(self, value):
        if self.holds(value):
            bump = lambda p, v: v + 3 * half_unit(p, self.rel_floor) * self.scale  # noqa: E731
        else:
            bump = lambda p, v: float(_clean(p)) * self.scale  # noqa: E731
        out = [bump(p, v) for p, v in self._pairs(value)]
        return out[0] if isinstance(self.printed, str) else tuple(out)


@dataclass(frozen=True)
class Near(Rule):
    """``|value - ref| <= tol`` (``value`` and ``ref`` numbers)."""

    ref: float
    tol: float

    def _holds(self, value) -> bool:
        return math.isfinite(float(value)) and abs(float(value) - self.ref) <= self.tol

    def _flip(self, value):
        return self.ref + 3 * self.tol + (self.tol == 0) if self.holds(value) else self.ref


@dataclass(frozen=True)
class AtMost(Rule):
    """``value <= limit`` (``strict``: ``<``)."""

    limit: float
    strict: bool = False

    def _holds(self, value) -> bool:
        v = float(value)
        return v < self.limit if self.strict else v <= self.limit

    def _flip(self, value):
        span = abs(self.limit) + abs(float(value)) + 1.0
        return self.limit + span if self.holds(value) else self.limit - span


@dataclass(frozen=True)
class Above(Rule):
    """``value > limit``."""

    limit: float

    def _holds(self, value) -> bool:
        return float(value) > self.limit

    def _flip(self, value):
        span = abs(self.limit) + abs(float(value)) + 1.0
        return self.limit - span if self.holds(value) else self.limit + span


@dataclass(frozen=True)
class Zero(Rule):
    """A symbolic or numeric difference that must vanish (SymPy decides)."""

    def _holds(self, value) -> bool:
        from qcar_sym.derivation.zero import is_zero

        return is_zero(value)

    def _flip(self, value):
        if self.holds(value):
            return value + sp.Symbol("perturbation", positive=True) * (
                sp.ones(*value.shape) if isinstance(value, sp.MatrixBase) else 1
            )
        return value * 0


@dataclass(frozen=True)
class NonZero(Zero):
    """A difference that must not vanish (the printed expression is a new one)."""

    def _holds(self, value) -> bool:
        return not Zero._holds(self, value)

    def _flip(self, value):
        return value * 0 if self.holds(value) else value + sp.Symbol("perturbation", positive=True)


@dataclass(frozen=True)
class Same(Rule):
    """``value == expected`` (numbers, strings, tuples, booleans)."""

    expected: Any

    def _holds(self, value) -> bool:
        return value == self.expected

    def _flip(self, value):
        if not self.holds(value):
            return self.expected
        if isinstance(value, bool):
            return not value
        if isinstance(value, int | float):
            return value + 1
        if isinstance(value, str):
            return value + " (changed)"
        return (*value, "changed")


# ----------------------------------------------------------------------------- specs
Text = str | Callable[[dict], str]


def _found_edits(ctx: dict) -> list:
    """The default edits of a row: those of ``ctx["found"]`` (a :class:`~.edit_search.Found`), else none."""
    found = ctx.get("found")
    return found.edits() if hasattr(found, "edits") else []


@dataclass(frozen=True)
class Spec:
    """One row: printed value, computation, rule, and the reason for each outcome."""

    id: str
    where: str
    quantity: str
    paper: str
    compute: Callable[[], dict]
    rule: Rule
    holds: Text
    fails: Text
    evidence: str
    on_hold: str = REPRODUCED
    on_fail: str = PAPER_ERROR
    #: what the row checks (a key of :data:`CHECKS`); None unless ``on_fail`` is paper-error
    checks: str | None = None
    show: Callable[[dict], Any] | None = field(default=None)
    #: ctx -> "major"/"minor": the consequence of correcting the row, run (see :func:`severity`)
    consequence: Callable[[dict], str] | None = None
    basis: str = "computed"
    #: ctx -> [(class, description)]: the edits of the printed text a search found (see :func:`kind_of`)
    edits: Callable[[dict], list] = _found_edits
    #: the row judges a name, label or symbol: cosmetic by rule (see :func:`severity`)
    notation: bool = False

    def __post_init__(self):
        if self.on_hold not in (REPRODUCED, GIVEN):
            raise ValueError(f"{self.id}: on_hold must be reproduced or given, got {self.on_hold!r}")
        if self.on_fail not in (PAPER_ERROR, NOT_REPRODUCIBLE):
            raise ValueError(
                f"{self.id}: on_fail must be paper-error or not-reproducible, got {self.on_fail!r}"
            )
        if (self.on_fail == PAPER_ERROR) != (self.checks is not None):
            raise ValueError(f"{self.id}: a paper-error outcome needs what it checks (and only it)")
        if self.checks is not None and self.checks not in CHECKS:
            raise ValueError(f"{self.id}: checks must be one of {', '.join(CHECKS)}, got {self.checks!r}")
        if self.basis not in BASES:
            raise ValueError(f"{self.id}: basis must be one of {', '.join(BASES)}, got {self.basis!r}")

    def judge(self, ctx: dict) -> dict:
        """The row for a computed context (``ctx["value"]`` is judged by the rule).

        Parameters
        ----------
        ctx : dict
            Computed context (``ctx["value"]`` is judged).
        """
        ok = bool(self.rule.holds(ctx["value"]))
        status = self.on_hold if ok else self.on_fail
        text = self.holds if ok else self.fails
        reason = text(ctx) if callable(text) else text
        kind = None
        if status == PAPER_ERROR:
            edits = list(self.edits(ctx))
            kind = kind_of(self.checks, edits)
            if kind == "typesetting":
                if "as printed in our copy" not in reason.lower():
                    raise ValueError(f"{self.id}: a typesetting reason must say 'as printed in our copy'")
                if not all(d in reason for _, d in edits):  # the reason names the edit the search found
                    reason += f" Edit found ({edits[0][0]}): {'; '.join(d for _, d in edits)}."
        cons, why = None, None
        run = self.consequence or _consequences().get(self.id)
        if kind and run and kind != "typesetting" and not self.notation:
            cons = run(ctx)
            cons, why = cons if isinstance(cons, tuple) else (cons, None)
            if why:
                reason += f" Severity {cons}, computed: {why}"
        elif kind and kind != "typesetting" and not self.notation and self.id in _not_run():
            reason += f" Severity minor, no consequence run: {_not_run()[self.id]}."
        ours = self.show(ctx) if self.show is not None else ctx.get("ours", ctx["value"])
        return {
            "id": self.id,
            "where": self.where,
            "quantity": self.quantity,
            "paper": primes(self.paper),
            "ours": primes(ours) if isinstance(ours := _plain(ours), str) else ours,
            "status": status,
            "reason": primes(reason),
            "evidence": self.evidence,
            "kind": kind,
            "severity": severity(kind, cons, self.notation),
            "basis": self.basis,
            "severity_basis": severity_basis(kind, cons, self.notation),
        }

    def row(self) -> dict:
        return self.judge(self.compute())


#: SymPy's time functions as primes in a row's text: Derivative(zk(t), t) -> zk', zk(t) -> zk.
_PRIMES = (
    (re.compile(r"Derivative\((\w+)\(t\), \(t, 2\)\)"), r"\1''"),
    (re.compile(r"Derivative\((\w+)\(t\), t\)"), r"\1'"),
    (re.compile(r"\b(z[a-z]|fa)\(t\)"), r"\1"),
)


def primes(text: str) -> str:
    """``text`` with SymPy's ``Derivative(zk(t), t)`` written ``zk'`` (and ``zk(t)`` as ``zk``).

    Parameters
    ----------
    text : str
        A reason or value of a row.

    Examples
    --------
    >>> primes("-2*cs*(Derivative(zk(t), t) - Derivative(zp(t), t)) + k2*zr(t)")
    "-2*cs*(zk' - zp') + k2*zr"
    """
    for pattern, repl in _PRIMES:
        text = pattern.sub(repl, text)
    return text.replace("**", "^")


def math_text(x) -> str:
    """A SymPy expression (or matrix, or list of them) as readable plain mathematics: a product as a
    space, a power as ``^``, time derivatives as primes (no ``*``, ``**``, ``Derivative(``).

    Parameters
    ----------
    x : sympy.Expr or sympy.Matrix or list
        What a row's text shows.

    Examples
    --------
    >>> zk, zp = sp.Function("zk")(sp.Symbol("t")), sp.Function("zp")(sp.Symbol("t"))
    >>> math_text(sp.Symbol("cs") * (zk.diff() - zp.diff()) + sp.Symbol("m1") ** 2)
    "cs (zk' - zp') + m1^2"
    """
    if isinstance(x, sp.MatrixBase):
        x = x.tolist()
    text = primes(sp.sstr(x)).replace("**", "^")
    return re.sub(r"(?<=[\w)'])\*(?=[\w(])", " ", text)


def _consequences() -> dict:
    from .consequences import CONSEQUENCES

    return CONSEQUENCES


def _not_run() -> dict:
    from .consequences import NOT_RUN

    return NOT_RUN


def _plain(x):
    """JSON-able ``ours``: Python numbers and strings only."""
    if isinstance(x, bool | str | int | float):
        return x
    try:
        return float(x)
    except (TypeError, ValueError):
        return str(x)


def _modules():
    mods = [
        importlib.import_module(f"{__name__}.{m.name}")
        for m in pkgutil.iter_modules(__path__)
        if hasattr(importlib.import_module(f"{__name__}.{m.name}"), "specs")
    ]
    mods.sort(key=lambda m: (getattr(m, "ORDER", 100), m.__name__))
    return mods


def all_specs() -> list[Spec]:
    """Specs of every topic module, ordered by each module's ``ORDER`` (paper order)."""
    return [s for m in _modules() for s in m.specs()]


def all_rows() -> list[dict]:
    """Rows of every topic module, ordered by each module's ``ORDER`` (fresh copies).

    The table is a pure function of the package's source and libraries, so it is computed
    once per source: kept on disk (:func:`qcar_sym.diskcache.computed`, keyed on every file
    of the package and the library versions) and in memory; every call returns its own
    copy.  ``python -m qcar_sym cache clear`` makes the next call compute it again.
    """
    import copy

    return copy.deepcopy(_rows_once())


@cache
def _rows_once() -> list[dict]:
    from qcar_sym.diskcache import computed

    return computed("paper.reproduction.rows", lambda: [s.row() for s in all_specs()])
