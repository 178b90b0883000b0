"""Severity by running the consequence: for a paper-error row, correct the printed statement,
re-run what the paper concludes from it, and see whether the conclusion changes.

Each function returns ``(severity, text)``: ``"major"`` when the corrected statement changes
a conclusion, a design or a stability verdict of the paper, ``"minor"`` when it does not; the
text gives the numbers.  :data:`CONSEQUENCES` maps row ids to them (rows whose consequence needs
their own topic module's runs pass it as ``Spec.consequence`` there, e.g. ``flc-rules``); rows that
judge notation or typesetting are cosmetic by rule and run none; :data:`NOT_RUN` says, per row,
why no consequence can be run.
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

__all__ = ["ALMOST_SAME_PCT", "CONSEQUENCES", "NOT_RUN", "poles_of_printed_eq1"]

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


def _derived_poles() -> np.ndarray:
    """Poles [1/s] of the derived state matrix (eq. 20-22) at Tab. 1."""
    return np.linalg.eigvals(np.array(D.state_space()[0].subs(_tab1()), dtype=float))


def _eq1_body(ctx) -> tuple[str, str]:
    printed = poles_of_printed_eq1()
    derived = _derived_poles()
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


def _almost_same_pct(car) -> float:
    """Sec. 3's test for ``car``: largest % gap between a one-DOF estimate and eig(K, M)'s frequency."""
    return max(100 * abs(r["sdof"]["wn"] / r["paper"]["wn"] - 1) for r in routes.damping_table(car))


def _optimised_frequencies(ctx) -> tuple[str, str]:
    """sec. 1: sec. 3's comparison run for the optimised designs of Tab. 3 instead of Tab. 1."""
    from qcar_sym.paper import printed_rms

    cars = {"Tab. 1": QuarterCar.paper()}
    cars |= {
        f"Tab. 3 {k.upper()}": QuarterCar(
            **{n: float(printed_rms.TAB3[k][n]) for n in ("m1", "m2", "cs", "k1", "k2")}
        )
        for k in ("sqp", "ga")
    }
    gaps = {k: _almost_same_pct(c) for k, c in cars.items()}
    verdicts = {k: g <= ALMOST_SAME_PCT for k, g in gaps.items()}
    same = len(set(verdicts.values())) == 1
    return ("minor" if same else "major"), (
        "sec. 3's one-DOF vs eig(K, M) comparison run for each design gives a largest gap of "
        + ", ".join(f"{g:.2f} % ({k})" for k, g in gaps.items())
        + f": 'almost the same' ({ALMOST_SAME_PCT:g} %) {'keeps' if same else 'changes'} its verdict for the "
        "optimised model."
    )


def _zk_fa_numerator(forcing: sp.Matrix) -> np.ndarray:
    """Monic-denominator numerator of zk/fa at Tab. 1 for the right side ``forcing`` fa (eq. 2)."""
    s = sp.Symbol("s")
    M, C, K, _ = (X.subs(_tab1()) for X in D.mck())
    Z = M * s**2 + C * s + K
    num = (Z.adjugate() * forcing)[0]
    lead = sp.Poly(Z.det(), s).LC()
    return np.array([float(c / lead) for c in sp.Poly(sp.expand(num), s).all_coeffs()])


def _eq2_forcing(ctx) -> tuple[str, str]:
    """eq. 2: the poles need only M, C, K; sec. 5's zk/fa shows which right side the paper used."""
    printed = _zk_fa_numerator(paper.eq2_forcing().subs(signal("fa"), 1))  # fa in both rows
    derived = _zk_fa_numerator(D.mck()[3][:, 0])
    sec5 = np.array(paper.SEC5_TF_FA["zk/fa"], dtype=float)
    d_der, d_pr = (float(np.max(np.abs(n - sec5) / np.max(np.abs(sec5)))) for n in (derived, printed))
    sev = "minor" if d_der < d_pr else "major"
    return sev, (
        "the right side does not enter the poles (eig of M, C, K), so Tab. 2 and the stability verdict hold; the "
        f"zk/fa numerator with fa in both rows is {np.round(printed, 4).tolist()}, with the derived [fa, -fa] "
        f"{np.round(derived, 4).tolist()}, and sec. 5's printed {sec5.tolist()} is the derived one's (relative "
        f"distance {d_der:.0e}, the printed right side's {d_pr:.2f}): the paper's results already use the corrected "
        "equation; the road input is eq. 6's (row eq6)."
    )


def _residue_poles(ctx) -> tuple[str, str]:
    """sec. 3: the printed residues are used for nothing; the printed poles of the same call are right."""
    d = routes.pole_set_distance(paper.SEC3_RESIDUE["p"], _derived_poles())
    ok = d < 1e-4
    return ("minor" if ok else "major"), (
        f"the poles p of the same residue call are those of zk/fa (relative distance {d:.0e}), and sec. 3 computes "
        f"its frequencies and damping from the poles only: they {'hold' if ok else 'change'}; no number of the "
        "paper is computed from r or k."
    )


