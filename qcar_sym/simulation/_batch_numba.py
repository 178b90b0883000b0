"""The compiled engine of :mod:`qcar_sym.simulation.batch_simulate` (imports numba; loaded only when used).

One function, compiled once (``cache=True``: later processes load it from ``__pycache__``),
steps every simulation of a batch over every sample: sensors, controller, exact plant
step, as the NumPy engine.  The fuzzy controller is the grid centroid of
:meth:`qcar_sym.control.flc.FuzzyController.__call__` (saturated inputs, min/max inference over
its rule table, the aggregate sampled on its output grid, trapezoid area and moment), so
any :class:`~qcar_sym.control.flc.FuzzyController` with ``defuzz="grid"`` runs here.
Its triangles are :func:`qcar_sym.control.flc.membership.trimf_scalar` compiled from the
same source.  Numba's on-disk cache is keyed by this file only: after editing
``trimf_scalar``, touch this file (or clear its ``__pycache__``) so the loop recompiles.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from qcar_sym.control.flc.membership import INPUT_LABELS, trimf_scalar

__all__ = ["flc_tables", "run"]


def flc_tables(flc):
    """Arrays of a grid-centroid FuzzyController: (tri (3, n_sets, 3), lo_hi (3, 2), gains (3,),
    rules (n_rules, 4) int: acc antecedent (0 ZE, 1 P or N), vel set, defl set, output set,
    mu (n_out, n_grid), wa, wm, output gain)."""
    if tuple(flc.inputs[0].labels) != INPUT_LABELS:
        raise ValueError("the compiled FLC expects the acceleration sets N, ZE, P")
    if len({len(v.triangles) for v in flc.inputs}) != 1:
        raise ValueError("the compiled FLC expects the same number of sets on every input")
    tri = np.array([v.triangles for v in flc.inputs], dtype=float)
    lo_hi = np.array([[v.lo, v.hi] for v in flc.inputs])
    io = np.array([flc.output.index(r[3]) for r in flc.rules])
    rules = np.stack([flc._ia, flc._iv, flc._id, io], axis=1).astype(np.int64)
    return (
        tri,
        lo_hi,
        np.array(flc.input_gains, dtype=float),
        rules,
        np.ascontiguousarray(flc._mu),
        np.ascontiguousarray(flc._wa),
        np.ascontiguousarray(flc._wm),
        float(flc.output_gain),
    )


#: The controller's triangle, compiled from its one source (inlined into the loop).
_tri1 = nb.njit(inline="always")(trimf_scalar)


@nb.njit(cache=True, inline="always")
def _flc(acc, vel, defl, tri, lo_hi, gains, rules, mu_out, wa, wm, out_gain, mus, H, agg):
    n_sets = tri.shape[1]
    for i in range(3):
        x = (acc if i == 0 else vel if i == 1 else defl) * gains[i]
        x = min(max(x, lo_hi[i, 0]), lo_hi[i, 1])
        for s in range(n_sets):
            mus[i, s] = _tri1(x, tri[i, s, 0], tri[i, s, 1], tri[i, s, 2])
    a_ze = mus[0, 1]
    a_pn = max(mus[0, 0], mus[0, 2])
    H[:] = 0.0
    for r in range(rules.shape[0]):
        wa_ = a_ze if rules[r, 0] == 0 else a_pn
        w = min(min(wa_, mus[1, rules[r, 1]]), mus[2, rules[r, 2]])
        o = rules[r, 3]
        if w > H[o]:
            H[o] = w
    # the aggregate on the grid (only the sets that fire add to it)
    agg[:] = 0.0
    for k in range(mu_out.shape[0]):
        h = H[k]
        if h > 0.0:
            for g in range(mu_out.shape[1]):
                agg[g] = max(agg[g], min(h, mu_out[k, g]))
    area = 0.0
    mom = 0.0
    for g in range(mu_out.shape[1]):
        area += agg[g] * wa[g]
        mom += agg[g] * wm[g]
    if area <= 0.0:
        return 0.0
    return out_gain * mom / area


@nb.njit(cache=True, inline="always")
def _step(P, Bu, Bw, x, u, w, b, k, xn):
    """The exact plant step of simulation ``b`` at sample ``k``: x <- P x + Bu u + Bw w[b, k]."""
    nx = x.shape[0]
    for i in range(nx):
        s = 0.0
        for j in range(nx):
            s += P[i, j] * x[j]
        for a in range(u.shape[0]):
            s += Bu[i, a] * u[a]
        for q in range(w.shape[2]):
            s += Bw[i, q] * w[b, k, q]
        xn[i] = s
    for i in range(nx):
        x[i] = xn[i]


@nb.njit(cache=True)
def _loop(
    kind,
    Phi,
    Gu,
    Gw,
    S,
    Saw,
    w,
    x0,
    gain,
    sky,
    limit,
    flc,
    X,
    U,
):
    tri, lo_hi, gains, rules, mu_out, wa, wm, out_gain = flc
    B, n, m_w = w.shape
    nx = Phi.shape[1]
    m_u = Gu.shape[2]
    x = np.empty(nx)
    xn = np.empty(nx)
    u = np.zeros(m_u)
    meas = np.empty(3 * m_u)
    mus = np.empty((3, tri.shape[1]))
    H = np.empty(mu_out.shape[0])
    agg = np.empty(mu_out.shape[1])
    for b in range(B):
        # this simulation's matrices, contiguous and local
        P = Phi[b].copy()
        Bu = Gu[b].copy()
        Bw = Gw[b].copy()
        Sb = S[b].copy()
        Sw = Saw[b].copy()
        Kb = gain[b].copy()
        for i in range(nx):
            x[i] = x0[b, i]
        for k in range(n):
            for i in range(nx):
                X[b, k, i] = x[i]
            if kind == 3 or kind == 1:
                for j in range(3 * m_u):
                    s = 0.0
                    for i in range(nx):
                        s += Sb[j, i] * x[i]
                    meas[j] = s
            for a in range(m_u):
                if kind == 0:
                    f = 0.0
                elif kind == 1:
                    f = min(max(-sky[b, a] * meas[m_u + a], -limit), limit)
                elif kind == 2:
                    s = 0.0
                    for i in range(nx):
                        s += Kb[a, i] * x[i]
                    f = min(max(-s, -limit), limit)
                else:
                    acc = meas[a]
                    for q in range(m_w):
                        acc += Sw[a, q] * w[b, k, q]
                    f = _flc(
                        acc,
                        meas[m_u + a],
                        meas[2 * m_u + a],
                        tri,
                        lo_hi,
                        gains,
                        rules,
                        mu_out,
                        wa,
                        wm,
                        out_gain,
                        mus,
                        H,
                        agg,
                    )
                u[a] = f
                U[b, k, a] = f
            _step(P, Bu, Bw, x, u, w, b, k, xn)


_DUMMY = None


def _dummy_tables():
    global _DUMMY
    if _DUMMY is None:
        _DUMMY = (
            np.zeros((3, 3, 3)),
            np.zeros((3, 2)),
            np.ones(3),
            np.zeros((1, 4), dtype=np.int64),
            np.zeros((1, 3)),
            np.zeros(3),
            np.zeros(3),
            1.0,
        )
    return _DUMMY


def run(kind, Phi, Gu, Gw, S, Saw, w, x0, gain, sky, limit, fuzzy):
    """(X, U) of the batch; ``fuzzy`` is the model_simulate fuzzy controller (kind 3) or None."""
    tables = flc_tables(fuzzy.flc) if fuzzy is not None else _dummy_tables()
    B, n, _ = w.shape
    X = np.empty((B, n, Phi.shape[1]))
    U = np.empty((B, n, Gu.shape[2]))
    c = np.ascontiguousarray
    _loop(
        int(kind),
        c(Phi),
        c(Gu),
        c(Gw),
        c(S),
        c(Saw),
        c(w),
        c(x0),
        c(gain, dtype=float),
        c(sky, dtype=float),
        float(limit),
        tables,
        X,
        U,
    )
    return X, U
