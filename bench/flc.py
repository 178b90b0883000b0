"""Benchmark: our FLC vs scikit-fuzzy, side by side in one run (never a timed test).

The same Mamdani system on both sides: the paper's sets and rules, inputs on 201-point
universes, the output on a 161-point universe that holds every triangle vertex.  Every
comparison is timed in interleaved rounds, best round kept (``timing.best_times``).

1. Batch inference of 10^5 random input triples in one call, per evaluation, against
   a. scikit-fuzzy ``ControlSystemSimulation`` called per input (200 fresh inputs a round:
      it memoises repeated ones): ``flc_batch_vs_skfuzzy``, ``flc_batch_exact_vs_skfuzzy``;
   b. its documented array-input path (``ControlSystemSimulation`` fed arrays, "inputs
      can be singletons or arrays"; 1000 inputs): ``flc_batch_vs_skfuzzy_array``;
   c. the batch vectorised by hand with scikit-fuzzy's array functions
      (``interp_membership`` on arrays, ``fmin``/``fmax`` rules and aggregation, then
      ``skfuzzy.defuzz`` row by row, as it takes one membership function at a time):
      ``flc_batch_vs_skfuzzy_vectorised``.
2. One input at a time on both sides (our scalar call vs CSS per input, the same 200
   fresh inputs a round): ``flc_scalar_vs_skfuzzy_scalar``.
3. The closed loop on the bump road at 1 kHz, our controller vs CSS in the same loop
   (same plant stepping), over the same 1 s (0.4-1.4 s, the bump and the response; a
   fresh CSS each run, so no run reuses another's memo), 3 runs of CSS and 9 of ours (3
   a round), interleaved, no extrapolation: ``closed_loop_vs_skfuzzy_loop``.

Agreement is asserted at the measured error, and the differences printed: the
hand-vectorised path samples the same 161-point grid as our grid centroid (round-off
apart); CSS refines the grid by the points where each output set reaches its clip level
(not by the crossings of two clipped edges), so it is neither our grid nor our exact
centroid and differs from both by up to 2.5 N.

Usage: ``python bench/flc.py``
"""

import sys
import warnings
from pathlib import Path

import numpy as np
import skfuzzy
from skfuzzy import control as ctrl

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import best_times  # noqa: E402

from qcar_sym.control.baselines import Fuzzy  # noqa: E402
from qcar_sym.control.flc import OUTPUT_LABELS, FuzzyController  # noqa: E402
from qcar_sym.models.vehicle import Vehicle  # noqa: E402
from qcar_sym.road.profiles import road_profile  # noqa: E402
from qcar_sym.simulation.model_simulate import simulate_model  # noqa: E402

#: Largest |ours - CSS| accepted [N], a little above the measured 2.51 N (grid centroid)
#: and 1.64 N (exact centroid) on these seeded inputs; CSS's refinement of the grid
#: explains them (module docstring).
TOL_GRID_CSS, TOL_EXACT_CSS = 2.6, 1.7
#: Largest |ours - hand-vectorised skfuzzy| [N]: the same grid interpolant, round-off only.
TOL_SAME_GRID = 1e-9
#: Largest |fa_ours - fa_CSS| over the closed-loop window [N]: measured 34.6 N (peak force
#: about 3 kN), the controllers' per-step differences above fed back through the plant.
TOL_LOOP = 36.0
ROUNDS = 3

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
system = ctrl.ControlSystem(rules)
sim = ctrl.ControlSystemSimulation(system)
sim_array = ctrl.ControlSystemSimulation(system)  # a separate one: array inputs disable its memo


def css(acc, vel, defl):
    sim.input["acc"], sim.input["vel"], sim.input["defl"] = acc, vel, defl
    sim.compute()
    return sim.output["fa"]


def css_array(acc, vel, defl):
    sim_array.input["acc"], sim_array.input["vel"], sim_array.input["defl"] = acc, vel, defl
    sim_array.compute()
    return sim_array.output["fa"]


