"""Term-by-term comparison of the printed eq. 29-31 with the exact variances (sec. 10).

Both sides are written per unit road-velocity intensity (the bracket multiplying
``pi R V``), split into additive terms, and each term gets its dimension
(:func:`qcar_sym.formula.dimensions.dimension`, the one dimension engine).  SymPy only,
but for three numerical cross-checks of the exact values of the quarter car (notebook 06):
:func:`rms_by_quadrature` (``scipy.integrate`` of ``|H(jw)|^2`` times the road PSD),
:func:`rms_by_control` (``control.norm(sys, 2)``) and :func:`rms_by_simulation`
(time-domain responses to synthesised road profiles).
"""

from __future__ import annotations

import sympy as sp

from qcar_sym.derivation import rms as DR
from qcar_sym.derivation.zero import is_zero
from qcar_sym.diskcache import persistent
from qcar_sym.formula.dimensions import dimension, format_dimension
from qcar_sym.paper import printed_rms as paper_rms
from qcar_sym.paper.printed_rms import EQUATION

__all__ = [
    "EQUATION",
    "compare",
    "exact_bracket",
    "printed_over_exact",
    "rms_by_control",
    "rms_by_quadrature",
    "rms_by_simulation",
]

#: Files of this comparison (they join the disk-cache key of its results).
_SOURCES = ("paper/rms_compare.py", "formula/dimensions.py")


def exact_bracket(name: str) -> sp.Expr:
    """Exact ``variance / q`` in the form of the printed bracket (tyre force over (m1 + m2)).

    Parameters
    ----------
    name : str
        RMS output name.
    """
    m1, m2 = sp.symbols("m1 m2", positive=True)
    v = DR.unit_variance(name)
    if name == "tyre_load_ratio":  # the paper's bracket is Var(F)/((m1 + m2)^2 q): no g
        v = v / (m1 + m2) ** 2
    return v


def _terms(expr: sp.Expr) -> list[sp.Expr]:
    return list(sp.Add.make_args(sp.expand(expr, deep=False)))


@persistent(sources=_SOURCES)
def compare(name: str) -> list[dict]:
    """Rows ``{"side", "term", "dimension", "in_other"}`` for the printed and the exact bracket.

    ``in_other`` tells whether the term appears unchanged on the other side.  Exact terms
    come from the partial-fraction form in the parameters of :func:`exact_bracket`.

    Parameters
    ----------
    name : str
        RMS output name.
    """
    printed = _terms(paper_rms.bracket(EQUATION[name]))
    exact = _terms(sp.apart(exact_bracket(name), sp.Symbol("cs", positive=True)))
    if name == "tyre_load_ratio":
        exact = _split_tyre(exact_bracket(name))
    rows = []
    for side, mine, other in (("paper", printed, exact), ("exact", exact, printed)):
        for term in mine:
            rows.append(
                {
                    "side": side,
                    "term": term,
                    "dimension": format_dimension(dimension(term)),
                    "in_other": any(is_zero(term - o) for o in other),
                }
            )
    return rows


def _split_tyre(expr: sp.Expr) -> list[sp.Expr]:
    """The exact tyre bracket in the paper's four-term layout (checked to sum to it)."""
    m1, m2, cs, k1, k2 = (sp.Symbol(n, positive=True) for n in ("m1", "m2", "cs", "k1", "k2"))
    terms = [
        k2**2 * m2 / (2 * cs * (m1 + m2) ** 2),
        (m1 + m2) * k1**2 / (2 * m1**2 * cs),
        -k2 * k1 * m2 / (cs * m1 * (m1 + m2)),
        cs * k2 / (2 * m1**2),
    ]
    if not is_zero(sum(terms) - expr):
        raise AssertionError("the four-term layout of the exact tyre-load variance does not add up")
    return terms


@persistent(sources=_SOURCES)
def printed_over_exact(name: str) -> sp.Expr:
    """``printed bracket / exact bracket`` of one RMS output, simplified.

    Parameters
    ----------
    name : str
        RMS output name.
    """
    return sp.simplify(paper_rms.bracket(EQUATION[name]) / exact_bracket(name))


