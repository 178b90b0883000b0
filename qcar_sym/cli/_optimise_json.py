"""The one JSON object of ``optimise --json``, whichever flags were given.

Both documented schemas in one object (README, "Changelog"; docs/reference.md): :data:`KEYS`
at the top level and :data:`PROBLEM_KEYS` in ``problem``, always all of them; a key that does
not apply to the run is ``null`` (:func:`optimise_object`).  ``x`` holds the varied
parameters, ``parameters`` every parameter of the model; ``constraint_margins`` are named
by :func:`margin_name`.
"""

from __future__ import annotations

import math

from ..errors import InputError

__all__ = ["KEYS", "PROBLEM_KEYS", "margin_name", "optimise_object", "rms_at"]

#: Top-level keys of ``optimise --json``, in print order.
KEYS = (
    "model",
    "method",
    "x",
    "parameters",
    "varied",
    "objective",
    "objective_m_s2",
    "objective_value",
    "objective_output",
    "constraints",
    "constraint_margins",
    "rms",
    "feasible",
    "max_violation",
    "success",
    "message",
    "history_length",
    "nit",
    "nfev",
    "njev",
    "iterations",
    "evaluations",
    "active",
    "kkt",
    "problem",
)
#: Keys of ``problem``: the RMS variants of objective and constraints, the road, the tracks.
PROBLEM_KEYS = ("objective", "constraints", "q_m2_s", "speed_m_s", "tracks")
#: The eq. 33 letters of the quarter car's two limits.
_EQ33_LETTERS = {"tyre_load_ratio": "a", "suspension_travel": "b"}
#: Unit-suffixed names of ``analyse --json`` added beside the quarter car's RMS names.
_SUFFIXED = {"body_acc": "body_acc_m_s2", "suspension_travel": "suspension_travel_m"}


def margin_name(model: str, output: str) -> str:
    """Key of ``RMS / limit - 1`` of ``output`` in ``constraint_margins``.

    Examples
    --------
    >>> from qcar_sym.cli._optimise_json import margin_name
    >>> margin_name("quarter", "tyre_load_ratio"), margin_name("half", "suspension_travel_front")
    ('tyre_load_ratio/a - 1', 'suspension_travel_front/limit - 1')
    """
    letter = _EQ33_LETTERS.get(output) if model == "quarter" else None
    return f"{output}/{letter or 'limit'} - 1"


def rms_at(vehicle, q: float, speed: float, tracks: str) -> dict:
    """Exact RMS of every RMS output of ``vehicle`` (``null`` where infinite), plus the
    unit-suffixed names of ``analyse --json`` (``body_acc_m_s2`` [m/s^2],
    ``suspension_travel_m`` [m]) where the model has those outputs.

    Examples
    --------
    >>> from qcar_sym.cli._optimise_json import rms_at
    >>> from qcar_sym.models.vehicle import Vehicle
    >>> r = rms_at(Vehicle.default("quarter"), 8.168e-4, 40.0, "independent")
    >>> round(r["body_acc_m_s2"], 4), r["body_acc"] == r["body_acc_m_s2"]
    (1.8406, True)
    """
    from qcar_sym.analysis.road_rms import rms

    out = {k: v.value for k, v in rms(vehicle, q, speed, tracks).items()}
    out.update({s: out[k] for k, s in _SUFFIXED.items() if k in out})
    return out


def optimise_object(model, constraints: dict, problem: dict, **fields) -> dict:
    """The JSON object: every key of :data:`KEYS`, ``fields`` given, the rest ``null``.

    ``model`` is the model (its name and the objective's unit are read from it);
    ``constraints`` ``{output: {"rms", "limit"}}`` ([output unit]) gives ``constraints``,
    ``constraint_margins`` and ``max_violation`` (largest margin, 0 when all are <= 0);
    a number that is not finite is ``null``;
    ``problem`` the keys of :data:`PROBLEM_KEYS`.  ``objective_value`` sets ``objective``
    too, and ``objective_m_s2`` when the objective's output is in m/s^2.

    Examples
    --------
    >>> from qcar_sym.cli._optimise_json import KEYS, optimise_object
    >>> from qcar_sym.models import get
    >>> o = optimise_object(get("half"), {"suspension_travel_front": {"rms": 0.004, "limit": 0.008}},
    ...     {"q_m2_s": 1e-3}, objective_value=1.5, objective_output="body_acc")
    >>> tuple(o) == KEYS, o["objective"], o["objective_m_s2"], o["constraint_margins"], o["kkt"]
    (True, 1.5, 1.5, {'suspension_travel_front/limit - 1': -0.5}, None)
    """
    unknown = set(fields) - set(KEYS) | set(problem) - set(PROBLEM_KEYS)
    if unknown:
        raise InputError(f"optimise JSON: unknown keys {sorted(unknown)}")  # a programming error
    out = dict.fromkeys(KEYS)
    out.update(fields)
    out["model"] = model.name
    value = fields.get("objective_value")
    out["objective"] = value
    unit = model.output(fields["objective_output"]).unit
    out["objective_m_s2"] = value if unit == "m/s^2" else None
    out["constraints"] = {
        k: {"rms": float(c["rms"]), "limit": float(c["limit"])} for k, c in constraints.items()
    }
    margins = {margin_name(model.name, k): c["rms"] / c["limit"] - 1.0 for k, c in out["constraints"].items()}
    out["constraint_margins"] = margins
    out["max_violation"] = float(max(0.0, *margins.values())) if margins else 0.0
    out["problem"] = {k: problem.get(k) for k in PROBLEM_KEYS}
    return _nulls(out)


def _nulls(obj):
    """``obj`` with every non-finite float ``null`` (an RMS infinite on a white-velocity road,
    as with tyre damping, and the margins computed from it; JSON has no infinity)."""
    if isinstance(obj, dict):
        return {k: _nulls(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_nulls(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
