"""Specs for sec. 3, 4, 7-9 and 13: modes, poles, damping, stability, ctrb/obsv, sensitivity."""

from __future__ import annotations

import itertools
from functools import cache

import numpy as np

from qcar_sym.analysis import controllability, sensitivity, stability
from qcar_sym.analysis.lti import linear_model
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.symbols import PARAMETERS
from qcar_sym.paper import printed as paper
from qcar_sym.paper import routes

from . import AtMost, Near, Rounds, Same, Spec, half_unit, within_printed
from .consequences import ALMOST_SAME_PCT  # our reading of "almost the same" (sec. 3, 13)
from .edit_search import Found, search, sign_flips
from .equations import listing_rows, matrix_search, token_edit_classes

_EYE4 = "[1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1]"

ORDER = 20
NB2 = "02-modes-and-poles.ipynb"
NB3 = "03-stability-controllability-observability.ipynb"
NB5 = "05-parametric-sensitivity.ipynb"
E = paper.EQ10_17
_EQ10_17 = f"{NB2} sec. 5"  # where eq. 10-17 are checked
TWO_PI = 2 * np.pi


def _c(z) -> str:
    return f"{z.real:.4f}{z.imag:+.4f}j"


def _f(x) -> float:
    return float(f"{x:.6g}")


@cache
def _ctx() -> dict:
    car = QuarterCar.paper()
    lm = linear_model(car)
    w, u = lm.natural_frequencies, lm.mode_shapes
    return dict(
        car=car,
        w=w,
        u=u,
        p=lm.poles,
        conv=routes.poles_by_convolution(car),
        res=routes.poles_by_residue(car),
        gen=routes.poles_by_generalised_eig(car),
        tab=routes.damping_table(car),
        A=routes.state_space(car)[0],
        B=routes.state_space(car)[1],
    )


def eigenvector_residual(V: np.ndarray, j: int) -> float:
    """Relative residual of column ``j`` of printed eigenvectors ``V`` for eigenvalue ``s_j``.

    Parameters
    ----------
    V : array_like
        Printed eigenvector matrix (columns).
    j : int
        Column index.
    """
    g = _ctx()["gen"]
    lam = paper.SEC3_EIG_S[j]
    Vn = routes.matlab_normalise(np.asarray(V))
    Mj = g["A"] - lam * g["B"]
    return float(np.linalg.norm(Mj @ Vn[:, j]) / (np.linalg.norm(Mj, 2) * np.linalg.norm(Vn[:, j])))


def eigenvector_sign_repair(cols=(2, 3)) -> dict:
    """The fewest real-part sign flips (same rows in both columns) that make ``cols`` eigenvectors.

    Tries every set of 1 or 2 rows; returns the rows (1-based), and the residual before and after.

    Parameters
    ----------
    cols : tuple of int
        Columns to repair.
    """
    V0 = np.array(paper.SEC3_EIG_V)
    before = max(eigenvector_residual(V0, j) for j in cols)
    best, tried = None, []
    for k in (1, 2):
        for rows in itertools.combinations(range(4), k):
            V = V0.copy()
            for i in rows:
                V[i, list(cols)] = -V[i, list(cols)].real + 1j * V[i, list(cols)].imag
            r = max(eigenvector_residual(V, j) for j in cols)
            tried.append((r, [i + 1 for i in rows]))
            if best is None or r < best[0]:
                best = (r, rows)
    hits = tuple(
        f"rows {' and '.join(map(str, rows))} (residual {r:.0e})" for r, rows in sorted(tried) if r <= 1e-3
    )
    return {
        "before": before,
        "after": best[0],
        "rows": [i + 1 for i in best[1]],
        "found": Found("minus sign", len(tried), hits),
    }


def _num(
    id, where, quantity, printed, value, holds, fails="differs.", evidence=_EQ10_17, checks="value", ours=None
):
    """A row judging one printed number by :class:`Rounds` (the default evidence: eq. 10-17's notebook)."""
    return Spec(
        id,
        where,
        quantity,
        printed,
        lambda: dict(value=float(value()), ours=_f(ours() if ours else value())),
        Rounds(printed),
        holds,
        fails,
        evidence,
        checks=checks,
    )


def _conv():
    conv = _ctx()["conv"]
    value = (*(conv["C"] / 1e9), *conv["e"], *(conv["f"] / 1e9))
    ours = (
        f"C={np.round(conv['C'] / 1e9, 4).tolist()}, e={conv['e'].astype(int).tolist()}, "
        f"f={np.round(conv['f'] / 1e9, 4).tolist()}"
    )
    return dict(value=value, ours=ours)


def _pole(i):
    def f():
        q = paper.TAB2_POLES[i]
        z = min(_ctx()["p"], key=lambda x: abs(x - q))
        return dict(value=(z.real, z.imag), ours=_c(z))

    return f


