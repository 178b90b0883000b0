"""An independent closed loop of the paper's quarter car, typed by hand for the tests.

State (zk, zp, zk', zp') from the free-body equations (ct = 0):
m1 zk'' = -k1 (zk - zp) - cs (zk' - zp') + fa,  m2 zp'' = k1 (zk - zp) + cs (zk' - zp') - k2 (zp - zr) - fa.
The exact ZOH (force) / FOH (road) step comes from ``scipy.linalg.expm`` of the augmented
matrix; the controllers are written from their definitions: skyhook 2 sqrt(k1 m1), the LQR on
the relative state xi = (zk - zp, zp - zr, zk', zp') with Bryson weights a0 = 1 m/s^2,
s0 = 0.05 m, t0 = (m1 + m2) g / k2, f0 = 4000 N; every force saturated at 4000 N.
"""

import math

import numpy as np
from scipy.linalg import expm

G = 9.81
LIMIT = 4000.0


def plant(p):
    m1, m2, cs, k1, k2 = (p[k] for k in ("m1", "m2", "cs", "k1", "k2"))
    A = np.array(
        [
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [-k1 / m1, k1 / m1, -cs / m1, cs / m1],
            [k1 / m2, -(k1 + k2) / m2, cs / m2, -cs / m2],
        ]
    )
    bf = np.array([0, 0, 1 / m1, -1 / m2])
    bz = np.array([0, 0, 0, k2 / m2])
    return A, bf, bz


def lqr_gain(p):
    """K of fa = -K xi (relative state), by control.lqr with the cross term of zk'' = ca xi + da fa."""
    import control

    A, bf, bz = plant(p)
    T = np.array([[1.0, -1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    Ti = np.linalg.inv(T)
    Ax, Bx = T @ A @ Ti, (T @ bf)[:, None]
    ca, da = A[2] @ Ti, bf[2]
    a0, s0, t0, f0 = 1.0, 0.05, (p["m1"] + p["m2"]) * G / p["k2"], LIMIT
    Q = np.outer(ca, ca) / a0**2
    Q[0, 0] += 1 / s0**2
    Q[1, 1] += 1 / t0**2
    K, _, _ = control.lqr(Ax, Bx, Q, np.array([[1 / f0**2 + da**2 / a0**2]]), (ca * da / a0**2)[:, None])
    return np.asarray(K)[0]


def controller(name, p, flc=None):
    """``ctrl(x, zr, acc) -> fa`` by name."""
    clip = lambda f: min(max(f, -LIMIT), LIMIT)  # noqa: E731
    if name == "passive":
        return lambda x, zr, acc: 0.0
    if name == "skyhook":
        c = 2.0 * math.sqrt(p["k1"] * p["m1"])
        return lambda x, zr, acc: clip(-c * x[2])
    if name == "lqr":
        k = lqr_gain(p)
        return lambda x, zr, acc: clip(
            -(k[0] * (x[0] - x[1]) + k[1] * (x[1] - zr) + k[2] * x[2] + k[3] * x[3])
        )
    if name == "fuzzy":
        from qcar_sym.control.flc import FuzzyController

        f = FuzzyController() if flc is None else flc
        return lambda x, zr, acc: float(f(acc, x[2], x[2] - x[3]))
    raise ValueError(name)


def closed_loop(p, zr, fs, name, measured=False, flc=None):
    """dict of zk, zp, body_acc, wheel_acc, suspension_travel, tyre_force, fa over the road zr [m]."""
    A, bf, bz = plant(p)
    n = 4
    Aa = np.zeros((n + 3, n + 3))
    Aa[:n, :n], Aa[:n, n], Aa[:n, n + 1] = A, bf, bz
    Aa[n + 1, n + 2] = 1.0  # z' = s over a step
    E = expm(Aa / fs)
    Phi, Gf, Gz, Gs = E[:n, :n], E[:n, n], E[:n, n + 1], E[:n, n + 2]
    ctrl = controller(name, p, flc)
    zr = np.asarray(zr, dtype=float)
    slope = np.append(np.diff(zr) * fs, 0.0)
    X, fa = np.empty((zr.size, 4)), np.empty(zr.size)
    x, f = np.zeros(4), 0.0
    for k in range(zr.size):
        X[k] = x
        acc = A[2] @ x + (bf[2] * f if measured else 0.0)
        f = float(ctrl(x, zr[k], acc))
        fa[k] = f
        x = Phi @ x + Gf * f + Gz * zr[k] + Gs * slope[k]
    return {
        "zk": X[:, 0],
        "zp": X[:, 1],
        "body_acc": X @ A[2] + bf[2] * fa,
        "wheel_acc": X @ A[3] + bf[3] * fa + bz[3] * zr,
        "suspension_travel": X[:, 0] - X[:, 1],
        "tyre_force": p["k2"] * (zr - X[:, 1]),
        "fa": fa,
    }
