"""Seeded random search of the FLC gains (input normalisation and output gain), sec. 12.

Search space: ``input_gains = (g_acc, g_vel, g_defl)`` and ``output_gain``, each
log-uniform on [0.05, 5] (the untuned controller is all ones and is always candidate 0).
Objective on one tuning road: RMS body acceleration, subject to the dynamic tyre load
RMS ratio not exceeding the passive car's by more than 10 % and the peak suspension
travel staying within 0.05 m (the paper's bound b, eq. 33); infeasible candidates
score +inf.  Verification on the other roads is left to the caller (notebook 09).
"""

from __future__ import annotations

import numpy as np

from qcar_sym.analysis.metrics import summary
from qcar_sym.control.baselines import Fuzzy, Passive
from qcar_sym.control.flc import FuzzyController
from qcar_sym.errors import InputError
from qcar_sym.models.params import QuarterCar
from qcar_sym.road.profiles import road_profile
from qcar_sym.simulation.simulate import simulate

__all__ = ["BOUNDS", "tune"]

BOUNDS = (0.05, 5.0)


def tune(
    car: QuarterCar,
    rng: np.random.Generator,
    n: int = 24,
    road="iso8608:C",
    duration=5.0,
    fs=1000.0,
    road_seed=0,
):
    """Return ``(best_params, table)``; ``table`` lists every candidate with its metrics."""
    if not isinstance(rng, np.random.Generator):
        raise InputError("rng must be a numpy.random.Generator")
    if int(n) != n or n < 1:
        raise InputError(f"n must be an integer >= 1, got {n!r}")
    _, zr, _ = road_profile(road, duration, fs, None, np.random.default_rng(road_seed))
    ref = summary(simulate(car, zr, fs, Passive()))
    lo, hi = np.log(BOUNDS[0]), np.log(BOUNDS[1])
    gains = np.exp(rng.uniform(lo, hi, (int(n), 4)))
    gains[0] = 1.0
    table = []
    for g in gains:
        params = {"input_gains": tuple(float(v) for v in g[:3]), "output_gain": float(g[3])}
        m = summary(simulate(car, zr, fs, Fuzzy(FuzzyController(**params))))
        ok = (
            m["tyre_load_rms_ratio"] <= 1.1 * ref["tyre_load_rms_ratio"]
            and m["suspension_travel_peak_m"] <= 0.05
        )
        table.append({**params, **m, "score": m["body_acc_rms_m_s2"] if ok else np.inf})
    best = min(table, key=lambda row: row["score"])
    return {"input_gains": best["input_gains"], "output_gain": best["output_gain"]}, table
