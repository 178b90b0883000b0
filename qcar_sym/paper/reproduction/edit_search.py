"""Edits of the printed text found by search, one edit class at a time.

A typesetting verdict names an edit a plain-text copy of a PDF makes (a lost overdot, minus
sign, digit, column order).  It is never one typed candidate: each function here enumerates
every candidate of its class for a printed object, applies each, and keeps those that make
the printed object equal the derivation (``accept``).  :class:`Found` records how many were
tried and which worked, so a reason can say "the only one of N".
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import sympy as sp

from qcar_sym.models.symbols import t

__all__ = ["Found", "column_orders", "digit_deletions", "overdots", "search", "search_fewest", "sign_flips"]


@dataclass(frozen=True)
class Found:
    """Outcome of a search: the edit class, the number of candidates tried, the ones that worked."""

    cls: str
    tried: int
    hits: tuple[str, ...]

    def edits(self) -> list[tuple[str, str]]:
        """``(class, description)`` per candidate that worked (for :func:`~.kind_of`).

        Examples
        --------
        >>> Found("digit", 3, ("91000 -> 9100",)).edits()
        [('digit', '91000 -> 9100')]
        """
        return [(self.cls, h) for h in self.hits]

    def text(self) -> str:
        """One clause for a reason: how many candidates were tried and which worked.

        Examples
        --------
        >>> Found("overdot", 15, ()).text()
        'none of the 15 overdot candidates makes it equal'
        >>> Found("digit", 3, ("91000 -> 9100",)).text()
        'of the 3 digit candidates exactly one makes it equal, 91000 -> 9100'
        """
        if not self.hits:
            return f"none of the {self.tried} {self.cls} candidates makes it equal"
        if len(self.hits) == 1:
            return f"of the {self.tried} {self.cls} candidates exactly one makes it equal, {self.hits[0]}"
        return f"of the {self.tried} {self.cls} candidates {len(self.hits)} make it equal: {'; '.join(self.hits)}"


def search(cls: str, candidates: Iterable[tuple[str, object]], accept: Callable[[object], bool]) -> Found:
    """Apply ``accept`` to every candidate ``(description, edited object)`` of one edit class.

    Parameters
    ----------
    cls : str
        The edit class (one of :data:`~.EDIT_CLASSES`).
    candidates : iterable of (str, object)
        Every candidate edit: its description and the edited printed object.
    accept : callable
        ``accept(edited) -> bool``: the edited object equals the derivation.

    Examples
    --------
    >>> search("digit", [("a", 1), ("b", 2), ("c", 2)], lambda x: x == 2)
    Found(cls='digit', tried=3, hits=('b', 'c'))
    """
    candidates = list(candidates)
    return Found(cls, len(candidates), tuple(what for what, edited in candidates if accept(edited)))


def search_fewest(cls: str, levels, accept: Callable[[object], bool]) -> Found:
    """:func:`search` over candidates of 1, 2, ... edits, stopping at the first count with a hit.

    Parameters
    ----------
    cls : str
        The edit class.
    levels : sequence of iterables
        Candidates of one edit, of two edits, ...
    accept : callable
        ``accept(edited) -> bool``.

    Examples
    --------
    >>> search_fewest("digit", [[("a", 1)], [("b", 2), ("c", 3)]], lambda x: x > 1)
    Found(cls='digit', tried=3, hits=('b', 'c'))
    """
    tried = 0
    for cands in levels:
        found = search(cls, cands, accept)
        tried += found.tried
        if found.hits:
            return Found(cls, tried, found.hits)
    return Found(cls, tried, ())


def overdots(expr, most: int = 2):
    """Every way of putting an overdot (d/dt) on 1..``most`` terms of a printed sum.

    Parameters
    ----------
    expr : sympy.Expr
        The printed expression (terms depending on time ``t``).
    most : int
        Most terms dotted at once.

    Examples
    --------
    >>> zk = sp.Function("zk")(t)
    >>> [d for d, _ in overdots(zk - sp.Symbol("x3"), 1)]
    ["zk -> zk'"]
    """
    from qcar_sym.paper.reproduction import math_text

    terms = sp.Add.make_args(sp.expand(expr))
    timed = [i for i, term in enumerate(terms) if term.has(t)]
    for k in range(1, most + 1):
        for combo in itertools.combinations(timed, k):
            edited = sp.Add(*(sp.diff(term, t) if i in combo else term for i, term in enumerate(terms)))
            yield (
                "; ".join(f"{math_text(terms[i])} -> {math_text(sp.diff(terms[i], t))}" for i in combo),
                edited,
            )


def sign_flips(matrix):
    """Every single-entry sign flip of a numeric matrix (zero entries have no sign to lose).

    Parameters
    ----------
    matrix : array_like
        The matrix as printed (numbers).

    Examples
    --------
    >>> [d for d, _ in sign_flips([[1.0, 0.0], [0.0, -2.0]])]
    ['entry (1,1): 1 -> -1', 'entry (2,2): -2 -> 2']
    """
    import numpy as np

    M = np.asarray(matrix, dtype=float)
    for i, j in zip(*np.nonzero(M), strict=True):
        edited = M.copy()
        edited[i, j] = -edited[i, j]
        yield f"entry ({i + 1},{j + 1}): {M[i, j]:g} -> {-M[i, j]:g}", edited


def digit_deletions(text: str):
    """Every distinct text left by deleting one digit of ``text`` (a printed number or name).

    Parameters
    ----------
    text : str
        The printed token, e.g. ``"91000"`` or ``"k21"``.

    Examples
    --------
    >>> [d for d, _ in digit_deletions("91000")]
    ['91000 -> 1000', '91000 -> 9000', '91000 -> 9100']
    """
    seen = set()
    for i, ch in enumerate(text):
        new = text[:i] + text[i + 1 :]
        if ch.isdigit() and new not in seen:
            seen.add(new)
            yield f"{text} -> {new}", new


def column_orders(matrix: sp.Matrix):
    """Every reordering of a printed matrix's rows and columns other than the printed one.

    Parameters
    ----------
    matrix : sympy.Matrix
        The matrix as printed.

    Examples
    --------
    >>> [d for d, _ in column_orders(sp.Matrix([[1, 2], [3, 4]]))]
    ['columns (2, 1)', 'rows (2, 1)', 'rows (2, 1), columns (2, 1)']
    """
    rows = list(itertools.permutations(range(matrix.rows)))
    cols = list(itertools.permutations(range(matrix.cols)))
    for r, c in itertools.product(rows, cols):
        if r == rows[0] and c == cols[0]:
            continue
        name = ", ".join(
            f"{what} {tuple(i + 1 for i in p)}"
            for what, p, first in (("rows", r, rows[0]), ("columns", c, cols[0]))
            if p != first
        )
        yield name, matrix.extract(list(r), list(c))
