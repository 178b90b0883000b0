"""Kernels of the stationary RMS responses and their exact gradients (sec. 10-11).

Arguments: the five parameters in :data:`qcar_sym.symbols.PARAMETERS` order (SI), then
q (white road-velocity intensity, m^2/s; q = pi R V) and g (m/s^2).  Outputs in
:data:`qcar_sym.derivation.rms.RMS_OUTPUTS` order: body acceleration [m/s^2],
suspension working space [m], dynamic tyre load / static weight [-].  ``variant`` is
``"exact"`` (Lyapunov, :mod:`qcar_sym.derivation.rms`) or ``"paper"`` (eq. 29-31 as
printed; its tyre-load formula has no 1/g^2, so g is ignored there).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import sympy as sp

from ..derivation import rms as DR
from ..symbols import parameter_symbols
from . import lambdify_array

__all__ = ["VARIANTS", "rms", "rms_and_gradient"]

VARIANTS = ("exact", "paper")


def _args():
    return (*parameter_symbols(), DR.q, DR.g)


def _values(variant: str):
    if variant == "exact":
        # sqrt of the variance kept as one square root (see kernels._cheapest)
        return [sp.Pow(sp.together(DR.variance(n)), sp.S.Half, evaluate=False) for n in DR.RMS_OUTPUTS]
    if variant == "paper":
        from ..paper_rms import variance_in_q

        return [sp.sqrt(variance_in_q(n)) for n in DR.RMS_OUTPUTS]
    raise KeyError(f"unknown RMS variant {variant!r}; choose one of {', '.join(VARIANTS)}")


@cache
def rms(variant: str = "exact") -> Callable:
    """Kernel ``(m1, m2, cs, k1, k2, q, g) -> (..., 3)`` of RMS values (eq. 29-31)."""
    return lambdify_array(_values(variant), (3,), args=_args())


@cache
def rms_and_gradient(variant: str = "exact") -> Callable:
    """Kernel returning RMS values (..., 3) and exact Jacobian (..., 3, 5) d rms / d p."""
    vals = _values(variant)
    grads = [e for n in DR.RMS_OUTPUTS for e in DR.gradient(n, paper=variant == "paper")]
    f = lambdify_array([*vals, *grads], (18,), args=_args())

    def kernel(*a):
        v = f(*a)
        return v[..., :3], v[..., 3:].reshape(*v.shape[:-1], 3, 5)

    return kernel
