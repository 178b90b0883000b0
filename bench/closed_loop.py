"""Benchmark: the package's batched closed loop vs a whole-loop numba reference.

64 simulations (8 designs x 8 road seeds) of the quarter car with the fuzzy controller,
10 s at 1 kHz on the ISO 8608 class C road (speed 20 m/s).  The reference, written here,
is one numba function for the plant (the quarter car typed here from its free-body equations
in (zk, zp, zk', zp'), its exact ZOH/FOH step by ``scipy.linalg.expm``) and the FLC (the grid centroid of the paper's controller, 101 points),
compiled before timing and run on the simulations one after another (each design's
exact step and acceleration row computed once, inside the timing, as ours does).  Ours is
:func:`qcar_sym.simulation.batch_simulate.simulate_batch` on the same 64 road records as one batch,
as a sweep chunk runs them (default engine: numba), timed from the designs to the states
and forces: linear models, sensors, discretisation, controller set-up and the loop.  The
outputs (computed on access) and the metrics of a sweep row are timed separately (once:
they are kept after the first access), and so is the NumPy engine (best of 3).  Reference
and ours are timed interleaved, 3 runs each, best kept; the forces must agree to 1e-8 N
(measured 2.4e-9 N).

Usage: ``python bench/closed_loop.py``
"""

import sys
from pathlib import Path

import numba as nb
import numpy as np
from scipy.linalg import expm

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import best_times  # noqa: E402

from qcar_sym import QuarterCar  # noqa: E402
from qcar_sym.control.flc import OUTPUT_LABELS, FuzzyController
from qcar_sym.control.flc.rules import ACC_LABELS
from qcar_sym.models.vehicle import Vehicle
from qcar_sym.simulation.batch_simulate import simulate_batch
from qcar_sym.simulation.model_simulate import road_signals


def discretise(car, fs):
    """(Phi, Gf, G0, G1, ca) of the exact ZOH-on-fa / FOH-on-zr step of length 1/fs, and the
    body-acceleration row of the suspension forces (ct = 0)."""
    m1, m2, cs, k1, k2 = car.as_tuple()
    A = np.array(
        [
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [-k1 / m1, k1 / m1, -cs / m1, cs / m1],
            [k1 / m2, -(k1 + k2) / m2, cs / m2, -cs / m2],
        ]
    )
    M = np.zeros((7, 7))
    M[:4, :4] = A
    M[:4, 4] = [0, 0, 1 / m1, -1 / m2]
    M[:4, 5] = [0, 0, 0, k2 / m2]
    M[5, 6] = 1.0
    E = expm(M / fs)
    return E[:4, :4], E[:4, 4], E[:4, 5], E[:4, 6], A[2].copy()


FS, DURATION, ROAD = 1000.0, 10.0, "iso8608:C"
rng = np.random.default_rng(12)
base = QuarterCar.paper()
designs = [
    base.replace(
        cs=base.cs * rng.uniform(0.7, 1.3),
        k1=base.k1 * rng.uniform(0.7, 1.3),
        m1=base.m1 * rng.uniform(0.9, 1.1),
    )
    for _ in range(8)
]
seeds = range(8)
cars = [Vehicle.from_mapping("quarter", d.as_dict()) for d in designs for _ in seeds]
r = np.stack(
    [road_signals(v, ROAD, DURATION, FS, None, s)[1] for v, s in zip(cars, list(seeds) * 8, strict=True)]
)

# --- the reference: plant + FLC in one compiled loop, one simulation at a time
flc = FuzzyController()
tri = np.array([v.triangles for v in flc.inputs])  # (3 inputs, 3 sets, 3)
lims = np.array([[v.lo, v.hi] for v in flc.inputs])
rule_rows = np.array(
    [
        (ACC_LABELS.index(a), flc.inputs[1].index(v), flc.inputs[2].index(d), OUTPUT_LABELS.index(o))
        for a, v, d, o in flc.rules
    ]
)
grid = np.linspace(flc.output.lo, flc.output.hi, flc.n_grid)
out_tri = np.array(flc.output.triangles)


@nb.njit
def tri1(x, a, b, c):
    if x == b:
        return 1.0
    if a < x < b:
        return (x - a) / (b - a)
    if b < x < c:
        return (c - x) / (c - b)
    return 0.0


mu_out = np.array([[tri1(x, *t) for x in grid] for t in out_tri])  # output sets on the grid