def skfuzzy_vectorised(acc, vel, defl):
    """The batch with scikit-fuzzy's array functions; defuzz takes one row at a time."""
    mu = [
        {
            lab: skfuzzy.interp_membership(
                ant.universe, ant[lab].mf, np.clip(x, ant.universe[0], ant.universe[-1])
            )
            for lab in ant.terms
        }
        for ant, x in zip(ants, (acc, vel, defl), strict=True)
    ]
    either = np.fmax(mu[0]["P"], mu[0]["N"])
    H = {lab: np.zeros(acc.shape) for lab in fa.terms}
    for ra, rv, rd, o in c.rules:
        w = mu[0]["ZE"] if ra == "ZE" else either
        H[o] = np.fmax(H[o], np.fmin(np.fmin(w, mu[1][rv]), mu[2][rd]))
    agg = np.zeros((acc.size, fa.universe.size))
    for lab in fa.terms:
        agg = np.fmax(agg, np.fmin(H[lab][:, None], fa[lab].mf[None, :]))
    return np.array([skfuzzy.defuzz(fa.universe, row, "centroid") for row in agg])


rng = np.random.default_rng(0)
N, M, M_ARRAY = 100_000, 200, 1000
X = [rng.uniform(-r, r, N) for r in (4.0, 1.0, 1.0)]
c.infer(*(x[:100] for x in X))
rounds = iter(range(ROUNDS * 2))


def fresh():
    """The next M inputs never given to CSS (it memoises repeated ones)."""
    r = next(rounds)
    return [x[r * M : (r + 1) * M] for x in X]


# --- 1a, 2: per input, fresh inputs each round; our scalar path on the same inputs
scalar_ref, scalar_ours = [], []


def run_css_scalar():
    xs = fresh()
    out = np.array([css(*t) for t in zip(*xs, strict=True)])
    scalar_ref.append((xs, out))


def run_ours_scalar():
    xs = scalar_ref[-1][0]  # the inputs CSS just had
    scalar_ours.append(np.array([c(*t) for t in zip(*xs, strict=True)]))


Xa = [x[:M_ARRAY] for x in X]
t_batch, t_exact, t_css, t_scalar, t_arr, t_vec = best_times(
    [
        lambda: c.infer(*X),
        lambda: c.infer(*X, defuzz="exact"),
        run_css_scalar,
        run_ours_scalar,
        lambda: css_array(*Xa),
        lambda: skfuzzy_vectorised(*Xa),
    ],
    ROUNDS,
)
t_batch, t_exact, t_arr, t_vec = t_batch / N, t_exact / N, t_arr / M_ARRAY, t_vec / M_ARRAY
t_css, t_scalar = t_css / M, t_scalar / M

# --- agreement, at the measured error
grid, exact = c.infer(*X), c.infer(*X, defuzz="exact")
xs0, ref = scalar_ref[0]
idx = slice(0, M)
d_scalar = float(np.max(np.abs(scalar_ours[0] - c.infer(*xs0))))
assert d_scalar <= 1e-9, d_scalar  # the scalar call is the batch, one input at a time
arr = css_array(*Xa)
assert np.array_equal(arr[idx], ref), "CSS array path differs from its per-input path"
d_grid_css = float(np.max(np.abs(grid[:M_ARRAY] - arr)))
d_exact_css = float(np.max(np.abs(exact[:M_ARRAY] - arr)))
d_vec = float(np.max(np.abs(grid[:M_ARRAY] - skfuzzy_vectorised(*Xa))))
assert d_grid_css <= TOL_GRID_CSS and d_exact_css <= TOL_EXACT_CSS, (d_grid_css, d_exact_css)
assert d_vec <= TOL_SAME_GRID, d_vec
for xs, out in scalar_ref:  # every round's CSS results
    assert np.max(np.abs(c.infer(*xs) - out)) <= TOL_GRID_CSS

