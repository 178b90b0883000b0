"""Paper-reproduction rows: every number and printed equation of the paper, checked.

Each topic module of this package (``modes``, ``rms``, ``flc``, ...) defines
``rows() -> list[dict]`` computing ``ours`` live from the package; :func:`all_rows`
collects them in paper order.  A row is a dict with the keys of :data:`FIELDS`.
"""

from __future__ import annotations

import importlib
import math
import pkgutil

__all__ = ["FIELDS", "STATUSES", "all_rows", "as_printed", "row", "within_printed"]

FIELDS = ("id", "where", "quantity", "paper", "ours", "status", "reason", "evidence")
STATUSES = ("reproduced", "paper-error", "not-reproducible")


def row(id, where, quantity, paper, ours, status, reason, evidence) -> dict:
    """One row; ``paper`` as printed (a string), ``ours`` computed now (string or number)."""
    if status not in STATUSES:
        raise ValueError(f"status must be one of {', '.join(STATUSES)}, got {status!r}")
    return {
        "id": id,
        "where": where,
        "quantity": quantity,
        "paper": paper,
        "ours": ours,
        "status": status,
        "reason": reason,
        "evidence": evidence,
    }


def within_printed(printed: str, ours: float, rel_floor: float = 0.0) -> bool:
    """True when ``ours`` rounds to the printed number (half a unit of its last digit).

    ``printed`` is the paper's text, e.g. ``"6.5612"`` or ``"4.848e04"``; the stated
    tolerance is half a unit in the last printed digit (the paper prints 4-5 significant
    digits), or ``rel_floor`` relative, whichever is larger.
    """
    text = printed.strip().lower().replace("+", "")
    mant, _, exp = text.partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    unit = 10.0 ** (-decimals) * 10.0 ** (int(exp) if exp else 0)
    value = float(text)
    tol = max(0.5 * unit * (1 + 1e-9), rel_floor * abs(value))
    return math.isfinite(ours) and abs(ours - value) <= tol


def as_printed(x: float, like: str) -> str:
    """``x`` formatted with as many decimals as the printed number ``like``."""
    mant, _, exp = like.strip().lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    if exp:
        return f"{x:.{decimals}e}"
    return f"{x:.{decimals}f}"


def all_rows() -> list[dict]:
    """Rows of every topic module, ordered by each module's ``ORDER`` (paper order)."""
    mods = [
        importlib.import_module(f"{__name__}.{m.name}")
        for m in pkgutil.iter_modules(__path__)
        if m.name != "report"
    ]
    mods.sort(key=lambda m: (getattr(m, "ORDER", 100), m.__name__))
    rows = []
    for m in mods:
        rows.extend(m.rows())
    return rows