# --- three numerical cross-checks of the exact values (notebook 06) --------------------

#: Transfer function from road elevation of each RMS output (the tyre load before / (m1 + m2) g).
_TF = {
    "body_acc": "body_acc/zr",
    "suspension_travel": "suspension_travel/zr",
    "tyre_load_ratio": "tyre_force/zr",
}


def _scale(name: str, car, g: float) -> float:
    return 1.0 / ((car.m1 + car.m2) * g) if name == "tyre_load_ratio" else 1.0


def _positive_damping(car) -> None:
    from qcar_sym.errors import InputError

    if car.cs <= 0:
        raise InputError("cs = 0 is out of range: an RMS needs damping, cs must be > 0 N s/m")


def rms_by_quadrature(car, q: float, g: float | None = None, w_max: float = float("inf")) -> dict[str, float]:
    """RMS from ``sigma^2 = (q / pi) int_0^w_max |H(jw) / (jw)|^2 dw`` (``scipy.integrate.quad``).

    H is the transfer function from road elevation to the output
    (:meth:`qcar_sym.analysis.lti.LinearModel.transfer_function`), so ``H / (jw)`` is the
    one from road velocity, whose two-sided PSD is q / (2 pi).

    Parameters
    ----------
    car : QuarterCar
        The design (SI), cs > 0.
    q : float
        White road-velocity intensity [m^2/s].
    g : float, optional
        Gravity [m/s^2] (default :data:`qcar_sym.models.symbols.GRAVITY`).
    w_max : float
        Upper limit [rad/s] (default infinity): ``pi fs`` gives the RMS a road sampled at fs holds.

    Examples
    --------
    >>> from qcar_sym.models.params import QuarterCar
    >>> round(rms_by_quadrature(QuarterCar.paper(), 8.168e-4)["body_acc"], 4)
    1.8406
    """
    import math

    import numpy as np
    from scipy.integrate import quad

    from qcar_sym.analysis.lti import linear_model
    from qcar_sym.models.symbols import GRAVITY

    _positive_damping(car)
    g = GRAVITY if g is None else g
    lm = linear_model(car)
    out = {}
    for name, key in _TF.items():
        num, den = lm.transfer_function(key)
        gain = _scale(name, car, g) * num[0] / den[0]
        zeros = np.roots(num)

        # factored form: accurate near lightly damped resonances, where polyval cancels
        def f(w, gain=gain, zeros=zeros):
            s = 1j * w
            return abs(gain * np.prod(s - zeros) / np.prod(s - lm.poles) / s) ** 2

        edges = [e for e in _quadrature_edges(lm.poles) if e < w_max]
        total = sum(
            quad(f, a, b, limit=200, epsabs=0, epsrel=1e-10)[0]
            for a, b in zip(edges[:-1], edges[1:], strict=True)
        )
        total += quad(f, edges[-1], w_max, limit=200, epsabs=0, epsrel=1e-10)[0]
        out[name] = math.sqrt(q / math.pi * total)
    return out


def _quadrature_edges(poles) -> list[float]:
    """Break points around each resonance: damped frequency +- geometric multiples of its half-width."""
    import numpy as np

    pts = {0.0}
    for p in poles:
        wd, hw = abs(p.imag), abs(p.real)
        if wd == 0:
            pts.update({hw / 10, hw, 10 * hw})
            continue
        k = hw * np.geomspace(1, 1e8, 17)  # offsets hw .. 1e8 hw, 3 per decade
        pts.update(wd + k[k < 10 * wd])
        pts.update(wd - k[k < wd])
        pts.add(wd)
    return sorted(x for x in pts if x >= 0)


def _output_rows(car, g: float):
    """``(C, D_r)`` of the three RMS outputs in the paper's coordinates, scaled (tyre load / weight)."""
    import numpy as np

    from qcar_sym.paper import routes

    C, D = routes.output_matrices(car, ["body_acc", "suspension_travel", "tyre_force"])
    s = np.array([[_scale(n, car, g)] for n in _TF])
    return C * s, D[:, [1]] * s


