"""Reproduction rows of sec. 10, 11 and 13: eq. 28-33, Tab. 3 and the conclusions' claims."""

from __future__ import annotations

import math

import sympy as sp

from . import as_printed, row, within_printed

ORDER = 40

NB06 = "notebooks/06-random-road-and-rms.ipynb"
NB07 = "notebooks/07-design-optimisation.ipynb"


def rows() -> list[dict]:
    """One row per printed number or equation of sec. 10, 11 and 13 (``ours`` computed now)."""
    from .. import optimise as O
    from .. import paper_rms, road
    from ..params import QuarterCar
    from ..rms import intensity, rms
    from ..rms_compare import exact_bracket

    q = intensity()
    out = [
        row(
            "eq28",
            "sec. 10, eq. 28",
            "road PSD Gq(n) = Gq(n0) (n/n0)^-w",
            "Gq(n0)(n/n0)^-w",
            f"Gq(0.2)/Gq(0.1) = {road.spatial_psd(0.2, 1.0) / road.spatial_psd(0.1, 1.0):.2f} (w = 2)",
            "reproduced",
            "Standard ISO 8608 form; with w = 2 it is white road velocity of intensity 2 pi^2 n0^2 Gq(n0) V.",
            f"{NB06} section 1",
        ),
        row(
            "sec11_R",
            "sec. 11",
            "irregularity coefficient R",
            "6.5e-6 m^3",
            f"{road.PAPER_R:.1e} m (Gq(n0) = {road.gq_from_coefficient(road.PAPER_R):.3e} m^3)",
            "paper-error",
            "In pi R V R must be in m for the variances to have their units; the printed m^3 is wrong.",
            f"{NB06} section 4",
        ),
        row(
            "sec11_V",
            "sec. 11",
            "speed V",
            paper_rms.SEC11_SPEED + " m/s",
            road.PAPER_SPEED,
            "reproduced",
            "Used as given.",
            f"{NB06} section 6",
        ),
    ]
    for name, eq in (("body_acc", 29), ("suspension_travel", 30), ("tyre_load_ratio", 31)):
        diff = sp.simplify(paper_rms.bracket(eq) - exact_bracket(name))
        out.append(
            row(
                f"eq{eq}",
                f"sec. 10, eq. {eq}",
                f"RMS {name} formula",
                f"pi R V [{paper_rms.bracket(eq)}]",
                f"pi R V [{exact_bracket(name)}]" + (" (and / g^2)" if eq == 31 else ""),
                "paper-error" if diff != 0 else "reproduced",
                {
                    29: "First term k2 cs/(2 m1^(3/2) k1^(1/2)) is s^-2, not s^-3; it is k2 cs/(2 m1^2).",
                    30: "Extra factor sqrt(k1/m1): the bracket is (m1 + m2)/(2 cs).",
                    31: "Last term cs k1/(2 m1 m2) should be cs k2/(2 m1^2) and the ratio needs 1/g^2.",
                }[eq],
                f"{NB06} section 4",
            )
        )
    out.append(
        row(
            "eq32",
            "sec. 11, eq. 32",
            "objective",
            "eq. 29",
            "eq. 29 (same expression)",
            "paper-error",
            "The objective repeats eq. 29 and its wrong first term.",
            f"{NB06} section 4",
        )
    )
    tyre_min = _printed_tyre_min()
    travel_max = _exact_travel_max(q)
    for key, val in paper_rms.EQ33_LIMITS.items():
        lim = float(val)
        if key == "a":
            status = "paper-error" if tyre_min > lim else "reproduced"
            reason = (
                f"With eq. 31 as printed sigma_Fd/G >= {tyre_min:.3f} in the whole box (its minimum over "
                f"the bounds), so a = {val} is {'infeasible' if tyre_min > lim else 'attainable'}."
            )
        else:
            status = "reproduced"
            reason = (
                f"The working-space limit {val} m is "
                f"{'inactive at every design of the box' if travel_max < lim else 'active somewhere in the box'}"
                f": the exact RMS travel is at most {travel_max:.4f} m there (m1, m2 upper, cs lower)."
            )
        out.append(
            row(
                f"eq33_{key}",
                "sec. 11, eq. 33",
                f"constraint limit {key}",
                val,
                lim,
                status,
                reason,
                f"{NB07} section 1",
            )
        )
    ratios = {n: float(hi) / float(lo) for n, (lo, hi) in paper_rms.EQ33_BOUNDS.items()}
    for n, (lo, hi) in paper_rms.EQ33_BOUNDS.items():
        others = max(v for m, v in ratios.items() if m != n)
        odd = ratios[n] > 5 * others
        out.append(
            row(
                f"eq33_{n}",
                "sec. 11, eq. 33",
                f"bounds of {n}",
                f"{lo} <= {n} <= {hi}",
                f"{O.BOUNDS[n][0]:g} .. {O.BOUNDS[n][1]:g}",
                "paper-error" if odd else "reproduced",
                f"Upper bound {hi} is {ratios[n]:.1f} x the lower one (the others at most {others:.2f} x), "
                f"probably 9100; Tab. 3's k1 = {paper_rms.TAB3['sqp'][n]} fits neither."
                if odd
                else "Used as printed.",
                f"{NB07} section 1",
            )
        )
    sqp_exact = O.sqp(O.Problem())
    sqp_paper = O.sqp(O.Problem(objective="paper"))
    x0 = float(paper_rms.TAB3["sqp"]["initial"].strip("[]").split()[0])
    outside = [n for n, (lo, hi) in O.BOUNDS.items() if not lo <= x0 <= hi]
    out.append(
        row(
            "tab3_x0",
            "sec. 11, Tab. 3",
            "initial values",
            paper_rms.TAB3["sqp"]["initial"],
            "outside every bound"
            if len(outside) == len(O.BOUNDS)
            else f"outside the bounds of {', '.join(outside)}",
            "paper-error" if outside else "reproduced",
            f"The start {x0:g} lies outside the bounds of {len(outside)} of {len(O.BOUNDS)} variables; "
            "SLSQP clips it to the box.",
            f"{NB07} section 1",
        )
    )
    for n in ("m1", "m2", "k2", "k1", "cs"):
        p = paper_rms.TAB3["sqp"][n]
        ok = within_printed(p, sqp_exact.x[n])
        out.append(
            row(
                f"tab3_sqp_{n}",
                "sec. 11, Tab. 3",
                f"SQP optimum {n}",
                p,
                sqp_exact.x[n],
                "reproduced" if ok else "not-reproducible",
                f"Ours {as_printed(sqp_exact.x[n], p)} rounds to the printed {p}; {_bound_text(n, sqp_exact.x[n])}."
                if ok
                else f"Exact optimum {sqp_exact.x[n]:.1f} ({_bound_text(n, sqp_exact.x[n])}), eq. 32 optimum "
                f"{sqp_paper.x[n]:.1f}; neither rounds to the printed {p}.",
                f"{NB07} section 5",
            )
        )
    ga_settings = {"seed": 1, "pop_size": 30, "n_gen": 40}
    ga = O.ga(O.Problem(), **ga_settings)
    stated = f"seed {ga_settings['seed']}, pop {ga_settings['pop_size']} x {ga_settings['n_gen']} gen stated"
    for n in ("m1", "m2", "k2", "k1", "cs"):
        p = paper_rms.TAB3["ga"][n]
        ok = within_printed(p, ga.x[n])
        rel = 100 * abs(ga.x[n] / float(p) - 1)
        out.append(
            row(
                f"tab3_ga_{n}",
                "sec. 11, Tab. 3",
                f"GA optimum {n}",
                p,
                ga.x[n],
                "reproduced" if ok else "not-reproducible",
                f"Ours {ga.x[n]:.6g} ({stated}) rounds to the printed {p}."
                if ok
                else f"Ours {ga.x[n]:.6g} ({stated}), {rel:.2f} % from the printed {float(p):.6g}; a GA optimum "
                f"is not reproducible to printed digits; ours {_bound_text(n, ga.x[n])}, the paper's "
                f"{_bound_text(n, float(p))}.",
                f"{NB07} section 5",
            )
        )
    for label in ("sqp", "ga"):
        d = paper_rms.TAB3[label]
        design = QuarterCar(**{n: float(d[n]) for n in ("m1", "m2", "cs", "k1", "k2")})
        exact = rms(design, q)["body_acc"]
        eq29 = rms(design, q, variant="paper")["body_acc"]
        printed = float(d["sigma"])
        ok = within_printed(d["sigma"], exact) or within_printed(d["sigma"], eq29)
        # sigma ~ sqrt(R): the R that would give the printed sigma, and the nearest natural reading
        need = {k: road.PAPER_R * (printed / v) ** 2 for k, v in (("exact", exact), ("eq. 29", eq29))}
        best = min(
            (
                (k, name, v * math.sqrt(f))
                for k, v in (("exact", exact), ("eq. 29", eq29))
                for name, f in _R_READINGS.items()
            ),
            key=lambda t: abs(t[2] / printed - 1),
        )
        natural = abs(best[2] / printed - 1) <= 1e-3
        out.append(
            row(
                f"tab3_{label}_sigma",
                "sec. 11, Tab. 3",
                f"{label.upper()} sigma (at the paper's {label.upper()} design)",
                d["sigma"],
                exact,
                "reproduced" if ok else "not-reproducible",
                f"At the paper's {label.upper()} design the exact RMS is {exact:.4f} and eq. 29 gives {eq29:.4f} "
                f"m/s^2 (R = {road.PAPER_R:.1e}, V = {road.PAPER_SPEED:g}), not {printed:.4f}; sigma scales with "
                f"sqrt(R), and {'the reading' if natural else 'no natural reading of R'} (m vs m^3, one- vs "
                f"two-sided PSD, 2 pi factors) gives {printed:.3f}"
                + (
                    f" ({best[1]}, {best[0]}: {best[2]:.4f})"
                    if natural
                    else f" (nearest: {best[1]} with {best[0]}, {best[2]:.4f}); it would need R = {need['exact']:.3g} "
                    f"(exact) or {need['eq. 29']:.3g} (eq. 29) instead of {road.PAPER_R:.1e}."
                ),
                f"{NB06} section 6",
            )
        )
    tab3_sqp = QuarterCar(**{n: float(paper_rms.TAB3["sqp"][n]) for n in ("m1", "m2", "cs", "k1", "k2")})
    claims = paper_rms.SEC13_CLAIMS
    counts = {"sqp": paper_rms.TAB3["sqp"]["count"], "ga": paper_rms.TAB3["ga"]["count"]}
    ga_gens = ga.nit - 1
    out += [
        row(
            "tab3_sqp_count",
            "sec. 11, Tab. 3",
            "SQP iterations",
            counts["sqp"],
            sqp_exact.nit,
            "reproduced" if sqp_exact.nit == int(counts["sqp"]) else "not-reproducible",
            f"Ours {sqp_exact.nit} SLSQP iterations from the box centre (scaled, exact gradients); counts depend "
            f"on start and implementation; the paper's own conclusions say {claims['sqp_iterations']}.",
            f"{NB07} section 2",
        ),
        row(
            "tab3_ga_count",
            "sec. 11, Tab. 3",
            "GA generations",
            counts["ga"],
            ga_gens,
            "reproduced" if ga_gens == int(counts["ga"]) else "not-reproducible",
            f"Ours runs a fixed {ga_gens} generations (pop {ga_settings['pop_size']}); the paper states no GA "
            f"settings or stopping rule; the conclusions say {claims['ga_generations']}.",
            f"{NB07} section 4",
        ),
        row(
            "sec13_sqp",
            "sec. 13",
            "SQP iterations",
            claims["sqp_iterations"],
            sqp_exact.nit,
            "paper-error" if claims["sqp_iterations"] != counts["sqp"] else "not-reproducible",
            f"Contradicts Tab. 3 ({counts['sqp']}); ours {sqp_exact.nit}.",
            f"{NB07} section 5",
        ),
        row(
            "sec13_ga",
            "sec. 13",
            "GA generations",
            claims["ga_generations"],
            ga_gens,
            "paper-error" if claims["ga_generations"] != counts["ga"] else "not-reproducible",
            f"Contradicts Tab. 3 ({counts['ga']}); ours {ga_gens}.",
            f"{NB07} section 5",
        ),
    ]
    peaks = _peaks(QuarterCar.paper()), _peaks(tab3_sqp)
    for i, (key, what, claim) in enumerate(
        (
            ("sec13_disp", "|zk/zr|", claims["body_displacement_peak_reduction"]),
            ("sec13_acc", "|s^2 zk/zr|", claims["body_acceleration_peak_reduction"]),
        )
    ):
        red = round(100 * (1 - peaks[1][i] / peaks[0][i]), 1) + 0.0  # no -0.0
        ok = within_printed(claim.rstrip("%"), red)
        change = -red
        verb = (
            "leaves the peak of " + what + " unchanged (to 0.1 %)"
            if change == 0
            else f"{'raises' if change > 0 else 'lowers'} the peak of {what} by {abs(change):.1f} %"
        )
        out.append(
            row(
                key,
                "sec. 13",
                f"peak body {'displacement' if i == 0 else 'acceleration'} reduction",
                claim,
                f"{red:.1f}%",
                "reproduced" if ok else "not-reproducible",
                f"Tab. 3's SQP design {verb} against Tab. 1, not the claimed {claim} reduction.",
                f"{NB07} section 6",
            )
        )
    return out


