"""Stationary RMS responses of a car on a random road (sec. 10, eq. 29-31), and checks.

:func:`rms` / :func:`rms_batch` evaluate the lambdified exact (Lyapunov) or printed
(eq. 29-31) formulas.  Three independent numerical checks of the exact values:
:func:`rms_by_quadrature` (``scipy.integrate`` of ``|H(jw)|^2`` times the road PSD),
:func:`rms_by_control` (``control.norm(sys, 2)``) and :func:`rms_by_simulation`
(time-domain response to synthesised road profiles).  SI units; the road enters
through the white-velocity intensity q = pi R V (:mod:`qcar_sym.road.psd`).
"""

from __future__ import annotations

import math
import os
from functools import cache

import numpy as np

from qcar_sym.analysis import linear
from qcar_sym.analysis.lti import linear_model
from qcar_sym.errors import InputError, UnknownName
from qcar_sym.models.params import QuarterCar, check_arrays
from qcar_sym.models.quarter_names import RMS_OUTPUTS
from qcar_sym.models.symbols import GRAVITY as _G
from qcar_sym.models.symbols import PARAMETERS
from qcar_sym.road import psd as road

__all__ = [
    "GRAVITY",
    "JSON_KEYS",
    "RMS_OUTPUTS",
    "intensity",
    "rms",
    "rms_batch",
    "rms_by_control",
    "rms_by_quadrature",
    "rms_by_simulation",
    "rms_json",
]

#: Gravity [m/s^2] for the static weight (m1 + m2) g: :data:`qcar_sym.models.symbols.GRAVITY`.
GRAVITY = _G
#: JSON key of each RMS output (``analyse --json``), units in the name.
JSON_KEYS = {
    "body_acc": "body_acc_m_s2",
    "suspension_travel": "suspension_travel_m",
    "tyre_load_ratio": "tyre_load_ratio",
}
_TF = {
    "body_acc": "body_acc/zr",
    "suspension_travel": "suspension_travel/zr",
    "tyre_load_ratio": "tyre_force/zr",
}


def intensity(speed: float, road_coefficient: float | None = None, gq_n0=None) -> float:
    """White road-velocity intensity q = pi R V [m^2/s] from R [m] or from Gq(n0) [m^3].

    Exactly one of ``road_coefficient`` and ``gq_n0`` must be given; ``speed`` V [m/s] > 0.
    (The paper's road, R = 6.5e-6 m at V = 40 m/s, is
    :func:`qcar_sym.paper.printed_rms.paper_intensity`.)
    """
    if (road_coefficient is None) == (gq_n0 is None):
        raise InputError("give exactly one of road_coefficient R or gq_n0 (an ISO 8608 class)")
    if gq_n0 is not None:
        return road.velocity_intensity(gq_n0, speed)
    return road.velocity_intensity(road.gq_from_coefficient(road_coefficient), speed)


def _check_q(q) -> np.ndarray:
    a = np.asarray(q, dtype=float)
    if np.any(~np.isfinite(a) | (a <= 0)):
        raise InputError("road intensity q is out of range: q = pi R V must be > 0 m^2/s, finite")
    return a


#: Designs per block of :func:`rms_batch`: a block's inputs and the kernel's temporaries
#: stay in cache, and the extra memory of a call is its result plus a few blocks.
_BLOCK = 131072
_MIN, _MAX = np.minimum.reduce, np.maximum.reduce
_MAX_BITS = np.float64(np.finfo(np.float64).max).view(np.uint64)  # 0x7FEFFFFFFFFFFFFF


def _output_names(outputs) -> tuple[str, ...]:
    """``outputs`` as a tuple of distinct names of :data:`RMS_OUTPUTS` (default all three)."""
    if outputs is None:
        return RMS_OUTPUTS
    names = (outputs,) if isinstance(outputs, str) else tuple(outputs)
    valid = ", ".join(RMS_OUTPUTS)
    if not names:
        raise InputError(f"outputs is empty: outputs must name one or more of {valid}")
    for n in names:
        if n not in RMS_OUTPUTS:
            raise UnknownName(f"outputs: unknown RMS output {n!r}; allowed: {valid}")
    if len(set(names)) != len(names):
        raise InputError(f"outputs {list(names)} repeats a name: give each of {valid} at most once")
    return names


