"""The course's exercises as data: question, kind, the package's answer, a tolerance, a worked
solution and one plausible wrong answer (graded by :func:`qcar_sym.course.grading.grade`).

``formula`` exercises name a quantity of ``python -m qcar_sym check`` (the derivation is
the expected answer); ``numeric`` ones name a function of this module that computes the
expected value from the package (never a typed number) and a function for the worked
solution, done another way (by hand formula, another method or another library).  The
``task`` is ``derive``, ``predict`` or ``design``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np

from ..errors import UnknownName

__all__ = ["EXERCISES", "Exercise", "get", "for_notebook"]

TWO_PI = 2 * math.pi
#: The model file notebook 13 writes into its working folder (its exercises are graded on it).
ENGINE_FILE = "engine-mount.toml"
DEN = "(m1*m2*s**4 + (m1 + m2)*cs*s**3 + (k2*m1 + (m1 + m2)*k1)*s**2 + k2*cs*s + k2*k1)"


@dataclass(frozen=True)
class Exercise:
    """One exercise; ``solution`` and ``wrong`` are formula text or a function of no argument."""

    id: str
    task: str  # "derive", "predict" or "design"
    question: str
    kind: str  # "formula" or "numeric"
    solution: str | Callable[[], float]
    wrong: str | Callable[[], float]
    quantity: str = ""  # formula: the check key
    model: str = "quarter"  # or the name in ``model_file``
    unit: str = ""
    tolerance: float = 0.0
    compute: Callable[[], float] | None = None
    model_file: str = ""  # formula and values on this model file (in the working folder)

    def value(self) -> float:
        """The package's answer (numeric exercises) [``unit``]."""
        return float(self.compute())

    def answer(self, which: str = "solution"):
        """The worked solution's (or the wrong) answer, as the grader takes it.

        Parameters
        ----------
        which : {"solution", "wrong"}
            Which stored answer.
        """
        x = getattr(self, which)
        return x if isinstance(x, str) else float(x())


# ---- the package's values and the worked solutions (another route) ----------------------


def _vehicle(model: str = "quarter", **changes):
    """The default design of a model by name, or of a model file (``*.toml``, e.g. :data:`ENGINE_FILE`)."""
    from pathlib import Path

    from ..models import load
    from ..models.vehicle import Vehicle

    v = Vehicle.default(load(Path(model)) if model.endswith(".toml") else model)
    return v.replace(**changes) if changes else v


def _lm(model: str = "quarter", **changes):
    from ..analysis.lti import linear_model

    return linear_model(_vehicle(model, **changes))


def _p(model: str = "quarter") -> dict[str, float]:
    return _vehicle(model).as_dict()


def _g() -> float:
    from ..models.symbols import GRAVITY

    return GRAVITY


def _sag_mm() -> float:
    """Static body sag under gravity from K x = M g [mm]."""
    M, _, K, *_ = _lm().matrices
    return 1e3 * float(np.linalg.solve(K, M @ np.full(len(M), _g()))[0])


def _sag_hand(tyre: bool = True) -> float:
    p = _p()
    return 1e3 * _g() * (p["m1"] / p["k1"] + (p["m1"] + p["m2"]) / p["k2"] * tyre)


def _f_mode(i: int, model: str = "quarter", **changes) -> float:
    return float(_lm(model, **changes).natural_frequencies[i]) / TWO_PI


def _f_body_hand(series: bool = True) -> float:
    p = _p()
    k = p["k1"] * p["k2"] / (p["k1"] + p["k2"]) if series else p["k1"]
    return math.sqrt(k / p["m1"]) / (TWO_PI if series else 1.0)


def _m2_for_10hz() -> float:
    from scipy.optimize import brentq

    return brentq(lambda m2: _f_mode(1, m2=m2) - 10.0, 5.0, 400.0, xtol=1e-9)


def _m2_hand(k: str = "k1+k2") -> float:
    p = _p()
    return (p["k2"] + p["k1"] * (k == "k1+k2")) / (TWO_PI * 10.0) ** 2


def _hand_den(p: dict[str, float]) -> list[float]:
    m1, m2, cs, k1, k2 = (p[n] for n in ("m1", "m2", "cs", "k1", "k2"))
    return [m1 * m2, (m1 + m2) * cs, k2 * m1 + (m1 + m2) * k1, k2 * cs, k1 * k2]


