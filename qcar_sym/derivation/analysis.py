"""Symbolic results of the linear analysis (pure SymPy, cached; paper sec. 3-4, 7-9).

* undamped natural frequencies in closed form (roots of det(K - w^2 M) = 0),
* Routh-Hurwitz determinants of the characteristic polynomial and the proof that the
  passive car is asymptotically stable for every positive m1, m2, cs, k1, k2,
* controllability / observability matrices and their determinants,
* implicit derivatives of a pole with respect to each parameter (sensitivity).
"""

from __future__ import annotations

import sympy as sp

from qcar_sym.models.symbols import PARAMETERS, s, sym

from ..diskcache import persistent
from . import INPUTS, characteristic_polynomial, mck, state_space, state_space_outputs
from . import model as DM

__all__ = [
    "ctrb",
    "ctrb_det",
    "hurwitz_determinants",
    "natural_frequencies_squared",
    "natural_frequency_log_sensitivity",
    "obsv",
    "obsv_det",
    "pole_sensitivity",
    "stability_proof",
]

lam = sp.Symbol("lambda", positive=True)


@persistent
def natural_frequencies_squared() -> tuple[sp.Expr, sp.Expr]:
    """``w1^2 <= w2^2``: roots of ``det(K - lambda M) = 0`` (sec. 3, ``eig(k, m)``).

    Written in the cancellation-free form ``w1^2 = 2c/(-b + r)``, ``w2^2 = (-b + r)/(2a)``
    (``a lambda^2 + b lambda + c``, b < 0, ``r = sqrt(b^2 - 4ac)``).
    """
    M, _, K, _ = mck()
    poly = sp.Poly(sp.expand((K - lam * M).det()), lam)
    a, b, c = poly.all_coeffs()
    root = sp.sqrt(sp.factor(b**2 - 4 * a * c))
    return 2 * c / (-b + root), (-b + root) / (2 * a)


@persistent
def hurwitz_determinants() -> tuple[sp.Expr, ...]:
    """Leading principal minors of the Hurwitz matrix of det Z(s) (a4 s^4 + ... + a0), factored.

    The model family's :func:`qcar_sym.derivation.model.hurwitz_minors` of the quarter
    model at ct = 0.  Stability <=> all coefficients and all returned minors are positive.
    """
    ct = DM.symbols("quarter").p["ct"]
    return tuple(sp.factor(h.subs(ct, 0)) for h in DM.hurwitz_minors("quarter"))


@persistent
def stability_proof() -> dict[str, sp.Expr]:
    """Each Routh-Hurwitz condition with its factored form.

    For positive parameters every factor is a product or a sum of products of positive
    symbols, so each condition holds: the passive car is asymptotically stable for all
    m1, m2, cs, k1, k2 > 0 (and only marginally stable for cs = 0, where H3 = 0).
    """
    coeffs = characteristic_polynomial().all_coeffs()
    conds = {f"a{4 - i}": sp.factor(c) for i, c in enumerate(coeffs)}
    for k, h in enumerate(hurwitz_determinants(), start=1):
        conds[f"H{k}"] = h
    return conds


@persistent
def ctrb(input_name: str = "fa") -> sp.Matrix:
    """Controllability matrix ``[B, AB, A^2 B, A^3 B]`` of one input (eq. 26).

    Parameters
    ----------
    input_name : str
        Input name (``"fa"`` or ``"zr"``).
    """
    if input_name not in INPUTS:
        raise KeyError(f"unknown input {input_name!r}; choose one of {', '.join(INPUTS)}")
    A, B = state_space()
    b = B[:, INPUTS.index(input_name)]
    cols = [b]
    for _ in range(3):
        cols.append((A * cols[-1]).applyfunc(sp.simplify))
    return sp.Matrix.hstack(*cols)


@persistent
def ctrb_det(input_name: str = "fa") -> sp.Expr:
    """``det ctrb`` factored: rank is lost exactly where it vanishes.

    Parameters
    ----------
    input_name : str
        Input name (``"fa"`` or ``"zr"``).
    """
    return sp.factor(ctrb(input_name).det())


@persistent
def obsv(output_name: str = "zk") -> sp.Matrix:
    """Observability matrix ``[C; CA; CA^2; CA^3]`` of one output (eq. 27).

    Parameters
    ----------
    output_name : str
        Output name (``"zk"``, ``"zp"``, ...).
    """
    A, _ = state_space()
    C, _ = state_space_outputs(output_name)
    rows = [C]
    for _ in range(3):
        rows.append((rows[-1] * A).applyfunc(sp.simplify))
    return sp.Matrix.vstack(*rows)


@persistent
def obsv_det(output_name: str = "zk") -> sp.Expr:
    """``det obsv`` factored.

    Parameters
    ----------
    output_name : str
        Output name (``"zk"``, ``"zp"``, ...).
    """
    return sp.factor(obsv(output_name).det())


@persistent
def pole_sensitivity() -> tuple[sp.Expr, ...]:
    """``dp/d(theta) = -(dP/d theta)/(dP/ds)`` at a simple root p of P = det Z(s).

    Returns one expression in s and the parameters per parameter (table order);
    evaluate at s = p.
    """
    P = characteristic_polynomial().as_expr()
    dPds = sp.diff(P, s)
    return tuple(sp.factor(-sp.diff(P, sym(n)) / dPds) for n in PARAMETERS)


@persistent
def natural_frequency_log_sensitivity() -> tuple[tuple[sp.Expr, ...], tuple[sp.Expr, ...]]:
    """``d ln w_i / d ln theta = theta/(2 w_i^2) d(w_i^2)/d theta`` for both modes.

    One tuple per mode, entries in parameter-table order (cs gives 0: undamped modes).
    """
    return tuple(
        tuple(sp.simplify(sym(n) * sp.diff(w2, sym(n)) / (2 * w2)) for n in PARAMETERS)
        for w2 in natural_frequencies_squared()
    )