print(f"batch inference: {N} inputs in {t_batch * N:.3f} s = {t_batch * 1e6:.3f} us/eval (best of {ROUNDS})")
print(f"batch inference, exact centroid: {t_exact * 1e6:.3f} us/eval")
print(f"our scalar call: {t_scalar * 1e6:.1f} us/eval ({M} fresh inputs a round)")
print(f"skfuzzy ControlSystemSimulation per input: {t_css * 1e3:.3f} ms/eval ({M} fresh inputs a round)")
print(f"skfuzzy ControlSystemSimulation, array input: {t_arr * 1e6:.0f} us/eval ({M_ARRAY} inputs)")
print(f"skfuzzy array functions, vectorised by hand: {t_vec * 1e6:.0f} us/eval ({M_ARRAY} inputs)")
print(
    f"max |ours_grid - CSS| on {M_ARRAY}: {d_grid_css:.3g} N, max |ours_exact - CSS| {d_exact_css:.3g} N "
    f"(asserted <= {TOL_GRID_CSS}, {TOL_EXACT_CSS} N); max |ours_grid - skfuzzy vectorised| {d_vec:.2g} N (<= {TOL_SAME_GRID} N)"
)

# --- 3: closed loop, the same 1 s on both sides, interleaved
car = Vehicle.default("quarter")
_, zr, _ = road_profile("bump", 10.0, 1000.0)
zr = zr[:, None]
window = zr[400:1400]  # 0.4-1.4 s: at rest, the bump at 0.5-0.7 s, the response
ours_ctrl = Fuzzy(c)
simulate_model(car, zr[:100], 1000.0, ours_ctrl)


class CSSController:
    """CSS in the loop: a fresh simulation per run, so no run reuses another's memo."""

    def __init__(self):
        self.sim = ctrl.ControlSystemSimulation(system)

    def __call__(self, acc, vel, defl, x):
        self.sim.input["acc"], self.sim.input["vel"], self.sim.input["defl"] = acc[0], vel[0], defl[0]
        self.sim.compute()
        return np.array([self.sim.output["fa"]])


loops = {}
# ours is short (tens of ms): 3 runs in each round, so 9 against CSS's 3
*t_ours, t_sk = best_times(
    [lambda: loops.__setitem__("ours", simulate_model(car, window, 1000.0, ours_ctrl))] * 3
    + [lambda: loops.__setitem__("css", simulate_model(car, window, 1000.0, CSSController()))],
    ROUNDS,
)
t_loop = min(t_ours)
d_loop = float(np.max(np.abs(loops["ours"].u - loops["css"].u)))
assert d_loop <= TOL_LOOP, d_loop
(t_full,) = best_times([lambda: simulate_model(car, zr, 1000.0, ours_ctrl)], ROUNDS)
print(
    f"closed loop, 1 s at 1 kHz around the bump: ours {t_loop:.3f} s, skfuzzy in the loop {t_sk:.1f} s "
    f"(best of {3 * ROUNDS} and {ROUNDS}, interleaved); max |fa_ours - fa_CSS| {d_loop:.3g} N (<= {TOL_LOOP} N, "
    f"peak |fa| {np.max(np.abs(loops['ours'].u)):.0f} N); "
    f"ours on the whole 10 s: {t_full:.3f} s"
)
print(f"flc_batch_vs_skfuzzy: {t_css / t_batch:.0f}x")
print(f"flc_batch_exact_vs_skfuzzy: {t_css / t_exact:.0f}x")
print(f"closed_loop_vs_skfuzzy_loop: {t_sk / t_loop:.0f}x")
print(f"flc_batch_vs_skfuzzy_array: {t_arr / t_batch:.0f}x")
print(f"flc_batch_vs_skfuzzy_vectorised: {t_vec / t_batch:.0f}x")
print(f"flc_scalar_vs_skfuzzy_scalar: {t_css / t_scalar:.0f}x")
