"""Severity by running the consequence: for a paper-error row, correct the printed statement,
re-run what the paper concludes from it, and see whether the conclusion changes.

Each function returns ``(severity, text)``: ``"major"`` when the corrected statement changes
a conclusion, a design or a stability verdict of the paper, ``"minor"`` when it does not; the
text gives the numbers.  :data:`CONSEQUENCES` maps row ids to them (the one place; rows that
judge notation or typesetting are cosmetic by rule and run none).
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from qcar_sym import derivation as D
from qcar_sym.analysis import controllability
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.symbols import signal, sym, t
from qcar_sym.paper import printed as paper
from qcar_sym.paper import routes

__all__ = ["ALMOST_SAME_PCT", "CONSEQUENCES", "poles_of_printed_eq1"]

#: Our reading of "almost the same" (sec. 3 and 13): within this many per cent.
ALMOST_SAME_PCT = 5.0


def _tab1() -> dict:
    return {sym(k): v for k, v in paper.TAB1.items()}


def poles_of_printed_eq1() -> np.ndarray:
    """Poles [1/s] of the car as eq. 1 prints it (its M, C, K read off the printed residuals), Tab. 1.

    Examples
    --------
    >>> bool(poles_of_printed_eq1().real.max() > 0)  # the printed damper sign makes the body unstable
    True
    """
    q = [signal("zk"), signal("zp")]
    res = [r.subs(signal("fa"), 0).subs(signal("zr"), 0) for r in paper.eq1()]

    def coef(order: int) -> sp.Matrix:
        return sp.Matrix(2, 2, lambda i, j: sp.diff(res[i], sp.diff(q[j], (t, order)) if order else q[j]))

    M, C, K = (np.array(coef(o).subs(_tab1()), dtype=float) for o in (2, 1, 0))
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])
    return np.linalg.eigvals(A)


def _eq1_body(ctx) -> tuple[str, str]:
    printed = poles_of_printed_eq1()
    derived = np.linalg.eigvals(np.array(D.state_space()[0].subs(_tab1()), dtype=float))
    d_der = routes.pole_set_distance(derived, paper.TAB2_POLES)
    d_pr = routes.pole_set_distance(printed, paper.TAB2_POLES)
    sev = "minor" if d_der < d_pr else "major"
    return sev, (
        f"eq. 1 as printed gives poles with largest real part {printed.real.max():+.4f} 1/s "
        f"({'unstable' if printed.real.max() > 0 else 'stable'}), the derived sign {derived.real.max():+.4f} 1/s; "
        f"Tab. 2 is the derived model's (relative distance {d_der:.0e}, the printed one's {d_pr:.2f}), so the "
        "paper's poles and stability verdict already rest on the corrected equation."
    )


def _sdof_verdict(ctx) -> tuple[str, str]:
    w_eig = float(paper.SEC3_NATURAL_FREQUENCIES[1])
    printed = float(paper.EQ10_17["eq15_wn2"])
    num, den = (float(x) for x in paper.EQ10_17["eq15_wn2_evaluated"])
    exact = float(np.sqrt(num / den))
    d_p, d_e = (100 * abs(w / w_eig - 1) for w in (printed, exact))
    same = (d_p <= ALMOST_SAME_PCT) == (d_e <= ALMOST_SAME_PCT)
    return ("minor" if same else "major"), (
        f"with the corrected {exact:.4f} rad/s the one-DOF wheel frequency differs from eig(K, M)'s {w_eig} by "
        f"{d_e:.2f} % instead of {d_p:.2f} %, so 'almost the same' ({ALMOST_SAME_PCT:g} %) "
        f"{'keeps' if same else 'changes'} its verdict."
    )


def _physical_ranks(ctx) -> tuple[str, str]:
    res = controllability.physical(QuarterCar.paper(), "fa", "zk")
    ok = res["rank_Qc"] == 4 and res["rank_Qo"] == 4
    return ("minor" if ok else "major"), (
        f"the test done on the car's own state (zk, zp, zk', zp'), input fa, output zk, gives rank Qc = "
        f"{res['rank_Qc']} and rank Qo = {res['rank_Qo']}: the verdicts 'controllable' and 'observable' "
        f"{'hold' if ok else 'change'}."
    )


def _lyapunov_verdict(ctx) -> tuple[str, str]:
    from qcar_sym.analysis import stability

    ly = stability.lyapunov(QuarterCar.paper())
    ok = bool(ly["eigenvalues"].min() > 0)
    return ("minor" if ok else "major"), (
        f"a valid Lyapunov test (A^T P + P A = -I) gives P with smallest eigenvalue {ly['eigenvalues'].min():.4f}: "
        f"the stability verdict {'holds' if ok else 'changes'}."
    )


def _numerator_fix(ctx) -> tuple[str, str]:
    """sec. 6 numerator: with k2 cs for k2 k1 cs, do the ssdata/ctrb/obsv verdicts of sec. 6-9 change?"""
    k2, k1, cs = (paper.TAB1[n] for n in ("k2", "k1", "cs"))
    num = np.array([k2 * cs, k2 * k1])
    den = np.array(paper.SEC6_MATLAB_TF["den"], dtype=float)
    A, B, C, _ = routes.matlab_ssdata(num, den)
    rc = controllability.rank(controllability.ctrb(A, B))
    ro = controllability.rank(controllability.obsv(A, C))
    ok = rc == 4 and ro == 4
    return ("minor" if ok else "major"), (
        f"with the numerator k2 cs s + k2 k1 the realisation's ranks are {rc} (ctrb) and {ro} (obsv): the "
        f"printed verdicts of sec. 8-9 {'hold' if ok else 'change'}; only the printed F, G, C and Qo values change."
    )


def _zeta_route(ctx) -> tuple[str, str]:
    """eq. 10-12 with zeta = -Re(p)/|p|: does 'almost the same' (eig(K, M) vs the pole route) change?"""
    poles = np.array(paper.TAB2_POLES)[[2, 0]]  # mode 1 (slow), mode 2
    w_eig = np.array(paper.SEC3_NATURAL_FREQUENCIES, dtype=float)
    wn = np.abs(poles)  # -Re(p)/zeta with zeta = -Re(p)/|p|
    d = float(100 * np.max(np.abs(wn / w_eig - 1)))
    ok = d <= ALMOST_SAME_PCT
    return ("minor" if ok else "major"), (
        f"with zeta = -Re(p)/|p| eq. 12 gives wn = |p| = {wn[0]:.4f}, {wn[1]:.4f} rad/s, within {d:.1f} % of "
        f"eig(K, M)'s {w_eig[0]:g}, {w_eig[1]:g}: 'almost the same' ({ALMOST_SAME_PCT:g} %) "
        f"{'keeps' if ok else 'changes'} its verdict."
    )


#: row id -> ctx -> (severity, text): the consequence of correcting the row, run.
CONSEQUENCES = {
    "eq1-body": _eq1_body,
    "eq15-wn2": _sdof_verdict,
    "eq10-zeta1": _zeta_route,
    "eq10-zeta2": _zeta_route,
    "eq10-wd1": _zeta_route,
    "eq10-wd2": _zeta_route,
    "sec4-eq19-sign": _lyapunov_verdict,
    "sec4-Q-vacuity": _lyapunov_verdict,
    "sec4-Q-listing": _lyapunov_verdict,
    "sec8-ctrb-vacuous": _physical_ranks,
    "sec9-obsv-vacuous": _physical_ranks,
    "sec6-num": _numerator_fix,
}
