"""Invariant points of a transmissibility: frequencies where ``|H(jw)|`` is the same for every
value of one damper (Den Hartog's fixed points, here for the quarter car's ``cs``).

A damper coefficient ``p`` enters a transfer function linearly,
``H = (n0 + p n1) / (d0 + p d1)``.  On ``s = jw`` the quarter car's ``n0, d0`` are real and
``n1, d1`` imaginary, so ``|H|^2 = (n0^2 + p^2 |n1|^2) / (d0^2 + p^2 |d1|^2)`` does not depend
on ``p`` exactly where the undamped ``|n0/d0|`` meets the locked ``|n1/d1|`` (``p -> oo``).
The coefficients come from the model's symbolic transfer function; nothing is typed in.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from ..derivation.model import s, symbols, transfer_function
from ..models import get as get_model

__all__ = ["damper_split", "invariant_points", "limit_magnitude"]


def damper_split(values: dict, key: str = "zk/zr", parameter: str = "cs", model="quarter"):
    """Coefficients in s (highest power first) of ``n0, n1, d0, d1`` of ``H = (n0 + p n1)/(d0 + p d1)``.

    Parameters
    ----------
    values : dict
        Parameter values [SI]; missing ones take the model's defaults.
    key : str
        ``"output/input"``.
    parameter : str
        The damper ``p`` (it must enter numerator and denominator linearly).
    model : str or Model
        The model.

    Examples
    --------
    >>> n0, n1, d0, d1 = damper_split({"m1": 200, "m2": 33, "k1": 9000, "k2": 2e5})
    >>> [float(c) for c in n0], [float(c) for c in n1]
    ([1800000000.0], [200000.0, 0.0])
    """
    m, S = get_model(model), symbols(model)
    sub = {S.p[q.name]: values.get(q.name, q.default) for q in m.parameters if q.name != parameter}
    p = S.p[parameter]
    out = []
    for poly in transfer_function(model, key):
        e = sp.expand(poly.as_expr().subs(sub))
        if sp.degree(e, p) > 1:
            raise ValueError(f"{parameter} enters {key} non-linearly")
        for part in (e.subs(p, 0), e.coeff(p, 1)):
            out.append(np.array([float(c) for c in sp.Poly(part, s).all_coeffs()]))
    return tuple(out)


def limit_magnitude(split, w, limit: str) -> np.ndarray:
    """``|H(jw)|`` with the damper removed (``limit="0"``) or locked (``limit="inf"``).

    Parameters
    ----------
    split : tuple
        :func:`damper_split`'s coefficients.
    w : array_like
        Angular frequencies [rad/s].
    limit : {"0", "inf"}
        Which limit of the damper coefficient.

    Examples
    --------
    >>> sp_ = damper_split({"m1": 200, "m2": 33, "k1": 9000, "k2": 2e5})
    >>> float(limit_magnitude(sp_, [0.0], "0")[0])
    1.0
    """
    n0, n1, d0, d1 = split
    jw = 1j * np.asarray(w, dtype=float)
    num, den = (n0, d0) if limit == "0" else (n1, d1)
    return np.abs(np.polyval(num, jw) / np.polyval(den, jw))


def invariant_points(split, w_min: float = 0.1, w_max: float = 200.0, n: int = 4000):
    """Frequencies where the removed and locked damper limits meet, and ``|H|`` there.

    Parameters
    ----------
    split : tuple
        :func:`damper_split`'s coefficients.
    w_min, w_max : float
        The searched band [rad/s].
    n : int
        Points of the logarithmic grid the crossings are bracketed on.

    Returns
    -------
    list of (float, float)
        ``(w [rad/s], |H|)``, low frequency first, refined to 1e-10 rad/s.

    Examples
    --------
    >>> pts = invariant_points(damper_split({"m1": 200, "m2": 33, "k1": 9000, "k2": 2e5}))
    >>> [round(w, 3) for w, _ in pts][:1]
    [9.082]
    """
    from scipy.optimize import brentq

    def gap(x):
        x = np.atleast_1d(x)
        return np.log(limit_magnitude(split, x, "0")) - np.log(limit_magnitude(split, x, "inf"))

    w = np.geomspace(w_min, w_max, n)
    g = gap(w)
    out = []
    for i in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
        r = brentq(lambda x: float(gap(x)[0]), w[i], w[i + 1], xtol=1e-10)
        if abs(gap(r)[0]) > 1e-6:  # a pole of one limit, not a crossing
            continue
        out.append((r, float(limit_magnitude(split, [r], "0")[0])))
    return out
