"""Transfer-function kernels on 10^6 random designs: lambdified vs hand-written vs subs.

Run: ``python bench/kernels.py [--n 1000000] [--repeat 9]``.  All three evaluate the
four transfer functions zk/zr, zp/zr, zk/fa, zp/fa (numerator and denominator
coefficients) in the same process; the SymPy ``subs`` route runs on a sample and is
extrapolated linearly.  Last lines: ``kernel_vs_handwritten_numpy: <x>x`` and
``kernel_vs_sympy_subs: <x>x`` (ratios > 1 mean the kernel is faster).
"""

import argparse
import time

import numpy as np
from timing import best_times

from qcar_sym import derivation as D
from qcar_sym import kernels
from qcar_sym.symbols import parameter_symbols

KEYS = D.TRANSFER_FUNCTIONS


def handwritten(m1, m2, cs, k1, k2):
    """The same coefficients typed by hand (eq. 25 and Cramer's rule), one output array.

    Written the fast way (contiguous rows, returned as a transposed view), the same
    memory layout as the kernel, so the ratio measures the generated code only.
    """
    n = m1.shape[0]
    out = np.empty((31, n))
    den = (m1 * m2, (m1 + m2) * cs, k2 * m1 + (m1 + m2) * k1, k2 * cs, k2 * k1)
    k2cs, k2k1 = den[3], den[4]
    cols = [k2cs, k2k1, *den, k2 * m1, k2cs, k2k1, *den, m2, 0.0, k2, *den, -m1, 0.0, 0.0, *den]
    for i, c in enumerate(cols):
        out[i] = c
    return out.T


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10**6)
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--subs-sample", type=int, default=200)
    a = ap.parse_args()
    rng = np.random.default_rng(0)
    base = np.array([200.0, 33.0, 1600.0, 9000.0, 2e5])
    P = tuple(b * rng.uniform(0.7, 1.3, a.n) for b in base)

    kern = kernels.transfer_functions(KEYS)
    kern(*(p[:10] for p in P))  # compile outside the timing
    res = kern(*P)
    flat = np.concatenate([np.concatenate(res[k], axis=-1) for k in KEYS], axis=-1)
    np.testing.assert_allclose(flat, handwritten(*P), rtol=1e-14)

    t_kernel, t_hand = best_times([lambda: kern(*P), lambda: handwritten(*P)], a.repeat)

    syms = parameter_symbols()
    polys = [D.transfer_function(k) for k in KEYS]
    exprs = [c for nm, dn in polys for c in (*nm.all_coeffs(), *dn.all_coeffs())]
    m = a.subs_sample
    t0 = time.perf_counter()
    sample = np.array(
        [[float(e.subs(dict(zip(syms, (p[i] for p in P), strict=True)))) for e in exprs] for i in range(m)]
    )
    t_subs = (time.perf_counter() - t0) * a.n / m
    np.testing.assert_allclose(sample, flat[:m], rtol=1e-12)

    print(f"designs: {a.n}, transfer functions: {', '.join(KEYS)}, best of {a.repeat}")
    print(f"lambdified kernel (cse) : {t_kernel * 1e3:10.2f} ms")
    print(f"hand-written NumPy      : {t_hand * 1e3:10.2f} ms")
    print(f"SymPy subs (extrapolated from {m}) : {t_subs:10.1f} s")
    print(f"kernel_vs_handwritten_numpy: {t_hand / t_kernel:.2f}x")
    print(f"kernel_vs_sympy_subs: {t_subs / t_kernel:.0f}x")


if __name__ == "__main__":
    main()