def _eq15_formula(ctx) -> tuple[str, str]:
    """eq. 15: the formula as written (m1) and as evaluated (m2) in sec. 3's 'almost the same' test."""
    tab, w_eig = paper.TAB1, float(paper.SEC3_NATURAL_FREQUENCIES[1])
    gaps = {m: 100 * abs(np.sqrt(tab["k2"] / tab[m]) / w_eig - 1) for m in ("m1", "m2")}
    printed = float(paper.EQ10_17["eq15_wn2"])
    used = min(gaps, key=lambda m: abs(np.sqrt(tab["k2"] / tab[m]) - printed))
    verdict = {m: g <= ALMOST_SAME_PCT for m, g in gaps.items()}
    return ("minor" if used == "m2" and verdict["m2"] else "major"), (
        f"sqrt(k2/m2) gives a wheel frequency {gaps['m2']:.2f} % from eig(K, M)'s {w_eig}, sqrt(k2/m1) "
        f"{gaps['m1']:.2f} %; the printed {printed} is nearest sqrt(k2/{used}) = {np.sqrt(tab['k2'] / tab[used]):.3f}, so the paper's 'almost the same' "
        f"({ALMOST_SAME_PCT:g} %) already rests on the corrected formula and holds."
    )


def _sec6_tf_used(ctx) -> tuple[str, str]:
    """sec. 6: the laplace printout feeds nothing; ssdata/ctrb/obsv use the tf's denominator."""
    den = np.array(paper.SEC6_MATLAB_TF["den"], dtype=float)
    d = routes.pole_set_distance(np.roots(den), paper.TAB2_POLES)
    A, B, C, _ = routes.matlab_ssdata(np.array(paper.SEC6_MATLAB_TF["num"], dtype=float), den)
    rc = controllability.rank(controllability.ctrb(A, B))
    ro = controllability.rank(controllability.obsv(A, C))
    ok = d < 1e-2 and rc == 4 and ro == 4
    return ("minor" if ok else "major"), (
        f"secs. 6-9 go on from tf(...)'s degree-4 denominator, whose roots are Tab. 2's poles (relative distance "
        f"{d:.0e}) and whose realisation has ranks {rc} (ctrb) and {ro} (obsv), not from the laplace printout: the "
        f"verdicts of secs. 8-9 {'hold' if ok else 'change'}."
    )


def _sec11_R_reading(ctx) -> tuple[str, str]:
    """sec. 11: with the unit m^3 the printed 6.5e-6 would be Gq(n0); R = 2 pi n0^2 Gq(n0) then. Re-optimise."""
    from qcar_sym.paper import optimise as O
    from qcar_sym.paper import printed_rms
    from qcar_sym.road.psd import N0

    factor = 2 * np.pi * N0**2
    a, b = (O.sqp(O.Problem(q=f * printed_rms.paper_intensity())) for f in (1.0, factor))
    moved = max(abs(b.x[n] / a.x[n] - 1) for n in a.x)
    same = moved < 1e-6 and a.feasible == b.feasible and a.active == b.active
    return ("minor" if same else "major"), (
        f"reading {printed_rms.SEC11_R} {printed_rms.SEC11_R_UNIT} as Gq(n0) makes R = 2 pi n0^2 Gq(n0) = "
        f"{factor:.4f} x the printed R; the exact SQP optimum then "
        + (
            "moves by less than 1e-6 (relative, every parameter)"
            if moved < 1e-6
            else f"moves by {moved:.1e} (relative)"
        )
        + f", feasible {a.feasible} -> "
        f"{b.feasible}, active bounds {'unchanged' if a.active == b.active else 'changed'}; only the RMS values "
        f"scale (body acceleration {a.objective:.4f} -> {b.objective:.4f} m/s^2): the design and its "
        f"feasibility {'hold' if same else 'change'}."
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
    "intro-natural-frequencies": _optimised_frequencies,
    "eq2": _eq2_forcing,
    "sec3-residue": _residue_poles,
    "eq15-wn2-formula": _eq15_formula,
    "sec6-laplace": _sec6_tf_used,
    "sec6-laplace-misuse": _sec6_tf_used,
    "sec11_R": _sec11_R_reading,
}

#: row id -> why no consequence can be run (one clause, appended to the reason of a minor-by-default row).
NOT_RUN = {
    "sec11-ga-cost": "a statement about the optimisers' cost, from which the paper computes no design or verdict "
    "(both designs are judged on their own in the tab3_* rows)",
    "flc-eq35": "the controller the paper runs is Fig. 9's table, which eq. 35's legend only names, so correcting "
    "the legend changes no rule or number",
    "sec13_sqp": "an iteration count is reported, not used: no design, feasibility or stability verdict is computed "
    "from it",
    "sec13_ga": "a generation count is reported, not used: no design, feasibility or stability verdict is computed "
    "from it",
}
