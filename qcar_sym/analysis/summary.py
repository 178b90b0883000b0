"""Summaries of one car as JSON-ready dicts and as text (used by the CLI).

The keys of :func:`analyse` are a public contract (see README): add, never rename.
"""

from __future__ import annotations

import numpy as np

from qcar_sym.models import quarter_names as D
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.symbols import PARAMETERS, info

from . import linear

__all__ = ["analyse", "format_polynomial", "report_text"]


def analyse(car: QuarterCar) -> dict:
    """JSON-ready analysis of one car (``analyse --json``).

    ``natural_frequencies_rad_s`` and ``mode_shapes`` are undamped (eig(K, M), mode
    shapes mass-normalised, columns = modes); ``damping_ratios`` and
    ``damped_frequencies_rad_s`` come from the poles, one per mode, low mode first;
    ``controllable`` is from the actuator force fa, ``observable`` from the body
    displacement zk.
    """
    from . import controllability, stability
    from .lti import damping_of_poles

    w, u = linear.modes(car)
    rh = stability.routh_hurwitz(car)
    poles = linear.poles(car)
    damping = damping_of_poles(poles)
    ctrl = controllability.physical(car, "fa", "zk")
    return {
        "parameters": car.as_dict(),
        "transfer_functions": linear.transfer_functions(car),
        "characteristic_polynomial": linear.characteristic_polynomial(car).tolist(),
        "natural_frequencies_rad_s": w.tolist(),
        "mode_shapes": u.tolist(),
        "poles": [{"re": float(p.real), "im": float(p.imag)} for p in poles],
        "damping_ratios": [r.zeta for r in damping],
        "damped_frequencies_rad_s": [r.wd for r in damping],
        "asymptotically_stable": bool(rh["asymptotically_stable"] and np.all(poles.real < 0)),
        "controllable": ctrl["rank_Qc"] == 4,
        "observable": ctrl["rank_Qo"] == 4,
        "controllability": {"input": "fa", "rank": ctrl["rank_Qc"]},
        "observability": {"output": "zk", "rank": ctrl["rank_Qo"]},
    }


def format_polynomial(coeffs, var: str = "s") -> str:
    """``[a, b, c]`` -> ``"a s^2 + b s + c"`` with 6 significant digits, zeros dropped."""
    n = len(coeffs) - 1
    terms = []
    for i, c in enumerate(coeffs):
        if c == 0:
            continue
        p = n - i
        mono = "" if p == 0 else (f" {var}" if p == 1 else f" {var}^{p}")
        terms.append((c < 0, f"{abs(c):.6g}{mono}"))
    if not terms:
        return "0"
    text = ("-" if terms[0][0] else "") + terms[0][1]
    for neg, term in terms[1:]:
        text += (" - " if neg else " + ") + term
    return text


def report_text(car: QuarterCar) -> str:
    """Short human-readable report: parameters, natural frequencies, poles, TFs."""
    lines = ["Quarter car (paper Tab. 1)" if car == QuarterCar.paper() else "Quarter car", ""]
    for name in PARAMETERS:
        row = info(name)
        lines.append(f"  {name:<3} {row.meaning:<32} {getattr(car, name):>12.6g} {row.unit}")
    w, _ = linear.modes(car)
    lines += ["", "Undamped natural frequencies eig(K, M):"]
    lines += [f"  w{i + 1} = {wi:.4f} rad/s  ({wi / 6.283185307179586:.4f} Hz)" for i, wi in enumerate(w)]
    lines += ["", "Poles (eigenvalues of A):"]
    lines += [f"  {p.real:+.4f} {p.imag:+.4f}j rad/s" for p in linear.poles(car)]
    lines += ["", "Transfer functions (descending powers of s):"]
    for key in D.TRANSFER_FUNCTIONS:
        num, den = linear.transfer_function(car, key)
        lines.append(f"  {key}: ({format_polynomial(num)}) / ({format_polynomial(den)})")
    return "\n".join(lines)
