"""Benchmark: our FLC vs scikit-fuzzy, side by side in one run (never a timed test).

1. Batch inference of 10^5 random input triples (one call) vs scikit-fuzzy
   ``ControlSystemSimulation`` per evaluation (timed on 200 inputs, per-evaluation cost
   compared; both timed in each of 3 interleaved rounds, best round kept, CSS on 200
   fresh inputs each round since it caches repeated ones; the exact
   centroid's batch time is printed too), at equal output: the same sets, rules and 161-point output universe (which
   holds every triangle vertex); CSS's results are checked against our exact centroid
   within :meth:`FuzzyController.grid_error_bound` and the maximum difference printed.
2. A 10 s, 1 kHz closed-loop bump simulation with our controller vs the same loop
   (same plant stepping) with CSS as the controller, timed on 0.5 s and extrapolated x20.

Usage: ``python bench/flc.py``
"""

import time
import warnings

import numpy as np
import skfuzzy
from skfuzzy import control as ctrl

from qcar_sym import QuarterCar
from qcar_sym.baselines import Fuzzy
from qcar_sym.flc import OUTPUT_LABELS, FuzzyController
from qcar_sym.road_inputs import road_profile
from qcar_sym.simulate import simulate

warnings.simplefilter("ignore", DeprecationWarning)
c = FuzzyController(n_grid=161)
names = ("acc", "vel", "defl")
ants = []
for name, var in zip(names, c.inputs, strict=True):
    a = ctrl.Antecedent(np.linspace(var.lo, var.hi, 201), name)
    for lab, t in zip(var.labels, var.triangles, strict=True):
        a[lab] = skfuzzy.trimf(a.universe, list(t))
    ants.append(a)
fa = ctrl.Consequent(np.linspace(c.output.lo, c.output.hi, c.n_grid), "fa")
for lab, t in zip(OUTPUT_LABELS, c.output.triangles, strict=True):
    fa[lab] = skfuzzy.trimf(fa.universe, list(t))
rules = [
    ctrl.Rule((ants[0]["ZE"] if a == "ZE" else ants[0]["P"] | ants[0]["N"]) & ants[1][v] & ants[2][d], fa[o])
    for a, v, d, o in c.rules
]
sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))


def css(acc, vel, defl):
    sim.input["acc"], sim.input["vel"], sim.input["defl"] = acc, vel, defl
    sim.compute()
    return sim.output["fa"]


rng = np.random.default_rng(0)
N = 100_000
X = [rng.uniform(-r, r, N) for r in (4.0, 1.0, 1.0)]
M = 200
ROUNDS = 3  # interleaved: each round times our batch (grid, exact) and CSS
c.infer(*(x[:100] for x in X))
t_batch = t_exact = t_css = np.inf
for r in range(ROUNDS):
    t0 = time.perf_counter()
    ours = c.infer(*X)
    t_batch = min(t_batch, (time.perf_counter() - t0) / N)
    t0 = time.perf_counter()
    c.infer(*X, defuzz="exact")
    t_exact = min(t_exact, (time.perf_counter() - t0) / N)
    # CSS memoises repeated inputs: every round evaluates 200 fresh ones
    t0 = time.perf_counter()
    out = np.array([css(X[0][i], X[1][i], X[2][i]) for i in range(r * M, (r + 1) * M)])
    t_css = min(t_css, (time.perf_counter() - t0) / M)
    if r == 0:
        ref = out
H = c.clip_levels(*(x[:M] for x in X))
exact, _ = c.centroid_exact(H)
bound = c.grid_error_bound(H)
assert np.all(np.abs(ref - exact) <= bound + 1e-9)
print(f"batch inference: {N} inputs in {t_batch * N:.3f} s = {t_batch * 1e6:.2f} us/eval (best of {ROUNDS})")
print(f"batch inference, exact centroid: {t_exact * 1e6:.2f} us/eval (best of {ROUNDS})")
print(f"skfuzzy ControlSystemSimulation: {t_css * 1e3:.3f} ms/eval ({M} evals, best of {ROUNDS})")
print(
    f"max |ours_grid - CSS| on {M}: {np.max(np.abs(ours[:M] - ref)):.3g} N; max |CSS - exact| {np.max(np.abs(ref - exact)):.3g} N <= bound"
)

car = QuarterCar.paper()
_, zr, _ = road_profile("bump", 10.0, 1000.0)
ours_ctrl = Fuzzy(c)
simulate(car, zr[:100], 1000.0, ours_ctrl)
t0 = time.perf_counter()
simulate(car, zr, 1000.0, ours_ctrl)
t_loop = time.perf_counter() - t0


class CSSController:
    def __call__(self, x, z, acc):
        return css(acc, x[2], x[2] - x[3])


short = 500  # 0.5 s, extrapolated to 10 s
t0 = time.perf_counter()
simulate(car, zr[:short], 1000.0, CSSController())
t_sk = (time.perf_counter() - t0) * (zr.size / short)
print(f"closed loop 10 s at 1 kHz: ours {t_loop:.3f} s; skfuzzy in the loop {t_sk:.1f} s (0.5 s run x20)")
print(f"flc_batch_vs_skfuzzy: {t_css / t_batch:.0f}x")
print(f"flc_batch_exact_vs_skfuzzy: {t_css / t_exact:.0f}x")
print(f"closed_loop_vs_skfuzzy_loop: {t_sk / t_loop:.0f}x")
