"""Lambdified kernels of :mod:`qcar_sym.derivation.analysis` (parameters in table order)."""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

from ..derivation import analysis as X
from ..symbols import parameter_symbols, s
from . import lambdify_array

__all__ = [
    "ctrb_det",
    "hurwitz",
    "natural_frequencies_squared",
    "natural_frequency_log_sensitivity",
    "obsv_det",
    "pole_sensitivity",
]


@cache
def natural_frequencies_squared() -> Callable:
    """Kernel: (..., 2) array of w1^2, w2^2 [rad^2/s^2] in closed form."""
    return lambdify_array(list(X.natural_frequencies_squared()), (2,))


@cache
def hurwitz() -> Callable:
    """Kernel: (..., 4) Hurwitz minors H1..H4 of det Z(s)."""
    return lambdify_array(list(X.hurwitz_determinants()), (4,))


@cache
def ctrb_det(input_name: str = "fa") -> Callable:
    """Kernel: determinant of the controllability matrix of one input."""
    return lambdify_array([X.ctrb_det(input_name)], ())


@cache
def obsv_det(output_name: str = "zk") -> Callable:
    """Kernel: determinant of the observability matrix of one output."""
    return lambdify_array([X.obsv_det(output_name)], ())


@cache
def pole_sensitivity() -> Callable:
    """Kernel ``f(p, m1, m2, cs, k1, k2)``: (..., 5) complex dp/d(theta) at a pole p."""
    return lambdify_array(list(X.pole_sensitivity()), (5,), args=(s, *parameter_symbols()), dtype=complex)


@cache
def natural_frequency_log_sensitivity() -> Callable:
    """Kernel: (..., 2, 5) d ln w_i / d ln theta (modes x parameters)."""
    rows = X.natural_frequency_log_sensitivity()
    return lambdify_array([e for r in rows for e in r], (2, 5))
