"""Rows for sec. 3, 4, 7-9 and 13: modes, poles, damping, stability, ctrb/obsv, sensitivity."""

from __future__ import annotations

import numpy as np

from .. import controllability, linear, modal, paper, sensitivity, stability
from ..params import QuarterCar
from . import row, within_printed

ORDER = 20
NB2 = "02-modes-and-poles.ipynb"
NB3 = "03-stability-controllability-observability.ipynb"
NB5 = "05-parametric-sensitivity.ipynb"


def _c(z) -> str:
    return f"{z.real:.4f}{z.imag:+.4f}j"


def _num(id, where, quantity, printed, ours, good, bad, evidence, ok=None):
    ok = within_printed(printed, ours) if ok is None else ok
    return row(
        id,
        where,
        quantity,
        printed,
        float(f"{ours:.6g}"),
        "reproduced" if ok else "paper-error",
        good if ok else bad,
        evidence,
    )


def rows() -> list[dict]:
    car = QuarterCar.paper()
    w, u = linear.modes(car)
    p = linear.poles(car)
    conv = modal.poles_by_convolution(car)
    res = modal.poles_by_residue(car)
    gen = modal.poles_by_generalised_eig(car)
    tab = modal.damping_table(car)
    e = paper.EQ10_17
    out = [
        _num(
            "sec3-w1",
            "sec. 3",
            "undamped natural frequency w1 [rad/s]",
            "6.5612",
            w[0],
            "sqrt of the smaller eigenvalue of eig(K, M).",
            "differs from eig(K, M).",
            f"{NB2} sec. 1",
        ),
        _num(
            "sec3-w2",
            "sec. 3",
            "undamped natural frequency w2 [rad/s]",
            "79.5945",
            w[1],
            "sqrt of the larger eigenvalue of eig(K, M).",
            "differs from eig(K, M).",
            f"{NB2} sec. 1",
        ),
    ]
    flip = np.sign(u[0] * np.array(paper.SEC3_MODE_SHAPES)[0])
    shapes_ok = np.abs(np.array(paper.SEC3_MODE_SHAPES) - u * flip).max() < 5e-5 + 1e-12
    out.append(
        row(
            "sec3-u",
            "sec. 3",
            "mass-normalised mode shapes",
            "[-0.0707 -0.0012; -0.0031 0.1741]",
            np.array2string(u, precision=4).replace("\n", ""),
            "reproduced" if shapes_ok else "paper-error",
            "Equal to the printed 4 decimals; MATLAB's mode 1 has the opposite (arbitrary) sign.",
            f"{NB2} sec. 1",
        )
    )
    c_ok = all(within_printed(a, b) for a, b in zip(paper.SEC3_CONV["C"], conv["C"] / 1e9, strict=True))
    f_ok = all(within_printed(a, b) for a, b in zip(paper.SEC3_CONV["f"], conv["f"] / 1e9, strict=True))
    e_ok = all(within_printed(a, b) for a, b in zip(paper.SEC3_CONV["e"], conv["e"], strict=True))
    out.append(
        row(
            "sec3-conv",
            "sec. 3",
            "conv route: C, e, f (C, f x 1e9)",
            "C=[0.0000 0.0004 0.0447 0.3488 1.8810], e=[2560000 28800000 81000000], f=[... 0.0421 0.3200 1.8000]",
            f"C={np.round(conv['C'] / 1e9, 4).tolist()}, e={conv['e'].astype(int).tolist()}, f={np.round(conv['f'] / 1e9, 4).tolist()}",
            "reproduced" if c_ok and e_ok and f_ok else "paper-error",
            "f = conv(a,b) - [0 0 conv(d,d)] is det Z(s).",
            f"{NB2} sec. 2",
        )
    )
    for i, printed in enumerate(paper.TAB2_POLES):
        ours = min(p, key=lambda z, q=printed: abs(z - q))
        ok = within_printed(f"{printed.real:.4f}", ours.real) and within_printed(
            f"{printed.imag:.4f}", ours.imag
        )
        out.append(
            row(
                f"tab2-s{i + 1}",
                "Tab. 2",
                f"pole s{i + 1}{i + 1} [rad/s]",
                _c(printed),
                _c(ours),
                "reproduced" if ok else "paper-error",
                "Eigenvalue of A; the three approaches of sec. 3 agree to 1e-12.",
                f"{NB2} sec. 4",
            )
        )
    dist = max(modal.pole_set_distance(r["poles"], gen["poles"]) for r in (conv, res))
    out.append(
        row(
            "sec3-three-ways",
            "sec. 3",
            "agreement of the three pole computations",
            "similar results",
            "agree to < 1e-9 relative" if dist < 1e-9 else f"differ by {dist:.1e} relative",
            "reproduced" if dist < 1e-9 else "paper-error",
            "roots(f), residue poles and eig(A, B) agree to round-off.",
            f"{NB2} sec. 4",
        )
    )
    pr = np.array(paper.SEC3_RESIDUE["r"])
    d = pr[:, None] - res["paper_r"][None, :]  # half a unit of the 4th decimal, per component
    r_ok = bool(np.maximum(np.abs(d.real), np.abs(d.imag)).min(axis=1).max() <= 5e-5 + 1e-9)
    out.append(
        row(
            "sec3-residue",
            "sec. 3",
            "residue(num, den): r and k",
            "r = -7.1146 -/+15.0873i, 0.0009 +/-0.0011i; k = [0.0050 -0.3127]",
            f"r = {', '.join(_c(z) for z in res['paper_r'])}; k = {np.round(res['paper_k'], 4).tolist()}",
            "paper-error",
            (
                "Reproduced only by reading the 2-row ss2tf numerator column by column as one degree-5 polynomial: "
                "a meaningless quantity (hence the two-term k); zk/fa and zp/fa have residues of order 1e-4."
            )
            if r_ok
            else "The printed residues are not reproduced.",
            f"{NB2} sec. 3",
        )
    )
    V = modal.matlab_normalise(np.array(paper.SEC3_EIG_V))
    resid = [
        np.linalg.norm((gen["A"] - lam * gen["B"]) @ V[:, j])
        / (np.linalg.norm(gen["A"] - lam * gen["B"], 2) * np.linalg.norm(V[:, j]))
        for j, lam in enumerate(paper.SEC3_EIG_S)
    ]
    out.append(
        row(
            "sec3-eigvec-12",
            "sec. 3",
            "eig(A, B) eigenvectors, columns 1-2",
            "v(:,1:2) as printed",
            f"relative residual {max(resid[:2]):.1e}",
            "reproduced" if max(resid[:2]) < 1e-3 else "paper-error",
            "Satisfy (A - s B) v = 0 to the printed 4 decimals.",
            f"{NB2} sec. 4",
        )
    )
    out.append(
        row(
            "sec3-eigvec-34",
            "sec. 3",
            "eig(A, B) eigenvectors, columns 3-4",
            "v(:,3:4) as printed",
            f"relative residual {max(resid[2:]):.1e}",
            "reproduced" if max(resid[2:]) < 1e-3 else "paper-error",
            "Right moduli but wrong phases: not eigenvectors of -3.8842 +/- 5.5424j (a sign lost in the printout).",
            f"{NB2} sec. 4",
        )
    )
    exact = [tab[i]["exact"] for i in range(2)]
    out += [
        row(
            "eq10-zeta1",
            "eq. 10",
            "damping ratio of mode 1",
            e["eq10_zeta1"],
            float(f"{exact[0]['zeta']:.4f}"),
            "paper-error",
            "zeta = -Re(p)/|p| = 3.8842/6.768; the paper divides by the undamped 6.5612 of eig(K, M).",
            f"{NB2} sec. 5",
        ),
        row(
            "eq10-zeta2",
            "eq. 10",
            "damping ratio of mode 2",
            e["eq10_zeta2"],
            float(f"{exact[1]['zeta']:.4f}"),
            "paper-error",
            "zeta = -Re(p)/|p| = 24.3582/77.163, not /79.5945.",
            f"{NB2} sec. 5",
        ),
        row(
            "eq10-wd1",
            "eq. 10",
            "damped natural frequency of mode 1 [rad/s]",
            e["eq10_wd1"],
            float(f"{exact[0]['wd']:.4f}"),
            "paper-error",
            "The damped frequency is Im(p) = 5.5424; 5.28792 mixes the undamped w with the wrong zeta.",
            f"{NB2} sec. 5",
        ),
        row(
            "eq10-wd2",
            "eq. 10",
            "damped natural frequency of mode 2 [rad/s]",
            "79.5945 sqrt(1 - 0.306^2) (not evaluated)",
            float(f"{exact[1]['wd']:.4f}"),
            "paper-error",
            "Im(p2) = 73.2172; the paper's formula would give 75.776.",
            f"{NB2} sec. 5",
        ),
        _num(
            "eq11-re1",
            "eq. 11",
            "-zeta1 wn1 = Re(p1) [rad/s]",
            e["eq11_re1"],
            p[0].real,
            "Real part of the body-mode pole.",
            "differs.",
            f"{NB2} sec. 5",
        ),
        _num(
            "eq11-re2",
            "eq. 11",
            "-zeta2 wn2 = Re(p2) [rad/s]",
            e["eq11_re2"],
            p[2].real,
            "Real part of the wheel-hop pole.",
            "differs.",
            f"{NB2} sec. 5",
        ),
        row(
            "eq12-wn1",
            "eq. 12",
            "wn1 = -3.8842/-0.592 [rad/s]",
            e["eq12_wn1"],
            float(f"{exact[0]['wn']:.4f}"),
            "paper-error",
            "Circular (0.592 was obtained by dividing by 6.5612); the pole modulus is 6.7679.",
            f"{NB2} sec. 5",
        ),
        row(
            "eq12-wn2",
            "eq. 12",
            "wn2 = -24.3582/-0.306 [rad/s]",
            e["eq12_wn2"],
            float(f"{exact[1]['wn']:.4f}"),
            "paper-error",
            "Circular, and 79.602 only reflects rounding 0.30603 to 0.306; the pole modulus is 77.1627.",
            f"{NB2} sec. 5",
        ),
        _num(
            "eq14-f1",
            "eq. 14",
            "f1 = w1/(2 pi) [Hz]",
            e["eq14_f1"],
            w[0] / (2 * np.pi),
            "1.04425 is 6.5612/(2 pi) from the printed (rounded) w1; the unrounded w1 gives 1.044242.",
            "differs from w1/(2 pi).",
            f"{NB2} sec. 5",
            ok=within_printed(e["eq14_f1"], float(paper.EQ10_17["eq12_wn1"]) / (2 * np.pi)),
        ),
        _num(
            "eq14-f2",
            "eq. 14",
            "f2 = w2/(2 pi) [Hz]",
            e["eq14_f2"],
            w[1] / (2 * np.pi),
            "Undamped w2 in Hz.",
            "differs.",
            f"{NB2} sec. 5",
        ),
        _num(
            "eq15-wn1",
            "eq. 15",
            "sqrt(k1/m1) [rad/s]",
            e["eq15_wn1"],
            tab[0]["sdof"]["wn"],
            "One-DOF body estimate.",
            "differs.",
            f"{NB2} sec. 5",
        ),
        row(
            "eq15-wn2",
            "eq. 15",
            "sqrt(k2/m1) as printed, evaluated as sqrt(200000/33) [rad/s]",
            e["eq15_wn2"],
            float(f"{tab[1]['sdof']['wn']:.4f}"),
            "paper-error",
            "The formula should read sqrt(k2/m2), and sqrt(200000/33) = 77.850, not 77.845.",
            f"{NB2} sec. 5",
        ),
        _num(
            "eq16-zeta1",
            "eq. 16",
            "cs/(2 sqrt(k1 m1))",
            e["eq16_zeta1"],
            tab[0]["sdof"]["zeta"],
            "Arithmetic right; a one-DOF estimate (exact 0.5739).",
            "differs.",
            f"{NB2} sec. 5",
        ),
        _num(
            "eq16-zeta2",
            "eq. 16",
            "cs/(2 sqrt(k2 m2))",
            e["eq16_zeta2"],
            tab[1]["sdof"]["zeta"],
            "Arithmetic right; a crude estimate (with k1 + k2: 0.3046; exact 0.3157).",
            "differs.",
            f"{NB2} sec. 5",
        ),
        _num(
            "eq17-f1",
            "eq. 17",
            "f1 = 6.708/(2 pi) [Hz]",
            e["eq17_f1"],
            tab[0]["sdof"]["wn"] / (2 * np.pi),
            "Right.",
            "differs.",
            f"{NB2} sec. 5",
        ),
        _num(
            "eq17-f2",
            "eq. 17",
            "f2 = 77.845/(2 pi) [Hz]",
            e["eq17_f2"],
            tab[1]["sdof"]["wn"] / (2 * np.pi),
            f"Arithmetic right on eq. 15's 77.845 (as eq. 14 is judged on its printed input); with the correct sqrt(200000/33) it is {tab[1]['sdof']['wn'] / (2 * np.pi):.3f}.",
            "differs even from 77.845/(2 pi).",
            f"{NB2} sec. 5",
            ok=within_printed(e["eq17_f2"], float(e["eq15_wn2"]) / (2 * np.pi)),
        ),
    ]
    sd = 100 * max(abs(tab[0]["sdof"]["wn"] / w[0] - 1), abs(tab[1]["sdof"]["wn"] / w[1] - 1))
    out.append(
        row(
            "sec3-almost-same",
            "sec. 3",
            "eig(K, M) vs one-DOF frequencies",
            "almost the same",
            f"within {sd:.1f} %",
            "reproduced",
            "The one-DOF estimates differ by about 2 % from eig(K, M).",
            f"{NB2} sec. 5",
        )
    )
    chk = stability.paper_lyapunov_check(car)
    C_ok = all(
        within_printed(paper.SEC4["C"][i][j], chk["C"][i, j] / 1e3) for i in range(4) for j in range(4)
    )
    out += [
        row(
            "sec4-C",
            "sec. 4",
            "printed C (x 1e3)",
            "[0 0 -0.0440 0.2727; ...; 0.2727 -6.3323 0.0565 -0.0970]",
            np.array2string(chk["C"] / 1e3, precision=4).replace("\n", ""),
            "reproduced" if C_ok else "paper-error",
            "It is A Q + Q A^T with Q = I, i.e. A + A^T.",
            f"{NB3} sec. 2",
        ),
        _num(
            "sec4-ans",
            "sec. 4",
            "ans = det(C)",
            paper.SEC4["ans"],
            chk["det"],
            "det(A + A^T).",
            "differs.",
            f"{NB3} sec. 2",
        ),
        row(
            "sec4-conclusion",
            "sec. 4",
            "'C is positive, so the model is asymptotically stable'",
            "C positive",
            f"eig(C) = {np.round(chk['eigenvalues'], 2).tolist()}",
            "paper-error",
            "A + A^T is indefinite and det > 0 proves nothing; solving A^T P + P A = -I gives P > 0, so the conclusion holds for another reason.",
            f"{NB3} sec. 1-2",
        ),
        row(
            "sec4-A-listing",
            "sec. 4",
            "A(3,1) in the Lyapunov listing",
            "k1/m1",
            float(linear.state_space(car)[0][2, 0]),
            "paper-error",
            "A minus sign is missing in the listing (the printed C was computed with -k1/m1 = -45).",
            f"{NB3} sec. 2",
        ),
    ]
    cl = stability.closed_loop_poles(car)
    out.append(
        row(
            "sec4-eig-A-BK",
            "sec. 4",
            "eig(A - B K), K = [0.01 1 0.01 0.1]",
            ", ".join(_c(z) for z in paper.SEC4["closed_loop"]),
            ", ".join(_c(z) for z in cl),
            "reproduced" if modal.pole_set_distance(cl, paper.SEC4["closed_loop"]) < 1e-5 else "paper-error",
            "State feedback through fa; the gain is too small to move the poles much.",
            f"{NB3} sec. 3",
        )
    )
    Am, Bm, Cm, _ = controllability.matlab_ssdata(paper.SEC6_MATLAB_TF["num"], paper.SEC6_MATLAB_TF["den"])
    Qc, Qo = controllability.ctrb(Am, Bm), controllability.obsv(Am, Cm)
    qc_ok = all(within_printed(paper.SEC8_QC[i][j], Qc[i, j] / 1e8) for i in range(4) for j in range(4))
    qo_ok = all(within_printed(paper.SEC9_QO[i][j], Qo[i, j] / 1e7) for i in range(4) for j in range(4))
    phys = controllability.physical(car, "fa", "zk")
    out += [
        row(
            "sec8-Qc",
            "sec. 8",
            "ctrb(A, B) (x 1e8)",
            "upper triangular, last column [2.5186 -1.0447 -0.5923 0.1678]",
            np.array2string(Qc[:, 3] / 1e8, precision=4),
            "reproduced" if qc_ok else "paper-error",
            "ctrb of MATLAB's ssdata realisation of eq. 25, not of the physical state.",
            f"{NB3} sec. 6",
        ),
        row(
            "sec8-rank",
            "sec. 8",
            "rank Qc",
            "4",
            f"{controllability.rank(Qc)} (physical, from fa: {phys['rank_Qc']})",
            "reproduced",
            "det Qc = -k2^2/(m1^2 m2^4) never vanishes for positive parameters.",
            f"{NB3} sec. 5",
        ),
        row(
            "sec9-Qo",
            "sec. 9",
            "obsv(A, C) (x 1e7)",
            "last row [-4.8140 -8.4945 -2.0177 -0.7093]",
            np.array2string(Qo[3] / 1e7, precision=4),
            "reproduced" if qo_ok else "paper-error",
            "obsv of the ssdata realisation (with its C from the wrong numerator and den[2] = 4.21e07).",
            f"{NB3} sec. 6",
        ),
        row(
            "sec9-rank",
            "sec. 9",
            "rank Qo",
            "4",
            f"{controllability.rank(Qo)} (physical, from zk: {phys['rank_Qo']})",
            "reproduced",
            "det Qo = -(cs^2 k2 + k1^2 m2)/(m1^2 m2) never vanishes for positive parameters.",
            f"{NB3} sec. 5",
        ),
    ]
    und = sensitivity.undamped_log_sensitivity(car)
    dam = sensitivity.damped_log_sensitivity(car)
    out.append(
        row(
            "sec13-mass",
            "sec. 13",
            "'mass is a very sensitive parameter'",
            "mass very sensitive",
            f"d ln w1/d ln m1 = {und[0, 0]:.3f}, d ln w1/d ln k1 = {und[0, 3]:.3f}, d ln zeta1/d ln cs = {dam['zeta'][0, 2]:.3f}",
            "not-reproducible",
            f"For each mode the mass sensitivities sum to {und[0, 0] + und[0, 1]:.3f} and the stiffness ones to {und[0, 3] + und[0, 4]:.3f}: masses are as sensitive as springs, not more; damping ratios are most sensitive to cs.",
            f"{NB5} sec. 2-3",
        )
    )
    return out