#: Factors on R (variance factors) of the natural readings of "R = 6.5e-6 m^3" and the PSD.
_R_READINGS = {
    "as printed": 1.0,
    "R read as Gq(n0) [m^3]": 2 * math.pi * 0.1**2,
    "one- vs two-sided PSD (x 2)": 2.0,
    "one- vs two-sided PSD (/ 2)": 0.5,
    "2 pi (Hz vs rad/s)": 2 * math.pi,
    "1 / (2 pi)": 1 / (2 * math.pi),
    "1 / pi (R V instead of pi R V)": 1 / math.pi,
    "Gq(n0) and / 2": math.pi * 0.1**2,
    "Gq(n0) and x 2": 4 * math.pi * 0.1**2,
}


def _bound_text(name: str, value: float) -> str:
    """Where ``value`` sits in the eq. 33 box: distance to its nearest bound, % of the range."""
    from .. import optimise as O

    lo, hi = O.BOUNDS[name]
    d_lo, d_hi = (value - lo) / (hi - lo), (hi - value) / (hi - lo)
    side, d = ("lower", d_lo) if d_lo <= d_hi else ("upper", d_hi)
    if d <= 1e-6:
        return f"at the {side} bound"
    return f"{100 * d:.2g} % of the range from the {side} bound"


def _printed_tyre_min() -> float:
    """Minimum of eq. 31 as printed (sigma_Fd/G) over the eq. 33 box (SLSQP from the vertices)."""
    import itertools

    import numpy as np
    from scipy.optimize import minimize

    from .. import optimise as O

    p = O.Problem(objective="paper", constraints="paper")
    lo, hi = p.lower, p.upper
    fun = lambda z: float((p.evaluate(lo + z * (hi - lo))[1][0] + 1) * p.a)  # noqa: E731
    best = min(fun(np.array(v, dtype=float)) for v in itertools.product((0, 1), repeat=5))
    for start in (np.full(5, 0.5), np.zeros(5), np.ones(5)):
        r = minimize(fun, start, method="L-BFGS-B", bounds=[(0, 1)] * 5)
        best = min(best, float(r.fun))
    return best


def _exact_travel_max(q: float) -> float:
    """Largest exact RMS working space over the eq. 33 box (at its vertices: monotone in each variable)."""
    import itertools

    import numpy as np

    from .. import optimise as O

    p = O.Problem(q=q)
    verts = np.array(list(itertools.product(*[O.BOUNDS[n] for n in p.bounds])))
    order = [list(p.bounds).index(n) for n in ("m1", "m2", "cs", "k1", "k2")]
    return float(max(p.rms(v[order])["suspension_travel"] for v in verts))


def _peaks(car) -> tuple[float, float]:
    import numpy as np

    from .. import linear

    w = np.linspace(0.5, 150, 30000)
    num, den = linear.transfer_function(car, "zk/zr")
    h = np.abs(np.polyval(num, 1j * w) / np.polyval(den, 1j * w))
    return float(h.max()), float((w**2 * h).max())