def rms_by_control(car, q: float, g: float | None = None) -> dict[str, float]:
    """RMS from ``sqrt(q) * control.norm(sys, 2)`` of the road-velocity-to-output system.

    Parameters
    ----------
    car : QuarterCar
        The design (SI), cs > 0.
    q : float
        White road-velocity intensity [m^2/s].
    g : float, optional
        Gravity [m/s^2].

    Examples
    --------
    >>> from qcar_sym.models.params import QuarterCar
    >>> round(rms_by_control(QuarterCar.paper(), 8.168e-4)["body_acc"], 4)
    1.8406
    """
    import math

    import control
    import numpy as np

    from qcar_sym.models.symbols import GRAVITY
    from qcar_sym.paper import routes

    _positive_damping(car)
    A, _ = routes.state_space(car)
    # state (zk - zr, zp - zr, zk', zp') driven by zr': A unchanged, b = (-1, -1, 0, 0)
    b = np.array([[-1.0], [-1.0], [0.0], [0.0]])
    C, _ = _output_rows(car, GRAVITY if g is None else g)
    return {
        n: math.sqrt(q) * float(control.norm(control.ss(A, b, C[[i]], 0.0), p=2)) for i, n in enumerate(_TF)
    }


def rms_by_simulation(
    car,
    gq_n0: float,
    speed: float,
    rng,
    *,
    runs: int = 8,
    duration: float = 200.0,
    fs: float = 400.0,
    g: float | None = None,
) -> dict[str, tuple[float, float]]:
    """RMS of time-domain responses to ``runs`` synthesised road profiles, with standard error.

    Each run synthesises a Gaussian profile of eq. 28 (``road.synthesise_profile`` with
    ``gaussian=True``, spatial band from ``1 / (V duration)`` to the Nyquist frequency),
    simulates the car with ``scipy.signal.lsim`` over two periods of the (periodic)
    profile and keeps the second, stationary one.  The error is the spread of the runs
    over sqrt(runs) (delta method: ``se(var) / (2 rms)``).  The road holds no frequency
    above fs/2, so this estimates the band-limited variance (:func:`rms_by_quadrature`
    with ``w_max = pi fs``).

    Parameters
    ----------
    car : QuarterCar
        The design (SI), cs > 0.
    gq_n0 : float
        Road roughness Gq(n0) [m^3] (eq. 28).
    speed : float
        Vehicle speed [m/s].
    rng : numpy.random.Generator
        Source of the road profiles.
    runs : int
        Number of profiles, >= 2.
    duration : float
        Length of one profile [s].
    fs : float
        Sampling frequency [Hz].
    g : float, optional
        Gravity [m/s^2].

    Examples
    --------
    >>> import numpy as np
    >>> from qcar_sym.models.params import QuarterCar
    >>> r = rms_by_simulation(QuarterCar.paper(), 1e-6, 20.0, np.random.default_rng(1), runs=2, duration=20.0)
    >>> sorted(r)
    ['body_acc', 'suspension_travel', 'tyre_load_ratio']
    """
    import math

    import numpy as np
    from scipy import signal

    from qcar_sym.errors import InputError
    from qcar_sym.models.symbols import GRAVITY
    from qcar_sym.paper import routes
    from qcar_sym.road import psd as road

    _positive_damping(car)
    if int(runs) < 2:
        raise InputError(f"runs = {runs!r} is out of range: runs must be >= 2 (for an error estimate)")
    A, B = routes.state_space(car)
    sys = signal.StateSpace(A, B[:, [1]], *_output_rows(car, GRAVITY if g is None else g))
    band = (1.0 / (speed * duration), 0.5 * fs / speed)
    var = np.empty((int(runs), len(_TF)))
    for i in range(int(runs)):
        t, zr = road.synthesise_profile(gq_n0, speed, duration, fs, rng, band=band, gaussian=True)
        n = t.size
        _, y, _ = signal.lsim(sys, np.concatenate([zr, zr]), np.arange(2 * n) / fs)
        var[i] = np.var(y[n:], axis=0)
    sig = np.sqrt(var.mean(axis=0))
    se_var = var.std(axis=0, ddof=1) / math.sqrt(runs)
    return {n: (float(s), float(e / (2 * s))) for n, s, e in zip(_TF, sig, se_var, strict=True)}