def _hand_ss(p: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    m1, m2, cs, k1, k2 = (p[n] for n in ("m1", "m2", "cs", "k1", "k2"))
    M, C = np.diag([m1, m2]), np.array([[cs, -cs], [-cs, cs]])
    K = np.array([[k1, -k1], [-k1, k1 + k2]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    return A, np.array([[0.0], [0.0], [1 / m1], [-1 / m2]])


def _ctrb_hand() -> float:
    A, B = _hand_ss(_p())
    return float(np.linalg.matrix_rank(np.hstack([np.linalg.matrix_power(A, i) @ B for i in range(4)])))


def _decay() -> float:
    return float(-np.max(_lm().poles.real))


def _decay_hand() -> float:
    return float(-np.max(np.roots(_hand_den(_p())).real))


def _peak(cs: float | None = None) -> tuple[float, float]:
    """(frequency [Hz], |zk/zr|) of the body peak (package)."""
    from ..analysis.frequency import resonance_peaks

    w, h = resonance_peaks(_vehicle(**({} if cs is None else {"cs": cs})), "zk/zr")[0]
    return w / TWO_PI, h


def _peak_hand(cs: float | None = None) -> tuple[float, float]:
    """The same peak on a fine grid of the hand-typed zk/zr."""
    p = _p() | ({} if cs is None else {"cs": cs})
    w = np.linspace(0.5, 20.0, 400_001)
    s = 1j * w
    h = np.abs(p["k2"] * (p["k1"] + p["cs"] * s) / np.polyval(_hand_den(p), s))
    i = int(np.argmax(h))
    return w[i] / TWO_PI, float(h[i])


def _cs_for_peak(peak: Callable, target: float = 1.5) -> float:
    from scipy.optimize import brentq

    return brentq(lambda cs: peak(cs)[1] - target, 300.0, 3000.0, xtol=1e-6)


def _q(speed: float = 20.0, road: str = "C") -> float:
    """White road-velocity intensity of an ISO 8608 class at ``speed`` [m^2/s]."""
    from ..road.psd import iso8608, velocity_intensity

    return velocity_intensity(iso8608(road), speed)


def _rms(output: str, speed: float = 20.0, road: str = "C", **changes) -> float:
    from ..analysis.road_rms import rms

    return float(rms(_vehicle(**changes), _q(speed, road), speed, outputs=(output,))[output].value)


def _rms_quadrature() -> float:
    from ..analysis.road_rms import rms_by_quadrature

    return float(rms_by_quadrature(_vehicle(), _q(), 20.0, outputs=("body_acc",))["body_acc"])


def _log_sens(row: str, param: str) -> float:
    from ..analysis.model_sensitivity import log_sensitivities

    s = log_sensitivities(_vehicle(), q=_q(), speed=20.0)
    col = s.parameters.index(param)
    if row == "f_body":
        return float(s.natural_frequencies[0, col])
    return float(s.rms[s.rms_outputs.index(row), col])


def _f_body_sens_hand() -> float:
    """d ln f / d ln m1 by central differences of eig(K, M) typed by hand."""
    p, h = _p(), 1e-5

    def f(m1: float) -> float:
        K = np.array([[p["k1"], -p["k1"]], [-p["k1"], p["k1"] + p["k2"]]])
        return float(np.sqrt(np.min(np.linalg.eigvals(np.linalg.solve(np.diag([m1, p["m2"]]), K)).real)))

    return (math.log(f(p["m1"] * (1 + h))) - math.log(f(p["m1"] * (1 - h)))) / (2 * h)


def _acc_sens_cs_hand() -> float:
    """d ln sigma / d ln cs of sigma^2 = q (cs^2 k2 + k1^2 (m1 + m2)) / (2 cs m1^2)."""
    p = _p()
    a, b = p["cs"] ** 2 * p["k2"], p["k1"] ** 2 * (p["m1"] + p["m2"])
    return 0.5 * (2 * a / (a + b) - 1)


def _speed_for(target: float = 1.0) -> float:
    from scipy.optimize import brentq

    return brentq(lambda v: _rms("body_acc", speed=v) - target, 0.5, 200.0, xtol=1e-9)


def _cs_optimum(output: str) -> float:
    from scipy.optimize import minimize_scalar

    r = minimize_scalar(lambda cs: _rms(output, cs=cs), bounds=(20.0, 8000.0), method="bounded")
    return float(r.x)


def _cs_tyre_hand() -> float:
    """cs^2 = N / (k2 (m1 + m2)^2), from d/dcs of the tyre-load variance (check var.tyre_load_ratio)."""
    p = _p()
    m1, m2, k1, k2, m = p["m1"], p["m2"], p["k1"], p["k2"], p["m1"] + p["m2"]
    n = k1**2 * m**3 - 2 * k1 * k2 * m1 * m2 * m + k2**2 * m1**2 * m2
    return math.sqrt(n / (k2 * m**2))


def _flc(acc: float, vel: float, defl: float) -> float:
    from ..control.flc import FuzzyController

    return float(FuzzyController()(acc, vel, defl))


def _trimf() -> float:
    from ..control.flc.membership import trimf_scalar

    return trimf_scalar(0.3, 0.0, 0.5, 1.0)


def _rules(paper: bool = False) -> float:
    from ..control.flc.rules import PAPER_RULES, rule_table

    return float(len(PAPER_RULES) + 1 if paper else len(rule_table()))


def _c_sky() -> float:
    from ..control.baselines import Skyhook

    return float(Skyhook(_lm()).c_sky[0])


def _bump_velocity() -> float:
    from ..road.profiles import bump

    t = np.arange(0.0, 2.0, 1e-5)
    return float(np.max(np.abs(np.gradient(bump(t), t))))


def _bump_hand(pi: bool = True) -> float:
    from ..road.profiles import BUMP, DEFAULT_SPEED

    return (math.pi if pi else 1.0) * BUMP["height"] * DEFAULT_SPEED["bump"] / BUMP["length"]


def _sky_zeta(c: float) -> float:
    """Body-mode damping ratio with cs = 0 and an ideal sky damper c on the body [1]."""
    from ..control.baselines import Sensors

    lm = _lm(cs=0.0)
    A, Bu, *_ = lm.state_space
    lam = np.linalg.eigvals(A - c * Bu @ Sensors(lm).vel)
    low = lam[np.argmin(np.abs(lam))]
    return float(-low.real / abs(low))


def _c_sky_for(zeta: float = 0.7) -> float:
    from scipy.optimize import brentq

    return brentq(lambda c: _sky_zeta(c) - zeta, 10.0, 2e4, xtol=1e-6)


def _half_delay(both: bool = True) -> float:
    p = _p("half")
    return (p["a"] + p["b"] * both) / 20.0


def _half_delay_data() -> float:
    from ..models import get

    m, p = get("half"), _p("half")
    x = [r.x(p) for r in m.roads]
    return (max(x) - min(x)) / 20.0


def _pitch_hz() -> float:
    lm = _lm("half")
    u, Iy = lm.mode_shapes, _p("half")["Iy"]
    i = int(np.argmax(Iy * u[1, :2] ** 2))  # of the two body modes, the one with more pitch energy
    return float(lm.natural_frequencies[i]) / TWO_PI


def _pitch_hand() -> float:
    p = _p("half")
    k = {e: p[f"ks{e}"] * p[f"kt{e}"] / (p[f"ks{e}"] + p[f"kt{e}"]) for e in "fr"}
    return math.sqrt((k["f"] * p["a"] ** 2 + k["r"] * p["b"] ** 2) / p["Iy"]) / TWO_PI


def _engine_body_hand(engine: bool = True) -> float:
    """Body bounce by hand: the engine rides with the body, suspension and tyre in series."""
    p = _p(ENGINE_FILE)
    if not engine:  # the wrong idea: the body alone on its spring
        return math.sqrt(p["k1"] / p["m1"]) / TWO_PI
    k = p["k1"] * p["k2"] / (p["k1"] + p["k2"])
    return math.sqrt(k / (p["m1"] + p["me"])) / TWO_PI


def _km_for_20hz() -> float:
    from scipy.optimize import brentq

    return brentq(lambda km: _f_mode(-1, ENGINE_FILE, km=km) - 20.0, 1e4, 1e8, xtol=1e-6)


def _km_hand(free_body: bool = True) -> float:
    """At 20 Hz the engine and the body swing against each other (k1 barely holds the body)."""
    p = _p(ENGINE_FILE)
    mass = p["me"] * p["m1"] / (p["me"] + p["m1"]) if free_body else p["me"]
    return (TWO_PI * 20.0) ** 2 * mass


def _ex(task: str, question: str, solution, wrong, **kw) -> dict:
    """An exercise's fields but its id (``nbNN-exK``: its notebook and place in :data:`_BY_NOTEBOOK`)."""
    kind = "formula" if isinstance(solution, str) else "numeric"
    return {"task": task, "question": question, "kind": kind, "solution": solution, "wrong": wrong, **kw}


_EOM = "equation of motion as a residual (= 0), with fa the actuator force; zk_d, zk_dd for zk', zk''"
_N13 = {"model": "engine-mount", "model_file": ENGINE_FILE}

_BY_NOTEBOOK = {
    1: (
        _ex(
            "derive",
            f"The body's {_EOM}.",
            "m1*zk_dd + cs*(zk_d - zp_d) + k1*(zk - zp) - fa",
            "m1*zk_dd + cs*(zk_d - zp_d) + k1*(zk - zp) + fa",
            quantity="eom.zk",
        ),
        _ex(
            "derive",
            f"The wheel's {_EOM}.",
            "m2*zp_dd - cs*(zk_d - zp_d) - k1*(zk - zp) + k2*(zp - zr) + fa",
            "m2*zp_dd - cs*(zk_d - zp_d) - k1*(zk - zp) - k2*(zp - zr) + fa",
            quantity="eom.zp",
        ),
        _ex(
            "predict",
            "Static sag of the body under gravity (springs k1 and k2 in series with m1, m2), in mm.",
            _sag_hand,
            lambda: _sag_hand(tyre=False),
            compute=_sag_mm,
            unit="mm",
            tolerance=0.01,
        ),
    ),
    2: (
        _ex(
            "derive",
            "Entry K[2,2] of the stiffness matrix (row and column zp).",
            "k1 + k2",
            "k2",
            quantity="K[2,2]",
        ),
        _ex(
            "predict",
            "Body natural frequency in Hz (hint: k1 and k2 in series carry m1).",
            _f_body_hand,
            lambda: _f_body_hand(series=False),
            compute=lambda: _f_mode(0),
            unit="Hz",
            tolerance=0.02,
        ),
        _ex(
            "design",
            "Wheel mass m2 [kg] that puts the wheel-hop mode at 10 Hz.",
            _m2_hand,
            lambda: _m2_hand("k2"),
            compute=_m2_for_10hz,
            unit="kg",
            tolerance=0.03,
        ),
    ),
    3: (
        _ex(
            "derive",
            "Entry C[1,2] of the damping matrix (row zk, column zp).",
            "-cs",
            "cs",
            quantity="C[1,2]",
        ),
        _ex(
            "predict",
            "Rank of the controllability matrix from the actuator fa.",
            _ctrb_hand,
            lambda: 2.0,
            compute=lambda: _lm().controllability_rank(),
            unit="1",
            tolerance=1e-9,
        ),
        _ex(
            "predict",
            "Decay rate -max Re(p) of the slowest pole [1/s].",
            _decay_hand,
            lambda: _p()["cs"] / (2 * _p()["m1"]),
            compute=_decay,
            unit="1/s",
            tolerance=0.01,
        ),
    ),
    4: (
        _ex(
            "derive",
            "The transfer function zk/zr (body displacement per road elevation).",
            f"k2*(k1 + cs*s)/{DEN}",
            f"k2*k1/{DEN}",
            quantity="zk/zr",
        ),
        _ex(
            "predict",
            "Frequency of the body peak of |zk/zr| [Hz] (damped: not the natural frequency).",
            lambda: _peak_hand()[0],
            lambda: _f_mode(0),
            compute=lambda: _peak()[0],
            unit="Hz",
            tolerance=0.01,
        ),
        _ex(
            "design",
            "Damping cs [N s/m] for which the body peak of |zk/zr| is 1.5.",
            lambda: _cs_for_peak(_peak_hand),
            lambda: 2 * math.sqrt(_p()["k1"] * _p()["m1"]),
            compute=lambda: _cs_for_peak(_peak),
            unit="N s/m",
            tolerance=0.01,
        ),
    ),
    5: (
        _ex(
            "derive",
            "The transfer function body_acc/zr (body acceleration per road elevation).",
            f"s**2*k2*(k1 + cs*s)/{DEN}",
            f"k2*(k1 + cs*s)/{DEN}",
            quantity="body_acc/zr",
        ),
        _ex(
            "predict",
            "Normalised sensitivity d ln f_body / d ln m1 of the body frequency.",
            _f_body_sens_hand,
            lambda: -1.0,
            compute=lambda: _log_sens("f_body", "m1"),
            unit="1",
            tolerance=0.01,
        ),
        _ex(
            "predict",
            "Normalised sensitivity d ln sigma / d ln cs of the body-acceleration RMS (class C).",
            _acc_sens_cs_hand,
            lambda: 0.5,
            compute=lambda: _log_sens("body_acc", "cs"),
            unit="1",
            tolerance=0.01,
        ),
    ),
    6: (
        _ex(
            "derive",
            "Variance of the suspension travel zk - zp on a white road velocity of intensity q.",
            "q*(m1 + m2)/(2*cs)",
            "q*(m1 + m2)/(2*cs*k1)",
            quantity="var.suspension_travel",
        ),
        _ex(
            "predict",
            "Body-acceleration RMS on ISO 8608 class C at 20 m/s [m/s^2].",
            _rms_quadrature,
            lambda: _rms("body_acc", road="B"),
            compute=lambda: _rms("body_acc"),
            unit="m/s^2",
            tolerance=0.01,
        ),
        _ex(
            "design",
            "Speed [m/s] at which the body-acceleration RMS on class C reaches 1 m/s^2.",
            lambda: 20.0 / _rms("body_acc") ** 2,
            lambda: 20.0 / _rms("body_acc"),
            compute=_speed_for,
            unit="m/s",
            tolerance=0.01,
        ),
    ),
    7: (
        _ex(
            "derive",
            "Variance of the body acceleration on a white road velocity of intensity q.",
            "q*(cs**2*k2 + k1**2*(m1 + m2))/(2*cs*m1**2)",
            "q*(cs**2*k2 + k1**2*(m1 + m2))/(2*cs*m1)",
            quantity="var.body_acc",
        ),
        _ex(
            "design",
            "Damping cs [N s/m] that minimises the body-acceleration RMS (k1 fixed).",
            lambda: _p()["k1"] * math.sqrt((_p()["m1"] + _p()["m2"]) / _p()["k2"]),
            lambda: 2 * math.sqrt(_p()["k1"] * _p()["m1"]),
            compute=lambda: _cs_optimum("body_acc"),
            unit="N s/m",
            tolerance=0.01,
        ),
        _ex(
            "design",
            "Damping cs [N s/m] that minimises the tyre-load RMS (k1 fixed).",
            _cs_tyre_hand,
            lambda: _p()["k1"] * math.sqrt((_p()["m1"] + _p()["m2"]) / _p()["k2"]),
            compute=lambda: _cs_optimum("tyre_load_ratio"),
            unit="N s/m",
            tolerance=0.01,
        ),
    ),
    8: (
        _ex(
            "derive",
            "Membership of x = 0.3 in the triangle (a, b, c) = (0, 0.5, 1).",
            lambda: (0.3 - 0) / 0.5,
            lambda: 0.3,
            compute=_trimf,
            unit="1",
            tolerance=1e-9,
        ),
        _ex(
            "predict",
            "Number of rules the FLC fires from (Fig. 9 plus the missing combination).",
            lambda: _rules(paper=True),
            lambda: _rules(paper=True) - 1,
            compute=_rules,
            unit="1",
            tolerance=1e-9,
        ),
        _ex(
            "predict",
            "FLC force [N] at acc = -1 m/s^2, vel = -0.1 m/s, defl = -0.1 m/s (use the symmetry).",
            lambda: -_flc(1.0, 0.1, 0.1),
            lambda: _flc(1.0, 0.1, 0.1) + 1.0,
            compute=lambda: _flc(-1.0, -0.1, -0.1),
            unit="N",
            tolerance=1e-6,
        ),
    ),
    9: (
        _ex(
            "derive",
            "The skyhook gain c_sky = 2 sqrt(k m) of the body on its spring [N s/m].",
            lambda: 2 * math.sqrt(_p()["k1"] * _p()["m1"]),
            lambda: math.sqrt(_p()["k1"] * _p()["m1"]),
            compute=_c_sky,
            unit="N s/m",
            tolerance=1e-6,
        ),
        _ex(
            "predict",
            "Largest road velocity of the default bump [m/s].",
            _bump_hand,
            lambda: _bump_hand(pi=False),
            compute=_bump_velocity,
            unit="m/s",
            tolerance=0.01,
        ),
        _ex(
            "design",
            "With cs = 0, the sky damping c [N s/m] that gives the body mode zeta = 0.7.",
            lambda: 2 * 0.7 * math.sqrt(_p()["m1"] * _p()["k1"] * _p()["k2"] / (_p()["k1"] + _p()["k2"])),
            lambda: 0.7 * math.sqrt(_p()["m1"] * _p()["k1"]),
            compute=_c_sky_for,
            unit="N s/m",
            tolerance=0.05,
        ),
    ),
    11: (
        _ex(
            "derive",
            "Entry K[1,1] of the half car's stiffness matrix (heave zs).",
            "ksf + ksr",
            "ksf + ktf",
            quantity="K[1,1]",
            model="half",
        ),
        _ex(
            "predict",
            "Delay between the front and the rear road input at 20 m/s [s].",
            _half_delay_data,
            lambda: _half_delay(both=False),
            compute=_half_delay,
            unit="s",
            tolerance=1e-9,
        ),
        _ex(
            "predict",
            "The half car's pitch natural frequency [Hz] (tyres in series with the springs).",
            _pitch_hand,
            lambda: _f_mode(0, "half"),
            compute=_pitch_hz,
            unit="Hz",
            tolerance=0.05,
        ),
    ),
    13: (
        _ex(
            "derive",
            f"The body's {_EOM}, of the model file {ENGINE_FILE} (the body also feels the engine mount).",
            "m1*zk_dd + cm*(zk_d - ze_d) + km*(zk - ze) + cs*(zk_d - zp_d) + k1*(zk - zp) - fa",
            "m1*zk_dd + cs*(zk_d - zp_d) + k1*(zk - zp) - fa",
            quantity="eom.zk",
            **_N13,
        ),
        _ex(
            "predict",
            "The body-bounce natural frequency [Hz] of the engine-mount car, without the eigenproblem.",
            _engine_body_hand,
            lambda: _engine_body_hand(engine=False),
            compute=lambda: _f_mode(0, ENGINE_FILE),
            unit="Hz",
            tolerance=0.01,
            **_N13,
        ),
        _ex(
            "design",
            "The mount stiffness km [N/m] that puts the engine mode (the highest frequency) at 20 Hz.",
            _km_hand,
            lambda: _km_hand(free_body=False),
            compute=_km_for_20hz,
            unit="N/m",
            tolerance=0.02,
            **_N13,
        ),
    ),
}

EXERCISES: tuple[Exercise, ...] = tuple(
    Exercise(f"nb{nb:02d}-ex{n}", **kw) for nb, group in _BY_NOTEBOOK.items() for n, kw in enumerate(group, 1)
)


@cache
def _table() -> dict[str, Exercise]:
    return {e.id: e for e in EXERCISES}


def get(exercise_id: str) -> Exercise:
    """The exercise ``exercise_id``.

    Parameters
    ----------
    exercise_id : str
        ``"nbNN-exK"``.

    Examples
    --------
    >>> get("nb02-ex1").quantity
    'K[2,2]'
    """
    try:
        return _table()[str(exercise_id)]
    except KeyError:
        raise UnknownName(f"unknown exercise {exercise_id!r}; known: {', '.join(_table())}") from None


def for_notebook(nb: int) -> tuple[Exercise, ...]:
    """The exercises of notebook ``nb``.

    Parameters
    ----------
    nb : int
        The notebook number (1 for ``01-equations-of-motion.ipynb``).

    Examples
    --------
    >>> [e.task for e in for_notebook(2)]
    ['derive', 'predict', 'design']
    """
    return tuple(e for e in EXERCISES if e.id.startswith(f"nb{nb:02d}-"))