@nb.njit
def reference(Phi, Gf, G0, G1, ca, daz, zr, fs, tri, lims, rule_rows, grid, mu_out):
    n = zr.size
    fa = np.empty(n)
    x = np.zeros(4)
    xn = np.zeros(4)
    mu = np.zeros((3, 3))
    H = np.zeros(9)
    agg = np.zeros(grid.size)
    for k in range(n):
        slope = (zr[k + 1] - zr[k]) * fs if k + 1 < n else 0.0
        acc = ca[0] * x[0] + ca[1] * x[1] + ca[2] * x[2] + ca[3] * x[3] + daz * zr[k]
        inp = (acc, x[2], x[2] - x[3])
        for i in range(3):
            xi = min(max(inp[i], lims[i, 0]), lims[i, 1])
            for s in range(3):
                mu[i, s] = tri1(xi, tri[i, s, 0], tri[i, s, 1], tri[i, s, 2])
        H[:] = 0.0
        for j in range(rule_rows.shape[0]):
            wa = mu[0, 1] if rule_rows[j, 0] == 0 else max(mu[0, 0], mu[0, 2])
            w = min(wa, mu[1, rule_rows[j, 1]], mu[2, rule_rows[j, 2]])
            o = rule_rows[j, 3]
            H[o] = max(H[o], w)
        agg[:] = 0.0
        for o in range(9):  # only the firing sets, on the sampled output grid
            if H[o] > 0.0:
                for g in range(grid.size):
                    agg[g] = max(agg[g], min(H[o], mu_out[o, g]))
        area = 0.0
        mom = 0.0
        h = grid[1] - grid[0]
        for g in range(1, grid.size):  # trapezoids of the piecewise-linear interpolant (eq. 34)
            x0, x1 = grid[g - 1], grid[g]
            area += h * (agg[g - 1] + agg[g]) / 2
            mom += h * (x0 * (2 * agg[g - 1] + agg[g]) + x1 * (agg[g - 1] + 2 * agg[g])) / 6
        f = mom / area if area > 0 else 0.0
        fa[k] = f
        for i in range(4):
            xn[i] = Phi[i, 0] * x[0] + Phi[i, 1] * x[1] + Phi[i, 2] * x[2] + Phi[i, 3] * x[3]
            xn[i] += Gf[i] * f + G0[i] * zr[k] + G1[i] * slope
        x[:] = xn
    return fa


def run_reference():
    out = np.empty((len(cars), r.shape[1]))
    for j, d in enumerate(designs):  # per design: the exact step and the acceleration row
        Phi, Gf, G0, G1, ca = discretise(d, FS)
        daz = 0.0  # no tyre damping: the road enters zk'' only through the state
        for i in range(8 * j, 8 * j + 8):  # its 8 road seeds, one after another
            out[i] = reference(Phi, Gf, G0, G1, ca, daz, r[i, :, 0], FS, tri, lims, rule_rows, grid, mu_out)
    return out


def run_ours():
    return simulate_batch(cars, r, FS, "fuzzy")


ref = run_reference()  # compiles the reference
ours = run_ours()  # compiles (or loads) ours
assert ours.engine == "numba", ours.engine
TOL_N = 1e-8  # a little above the measured 2.4e-9 N (operation order), peak force ~3 kN
np.testing.assert_allclose(ours.u[:, :, 0], ref, rtol=0, atol=TOL_N)
t_ref, t_ours = best_times([run_reference, run_ours], 3)
print(f"64 simulations of 10 s at 1 kHz, fuzzy, {ROAD}: numba reference {t_ref:.3f} s, ours {t_ours:.3f} s")
print(f"max |fa_ours - fa_ref| = {np.abs(ours.u[:, :, 0] - ref).max():.2g} N (asserted <= {TOL_N:g} N)")
(t_np,) = best_times([lambda: simulate_batch(cars, r, FS, "fuzzy", engine="numpy")], 3)
# one run: the outputs are computed on first access and then kept, so a repeat times a lookup
(t_metrics,) = best_times([lambda: [ours.summary(i) for i in range(len(cars))]], 1)
print(f"NumPy engine (no numba) {t_np:.2f} s; outputs and summary metrics of the 64 rows {t_metrics:.3f} s")
print(f"closed_loop_vs_numba_loop: {t_ref / t_ours:.2f}x")
