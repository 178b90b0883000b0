"""Lambdified kernels of :mod:`qcar_sym.derivation.analysis` (parameters in table order).

Kernels come from the disk cache (:func:`qcar_sym.kernels.compiled`); the derivation is
imported only on a miss.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

from . import Spec, compiled

__all__ = [
    "natural_frequencies_squared",
    "natural_frequency_log_sensitivity",
    "pole_sensitivity",
]


def _X():
    from ..derivation import analysis as X

    return X


@cache
def natural_frequencies_squared() -> Callable:
    """Kernel: (..., 2) array of w1^2, w2^2 [rad^2/s^2] in closed form."""
    return compiled(
        "quarter.natural_frequencies_squared",
        lambda: Spec(list(_X().natural_frequencies_squared()), (2,)),
    )[0]


@cache
def pole_sensitivity() -> Callable:
    """Kernel ``f(p, m1, m2, cs, k1, k2)``: (..., 5) complex dp/d(theta) at a pole p."""

    def build():
        from qcar_sym.models.symbols import parameter_symbols, s

        return Spec(list(_X().pole_sensitivity()), (5,), (s, *parameter_symbols()), complex)

    return compiled("quarter.pole_sensitivity", build)[0]


@cache
def natural_frequency_log_sensitivity() -> Callable:
    """Kernel: (..., 2, 5) d ln w_i / d ln theta (modes x parameters)."""

    def build():
        rows = _X().natural_frequency_log_sensitivity()
        return Spec([e for r in rows for e in r], (2, 5))

    return compiled("quarter.natural_frequency_log_sensitivity", build)[0]
