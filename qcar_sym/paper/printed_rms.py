"""What the paper prints in sec. 10-11 and 13 (eq. 28-33, Tab. 3): data only.

Eq. 29-31 are built verbatim, in the paper's own symbols (R irregularity coefficient,
V speed), including their errors, so that notebooks and tests can compare them with
the exact result of :mod:`qcar_sym.derivation.rms` term by term.  Numbers are as
printed (strings, to keep the printed digits).
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

from qcar_sym.diskcache import persistent
from qcar_sym.kernels.rms import register_variant
from qcar_sym.models.symbols import parameter_symbols, sym

if TYPE_CHECKING:
    import sympy as sp

__all__ = [
    "EQ33_BOUNDS",
    "EQ33_LIMITS",
    "EQUATION",
    "JSON_KEYS",
    "PAPER_R",
    "PAPER_SPEED",
    "R",  # noqa: F822 (module __getattr__)
    "SEC11_R",
    "SEC11_SPEED",
    "SEC13_CLAIMS",
    "TAB3",
    "V",  # noqa: F822 (module __getattr__)
    "bracket",
    "paper_intensity",
    "rms",
    "rms_json",
    "gradient",
    "variance_in_q",
]


#: The paper's irregularity coefficient (printed unit m^3) and speed (m/s).
# ``R`` and ``V`` are the symbols of the table, created (with SymPy) on first use.
def __getattr__(name: str):
    if name in ("R", "V"):
        return sym(name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


#: Sec. 11: "40 m/s", "6.5 x 10^-6 m^3".
SEC11_SPEED = "40"
SEC11_R = "6.5e-6"
SEC11_R_UNIT = "m^3"
#: The paper's road as numbers: R [m] (read as the unit the variances need; notebook 06)
#: and V [m/s], the defaults of the CLI and the course.
PAPER_R = float(SEC11_R)
PAPER_SPEED = float(SEC11_SPEED)
#: Sec. 1 on the suspension working space, and the direction of each eq. 33 constraint.
INTRO_SWS = "If the SWS is too small, the sprung mass will strike the un-sprung mass"
EQ33_DIRECTION = {"a": "<=", "b": "<="}
#: Sec. 1 on the dynamic tyre load (the eq. 33 limit a is relative to the static load G).
INTRO_DTL = "If the DTL is greater than the static tire load, the vehicle's tires will bounce off the road"
#: Eq. 33: constraint limits a (on sigma_Fd/G) and b (on sigma_fd), as printed.
EQ33_LIMITS = {"a": "0.5", "b": "0.05"}
#: Eq. 33 bounds as printed (lower, upper), parameter names of the symbol table.
EQ33_BOUNDS = {
    "m1": ("150", "200"),
    "m2": ("32", "40"),
    "k2": ("200000", "220000"),
    "k1": ("8500", "91000"),
    "cs": ("1580", "1861"),
}
#: Tab. 3 as printed (the "sigma" row is labelled sigma_z1 in the table).
TAB3 = {
    "original": {"m1": "200", "m2": "33", "k2": "200000", "k1": "9000", "cs": "1600"},
    "sqp": {
        "initial": "[10 10 10 10 10]",
        "m1": "200.0",
        "m2": "32.0",
        "k2": "200000.0",
        "k1": "9100.0",
        "cs": "1580.0",
        "sigma": "1.2673254442031",
        "count": "52",  # "Optimum found: 52 iterations"
    },
    "ga": {
        "initial": "[10 10 10 10 10]",
        "m1": "199.918612498565",
        "m2": "32.04226032330942",
        "k2": "200305.81925474654",
        "k1": "9099.82776078753",
        "cs": "1591.7473971815848",
        "sigma": "1.26976709377",
        "count": "51",  # "Optimum found: 51 generations"
    },
}
#: Sec. 13: counts and reductions claimed in the conclusions.
SEC13_CLAIMS = {
    "ga_generations": "19",
    "sqp_iterations": "51",
    "body_displacement_peak_reduction": "9%",
    "body_acceleration_peak_reduction": "22%",
    "acceleration_decreases": "the sprung mass (body) acceleration decreases",
    "constraints_satisfied": "The suspension working space and the dynamic tire load satisfy the specified design constraints",
    "speed_road": (
        "different vehicle speed and road irregularity have different requirements on the design variables, "
        "in particular, the un-sprung mass"
    ),
}
#: Sec. 1 and sec. 11 on the cost of the GA.
GA_CLAIMS = {
    "intro": "GAs is characterized by a large number of function evaluations",
    "sec11": "The GA has higher reliability to find the global optimum with minimum number of computational operations",
}


def paper_intensity() -> float:
    """q = pi R V [m^2/s] of the paper's road (R = 6.5e-6 m, V = 40 m/s; sec. 11).

    Examples
    --------
    >>> round(paper_intensity(), 8)
    0.00081681
    """
    from qcar_sym.road.psd import intensity

    return intensity(PAPER_SPEED, road_coefficient=PAPER_R)


@cache
def bracket(eq: int) -> sp.Expr:
    """The bracket ``[...]`` of eq. 29 (= 32), 30 or 31 as printed (multiplies pi R V).

    Parameters
    ----------
    eq : int
        Equation number: 29, 30 or 31.
    """
    m1, m2, cs, k1, k2 = parameter_symbols()
    import sympy as sp

    half = sp.Rational(1, 2)
    if eq in (29, 32):
        return k2 * cs / (2 * m1 ** sp.Rational(3, 2) * k1**half) + (m1 + m2) * k1**2 / (2 * cs * m1**2)
    if eq == 30:
        return (m1 + m2) * (m1 * k1) ** half / (2 * m1 * cs)
    if eq == 31:
        return (
            k2**2 * m2 / (2 * cs * (m1 + m2) ** 2)
            + (m1 + m2) * k1**2 / (2 * m1**2 * cs)
            - k2 * k1 * m2 / (cs * m1 * (m1 + m2))
            + cs * k1 / (2 * m1 * m2)
        )
    raise KeyError(f"no RMS formula eq. {eq}; the paper prints eq. 29, 30, 31 (32 = 29)")


#: Paper equation of each RMS output.
EQUATION = {"body_acc": 29, "suspension_travel": 30, "tyre_load_ratio": 31}


@cache
def variance_in_q(name: str) -> sp.Expr:
    """Printed variance of an RMS output with ``pi R V`` replaced by q (white-velocity intensity).

    Parameters
    ----------
    name : str
        RMS output name.
    """
    from qcar_sym.derivation.rms import q

    if name not in EQUATION:
        raise KeyError(f"unknown RMS output {name!r}; choose one of {', '.join(EQUATION)}")
    return q * bracket(EQUATION[name])


@persistent
def gradient(name: str) -> tuple[sp.Expr, ...]:
    """``d rms / d p`` of the printed formula (eq. 29-31, ``pi R V = q``), p in m1 .. k2.

    Parameters
    ----------
    name : str
        RMS output name.
    """
    from qcar_sym.derivation.rms import gradient_of

    return gradient_of(variance_in_q(name))


# the kernels' RMS variant "paper": eq. 29-31 as printed (its tyre-load formula has no
# 1/g^2, so g is ignored there)
register_variant("paper", variance_in_q, gradient)


#: JSON key of each RMS output (``analyse --json``), units in the name.
JSON_KEYS = {
    "body_acc": "body_acc_m_s2",
    "suspension_travel": "suspension_travel_m",
    "tyre_load_ratio": "tyre_load_ratio",
}


def rms(car, q: float, variant: str = "exact", g: float | None = None, *, outputs=None) -> dict[str, float]:
    """``{output: RMS}`` of one quarter car at intensity q [m^2/s], exact or eq. 29-31 as printed.

    The closed form of :mod:`qcar_sym.kernels.rms` at one design (the fast path of
    :func:`qcar_sym.analysis.road_rms.rms`), evaluated on NumPy scalars.

    Parameters
    ----------
    car : QuarterCar
        The design (SI units).
    q : float
        White road-velocity intensity pi R V [m^2/s], > 0.
    variant : {"exact", "paper"}
        The exact values or eq. 29-31 as printed.
    g : float, optional
        Gravity [m/s^2] (default :data:`qcar_sym.models.symbols.GRAVITY`).
    outputs : sequence of str or str, optional
        Names from :data:`qcar_sym.models.quarter_names.RMS_OUTPUTS` (default all three).

    Examples
    --------
    >>> from qcar_sym.models.params import QuarterCar
    >>> {k: round(v, 5) for k, v in rms(QuarterCar.paper(), paper_intensity(), outputs="suspension_travel").items()}
    {'suspension_travel': 0.00771}
    """
    import math

    import numpy as np

    from qcar_sym.errors import InputError, UnknownName
    from qcar_sym.kernels.rms import rms as kernel
    from qcar_sym.models.quarter_names import RMS_OUTPUTS
    from qcar_sym.models.symbols import GRAVITY

    names = RMS_OUTPUTS if outputs is None else ((outputs,) if isinstance(outputs, str) else tuple(outputs))
    for n in names:
        if n not in RMS_OUTPUTS:
            raise UnknownName(f"outputs: unknown RMS output {n!r}; allowed: {', '.join(RMS_OUTPUTS)}")
    if car.cs <= 0:
        raise InputError("cs = 0 is out of range: an RMS needs damping, cs must be > 0 N s/m")
    if not (math.isfinite(q) and q > 0):
        raise InputError("road intensity q is out of range: q = pi R V must be > 0 m^2/s, finite")
    args = [np.asarray(v, dtype=float) for v in (*car.as_tuple(), q)]
    vals = kernel(variant, names)(*args, GRAVITY if g is None else g)
    return {n: float(v) for n, v in zip(names, vals, strict=True)}


def rms_json(car, q: float, g: float | None = None) -> dict[str, dict[str, float]]:
    """``{"exact": {...}, "paper": {...}}`` of :func:`rms` with the keys of :data:`JSON_KEYS`.

    Parameters
    ----------
    car : QuarterCar
        The design (SI units).
    q : float
        White road-velocity intensity pi R V [m^2/s], > 0.
    g : float, optional
        Gravity [m/s^2].

    Examples
    --------
    >>> from qcar_sym.models.params import QuarterCar
    >>> sorted(rms_json(QuarterCar.paper(), paper_intensity())["paper"])
    ['body_acc_m_s2', 'suspension_travel_m', 'tyre_load_ratio']
    """
    return {v: {JSON_KEYS[n]: x for n, x in rms(car, q, variant=v, g=g).items()} for v in ("exact", "paper")}
