"""The FLC against scikit-fuzzy 0.5.0 (test-only oracle), same sets, rules and output grid.

For 10^4 random inputs scikit-fuzzy's plain functions are used (``trimf``,
``interp_membership``, ``fmin``/``fmax``, ``defuzz``), vectorised over the inputs
except ``defuzz`` (one call per input); ``ControlSystemSimulation`` itself is slow
(about 7 ms per evaluation) and is checked on 300 inputs.
"""

import warnings

import numpy as np
import pytest
import skfuzzy
from skfuzzy import control as ctrl

from qcar_sym.control.flc import OUTPUT_LABELS, FuzzyController

N_PLAIN = 10_000
N_CSS = 300


def _inputs(rng, n, c):
    # 10 % beyond each universe edge, to exercise the saturation
    r = np.array([v.hi for v in c.inputs]) / np.array(c.input_gains)
    return [rng.uniform(-1.1 * ri, 1.1 * ri, n) for ri in r]


def _skfuzzy_plain(c: FuzzyController, acc, vel, defl):
    """Mamdani with skfuzzy's plain functions on universes sampled at 201 input points."""
    xs, sets = [], []
    for var in c.inputs:
        x = np.linspace(var.lo, var.hi, 201)  # holds every triangle vertex
        xs.append(x)
        sets.append(
            {lab: skfuzzy.trimf(x, list(t)) for lab, t in zip(var.labels, var.triangles, strict=True)}
        )
    crisp = [
        np.clip(v * g, var.lo, var.hi)
        for v, g, var in zip((acc, vel, defl), c.input_gains, c.inputs, strict=True)
    ]
    mu = [
        {lab: skfuzzy.interp_membership(x, mf, v) for lab, mf in s.items()}
        for x, s, v in zip(xs, sets, crisp, strict=True)
    ]
    mu[0]["P or N"] = np.fmax(mu[0]["P"], mu[0]["N"])
    y = np.linspace(c.output.lo, c.output.hi, c.n_grid)
    out = {lab: skfuzzy.trimf(y, list(t)) for lab, t in zip(c.output.labels, c.output.triangles, strict=True)}
    agg = np.zeros((acc.size, y.size))
    for a, v, d, o in c.rules:
        w = np.fmin(np.fmin(mu[0][a], mu[1][v]), mu[2][d])
        agg = np.fmax(agg, np.fmin(w[:, None], out[o][None, :]))
    return np.array([skfuzzy.defuzz(y, row, "centroid") * c.output_gain for row in agg])


@pytest.mark.parametrize(
    "params",
    [
        {},
        {"input_width": 1.5, "output_width": 1.3, "n_grid": 161},
        {"input_gains": (0.5, 3.0, 2.0), "output_gain": 0.7},
    ],
)
def test_plain_skfuzzy_agrees_at_1e4_inputs(params):
    c = FuzzyController(**params)
    rng = np.random.default_rng(5)
    acc, vel, defl = _inputs(rng, N_PLAIN, c)
    ours = c.infer(acc, vel, defl)
    ref = _skfuzzy_plain(c, acc, vel, defl)
    assert np.max(np.abs(ours - ref)) <= 1e-6


def test_control_system_simulation_agrees():
    """CSS fires the same rules; its centroid is within the grid error bound of the exact one.

    scikit-fuzzy 0.5's ``ControlSystemSimulation`` adds to the output universe the points
    where each set reaches its clip level (not the crossings of different sets), so it is
    neither our grid centroid nor the exact one: both are within :meth:`grid_error_bound`
    of the exact centroid.  A 161-point universe holds every triangle vertex.
    """
    c = FuzzyController(n_grid=161)
    names = ("acc", "vel", "defl")
    ants = []
    for name, var in zip(names, c.inputs, strict=True):
        a = ctrl.Antecedent(np.linspace(var.lo, var.hi, 201), name)
        for lab, t in zip(var.labels, var.triangles, strict=True):
            a[lab] = skfuzzy.trimf(a.universe, list(t))
        ants.append(a)
    fa = ctrl.Consequent(np.linspace(c.output.lo, c.output.hi, c.n_grid), "fa", defuzzify_method="centroid")
    for lab, t in zip(OUTPUT_LABELS, c.output.triangles, strict=True):
        fa[lab] = skfuzzy.trimf(fa.universe, list(t))
    rules = []
    for a, v, d, o in c.rules:
        ta = ants[0]["ZE"] if a == "ZE" else (ants[0]["P"] | ants[0]["N"])
        rules.append(ctrl.Rule(ta & ants[1][v] & ants[2][d], fa[o]))
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))
    rng = np.random.default_rng(6)
    acc, vel, defl = _inputs(rng, N_CSS, c)
    ref, cuts = [], []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # skfuzzy's own np.maximum call
        for x in zip(acc, vel, defl, strict=True):
            for name, v in zip(names, x, strict=True):
                sim.input[name] = v
            sim.compute()
            ref.append(sim.output["fa"])
            cuts.append([fa.terms[lab].membership_value[sim] for lab in OUTPUT_LABELS])
    H = c.clip_levels(acc, vel, defl)
    np.testing.assert_allclose(H, np.array(cuts), rtol=0, atol=1e-12)
    exact, _ = c.centroid_exact(H)
    bound = c.grid_error_bound(H)
    assert np.all(np.abs(np.array(ref) - exact) <= bound + 1e-9)
    assert np.all(np.abs(c.infer(acc, vel, defl) - exact) <= bound + 1e-9)