def _residue():
    res = _ctx()["res"]
    pr = np.array(paper.SEC3_RESIDUE["r"])

    def mismatch(r):
        d = pr[:, None] - np.asarray(r)[None, :]
        return float(np.maximum(np.abs(d.real), np.abs(d.imag)).min(axis=1).max())

    return dict(
        value=mismatch(res["r_zk"]),
        column_reading=mismatch(res["paper_r"]),
        r_zk=np.abs(res["r_zk"]).max(),
        ours=f"r = {', '.join(_c(z) for z in res['paper_r'])}; k = {np.round(res['paper_k'], 4).tolist()}",
    )


def _eigvec(cols):
    def f():
        r = max(eigenvector_residual(np.array(paper.SEC3_EIG_V), j) for j in cols)
        out = dict(value=r, ours=f"relative residual {r:.1e}")
        if cols == (2, 3):
            out["repair"] = eigenvector_sign_repair(cols)
        return out

    return f


def _mode(i, key):
    def f():
        tab = _ctx()["tab"][i]
        return dict(value=tab["exact"][key], paper_route=tab["paper"][key], p=_ctx()["p"][2 * i], tab=tab)

    return f


def _interval_quotient(num: str, den: str) -> tuple[float, float]:
    """Range of -num/den over the rounding intervals (half a unit) of two printed numbers."""
    n, d = float(num), float(den)
    hn, hd = half_unit(num), half_unit(den)
    ends = [-(n + a) / (d + b) for a in (-hn, hn) for b in (-hd, hd)]
    return min(ends), max(ends)


def _wn_from_inputs(i: int) -> Spec:
    """Eq. 12's wn = -Re(p)/zeta, judged (as every printed value derived from printed values)
    by whether it follows from its printed inputs within their rounding."""
    re, zeta, wn = E[f"eq11_re{i + 1}"], E[f"eq10_zeta{i + 1}"], E[f"eq12_wn{i + 1}"]
    lo, hi = _interval_quotient(re, zeta)

    def compute():
        tab = _ctx()["tab"][i]
        return dict(
            value=float(wn),
            modulus=tab["exact"]["wn"],
            undamped=tab["paper"]["wn"],
            ours=_f(round(tab["exact"]["wn"], 4)),
        )

    return Spec(
        f"eq12-wn{i + 1}",
        "eq. 12",
        f"wn{i + 1} = {re}/-{zeta} [rad/s]",
        wn,
        compute,
        Near((lo + hi) / 2, (hi - lo) / 2),
        lambda c: (
            f"Follows from the printed {re} and {zeta} (over their rounding, -Re/zeta lies in [{lo:.4f}, {hi:.4f}]); "
            f"it is the undamped w = {c['undamped']:.4f} of eig(K, M) that sec. 3 calls the natural frequency, "
            f"{'only through rounding zeta to ' + zeta if not within_printed(wn, c['undamped']) else 'exactly'}. "
            f"Only the route is circular (zeta was obtained by dividing by it); the pole modulus is {c['modulus']:.4f}."
        ),
        lambda c: (
            f"Outside [{lo:.4f}, {hi:.4f}], the range -{re}/{zeta} covers over the rounding of its inputs."
        ),
        f"{NB2} sec. 5",
        checks="value",
    )


def _wd2():
    tab = _ctx()["tab"][1]
    return dict(value=tab["paper"]["wd"], exact=tab["exact"]["wd"], ours=_f(tab["exact"]["wd"]))


def _sdof(i, key):
    return lambda: _ctx()["tab"][i]["sdof"][key]


def _eq15_formula():
    num, den = (float(x) for x in E["eq15_wn2_evaluated"])
    tab = paper.TAB1
    used = next(n for n in ("m1", "m2") if tab[n] == den)
    return dict(
        value=used,
        as_written=np.sqrt(tab["k2"] / tab["m1"]),
        ours=f"evaluated with {den:g} = {used}",
    )


def _almost_same():
    c = _ctx()
    tab = c["tab"]
    d = 100 * max(abs(tab[i]["sdof"]["wn"] / c["w"][i] - 1) for i in range(2))
    return dict(value=d, ours=f"within {d:.1f} %")


def _lyap():
    return routes.paper_lyapunov_check(_ctx()["car"])


def _sec4_C():
    chk = _lyap()
    return dict(
        value=tuple((chk["C"] / 1e3).ravel()),
        ours=np.array2string(chk["C"] / 1e3, precision=4).replace("\n", ""),
    )


def _sec4_conclusion():
    chk = _lyap()
    ly = stability.lyapunov(_ctx()["car"])
    return dict(
        value=bool(chk["eigenvalues"].min() > 0),
        eig=chk["eigenvalues"],
        P_min=ly["eigenvalues"].min(),
        ours=f"eig(C) = {np.round(chk['eigenvalues'], 2).tolist()}",
    )


