"""Parametric sensitivity of any model: normalised sensitivities ``S = d ln y / d ln p``.

For the undamped natural frequencies, the modal damping ratios and pole moduli from
exact eigenvalue derivatives, and (given a road) for the exact random-road RMS of the
model's RMS outputs by central differences in ln p (relative step 1e-5), every
perturbed design evaluated in one batch.  A 1 % change of p changes y by about S %.  Laws that hold for every model (tests): the stiffness
sensitivities of each natural frequency add up to 1/2 and the mass and inertia ones to
-1/2 (w scales as sqrt(k/m)).  (The damping ratios obey no such law: the poles are not
homogeneous in the damping coefficients.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from qcar_sym.kernels import model as KM
from qcar_sym.models.vehicle import Vehicle

from .poles import damping_of_poles
from .road_rms import rms_batch

__all__ = ["Sensitivity", "log_sensitivities"]


@dataclass(frozen=True)
class Sensitivity:
    """``d ln y / d ln p``: rows are quantities, columns the parameters ``parameters``."""

    parameters: tuple[str, ...]
    natural_frequencies: np.ndarray  # (n modes, n params), undamped, ascending
    damping_ratios: np.ndarray  # (n modes, n params), per mode as LinearModel.damping
    rms_outputs: tuple[str, ...]
    rms: np.ndarray | None  # (n outputs, n params) or None without a road
    pole_moduli: np.ndarray  # (n modes, n params): wn = |p| per mode as LinearModel.damping


def log_sensitivities(
    vehicle: Vehicle,
    q: float | None = None,
    speed: float = 20.0,
    tracks: str = "independent",
    rel_step: float = 1e-5,
) -> Sensitivity:
    """Normalised sensitivities of one design to each of its non-zero parameters.

    Parameters
    ----------
    vehicle : Vehicle
    q : float, optional
        White road-velocity intensity [m^2/s]; None: no RMS sensitivities.
    speed : float
        Forward speed [m/s] (wheelbase delay).
    tracks : str
        ``"independent"`` or ``"correlated"`` left and right tracks.
    rel_step : float
        Relative step of the central differences.

    Examples
    --------
    >>> from qcar_sym.analysis.model_sensitivity import log_sensitivities
    >>> from qcar_sym.models.vehicle import Vehicle
    >>> s = log_sensitivities(Vehicle.default("quarter"))
    >>> s.parameters
    ('m1', 'm2', 'cs', 'k1', 'k2')
    >>> [f"{x:+.4f}" for x in s.natural_frequencies[0]]  # body mode
    ['-0.4998', '-0.0002', '+0.0000', '+0.4782', '+0.0218']
    """
    m = vehicle.model
    base = vehicle.as_dict()
    names = tuple(n for n in m.parameter_names if base[n] != 0.0)  # ln p needs p != 0
    k = len(names)
    designs = {n: np.full(2 * k + 1, v) for n, v in base.items()}  # the last one: the design
    for j in range(2 * k):
        designs[names[j % k]][j] *= 1 + rel_step if j < k else 1 - rel_step
    M, C, K, *_ = KM.matrices(m)(*(designs[n] for n in m.parameter_names))
    # p dX/dp by central differences: exact (to round-off) for X at most quadratic in p
    dM, dC, dK = ((X[:k] - X[k : 2 * k]) / (2 * rel_step) for X in (M, C, K))
    w, wn, zeta = _modal(M[-1], C[-1], K[-1], dM, dC, dK)
    rms = None
    if q is not None:
        r = rms_batch(m, {n: v[: 2 * k] for n, v in designs.items()}, q, speed, tracks)
        dlnp = np.log1p(rel_step) - np.log1p(-rel_step)
        with np.errstate(invalid="ignore"):
            rms = ((np.log(r[:k]) - np.log(r[k:])) / dlnp).T  # an infinite RMS gives nan
    return Sensitivity(names, w, zeta, m.rms_outputs, rms, wn)


def _modal(M, C, K, dM, dC, dK, eps: float = 1e-6):
    """(n modes, k params) d ln w (undamped), d ln wn and d ln zeta from exact eigen-derivatives.

    ``w^2`` of ``K v = w^2 M v`` moves by ``v^T (dK - w^2 dM) v`` (v M-normal); a pole
    ``lam`` of A by ``y^H dA x / y^H x`` (left y, right x); the damping rows of
    :func:`~qcar_sym.analysis.poles.damping_of_poles` by central differences of relative
    step ``eps`` along that first-order motion (no cancellation in Re p at small zeta).
    """
    n = M.shape[0]
    lam, V = sla.eigh(K, M)
    dlam = np.einsum("ji,pjl,li->ip", V, dK, V) - lam[:, None] * np.einsum("ji,pjl,li->ip", V, dM, V)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = dlam / (2 * lam[:, None])
    Minv = np.linalg.inv(M)
    lower = -Minv @ np.hstack([K, C])
    A = np.block([[np.zeros((n, n)), np.eye(n)], [lower]])
    p, left, right = sla.eig(A, left=True, right=True)
    den = np.sum(np.conj(left) * right, axis=0)
    wn, zeta = np.empty((2, n, len(dM)))
    for j in range(len(dM)):
        d_lower = -Minv @ (dM[j] @ lower + np.hstack([dK[j], dC[j]]))
        dp = np.einsum("ji,jl,li->i", np.conj(left[n:]), d_lower, right) / den
        up, dn = (damping_of_poles(p + sign * eps * dp) for sign in (1, -1))
        wn[:, j] = [np.log(a.wn / b.wn) / (2 * eps) for a, b in zip(up, dn, strict=True)]
        zeta[:, j] = [np.log(a.zeta / b.zeta) / (2 * eps) for a, b in zip(up, dn, strict=True)]
    return w, wn, zeta
