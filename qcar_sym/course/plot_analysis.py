"""Figures of the linear analysis (Figs. 2-4 and the sensitivity sweeps).

Each function draws on a given matplotlib Axes and returns the numbers it drew, so
notebooks can print a summary next to every figure.  They draw part of a figure, so the
caller checks the whole with :func:`qcar_sym.course.figures.finish` once it is labelled
(``schematic`` and ``free_body_diagrams`` draw whole figures and finish them themselves).
"""

from __future__ import annotations

import numpy as np

from qcar_sym.analysis import frequency
from qcar_sym.analysis.lti import linear_model
from qcar_sym.models.params import QuarterCar

__all__ = ["bode_magnitude", "mode_shape", "pole_map", "sweep_lines"]

#: Mathtext of the swept quantities.
_SYMBOL = {"w": r"$\omega$", "wn": r"$\omega_n$", "zeta": r"$\zeta$"}


def pole_map(ax, car: QuarterCar, label: str = "poles") -> np.ndarray:
    """Fig. 2: poles in the complex plane [rad/s].

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    car : QuarterCar
    label : str
        Legend label.
    """
    p = linear_model(car).poles
    _ = ax.plot(p.real, p.imag, "x", ms=9, mew=2, label=label)
    ax.axvline(0, color="0.6", lw=0.8)
    ax.set_xlabel(r"$\mathrm{Re}\,p$ [rad/s]")
    ax.set_ylabel(r"$\mathrm{Im}\,p$ [rad/s]")
    ax.grid(True, alpha=0.3)
    return p


def mode_shape(ax, car: QuarterCar, mode: int = 1) -> np.ndarray:
    """Fig. 3: the undamped mode shape (body and wheel amplitude), mass-normalised.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    car : QuarterCar
    mode : int
        Mode number, low mode first.
    """
    u = linear_model(car).mode_shapes
    v = u[:, mode - 1]
    ax.stem([0, 1], v, basefmt=" ")  # one amplitude per coordinate: no line between them
    ax.axhline(0, color="0.6", lw=0.8)
    ax.set_xlim(-0.5, 1.5)
    ax.set_xticks([0, 1], ["body $z_k$", "wheel $z_p$"])
    ax.set_ylabel(r"amplitude $u$ [kg$^{-1/2}$]")
    ax.set_title(f"mode {mode}")
    ax.grid(True, alpha=0.3)
    return v


def bode_magnitude(ax, car: QuarterCar, key: str, w=None, label=None) -> tuple[np.ndarray, np.ndarray]:
    """Fig. 4: |H(jw)| of ``key`` over 0.1-200 rad/s on log axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    car : QuarterCar
    key : str
        ``"output/input"``.
    w : array_like, optional
        Angular frequencies [rad/s].
    label : str, optional
        Legend label.
    """
    w = np.geomspace(0.1, 200, 800) if w is None else np.asarray(w)
    mag, _ = frequency.frequency_response(car, key, w)
    _ = ax.loglog(w, mag, label=label or key)
    ax.set_xlabel(r"angular frequency $\omega$ [rad/s]")
    ax.grid(True, which="both", alpha=0.3)
    return w, mag


def sweep_lines(ax, result: dict, quantity: str, name: str, modes=(1, 2)) -> None:
    """Relative change [%] of ``quantity`` ('w', 'wn' or 'zeta') per mode in a sweep.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    result : dict
        ``"factor"`` (n,) and ``quantity`` (n, modes) of a one-parameter sweep.
    quantity : str
        ``"w"``, ``"wn"`` or ``"zeta"``.
    name : str
        The swept parameter.
    modes : sequence of int
        Mode numbers.
    """
    base = result[quantity][len(result["factor"]) // 2]
    for m in modes:
        i = m - 1
        label = name if len(modes) == 1 else f"{name}: mode {m}"
        _ = ax.plot(100 * (result["factor"] - 1), 100 * (result[quantity][:, i] / base[i] - 1), label=label)
    ax.set_xlabel("parameter change [%]")
    ax.set_ylabel(f"change of {_SYMBOL.get(quantity, quantity)} [%]")
    ax.grid(True, alpha=0.3)


def damping_summary(car: QuarterCar) -> list[tuple[int, float, float, float]]:
    """(mode, wn, zeta, wd) rows used in the captions of the pole figures."""
    return [(r.mode, r.wn, r.zeta, r.wd) for r in linear_model(car).damping]
