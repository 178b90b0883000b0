"""Exact stationary RMS of any model on a random road with several wheel inputs (sec. 10).

The road velocity of each wheel track is white noise of intensity q [m^2/s] (q = pi R V,
:mod:`qcar_sym.road.psd`).  Contacts of one track see the same profile, the rear ones
delayed by tau = (x_front - x) / V (wheelbase filtering).  With ``x' = A x + sum_j b_j
w(t - tau_j)`` (:mod:`qcar_sym.analysis.lti`) the stationary covariance is, exactly,

    P = q sum_{i, j} e^(A (tau_j - tau_i)) S_ij   (tau_j >= tau_i; the transpose otherwise),
    A S_ij + S_ij A^T + b_i b_j^T = 0,

i.e. for two contacts P = P11 + P22 + e^(A tau) S + (e^(A tau) S)^T.  An output
``y = Cx x + Dw w + Er r`` whose road-elevation part ``Er r`` does not cancel over a
track grows like a random walk; one whose ``Dw`` is non-zero (tyre damping passes the
white road velocity straight through) has infinite variance: both are reported as
infinite with the reason, never as a finite number.  Where ``Er`` cancels over the
track but not per contact (the warp of a full car on independent tracks) the finite
part ``-sum_j Er_j (r(t) - r(t - tau_j))`` is added in closed form as well.

:func:`rms` evaluates one design with SciPy (Lyapunov, Sylvester, expm);
:func:`rms_batch` many designs at once in the eigenbasis of A (one batched
``numpy.linalg.eig``); :func:`rms_by_quadrature` is the frequency-domain cross-check.

Fast path: a model with a symbolic closed-form RMS (the quarter car without tyre damping:
the lambdified Lyapunov solution of :mod:`qcar_sym.kernels.rms`, one wheel, so no delay)
is evaluated by it, chosen automatically (``closed_form=False`` forces the general
route); :func:`rms_and_gradient` gives its RMS with the exact parameter gradient, and
:func:`symbolic_gradient` says whether a design has one.  Only the closed form knows
the RMS variants a higher tier registers (``"paper"``, eq. 29-31 as printed).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from functools import cache

import numpy as np
import scipy.linalg as sla

from qcar_sym.errors import SMALLEST, InputError
from qcar_sym.kernels import model as KM
from qcar_sym.models import get as get_model
from qcar_sym.models.symbols import GRAVITY
from qcar_sym.models.vehicle import Vehicle, check_model_arrays

from .lti import LinearModel, linear_model

__all__ = [
    "TRACKS",
    "RMSValue",
    "contact_groups",
    "rms",
    "rms_and_gradient",
    "rms_batch",
    "rms_by_quadrature",
    "symbolic_gradient",
]

TRACKS = ("independent", "correlated")
#: Models with a symbolic closed-form RMS: name -> (its parameters in the kernels' order,
#: its outputs, the parameter that must be zero for it: tyre damping).
_CLOSED_FORM = {
    "quarter": (("m1", "m2", "cs", "k1", "k2"), ("body_acc", "suspension_travel", "tyre_load_ratio"), "ct")
}


def _closed_form(m, values: dict, outputs) -> bool:
    """True where the closed form covers the model, every design (``values``: name -> array
    or float) and every output asked for."""
    spec = _CLOSED_FORM.get(m.name)
    if spec is None:
        return False
    _, known, zero = spec
    ct = values.get(zero, m.parameter(zero).default)
    return all(o in known for o in outputs) and not np.any(np.asarray(ct, dtype=float) != 0)


def symbolic_gradient(model, values: dict, vary, outputs) -> bool:
    """Whether the RMS of ``outputs`` has an exact gradient kernel with respect to the
    parameters ``vary`` at the designs ``values`` (name -> value; missing: defaults).

    Parameters
    ----------
    model : str or Model
    values : dict
        Parameter name -> value [SI].
    vary : sequence of str
        Parameters of the gradient.
    outputs : sequence of str
        Output names of the model.

    Examples
    --------
    >>> from qcar_sym.analysis.road_rms import symbolic_gradient
    >>> symbolic_gradient("quarter", {}, ["cs", "k1"], ["body_acc", "tyre_load_ratio"])
    True
    >>> symbolic_gradient("quarter", {"ct": 100.0}, ["cs"], ["body_acc"]), symbolic_gradient("half", {}, ["csf"], ["body_acc"])
    (False, False)
    """
    m = get_model(model)
    full = {p.name: p.default for p in m.parameters}
    full.update(values)
    return _closed_form(m, full, outputs) and all(n in _CLOSED_FORM[m.name][0] for n in vary)


def rms_and_gradient(
    model, params: dict, q, outputs, wrt, variant: str = "exact", g: float = GRAVITY
) -> tuple[np.ndarray, np.ndarray]:
    """RMS of ``outputs`` (N, no) and its exact gradient (N, no, len(wrt)) by the symbolic
    kernel (:func:`qcar_sym.kernels.rms.rms_and_gradient`); units: each output's per the
    SI unit of each parameter.

    ``params``: name -> array (N,) or float (missing: the model's defaults; all floats:
    one design, N = 1, evaluated by NumPy's scalar arithmetic); ``q`` the
    white road-velocity intensity [m^2/s]; ``variant`` ``"exact"`` or a registered one.
    :class:`~qcar_sym.errors.InputError` where :func:`symbolic_gradient` is False.

    Parameters
    ----------
    model : str or Model
    params : dict
        Parameter name -> array (N,) or float [SI].
    q : float
        White road-velocity intensity [m^2/s].
    outputs : sequence of str
        Output names of the model.
    wrt : sequence of str
        Parameters of the gradient.
    variant : str
        ``"exact"`` or a registered RMS variant.
    g : float
        Gravity [m/s^2].

    Examples
    --------
    >>> import numpy as np
    >>> from qcar_sym.analysis.road_rms import rms_and_gradient, rms_batch
    >>> v, d = rms_and_gradient("quarter", {"cs": np.array([1600.0])}, 8e-4, ["body_acc"], ["cs", "k1"])
    >>> v.shape, d.shape, bool(np.allclose(v, rms_batch("quarter", {}, 8e-4, 40.0, outputs=["body_acc"])))
    ((1, 1), (1, 1, 2), True)
    """
    from qcar_sym.kernels.rms import rms_and_gradient as kernel

    m = get_model(model)
    if not symbolic_gradient(m, params, wrt, outputs):
        raise InputError(f"model {m.name!r} has no symbolic RMS gradient for these parameters and outputs")
    names, known, _ = _CLOSED_FORM[m.name]
    vals = np.broadcast_arrays(*check_model_arrays(m, params))
    if vals[0].ndim == 0:  # one design: NumPy's scalar arithmetic, as a scalar caller gets it
        values = {k: np.float64(v) for k, v in zip(m.parameter_names, vals, strict=True)}
    else:
        values = dict(zip(m.parameter_names, (v.ravel() for v in vals), strict=True))
    f, jac = kernel(variant)(*(values[n] for n in names), _check_q(q), g)
    f, jac = np.atleast_2d(f), jac.reshape(-1, *jac.shape[-2:])
    rows = [known.index(o) for o in outputs]
    cols = [names.index(n) for n in wrt]
    return f[:, rows], jac[:, rows, :][:, :, cols]


@dataclass(frozen=True)
class RMSValue:
    """RMS of one output: ``value`` in ``unit``, or ``None`` with the ``reason`` it is infinite."""

    name: str
    unit: str
    value: float | None
    reason: str = ""

    @property
    def finite(self) -> bool:
        return self.value is not None


def contact_groups(model, values: dict[str, float], speed: float, tracks: str = "independent"):
    """``[(contact indices, delays [s]), ...]``: one group per independent track.

    ``tracks="correlated"`` puts every contact on one track (left = right).

    Parameters
    ----------
    model : str or Model
    values : dict
        Parameter name -> value [SI].
    speed : float
        Forward speed [m/s].
    tracks : str
        ``"independent"`` or ``"correlated"``.
    """
    m = get_model(model)
    if tracks not in TRACKS:
        raise InputError(f"tracks must be one of {', '.join(TRACKS)}, got {tracks!r}")
    if not (math.isfinite(speed) and speed > 0):
        raise InputError(f"speed = {speed!r} is out of range: speed must be > 0 m/s, finite")
    xs = [r.x(values) for r in m.roads]
    front = max(xs)
    names = ["all"] if tracks == "correlated" else sorted({r.track for r in m.roads})
    groups = [[j for j, r in enumerate(m.roads) if tracks == "correlated" or r.track == t] for t in names]
    return [(idx, [(front - xs[j]) / speed for j in idx]) for idx in groups]


def _check_q(q: float) -> float:
    q = float(q)
    if not (math.isfinite(q) and q > 0):
        raise InputError(f"road intensity q = {q!r} is out of range: q must be > 0 m^2/s, finite")
    return q


def _infinite_reason(name: str, dw: np.ndarray, er: np.ndarray, groups) -> str:
    if np.any(dw != 0):
        return f"{name} contains the white road velocity itself (tyre damping): infinite on a white-velocity road"
    for idx, _ in groups:
        total = er[idx].sum()
        if abs(total) > 1e-9 * max(np.abs(er[idx]).sum(), 1e-300) and abs(total) > 1e-12:
            return f"{name} follows the road elevation itself (a random walk): no stationary variance"
    return ""


def rms(
    vehicle: Vehicle,
    q: float,
    speed: float,
    tracks: str = "independent",
    outputs=None,
    g: float = GRAVITY,
    *,
    closed_form: bool = True,
) -> dict[str, RMSValue]:
    """Exact RMS of ``outputs`` (default ``model.rms_outputs``) for one design.

    Parameters
    ----------
    vehicle
        The design (any model).
    q
        White road-velocity intensity per track [m^2/s].
    speed
        Vehicle speed V [m/s] (sets the wheelbase delay).
    tracks
        ``"independent"`` (left and right profiles uncorrelated) or ``"correlated"``.
    outputs
        Output names (default ``model.rms_outputs``).
    g
        Gravity [m/s^2].
    closed_form
        Use the model's symbolic closed form where it has one (module docstring);
        ``False``: the general Lyapunov route.

    Examples
    --------
    >>> from qcar_sym.analysis.road_rms import rms
    >>> from qcar_sym.models.vehicle import Vehicle
    >>> r = rms(Vehicle.default("quarter"), q=8.168e-4, speed=40.0)
    >>> f"{r['body_acc'].value:.4f} {r['body_acc'].unit}"
    '1.8406 m/s^2'
    >>> bus = Vehicle.default("quarter").replace(ct=15020.0)
    >>> rms(bus, q=8.168e-4, speed=40.0)["tyre_load_ratio"].value is None
    True
    """
    m = vehicle.model
    q = _check_q(q)
    names = m.rms_outputs if outputs is None else tuple(outputs)
    if closed_form and _closed_form(m, vehicle.as_dict(), names):
        contact_groups(m, vehicle.as_dict(), speed, tracks)  # the same checks of speed and tracks
        vals = rms_batch(m, vehicle.as_dict(), q, speed, tracks, names, g)[0]
        return {n: RMSValue(n, m.output(n).unit, float(v)) for n, v in zip(names, vals, strict=True)}
    return _lyapunov_rms(vehicle, q, speed, tracks, names, g)


def _lyapunov_rms(
    vehicle: Vehicle, q: float, speed: float, tracks: str, names, g: float
) -> dict[str, RMSValue]:
    """:func:`rms` by the general route: Lyapunov, Sylvester and expm (SciPy)."""
    m = vehicle.model
    lm = linear_model(vehicle, g)
    if not lm.asymptotically_stable:
        raise InputError("the car is not asymptotically stable (zero damping?): an RMS needs damping > 0")
    A, _, Bw, _ = lm.state_space
    om = lm.outputs(names)
    groups = contact_groups(m, vehicle.as_dict(), speed, tracks)
    P = np.zeros_like(A)
    cross = np.zeros((len(names),))
    extra = np.zeros((len(names),))
    for idx, tau in groups:
        for a, i in enumerate(idx):
            for b, j in enumerate(idx):
                if tau[b] < tau[a] or (tau[b] == tau[a] and b < a):
                    continue
                S = sla.solve_sylvester(A, A.T, -np.outer(Bw[:, i], Bw[:, j]))
                term = sla.expm(A * (tau[b] - tau[a])) @ S
                P += term if i == j else term + term.T
        er = om.Er[:, idx]
        for b in range(len(idx)):
            cov = np.zeros(A.shape[0])  # Cov(x, r(t) - r(t - tau_j)) / q
            for a, i in enumerate(idx):
                d = tau[b] - tau[a]
                if d > 0:
                    cov += np.linalg.solve(A, (sla.expm(A * d) - np.eye(A.shape[0])) @ Bw[:, i])
            cross += -2 * er[:, b] * (om.Cx @ cov)
            extra += er[:, b] * (er @ np.minimum(tau[b], np.asarray(tau)))
    var = q * (np.einsum("ok,kl,ol->o", om.Cx, P, om.Cx) + cross + extra)
    out = {}
    for o, name in enumerate(names):
        reason = _infinite_reason(name, om.Dw[o], om.Er[o], groups)
        val = None if reason else float(math.sqrt(max(var[o], 0.0)))
        out[name] = RMSValue(name, m.output(name).unit, val, reason)
    return out


def rms_batch(
    model,
    params: dict,
    q,
    speed,
    tracks: str = "independent",
    outputs=None,
    g: float = GRAVITY,
    *,
    variant: str = "exact",
    closed_form: bool = True,
) -> np.ndarray:
    """Exact RMS of many designs at once: array ``shape + (len(outputs),)``; infinite ones are ``inf``.

    Parameters
    ----------
    model : str or Model
        The model (name or object).
    params : dict
        Parameter name -> array (broadcast together; missing names: the model's defaults);
        ``shape`` is their broadcast shape, at least ``(1,)``.
    q : float
        White road-velocity intensity per track [m^2/s], > 0.
    speed : float
        Vehicle speed V [m/s] (sets the wheelbase delays).
    tracks : {"independent", "correlated"}
        Left and right road profiles uncorrelated or identical.
    outputs : sequence of str or str, optional
        Output names, each at most once (default ``model.rms_outputs``).
    g : float
        Gravity [m/s^2].
    variant : str
        ``"exact"`` or a variant a higher tier registers (needs the closed form).
    closed_form : bool
        Use the model's closed form where it has one (module docstring).

    Notes
    -----
    The general route: one batched eigendecomposition of A replaces the per-design
    Lyapunov, Sylvester and expm solves of :func:`rms`; the delays vary per design
    (they depend on a, b).  The closed form validates and evaluates block by block
    (:func:`_closed_batch`).

    Examples
    --------
    >>> from qcar_sym.analysis.road_rms import rms_batch
    >>> r = rms_batch("quarter", {"cs": [1600.0, 2000.0]}, 8.168e-4, 40.0, outputs=["body_acc"])
    >>> r.shape, round(float(r[0, 0]), 4)
    ((2, 1), 1.8406)
    """
    m = get_model(model)
    q = _check_q(q)
    names = _output_names(m, outputs)
    unknown = [k for k in params if k not in m.parameter_names]
    if closed_form and not unknown and _closed_form(m, params, names):
        defaults = {p.name: p.default for p in m.parameters}
        contact_groups(m, defaults, float(speed), tracks)  # the checks of speed and tracks
        return _closed_batch(m, params, q, variant, g, names)
    if variant != "exact":
        raise InputError(
            f"RMS variant {variant!r} needs a closed form (the quarter car without tyre damping); "
            f"model {m.name!r} here has the exact RMS only"
        )
    vals = np.broadcast_arrays(*check_model_arrays(m, params))
    shape = vals[0].shape or (1,)
    vals = [np.atleast_1d(v).ravel() for v in vals]
    out = _eigenbasis_rms(m, vals, q, speed, tracks, names, g)
    return out.reshape(*shape, len(names))


def _output_names(m, outputs) -> tuple[str, ...]:
    """``outputs`` as a tuple of distinct output names of ``m`` (default its RMS outputs)."""
    if outputs is None:
        return m.rms_outputs
    names = (outputs,) if isinstance(outputs, str) else tuple(outputs)
    if not names:
        raise InputError(f"outputs is empty: outputs must name one or more of {', '.join(m.rms_outputs)}")
    for n in names:
        m.output(n)
    if len(set(names)) != len(names):
        raise InputError(f"outputs {list(names)} repeats a name: give each output at most once")
    return names


#: Designs per block of the closed form: a block's inputs and the kernel's temporaries
#: stay in cache, and the extra memory of a call is its result plus a few blocks.
_CLOSED_BLOCK = 131072
_MIN, _MAX = np.minimum.reduce, np.maximum.reduce
_MAX_BITS = np.float64(np.finfo(np.float64).max).view(np.uint64)  # 0x7FEFFFFFFFFFFFFF


def _in_range(a: np.ndarray) -> bool:
    """All of ``a`` finite and >= :data:`~qcar_sym.errors.SMALLEST` (> 0, not subnormal),
    by two reductions (no copies, no temporaries).

    ``min >= SMALLEST`` fails on NaN (``min`` propagates it), zeros and negatives; the largest
    bit pattern (the float64 bits read as uint64, a view) is at most that of the largest
    finite float unless some value is +-inf, NaN or has its sign bit set.  An integer
    ``max`` is faster than a float one, which handles NaN.
    """
    return a.size == 0 or bool(
        _MIN(a, axis=None) >= SMALLEST and _MAX(a.view(np.uint64), axis=None) <= _MAX_BITS
    )


def _raise_first_error(m, params: dict) -> None:
    """Raise the error of the first bad input in the words of
    :func:`~qcar_sym.models.vehicle.check_model_arrays`, then of the damping.  Only called
    once a block has failed the fast check, so its temporaries do not matter."""
    values = dict(zip(m.parameter_names, check_model_arrays(m, params), strict=True))
    if np.any(values["cs"] <= 0):
        raise InputError("cs = 0 is out of range: an RMS needs damping, cs must be > 0 N s/m")
    raise AssertionError("a block failed the range check but no input is out of range")  # pragma: no cover


def _closed_batch(m, params: dict, q: float, variant: str, g: float, names) -> np.ndarray:
    """The closed form of :func:`rms_batch` (:func:`qcar_sym.kernels.rms.rms`).

    Each input is validated once, block by block (:data:`_CLOSED_BLOCK` designs) together
    with the evaluation, by two reductions per block (no copies, no temporaries); float64
    arrays are used as given, not copied; blocks run on threads (:func:`_pool`).
    """
    from qcar_sym.kernels.rms import rms as kernel

    f = kernel(variant, names)
    inputs = [np.asarray(params.get(n, m.parameter(n).default), dtype=float) for n in _CLOSED_FORM[m.name][0]]
    try:
        shape = np.broadcast_shapes(*(a.shape for a in inputs))
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip(_CLOSED_FORM[m.name][0], inputs, strict=True))
        raise InputError(f"the inputs do not broadcast together: {shapes}") from None
    if not shape:  # one design: a batch of one
        inputs, shape = [a.reshape(1) for a in inputs], (1,)
    scalars = [a.ndim == 0 for a in inputs]
    if not all(_in_range(a) for a, s in zip(inputs, scalars, strict=True) if s):
        _raise_first_error(m, params)
    out = np.empty((len(names), *shape))
    if out.size == 0:  # nothing to evaluate, but every given value is still checked
        if not all(_in_range(a) for a in inputs):
            _raise_first_error(m, params)
        return np.moveaxis(out, 0, -1)
    if not _evaluate_blocks(f, inputs, scalars, shape, (q, g), out):
        _raise_first_error(m, params)
    return np.moveaxis(out, 0, -1)


def _evaluate_blocks(f, inputs, scalars, shape, extra, out) -> bool:
    """Validate and evaluate ``f`` block by block into ``out`` (outputs first); False
    where a block is out of range (nothing of it written)."""
    views = [
        a if s or a.shape == shape else np.broadcast_to(a, shape)
        for a, s in zip(inputs, scalars, strict=True)
    ]
    arrays_only = [i for i, s in enumerate(scalars) if not s]
    rows = max(1, _CLOSED_BLOCK // max(1, math.prod(shape[1:])))
    errstate = np.geterr()  # the caller's floating-point error handling, in every thread

    def block(i: int) -> bool:
        part = list(views)
        for j in arrays_only:
            b = part[j] = views[j][i : i + rows]
            if not _in_range(b):
                return False
        with np.errstate(**errstate):
            res = f(*part, *extra)
        out[:, i : i + rows] = res.T if res.ndim == 2 else np.moveaxis(res, -1, 0)
        return True

    starts = range(0, shape[0], rows)
    pool = _pool() if len(starts) > 1 else None
    return all(pool.map(block, starts)) if pool is not None else all(block(i) for i in starts)


@cache
def _threads() -> int:
    try:
        n = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not on Linux
        n = os.cpu_count() or 1
    return max(1, min(n, 8))


_POOL: list = []


def _pool():
    """Threads for the blocks of the closed form (NumPy releases the GIL in its loops);
    None on a one-core machine.  Blocks are independent, so the result does not depend
    on the number of threads."""
    if _threads() < 2:
        return None
    if not _POOL:
        from concurrent.futures import ThreadPoolExecutor

        _POOL.append(ThreadPoolExecutor(_threads(), thread_name_prefix="qcar_sym-rms"))
    return _POOL[0]


# a forked child inherits the pool object but not its threads: it starts a pool of its own
if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_POOL.clear)


def _eigenbasis_rms(m, vals: list, q: float, speed, tracks: str, names, g: float) -> np.ndarray:
    """:func:`rms_batch` by the general route: one batched eigendecomposition of A.

    Notes
    -----
    With ``A = V diag(lam) V^-1``, ``c = Cx V``, ``b_i = V^-1 Bw[:, i]`` and ``D_kl = 1 /
    (lam_k + lam_l)``, the diagonal of ``Cx e^(A d) S_ij Cx^T`` is that of ``-Re c (D *
    outer(e^(lam d) b_i, b_j)) c^T``: the pairs of a track add up into one matrix per
    design, then one small product (no per-pair einsum, no inverse).  Designs
    go in blocks of :data:`_BLOCK` (the temporaries stay in cache).
    """
    mats = KM.matrices(m)
    rows = KM.output_rows(m, names)
    values = dict(zip(m.parameter_names, vals, strict=True))
    groups = contact_groups(m, {k: float(v[0]) for k, v in values.items()}, float(speed), tracks)
    N = vals[0].shape[0]
    out = np.empty((N, len(names)))
    for s in range(0, N, _BLOCK):
        part = [v[s : s + _BLOCK] for v in vals]
        out[s : s + _BLOCK] = _variance_block(m, mats, rows, part, groups, float(speed), g)
    out *= q
    infinite = np.isinf(out)
    np.clip(out, 0.0, None, out=out)
    np.sqrt(out, out=out)
    out[infinite] = np.inf
    return out


#: Designs per block of :func:`rms_batch` (its temporaries stay in cache).
_BLOCK = 1024


def _mass_inverse_times(Mm: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``M^-1 X``; a diagonal M (every model's lumped masses) by one product per row."""
    n = Mm.shape[-1]
    d = Mm.reshape(Mm.shape[0], n * n)[:, :: n + 1]
    if np.count_nonzero(Mm) == np.count_nonzero(d):
        # the same numbers as inv(M) @ X: each row of X times the one non-zero 1 / m_i
        return X * (1.0 / d)[:, :, None]
    return np.linalg.inv(Mm) @ X


def _variance_block(m, mats, rows, vals, groups, speed, g) -> np.ndarray:
    """Variance / q of one block of designs (inf where infinite)."""
    Mm, Cm, Km, Fm, Gk, Gc = mats(*vals)
    R = rows(*vals, g)
    N, n = Mm.shape[0], Mm.shape[1]
    MX = _mass_inverse_times(Mm, np.concatenate([Km, Cm, Gc], axis=2))  # M^-1 [K C Gc]
    # A in Fortran order (the layout LAPACK reads: no transposing copy in eig)
    A = np.empty((N, 2 * n, 2 * n)).transpose(0, 2, 1)
    A[:, :n, :n] = 0.0
    A[:, :n, n:] = np.eye(n)
    np.negative(MX[:, :, : 2 * n], out=A[:, n:, :])
    Q = np.linalg.solve(Km, Gk)
    CaX = np.ascontiguousarray(R["Ca"]) @ MX  # Ca M^-1 [K C Gc]
    no = CaX.shape[1]
    Cx = np.empty((N, no, 2 * n))
    Cx[:, :, :n] = R["Cq"]
    Cx[:, :, n:] = R["Cv"]
    Cx -= CaX[:, :, : 2 * n]
    Dw = R["Drd"] + CaX[:, :, 2 * n :]
    Er = R["Cq"] @ Q + R["Dr"]
    lam, V = np.linalg.eig(A)
    if np.any(lam.real >= 0):
        raise InputError("a design is not asymptotically stable (zero damping?): an RMS needs damping > 0")
    Bw = np.empty((N, 2 * n, Gk.shape[2]), dtype=complex)
    Bw[:, :n] = -Q
    Bw[:, n:] = MX[:, :, 2 * n :]
    Bt = np.linalg.solve(V, Bw)  # V^-1 Bw: (N, 2n, m_r)
    ct = _real_times(Cx, V)  # Cx V: (N, no, 2n)
    D = lam[:, :, None] + lam[:, None, :]
    np.reciprocal(D, out=D)
    values = dict(zip(m.parameter_names, vals, strict=True))
    xs = np.stack([sum(f * values[p] for p, f in r.position) + 0 * vals[0] for r in m.roads], axis=1)
    front = xs.max(axis=1, keepdims=True)
    tau_all = (front - xs) / speed
    var = np.zeros((N, no))
    infinite = np.any(Dw != 0, axis=2)
    for idx, _ in groups:
        tau = tau_all[:, idx]
        bt = [Bt[:, :, i] for i in idx]  # (N, 2n) per contact
        # P = D * sum over pairs (a <= b) of weight * (bt_a e^(lam d)) bt_b^T; var -= Re ct P ct^T
        P = np.zeros_like(D)
        E = {}  # (a, b) -> e^(lam |tau_b - tau_a|)
        for a in range(len(idx)):
            P += bt[a][:, :, None] * bt[a][:, None, :]
            for b in range(a + 1, len(idx)):
                d = tau[:, b] - tau[:, a]  # may be negative for some designs: use the transpose
                e = E[a, b] = np.exp(lam * np.abs(d)[:, None])
                fwd = (d >= 0)[:, None]
                u = 2 * e * np.where(fwd, bt[a], bt[b])
                P += u[:, :, None] * np.where(fwd, bt[b], bt[a])[:, None, :]
        P *= D
        var -= _re_sum(ct @ P, ct)
        er = Er[:, :, idx]
        total = er.sum(axis=2)
        scale = np.abs(er).sum(axis=2)
        infinite |= (np.abs(total) > 1e-9 * scale) & (np.abs(total) > 1e-12)
        if np.any(er != 0):
            for b in range(len(idx)):
                F = np.zeros_like(lam)  # Cov(x, r(t) - r(t - tau_b)) / q in the eigenbasis
                for a in range(len(idx)):
                    pos = tau[:, b] - tau[:, a] > 0
                    if a == b or not np.any(pos):
                        continue
                    f = np.where(pos[:, None], (E[min(a, b), max(a, b)] - 1) / lam, 0)
                    F += bt[a] * f
                var -= 2 * er[:, :, b] * _re_sum(ct, F[:, None, :])
                var += er[:, :, b] * np.einsum("noj,nj->no", er, np.minimum(tau[:, [b]], tau))
    var[infinite] = np.inf
    return var


def _real_times(X: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """``X @ Z`` for real X and complex Z: one real product on Z's (re, im) pairs."""
    return (X @ Z.view(float)).view(complex)


def _re_sum(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``Re sum_k x y`` over the last axis, without the imaginary half of the products."""
    return np.einsum("...k,...k->...", x.real, y.real) - np.einsum("...k,...k->...", x.imag, y.imag)


def rms_by_quadrature(
    vehicle: Vehicle,
    q: float,
    speed: float,
    tracks: str = "independent",
    outputs=None,
    g: float = GRAVITY,
    w_max: float = 2e4,
    n: int = 100_001,
) -> dict[str, float]:
    """Cross-check: ``sigma^2 = (q / pi) int_0^inf sum_tracks |sum_j H_j(jw) e^(-jw tau_j)|^2 / w^2 dw``.

    ``H_j`` from the Laplace matrix (:meth:`qcar_sym.analysis.lti.LinearModel.frequency_responses`);
    Simpson's rule on a grid log-spaced below 1 rad/s, ``n`` points up to ``w_max`` and
    a dense patch of +/- 30 half-widths around each resonance, plus the tail beyond
    ``w_max`` where H is constant.  About 1e-6 relative; only for finite outputs.

    Parameters
    ----------
    vehicle : Vehicle
    q : float
        White road-velocity intensity [m^2/s].
    speed : float
        Forward speed [m/s].
    tracks : str
        ``"independent"`` or ``"correlated"``.
    outputs : sequence of str, optional
        Output names (default: the model's RMS outputs).
    g : float
        Gravity [m/s^2].
    w_max : float
        Upper end of the grid [rad/s].
    n : int
        Number of grid points up to ``w_max``.
    """
    from scipy.integrate import simpson

    lm: LinearModel = linear_model(vehicle, g)
    m = vehicle.model
    names = m.rms_outputs if outputs is None else tuple(outputs)
    patches = [abs(p.imag) + abs(p.real) * np.linspace(-30, 30, 1201) for p in lm.poles if p.imag > 0]
    w = np.concatenate([np.geomspace(1e-6, 1.0, 2001), np.linspace(1.0, w_max, n), *patches])
    w = np.unique(w[(w >= 1e-6) & (w <= w_max)])
    H = lm.frequency_responses(names, m.road_names, w)  # (nw, no, nr)
    total = np.zeros((w.size, len(names)))
    for idx, tau in contact_groups(m, vehicle.as_dict(), speed, tracks):
        phase = np.exp(-1j * w[:, None] * np.asarray(tau)[None, :])  # (nw, len(idx))
        h = np.einsum("wok,wk->wo", H[:, :, idx], phase)
        total += np.abs(h) ** 2 / w[:, None] ** 2
    tail = total[-1] * w[-1]  # int_{w_max}^inf C / w^2 dw
    var = q / math.pi * (simpson(total, x=w, axis=0) + tail)
    return {k: float(math.sqrt(v)) for k, v in zip(names, var, strict=True)}
