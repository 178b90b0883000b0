"""Grade a student's answer to an exercise of the course (:mod:`qcar_sym.course.exercises`).

A formula answer goes through :func:`qcar_sym.check.engine.check` against the model's
derivation (a registered model, or the model file an exercise names, e.g. the one notebook 13
writes; whitelist parser, nothing evaluated): the verdict is ``"right"``,
``"wrong dimension"``, ``"off by a constant factor"`` (with the factor) or ``"wrong"``.
A numeric answer is compared with the value the package computes, within the
exercise's stated relative tolerance: ``"right"``, ``"off by a constant factor"`` when
the ratio is a power of ten or 2 pi (a unit slip: mm for m, Hz for rad/s) or ``"wrong"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError

__all__ = ["Grade", "grade"]

#: Ratios (yours / expected) that are a unit slip rather than a wrong idea.
_FACTORS = {
    **{f"10^{k}": 10.0**k for k in (-6, -3, 3, 6)},
    "2 pi": 2 * math.pi,
    "1/(2 pi)": 1 / (2 * math.pi),
}


@dataclass(frozen=True)
class Grade:
    """A verdict: ``verdict`` (one of four words), a one-line ``message`` and ``right``."""

    exercise: str
    verdict: str
    message: str

    @property
    def right(self) -> bool:
        return self.verdict == "right"

    def __str__(self) -> str:
        return f"{self.exercise}: {self.verdict} -- {self.message}"


def _source(ex):
    """The check engine's model of an exercise: a registered model, or the exercise's model file."""
    from ..check.engine import from_registry, get_model
    from ..models import load

    return from_registry(load(Path(ex.model_file)).name) if ex.model_file else get_model(ex.model)


def _formula(ex, answer: str) -> Grade:
    from ..check.engine import check

    r = check(ex.quantity, str(answer), _source(ex))
    if r["equal"]:
        return Grade(ex.id, "right", f"equal to the derivation of {ex.quantity} ({r['proof']} proof)")
    if not r["dimensionally_consistent"]:
        msg = f"term {r['first_inconsistent_term']} has [{r['term_dimension']}], [{r['expected_dimension']}] needed"
        return Grade(ex.id, "wrong dimension", msg)
    if "constant_factor" in r:
        return Grade(
            ex.id, "off by a constant factor", f"yours is {r['constant_factor']} times the derivation's"
        )
    return Grade(ex.id, "wrong", f"dimensions agree, but yours - derivation's = {r['difference']}")


def _numeric(ex, answer) -> Grade:
    try:
        x = float(answer)
    except (TypeError, ValueError):
        raise InputError(f"answer to {ex.id} must be a number in {ex.unit}, got {answer!r}") from None
    want = ex.value()
    err = abs(x - want) / max(abs(want), 1e-300)
    shown = f"{want:.4g} {ex.unit}"
    if math.isfinite(x) and err <= ex.tolerance:
        return Grade(ex.id, "right", f"{x:.4g} is within a relative {ex.tolerance:g} of {shown}")
    for name, f in _FACTORS.items():
        if math.isfinite(x) and want != 0 and abs(x / (f * want) - 1) <= ex.tolerance:
            return Grade(ex.id, "off by a constant factor", f"yours is {name} times {shown} (check the unit)")
    return Grade(
        ex.id, "wrong", f"{x:.4g} is {err:.1%} away from {shown} (relative tolerance {ex.tolerance:g})"
    )


def grade(exercise_id: str, answer) -> Grade:
    """Grade ``answer`` to the exercise ``exercise_id``.

    Parameters
    ----------
    exercise_id : str
        The exercise's id, e.g. ``"nb01-ex1"`` (:data:`qcar_sym.course.exercises.EXERCISES`).
    answer : str or float
        A formula in the check syntax (``zk_d`` for zk', ``s`` the Laplace variable) for a
        ``formula`` exercise, a number in the stated unit for a ``numeric`` one.

    Returns
    -------
    Grade
        ``verdict`` ``"right"``, ``"wrong"``, ``"wrong dimension"`` or ``"off by a constant
        factor"``, with a one-line message.

    Examples
    --------
    >>> from qcar_sym.course import grade
    >>> grade("nb02-ex1", "k1 + k2").verdict
    'right'
    >>> grade("nb02-ex1", "2*(k1 + k2)").verdict
    'off by a constant factor'
    >>> grade("nb02-ex1", "k1 + m2").verdict
    'wrong dimension'
    """
    from .exercises import get

    ex = get(exercise_id)
    if ex.model_file and not Path(ex.model_file).is_file():
        raise InputError(
            f"{ex.id} is graded on the model file {ex.model_file}: write it first (its notebook does)"
        )
    return _formula(ex, answer) if ex.kind == "formula" else _numeric(ex, answer)