def _sec4_definite():
    A = _ctx()["A"]
    sym_eig = np.linalg.eigvalsh(A + A.T)
    definite = bool(sym_eig.min() > 0 or sym_eig.max() < 0)
    return dict(
        value=definite,
        sym_eig=sym_eig,
        max_re=float(_ctx()["p"].real.max()),
        ours=f"eig(A + A^T) = {np.round(sym_eig, 2).tolist()}",
    )


def _eq19_sign():
    chk = _lyap()
    printed = np.array([[float(x) for x in r] for r in paper.SEC4["C"]]) * 1e3
    AQ = chk["C"]  # A Q + Q A^T with Q = I
    sign = min((+1, -1), key=lambda sg: np.abs(printed - sg * AQ).max())
    return dict(value=sign, ours=f"printed C = {'+' if sign > 0 else '-'}(A Q + Q A^T)")


def _a31():
    printed_C13 = float(paper.SEC4["C"][0][2]) * 1e3
    A = _ctx()["A"]
    needed = printed_C13 - A[0, 2]  # C = A + A^T: C(1,3) = A(1,3) + A(3,1)
    car = _ctx()["car"]
    A_plus = A.copy()
    A_plus[2, 0] = car.k1 / car.m1  # the listing as printed
    B = _ctx()["B"]
    cl_plus = np.linalg.eigvals(A_plus - B[:, [0]] @ routes.paper_k())
    found = search("minus sign", sign_flips(A_plus), lambda E: _matches_sec4_printout(E, B))
    return dict(value=needed, listing=car.k1 / car.m1, cl_plus=cl_plus, found=found, ours=_f(A[2, 0]))


def _matches_sec4_printout(A, B) -> bool:
    """The listing's A gives sec. 4's printout: C = A + A^T to the printed digits and eig(A - B K) to 1e-5."""
    printed_C = [x for r in paper.SEC4["C"] for x in r]
    C = (A + A.T) / 1e3
    if not all(within_printed(p, v) for p, v in zip(printed_C, C.ravel(), strict=True)):
        return False
    cl = np.linalg.eigvals(A - B[:, [0]] @ routes.paper_k())
    return routes.pole_set_distance(cl, paper.SEC4["closed_loop"]) <= 1e-5


def _q_listing():
    rows = listing_rows(paper.SEC4_LISTING_Q)
    found = matrix_search(paper.SEC4_LISTING_Q, _EYE4)
    return dict(value=rows, edit=found["edit"], tried=found["tried"], ours=f"entries per row {list(rows)}")


def _closed_loop():
    cl = stability.closed_loop_poles(_ctx()["car"], routes.paper_k())
    return dict(
        value=routes.pole_set_distance(cl, paper.SEC4["closed_loop"]),
        max_re=float(cl.real.max()),
        ours=", ".join(_c(z) for z in cl),
    )


def _roots_negative():
    c = _closed_loop()
    return dict(value=c["max_re"], ours=f"largest real part {c['max_re']:.4f}")


@cache
def _listing_ss():
    Am, Bm, Cm, _ = routes.matlab_ssdata(paper.SEC6_MATLAB_TF["num"], paper.SEC6_MATLAB_TF["den"])
    return Am, Bm, Cm


def _Qc():
    Am, Bm, _ = _listing_ss()
    Qc = controllability.ctrb(Am, Bm)
    return dict(value=tuple((Qc / 1e8).ravel()), ours=np.array2string(Qc[:, 3] / 1e8, precision=4))


def _Qo():
    Am, _, Cm = _listing_ss()
    Qo = controllability.obsv(Am, Cm)
    return dict(value=tuple((Qo / 1e7).ravel()), ours=np.array2string(Qo[3] / 1e7, precision=4))


def _rank(which):
    def f():
        Am, Bm, Cm = _listing_ss()
        M = controllability.ctrb(Am, Bm) if which == "Qc" else controllability.obsv(Am, Cm)
        phys = controllability.physical(_ctx()["car"], "fa", "zk")
        r = controllability.rank(M)
        return dict(value=r, phys=phys[f"rank_{which}"], ours=f"{r} (physical: {phys[f'rank_{which}']})")

    return f


def _qo_formula():
    Am, _, Cm = _listing_ss()
    n = Am.shape[0]
    row = np.hstack([Cm @ np.linalg.matrix_power(Am, k) for k in range(n)])  # [C, CA, ..., CA^(n-1)]
    literal = row.T  # the whole row transposed: one column
    stacked = np.vstack([Cm @ np.linalg.matrix_power(Am, k) for k in range(n)])  # the blocks stacked
    r, r_lit = (int(np.linalg.matrix_rank(m)) for m in (stacked, literal))
    return dict(
        value=r,
        literal=r_lit,
        shape=literal.shape,
        n=n,
        ours=f"stacked rank {r}; literal {literal.shape[0]}x{literal.shape[1]}, rank {r_lit}",
    )