def _raise_first_error(arrays, q) -> None:
    """Raise the error of the first bad input, in the order and words of the checks
    (:func:`~qcar_sym.models.params.check_arrays`, then damping, then q).  Only called once a
    block has failed the fast check, so its temporaries do not matter."""
    check_arrays(**dict(zip(PARAMETERS, arrays, strict=True)))
    if np.any(arrays[2] <= 0):
        raise InputError("cs = 0 is out of range: an RMS needs damping, cs must be > 0 N s/m")
    _check_q(q)
    raise AssertionError("a block failed the range check but no input is out of range")  # pragma: no cover


def _in_range(a: np.ndarray) -> bool:
    """All of ``a`` finite and > 0, by two reductions (no copies, no temporaries).

    ``min > 0`` fails on NaN (``min`` propagates it), zeros and negatives; the largest
    bit pattern (the float64 bits read as uint64, a view) is at most that of the largest
    finite float unless some value is +-inf, NaN or has its sign bit set.  An integer
    ``max`` is faster than a float one, which handles NaN.
    """
    return a.size == 0 or bool(_MIN(a, axis=None) > 0.0 and _MAX(a.view(np.uint64), axis=None) <= _MAX_BITS)


def rms_batch(
    m1, m2, cs, k1, k2, q, variant: str = "exact", g: float = GRAVITY, *, outputs=None
) -> np.ndarray:
    """RMS responses of many designs in one call (eq. 29-31 or the exact Lyapunov values).

    Parameters
    ----------
    m1, m2, cs, k1, k2 : float or array_like
        The parameters (SI), broadcast together with ``q``; ``cs`` must be > 0 (without
        damping the response to white road velocity has no stationary variance), the
        others > 0, all finite.
    q : float or array_like
        White road-velocity intensity pi R V [m^2/s], > 0.
    variant : {"exact", "paper"}
        The exact (Lyapunov) values or eq. 29-31 as printed.
    g : float
        Gravity [m/s^2] of the static weight in the tyre-load ratio.
    outputs : sequence of str or str, optional
        Names from :data:`RMS_OUTPUTS` (default all three, in that order); only those are
        computed.  A single name gives shape ``(..., 1)``.

    Returns
    -------
    numpy.ndarray
        Shape ``broadcast_shape + (len(outputs),)``, columns in the order of ``outputs``.

    Raises
    ------
    InputError
        An unknown or repeated output name, an unknown variant, or an input out of range
        (the message names the first offending field and its allowed range).

    Notes
    -----
    Each input is validated once, block by block (:data:`_BLOCK` designs) together with
    the evaluation, by two reductions per block (no copies, no temporaries); float64
    arrays are used as given, not copied.  The extra memory of a call is its result plus
    a few blocks.

    Examples
    --------
    >>> from qcar_sym.analysis.rms import intensity, rms_batch
    >>> v = rms_batch([200.0, 250.0], 33.0, 1600.0, 9000.0, 2e5, intensity(40.0, road_coefficient=6.5e-6), outputs=["body_acc"])
    >>> v.shape, [round(float(x), 4) for x in v[:, 0]]
    ((2, 1), [1.8406, 1.4781])
    """
    from qcar_sym.kernels.rms import rms as kernel

    names = _output_names(outputs)
    f = kernel(variant, names)
    arrays = [np.asarray(a, dtype=float) for a in (m1, m2, cs, k1, k2)]
    qa = np.asarray(q, dtype=float)
    inputs = [*arrays, qa]
    try:
        shape = np.broadcast_shapes(*(a.shape for a in inputs))
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip((*PARAMETERS, "q"), inputs, strict=True))
        raise InputError(f"the inputs do not broadcast together: {shapes}") from None
    scalars = [a.ndim == 0 for a in inputs]
    if not all(_in_range(a) for a, s in zip(inputs, scalars, strict=True) if s):
        _raise_first_error(arrays, qa)
    if not shape:
        return f(*inputs, g)
    views = [
        a if s or a.shape == shape else np.broadcast_to(a, shape)
        for a, s in zip(inputs, scalars, strict=True)
    ]
    arrays_only = [i for i, s in enumerate(scalars) if not s]
    out = np.empty((len(names), *shape))
    if out.size == 0:  # nothing to evaluate, but every given value is still checked
        if not all(_in_range(a) for a in inputs):
            _raise_first_error(arrays, qa)
        return np.moveaxis(out, 0, -1)
    rows = max(1, _BLOCK // max(1, math.prod(shape[1:])))
    errstate = np.geterr()  # the caller's floating-point error handling, in every thread

    def block(i: int) -> bool:
        # validate and evaluate rows i .. i + rows; False (nothing written) if out of range
        part = list(views)
        for j in arrays_only:
            b = part[j] = views[j][i : i + rows]
            if not _in_range(b):
                return False
        with np.errstate(**errstate):
            res = f(*part, g)
        out[:, i : i + rows] = res.T if res.ndim == 2 else np.moveaxis(res, -1, 0)
        return True

    starts = range(0, shape[0], rows)
    pool = _pool() if len(starts) > 1 else None
    ok = all(pool.map(block, starts)) if pool is not None else all(block(i) for i in starts)
    if not ok:
        _raise_first_error(arrays, qa)
    return np.moveaxis(out, 0, -1)


@cache
def _threads() -> int:
    try:
        n = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not on Linux
        n = os.cpu_count() or 1
    return max(1, min(n, 8))


_POOL: list = []


def _pool():
    """Threads for the blocks of :func:`rms_batch` (NumPy releases the GIL in its loops);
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


def rms(
    car: QuarterCar,
    q: float,
    variant: str = "exact",
    g: float = GRAVITY,
    *,
    outputs=None,
) -> dict[str, float]:
    """``{output: RMS}`` of one car at intensity q [m^2/s].

    Parameters
    ----------
    car : QuarterCar
        The design.
    q : float
        White road-velocity intensity pi R V [m^2/s], > 0.
    variant : {"exact", "paper"}
        The exact values or eq. 29-31 as printed.
    g : float
        Gravity [m/s^2].
    outputs : sequence of str or str, optional
        Names from :data:`RMS_OUTPUTS` (default all three); only those are computed.

    Returns
    -------
    dict
        ``{name: value}`` in the order of ``outputs``.

    Examples
    --------
    >>> from qcar_sym import QuarterCar
    >>> from qcar_sym.analysis.rms import rms
    >>> q = intensity(40.0, road_coefficient=6.5e-6)  # the paper's road
    >>> {k: round(v, 5) for k, v in rms(QuarterCar.paper(), q, outputs="suspension_travel").items()}
    {'suspension_travel': 0.00771}
    """
    names = _output_names(outputs)
    vals = rms_batch(*car.as_tuple(), q, variant=variant, g=g, outputs=names)
    return {n: float(v) for n, v in zip(names, vals, strict=True)}


def rms_json(car: QuarterCar, q: float, g: float = GRAVITY) -> dict[str, dict[str, float]]:
    """``{"exact": {...}, "paper": {...}}`` with the keys of :data:`JSON_KEYS`."""
    return {v: {JSON_KEYS[n]: x for n, x in rms(car, q, variant=v, g=g).items()} for v in ("exact", "paper")}


def _scale(name: str, car: QuarterCar, g: float) -> float:
    return 1.0 / ((car.m1 + car.m2) * g) if name == "tyre_load_ratio" else 1.0


def _positive_damping(car: QuarterCar) -> None:
    if car.cs <= 0:
        raise InputError("cs = 0 is out of range: an RMS needs damping, cs must be > 0 N s/m")


def rms_by_quadrature(
    car: QuarterCar, q: float, g: float = GRAVITY, w_max: float = np.inf
) -> dict[str, float]:
    """RMS from ``sigma^2 = (q / pi) int_0^w_max |H(jw) / (jw)|^2 dw`` (``scipy.integrate.quad``).

    ``w_max`` [rad/s] (default infinity) gives the band-limited RMS, e.g. ``pi fs`` for a
    road sampled at fs.

    H is the transfer function from road elevation to the output (:mod:`qcar_sym.analysis.linear`),
    so ``H / (jw)`` is the one from road velocity, whose two-sided PSD is q / (2 pi).
    """
    from scipy.integrate import quad

    _positive_damping(car)
    out = {}
    poles = linear_model(car).poles
    for name in RMS_OUTPUTS:
        num, den = linear.transfer_function(car, _TF[name])
        num = np.trim_zeros(num, "f")
        gain = _scale(name, car, g) * num[0] / den[0]
        zeros = np.roots(num)

        # factored form: accurate near lightly damped resonances, where polyval cancels
        def f(w, gain=gain, zeros=zeros):
            s = 1j * w
            return abs(gain * np.prod(s - zeros) / np.prod(s - poles) / s) ** 2

        edges = [e for e in _quadrature_edges(car) if e < w_max]
        total = sum(
            quad(f, a, b, limit=200, epsabs=0, epsrel=1e-10)[0]
            for a, b in zip(edges[:-1], edges[1:], strict=True)
        )
        total += quad(f, edges[-1], w_max, limit=200, epsabs=0, epsrel=1e-10)[0]
        out[name] = math.sqrt(q / math.pi * total)
    return out


def _quadrature_edges(car: QuarterCar) -> list[float]:
    """Break points around each resonance: damped frequency +- geometric multiples of its half-width."""
    pts = {0.0}
    for p in linear_model(car).poles:
        wd, hw = abs(p.imag), abs(p.real)
        if wd == 0:
            pts.update({hw / 10, hw, 10 * hw})
            continue
        k = hw * np.geomspace(1, 1e8, 17)  # offsets hw .. 1e8 hw, 3 per decade
        pts.update(wd + k[k < 10 * wd])
        pts.update(wd - k[k < wd])
        pts.add(wd)
    return sorted(x for x in pts if x >= 0)


def rms_by_control(car: QuarterCar, q: float, g: float = GRAVITY) -> dict[str, float]:
    """RMS from ``sqrt(q) * control.norm(sys, 2)`` of the road-velocity-to-output system."""
    import control

    _positive_damping(car)
    A, B = linear.state_space(car)
    # state (zk - zr, zp - zr, zk', zp') driven by zr': A unchanged, b = (-1, -1, 0, 0)
    b = np.array([[-1.0], [-1.0], [0.0], [0.0]])
    out = {}
    for name, key in (("body_acc", "body_acc"), ("suspension_travel", "suspension_travel")):
        C, _ = _output_row(car, key)
        out[name] = math.sqrt(q) * float(control.norm(control.ss(A, b, C, 0.0), p=2))
    C = car.k2 * np.array([[0.0, -1.0, 0.0, 0.0]]) * _scale("tyre_load_ratio", car, g)
    out["tyre_load_ratio"] = math.sqrt(q) * float(control.norm(control.ss(A, b, C, 0.0), p=2))
    return {n: out[n] for n in RMS_OUTPUTS}


def _output_row(car: QuarterCar, key: str):
    from qcar_sym import kernels

    return kernels.output_matrices(key)(*car.as_tuple())


def rms_by_simulation(
    car: QuarterCar,
    gq_n0: float,
    speed: float,
    rng: np.random.Generator,
    *,
    runs: int = 8,
    duration: float = 200.0,
    fs: float = 400.0,
    g: float = GRAVITY,
) -> dict[str, tuple[float, float]]:
    """RMS of time-domain responses to ``runs`` synthesised road profiles, with standard error.

    Each run synthesises a Gaussian profile of eq. 28 (``road.synthesise_profile`` with
    ``gaussian=True``, spatial band from
    ``1 / (V duration)`` to the Nyquist frequency, so only frequencies the sample can hold
    are cut), simulates the car with ``scipy.signal.lsim`` over two periods of the
    (periodic) profile and keeps the second, stationary one.  Returns
    ``{output: (rms, standard error of the rms)}``; the error is the spread of the runs
    over sqrt(runs) (delta method: ``se(var) / (2 rms)``).  The road holds no
    frequency above fs/2, so the estimate is of the band-limited variance: the exact
    value minus ``(q / pi) int_{pi fs}^inf |H / (jw)|^2 dw`` (about
    ``q k2^2 / (pi^2 fs)`` for the tyre force, whose H tends to k2).
    """
    from scipy import signal

    _positive_damping(car)
    if int(runs) < 2:
        raise InputError(f"runs = {runs!r} is out of range: runs must be >= 2 (for an error estimate)")
    A, B = linear.state_space(car)
    rows = []
    for name in RMS_OUTPUTS:
        key = "tyre_force" if name == "tyre_load_ratio" else name
        C, Dm = _output_row(car, key)
        c = _scale(name, car, g)
        rows.append((C * c, Dm[:, [1]] * c))
    Cs = np.vstack([r[0] for r in rows])
    Ds = np.vstack([r[1] for r in rows])
    sys = signal.StateSpace(A, B[:, [1]], Cs, Ds)
    band = (1.0 / (speed * duration), 0.5 * fs / speed)
    var = np.empty((int(runs), len(RMS_OUTPUTS)))
    for i in range(int(runs)):
        t, zr = road.synthesise_profile(gq_n0, speed, duration, fs, rng, band=band, gaussian=True)
        n = t.size
        tt = np.arange(2 * n) / fs
        _, y, _ = signal.lsim(sys, np.concatenate([zr, zr]), tt)
        var[i] = np.var(y[n:], axis=0)
    mean = var.mean(axis=0)
    se_var = var.std(axis=0, ddof=1) / math.sqrt(runs)
    sig = np.sqrt(mean)
    return {n: (float(s), float(e / (2 * s))) for n, s, e in zip(RMS_OUTPUTS, sig, se_var, strict=True)}
