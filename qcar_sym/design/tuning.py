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

from qcar_sym.control.baselines import Fuzzy
from qcar_sym.control.flc import FuzzyController
from qcar_sym.errors import InputError
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.vehicle import Vehicle
from qcar_sym.simulation.model_simulate import road_signals, simulate_model

__all__ = ["BOUNDS", "tune"]

BOUNDS = (0.05, 5.0)


def tune(
    car: QuarterCar | Vehicle,
    rng: np.random.Generator,
    n: int = 24,
    road="iso8608:C",
    duration=5.0,
    fs=1000.0,
    road_seed=0,
):
    """Return ``(best_params, table)``; ``table`` lists every candidate with its metrics.

    Parameters
    ----------
    car : QuarterCar or Vehicle
        The design (a quarter-model :class:`~qcar_sym.models.vehicle.Vehicle`, or one with a
        single actuator and the body acceleration, travel and tyre-load outputs).
    rng : numpy.random.Generator
        Draws the candidate gains.
    n : int
        Number of candidates (the untuned controller is candidate 0).
    road : str
        Tuning road (:func:`qcar_sym.road.profiles.road_profile`).
    duration : float
        Length of each run [s].
    fs : float
        Sample rate [Hz].
    road_seed : int
        Seed of the random road.

    Returns
    -------
    tuple
        ``(best_params, table)``: the FLC gains of the best feasible candidate and a list of
        dicts (gains, :meth:`~qcar_sym.simulation.model_simulate.ModelResponse.summary`
        metrics, ``score`` [m/s^2], +inf when infeasible).

    Examples
    --------
    >>> import numpy as np
    >>> from qcar_sym import QuarterCar
    >>> from qcar_sym.design.tuning import tune
    >>> best, table = tune(QuarterCar.paper(), np.random.default_rng(0), n=2, duration=1.0)
    >>> len(table), sorted(best)
    (2, ['input_gains', 'output_gain'])
    """
    if not isinstance(rng, np.random.Generator):
        raise InputError("rng must be a numpy.random.Generator")
    if int(n) != n or n < 1:
        raise InputError(f"n must be an integer >= 1, got {n!r}")
    vehicle = car if isinstance(car, Vehicle) else Vehicle.from_mapping("quarter", car.as_dict())
    _, r, _ = road_signals(vehicle, road, duration, fs, None, road_seed)
    ref = simulate_model(vehicle, r, fs, "passive").summary()
    lo, hi = np.log(BOUNDS[0]), np.log(BOUNDS[1])
    gains = np.exp(rng.uniform(lo, hi, (int(n), 4)))
    gains[0] = 1.0
    table = []
    for g in gains:
        params = {"input_gains": tuple(float(v) for v in g[:3]), "output_gain": float(g[3])}
        m = simulate_model(vehicle, r, fs, Fuzzy(FuzzyController(**params))).summary()
        ok = (
            m["tyre_load_rms_ratio"] <= 1.1 * ref["tyre_load_rms_ratio"]
            and m["suspension_travel_peak_m"] <= 0.05
        )
        table.append({**params, **m, "score": m["body_acc_rms_m_s2"] if ok else np.inf})
    best = min(table, key=lambda row: row["score"])
    return {"input_gains": best["input_gains"], "output_gain": best["output_gain"]}, table