def _mass():
    car = _ctx()["car"]
    und = sensitivity.undamped_log_sensitivity(car)
    dam = sensitivity.damped_log_sensitivity(car)
    top = [PARAMETERS[int(np.argmax(np.abs(und[i])))] for i in range(2)]
    spring = [max(abs(und[i, PARAMETERS.index(k)]) for k in ("k1", "k2")) for i in range(2)]
    zeta_top = [PARAMETERS[int(np.argmax(np.abs(dam["zeta"][i])))] for i in range(2)]
    return dict(
        value=all(t in ("m1", "m2") for t in top),
        und=und,
        top=top,
        spring=spring,
        zeta_top=zeta_top,
        dam=dam,
        ours=f"d ln w1/d ln m1 = {und[0, 0]:.3f}, d ln w1/d ln k1 = {und[0, 3]:.3f}, "
        f"d ln zeta1/d ln cs = {dam['zeta'][0, 2]:.3f}",
    )


def _pole_text(c) -> str:
    p = c["p"]
    return f"{-p.real:.4f}/{abs(p):.4f}"


def specs() -> list[Spec]:
    g_text = "differs from eig(K, M)."
    out = [
        _num(
            "sec3-w1",
            "sec. 3",
            "undamped natural frequency w1 [rad/s]",
            f"{paper.SEC3_NATURAL_FREQUENCIES[0]:.4f}",
            lambda: _ctx()["w"][0],
            "sqrt of the smaller eigenvalue of eig(K, M).",
            g_text,
            f"{NB2} sec. 1",
        ),
        _num(
            "sec3-w2",
            "sec. 3",
            "undamped natural frequency w2 [rad/s]",
            f"{paper.SEC3_NATURAL_FREQUENCIES[1]:.4f}",
            lambda: _ctx()["w"][1],
            "sqrt of the larger eigenvalue of eig(K, M).",
            g_text,
            f"{NB2} sec. 1",
        ),
        Spec(
            "sec3-u",
            "sec. 3",
            "mass-normalised mode shapes",
            "[" + "; ".join(" ".join(f"{x:.4f}" for x in r) for r in paper.SEC3_MODE_SHAPES) + "]",
            lambda: _shapes(),
            AtMost(5e-5 + 1e-12),
            "Equal to the printed 4 decimals; MATLAB's mode 1 has the opposite (arbitrary) sign.",
            lambda c: f"Differs from eig(K, M) by {c['value']:.1e}.",
            f"{NB2} sec. 1",
            checks="value",
        ),
        Spec(
            "sec3-conv",
            "sec. 3",
            "conv route: C, e, f (C, f x 1e9)",
            ", ".join(f"{k}=[{' '.join(paper.SEC3_CONV[k])}]" for k in "Cef"),
            _conv,
            Rounds((*paper.SEC3_CONV["C"], *paper.SEC3_CONV["e"], *paper.SEC3_CONV["f"])),
            "f = conv(a,b) - [0 0 conv(d,d)] is det Z(s).",
            "The printed C, e, f are not the convolutions of the listing.",
            f"{NB2} sec. 2",
            checks="value",
        ),
    ]
    for i, q in enumerate(paper.TAB2_POLES):
        out.append(
            Spec(
                f"tab2-s{i + 1}",
                "Tab. 2",
                f"pole s{i + 1}{i + 1} [rad/s]",
                _c(q),
                _pole(i),
                Rounds((f"{q.real:.4f}", f"{q.imag:.4f}")),
                "Eigenvalue of A; the three approaches of sec. 3 agree to round-off.",
                "Not an eigenvalue of A to the printed digits.",
                f"{NB2} sec. 4",
                checks="value",
            )
        )
    out += [
        Spec(
            "sec3-three-ways",
            "sec. 3",
            "agreement of the three pole computations",
            "similar results",
            _three_ways,
            AtMost(1e-9),
            "roots(f), residue poles and eig(A, B) agree to round-off (below 1e-9 relative).",
            lambda c: f"They differ by {c['value']:.1e} relative.",
            f"{NB2} sec. 4",
            checks="listing",
        ),
        Spec(
            "sec3-residue",
            "sec. 3",
            "residue(num, den): r and k",
            f"r = {', '.join(_c(z) for z in paper.SEC3_RESIDUE['r'])}; "
            f"k = [{' '.join(f'{k:.4f}' for k in paper.SEC3_RESIDUE['k'])}]",
            _residue,
            AtMost(5e-5 + 1e-9),
            "The printed residues are those of zk/fa.",
            lambda c: (
                f"Not the residues of zk/fa (largest modulus {c['r_zk']:.1e}; printed ones differ by up to "
                f"{c['value']:.2f}); they are reproduced (to {c['column_reading']:.0e}) only by reading the 2-row ss2tf "
                "numerator column by column as one degree-5 polynomial, a meaningless quantity (hence the two-term k)."
            ),
            f"{NB2} sec. 3",
            checks="listing",
        ),
        Spec(
            "sec3-eigvec-12",
            "sec. 3",
            "eig(A, B) eigenvectors, columns 1-2",
            "v(:,1:2) as printed",
            _eigvec((0, 1)),
            AtMost(1e-3),
            lambda c: (
                f"Satisfy (A - s B) v = 0 to the printed 4 decimals (relative residual {c['value']:.0e})."
            ),
            lambda c: f"Relative residual {c['value']:.1e}: not eigenvectors.",
            f"{NB2} sec. 4",
            checks="value",
        ),
        Spec(
            "sec3-eigvec-34",
            "sec. 3",
            "eig(A, B) eigenvectors, columns 3-4",
            "v(:,3:4) as printed",
            _eigvec((2, 3)),
            AtMost(1e-3),
            lambda c: f"Satisfy (A - s B) v = 0 (relative residual {c['value']:.0e}).",
            lambda c: (
                f"As printed in our copy the residual is {c['value']:.1e}; flipping the signs of the real parts of "
                f"one or two rows (both columns), {c['repair']['found'].text()} "
                ": real-part signs lost in our copy (the smallest residual first)."
            ),
            f"{NB2} sec. 4",
            checks="listing",
            edits=lambda c: c["repair"]["found"].edits(),
        ),
        Spec(
            "eq10-zeta1",
            "eq. 10",
            "damping ratio of mode 1",
            E["eq10_zeta1"],
            _mode(0, "zeta"),
            Rounds(E["eq10_zeta1"]),
            "zeta = -Re(p)/|p|.",
            lambda c: (
                f"zeta = -Re(p)/|p| = {_pole_text(c)} = {c['value']:.4f}; the printed value is "
                f"{c['tab']['paper']['zeta']:.4f} = -Re(p)/{c['tab']['paper']['wn']:.4f}, the undamped w of eig(K, M)."
            ),
            f"{NB2} sec. 5",
            checks="formula",
            show=lambda c: _f(round(c["value"], 4)),
        ),
        Spec(
            "eq10-zeta2",
            "eq. 10",
            "damping ratio of mode 2",
            E["eq10_zeta2"],
            _mode(1, "zeta"),
            Rounds(E["eq10_zeta2"]),
            "zeta = -Re(p)/|p|.",
            lambda c: (
                f"zeta = -Re(p)/|p| = {_pole_text(c)} = {c['value']:.4f}, not -Re(p)/"
                f"{c['tab']['paper']['wn']:.4f} = {c['tab']['paper']['zeta']:.4f}."
            ),
            f"{NB2} sec. 5",
            checks="formula",
            show=lambda c: _f(round(c["value"], 4)),
        ),
        Spec(
            "eq10-wd1",
            "eq. 10",
            "damped natural frequency of mode 1 [rad/s]",
            E["eq10_wd1"],
            _mode(0, "wd"),
            Rounds(E["eq10_wd1"]),
            "Im(p).",
            lambda c: (
                f"The damped frequency is Im(p) = {c['value']:.4f}; {E['eq10_wd1']} = "
                f"{c['tab']['paper']['wn']:.4f} sqrt(1 - {c['tab']['paper']['zeta']:.3f}^2) mixes the undamped w with "
                "the wrong zeta."
            ),
            f"{NB2} sec. 5",
            checks="formula",
            show=lambda c: _f(round(c["value"], 4)),
        ),
        Spec(
            "eq10-wd2",
            "eq. 10",
            "damped natural frequency of mode 2 [rad/s]",
            f"{paper.SEC3_NATURAL_FREQUENCIES[1]:.4f} sqrt(1 - {E['eq10_zeta2']}^2) (not evaluated)",
            _wd2,
            Near(_wd2()["exact"], 5e-5),
            "The paper's formula gives Im(p2).",
            lambda c: f"Im(p2) = {c['exact']:.4f}; the paper's formula would give {c['value']:.3f}.",
            f"{NB2} sec. 5",
            checks="formula",
            show=lambda c: _f(round(c["exact"], 4)),
        ),
    ]
    out += [
        _num(
            "eq11-re1",
            "eq. 11",
            "-zeta1 wn1 = Re(p1) [rad/s]",
            E["eq11_re1"],
            lambda: _ctx()["p"][0].real,
            "Real part of the body-mode pole.",
        ),
        _num(
            "eq11-re2",
            "eq. 11",
            "-zeta2 wn2 = Re(p2) [rad/s]",
            E["eq11_re2"],
            lambda: _ctx()["p"][2].real,
            "Real part of the wheel-hop pole.",
        ),
        _wn_from_inputs(0),
        _wn_from_inputs(1),
        _num(
            "eq14-f1",
            "eq. 14",
            "f1 = w1/(2 pi) [Hz]",
            E["eq14_f1"],
            lambda: float(E["eq12_wn1"]) / TWO_PI,
            lambda c: (
                f"{E['eq14_f1']} is {E['eq12_wn1']}/(2 pi) from the printed (correctly rounded) w1; the "
                f"unrounded w1 gives {_ctx()['w'][0] / TWO_PI:.6f}."
            ),
            "differs from w1/(2 pi).",
            ours=lambda: _ctx()["w"][0] / TWO_PI,
        ),
        _num(
            "eq14-f2",
            "eq. 14",
            "f2 = w2/(2 pi) [Hz]",
            E["eq14_f2"],
            lambda: _ctx()["w"][1] / TWO_PI,
            "Undamped w2 in Hz.",
        ),
        _num(
            "eq15-wn1",
            "eq. 15",
            "sqrt(k1/m1) [rad/s]",
            E["eq15_wn1"],
            _sdof(0, "wn"),
            "One-DOF body estimate.",
        ),
        _num(
            "eq15-wn2",
            "eq. 15",
            "sqrt({}/{}) [rad/s]".format(*E["eq15_wn2_evaluated"]),
            E["eq15_wn2"],
            _sdof(1, "wn"),
            "One-DOF wheel estimate.",
            lambda c: (
                "sqrt({}/{})".format(*E["eq15_wn2_evaluated"]) + f" = {c['value']:.3f}, not {E['eq15_wn2']}."
            ),
        ),
        Spec(
            "eq15-wn2-formula",
            "eq. 15",
            f"the formula {E['eq15_wn2_formula']} and the numbers put in it",
            f"{E['eq15_wn2_formula']} = " + "sqrt({}/{})".format(*E["eq15_wn2_evaluated"]),
            _eq15_formula,
            Same("m1"),
            "Evaluated with m1.",
            lambda c: (
                f"The formula reads {E['eq15_wn2_formula']} but is evaluated with {c['ours'].split()[2]} = "
                f"{c['value']}: the formula should read sqrt(k2/m2) (as written it would give {c['as_written']:.2f})."
            ),
            f"{NB2} sec. 5",
            checks="statements",
        ),
        _num(
            "eq16-zeta1",
            "eq. 16",
            "cs/(2 sqrt(k1 m1))",
            E["eq16_zeta1"],
            _sdof(0, "zeta"),
            lambda c: (
                f"Arithmetic right; a one-DOF estimate (exact {_ctx()['tab'][0]['exact']['zeta']:.4f})."
            ),
        ),
        _num(
            "eq16-zeta2",
            "eq. 16",
            "cs/(2 sqrt(k2 m2))",
            E["eq16_zeta2"],
            _sdof(1, "zeta"),
            lambda c: (
                "Arithmetic right; a crude estimate (with k1 + k2: "
                f"{_c_k12():.4f}; exact {_ctx()['tab'][1]['exact']['zeta']:.4f})."
            ),
        ),
        _num(
            "eq17-f1",
            "eq. 17",
            f"f1 = {E['eq15_wn1']}/(2 pi) [Hz]",
            E["eq17_f1"],
            lambda: _ctx()["tab"][0]["sdof"]["wn"] / TWO_PI,
            "Right.",
        ),
        _num(
            "eq17-f2",
            "eq. 17",
            f"f2 = {E['eq15_wn2']}/(2 pi) [Hz]",
            E["eq17_f2"],
            lambda: float(E["eq15_wn2"]) / TWO_PI,
            lambda c: (
                f"{E['eq17_f2']} is the printed {E['eq15_wn2']}/(2 pi) = {float(E['eq15_wn2']) / TWO_PI:.4f} (judged, "
                f"like eq14-f1, from its printed input); the exact sqrt(k2/m2)/(2 pi) is "
                f"{_ctx()['tab'][1]['sdof']['wn'] / TWO_PI:.4f}: eq. 15's slip, counted once on eq15-wn2."
            ),
            "differs from its printed input over 2 pi.",
            ours=lambda: _ctx()["tab"][1]["sdof"]["wn"] / TWO_PI,
        ),
        Spec(
            "sec3-almost-same",
            "sec. 3",
            "eig(K, M) vs one-DOF frequencies",
            "almost the same",
            _almost_same,
            AtMost(ALMOST_SAME_PCT),
            lambda c: (
                f"The one-DOF estimates differ by at most {c['value']:.1f} % from eig(K, M) (rule: 'almost "
                f"the same' read as within {ALMOST_SAME_PCT:g} %)."
            ),
            lambda c: f"They differ by up to {c['value']:.1f} % (more than {ALMOST_SAME_PCT:g} %).",
            f"{NB2} sec. 5",
            checks="prose",
            basis="reading",
        ),
        Spec(
            "sec4-definite",
            "sec. 4",
            f"'{paper.SEC4_A_DEFINITE}'",
            paper.SEC4_A_DEFINITE,
            _sec4_definite,
            Same(True),
            "A is definite.",
            lambda c: (
                f"A is not definite (eig(A + A^T) = {np.round(c['sym_eig'], 2).tolist()}) although every pole "
                f"has Re(p) <= {c['max_re']:.4f} < 0: Lyapunov's theorem needs A Hurwitz, not definite."
            ),
            f"{NB3} sec. 1-2",
            checks="prose",
            consequence=lambda c: "minor" if c["max_re"] < 0 else "major",
        ),
        Spec(
            "sec4-eq19-sign",
            "sec. 4, eq. 19",
            "sign of C: eq. 19 vs the listing",
            "A Q + Q A^T = -C; listing C = A*Q+Q*transpose(A)",
            _eq19_sign,
            Same(paper.SEC4_EQ19_SIGN),
            "The printed C is -(A Q + Q A^T) as eq. 19 defines it.",
            lambda c: (
                f"Eq. 19 defines C = -(A Q + Q A^T) but the printed C is {c['ours'].split('= ')[1]}: the "
                "listing drops the minus, so the C it inspects is the negative of eq. 19's."
            ),
            f"{NB3} sec. 2",
            checks="statements",
        ),
        Spec(
            "sec4-Q-listing",
            "sec. 4",
            "Q typed in the Lyapunov listing",
            paper.SEC4_LISTING_Q,
            _q_listing,
            Same((4, 4, 4, 4)),
            "Four rows of four.",
            lambda c: (
                f"As printed in our copy rows of {', '.join(map(str, c['value']))} entries, which MATLAB rejects; the "
                f"printed C = A + A^T (row sec4-C) needs Q = I, and a search over the {c['tried']} distinct literals "
                f"at most {len(c['edit'])} token edits make finds the fewest that give it, {len(c['edit'])} ({'; '.join(c['edit'])}), "
                f"of {len({k for k, _ in token_edit_classes(c['edit'])})} classes ({', '.join(sorted({k for k, _ in token_edit_classes(c['edit'])}))}), so "
                "no single lost glyph class explains it: a garbled math-mode listing. X = lyap(A, Q) is then never used."
            ),
            f"{NB3} sec. 2",
            checks="listing",
            edits=lambda c: token_edit_classes(c["edit"]),
        ),
        Spec(
            "sec4-C",
            "sec. 4",
            "printed C (x 1e3)",
            "[" + "; ".join(" ".join(r) for r in paper.SEC4["C"]) + "]",
            _sec4_C,
            Rounds(tuple(x for r in paper.SEC4["C"] for x in r)),
            "It is A Q + Q A^T with Q = I, i.e. A + A^T (with A(3,1) = -k1/m1).",
            "Not A + A^T.",
            f"{NB3} sec. 2",
            checks="listing",
        ),
        _num(
            "sec4-ans",
            "sec. 4",
            "ans = det(C)",
            paper.SEC4["ans"],
            lambda: _lyap()["det"],
            "det(A + A^T).",
            "differs.",
            f"{NB3} sec. 2",
        ),
        Spec(
            "sec4-conclusion",
            "sec. 4",
            "'C is positive, so the model is asymptotically stable'",
            "C positive",
            _sec4_conclusion,
            Same(True),
            "C is positive definite.",
            lambda c: (
                f"C = A + A^T is indefinite (eigenvalues from {c['eig'].min():.2f} to {c['eig'].max():.2f}) "
                f"and det > 0 proves nothing; solving A^T P + P A = -I gives P > 0 (smallest eigenvalue "
                f"{c['P_min']:.4f}), so the conclusion holds for another reason."
            ),
            f"{NB3} sec. 1-2",
            checks="prose",
            consequence=lambda c: "minor" if c["P_min"] > 0 else "major",
        ),
        Spec(
            "sec4-A-listing",
            "sec. 4",
            "A(3,1) in the Lyapunov listing",
            paper.SEC4_LISTING_A31,
            _a31,
            Near(paper.TAB1["k1"] / paper.TAB1["m1"], 5e-5 * 1e3),
            "The printed C is computed with A(3,1) = +k1/m1.",
            lambda c: (
                f"As printed in our copy A(3,1) = +{c['listing']:.0f}; the printed C(1,3) needs A(3,1) = "
                f"{c['value']:.1f}, and with +{c['listing']:.0f} eig(A - BK) would have a pole at "
                f"{c['cl_plus'].real.max():.4f}{' (unstable)' if c['cl_plus'].real.max() > 0 else ''} instead of the "
                f"printed ones; flipping the sign of one non-zero entry of the listing's A, {c['found'].text()} "
                "(printed C and eig(A - BK) both agree): a leading minus lost in our copy."
            ),
            f"{NB3} sec. 2",
            checks="listing",
        ),
        Spec(
            "sec4-eig-A-BK",
            "sec. 4",
            "eig(A - B K), K = [" + " ".join(paper.SEC4_K) + "]",
            ", ".join(_c(z) for z in paper.SEC4["closed_loop"]),
            _closed_loop,
            AtMost(1e-5),
            "State feedback through fa; the gain is too small to move the poles much.",
            lambda c: f"Differs from the printed poles by {c['value']:.1e} relative.",
            f"{NB3} sec. 3",
            checks="value",
        ),
        Spec(
            "sec4-roots",
            "sec. 4",
            f"'{paper.SEC4_ROOTS_CLAIM}' (eig(A - B K))",
            paper.SEC4_ROOTS_CLAIM,
            _roots_negative,
            AtMost(0.0, strict=True),
            lambda c: f"The largest real part is {c['value']:.4f} < 0.",
            lambda c: f"A real part is {c['value']:.4f} >= 0.",
            f"{NB3} sec. 3",
            checks="prose",
        ),
        Spec(
            "sec8-Qc",
            "sec. 8",
            "ctrb(A, B) (x 1e8)",
            "[" + "; ".join(" ".join(r) for r in paper.SEC8_QC) + "]",
            _Qc,
            Rounds(tuple(x for r in paper.SEC8_QC for x in r)),
            "Checks consistency with the listing, not the model: ctrb of MATLAB's ssdata realisation of the typed "
            "(wrong) numerator, not of the physical state.",
            "Not ctrb of the listing's realisation.",
            f"{NB3} sec. 6",
            checks="listing",
        ),
        Spec(
            "sec8-rank",
            "sec. 8",
            "rank Qc",
            "4",
            _rank("Qc"),
            Same(4),
            lambda c: (
                f"Rank 4 for the listing's realisation (consistency with the listing) and {c['phys']} for the "
                "physical state from fa: det Qc = -k2^2/(m1^2 m2^4) never vanishes for positive parameters."
            ),
            lambda c: f"Rank {c['value']}.",
            f"{NB3} sec. 5",
            checks="value",
        ),
        Spec(
            "sec9-Qo-formula",
            "sec. 9",
            "observability matrix as printed",
            paper.SEC9_QO_FORMULA,
            _qo_formula,
            Same(4),
            lambda c: (
                f"Read as the common shorthand for stacking the blocks, [C; CA; ...; CA^(n-1)], it has rank "
                f"{c['value']} = n. (Read literally, the transpose of the row [C, CA, ...] of a 1x4 C is "
                f"{c['shape'][0]}x{c['shape'][1]} of rank {c['literal']}, never {c['n']}.)"
            ),
            lambda c: f"Even stacked, [C; CA; ...; CA^(n-1)] has rank {c['value']}, not {c['n']}.",
            f"{NB3} sec. 6",
            checks="formula",
            basis="reading",
        ),
        Spec(
            "sec9-Qo",
            "sec. 9",
            "obsv(A, C) (x 1e7)",
            "[" + "; ".join(" ".join(r) for r in paper.SEC9_QO) + "]",
            _Qo,
            Rounds(tuple(x for r in paper.SEC9_QO for x in r)),
            "Checks consistency with the listing, not the model: obsv of the ssdata realisation (with its C from "
            "the wrong numerator).",
            "Not obsv of the listing's realisation.",
            f"{NB3} sec. 6",
            checks="listing",
        ),
        Spec(
            "sec9-rank",
            "sec. 9",
            "rank Qo",
            "4",
            _rank("Qo"),
            Same(4),
            lambda c: (
                f"Rank 4 for the listing's realisation (consistency with the listing) and {c['phys']} for the "
                "physical state from zk: det Qo = -(cs^2 k2 + k1^2 m2)/(m1^2 m2) never vanishes."
            ),
            lambda c: f"Rank {c['value']}.",
            f"{NB3} sec. 5",
            checks="value",
        ),
        Spec(
            "sec13-mass",
            "sec. 13",
            "'mass is a very sensitive parameter'",
            "mass very sensitive",
            _mass,
            Same(True),
            lambda c: (
                "Supported for the natural frequencies: the log-sensitivity of each w_i to its own mode's mass "
                f"is {c['und'][0, 0]:.3f} and {c['und'][1, 1]:.3f}, the largest in magnitude (springs "
                f"{c['spring'][0]:.3f}, {c['spring'][1]:.3f}); the damping ratios are most sensitive to "
                f"{' and '.join(sorted(set(c['zeta_top'])))}."
            ),
            lambda c: f"The natural frequencies are most sensitive to {', '.join(c['top'])}, not to a mass.",
            f"{NB5} sec. 2-3",
            checks="prose",
        ),
    ]
    return out


def _c_k12() -> float:
    t = paper.TAB1
    return t["cs"] / (2 * np.sqrt((t["k1"] + t["k2"]) * t["m2"]))


def _shapes():
    u = _ctx()["u"]
    P = np.array(paper.SEC3_MODE_SHAPES)
    flip = np.sign(u[0] * P[0])
    return dict(
        value=float(np.abs(P - u * flip).max()), ours=np.array2string(u, precision=4).replace("\n", "")
    )


def _three_ways():
    c = _ctx()
    d = max(routes.pole_set_distance(r["poles"], c["gen"]["poles"]) for r in (c["conv"], c["res"]))
    return dict(value=d, ours="agree to < 1e-9 relative" if d < 1e-9 else f"differ by {d:.1e} relative")
