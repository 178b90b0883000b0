"""Reproduction rows of sec. 10, 11 and 13: eq. 28-33, Tab. 3 and the conclusions' claims."""

from __future__ import annotations

import sympy as sp

from . import row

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
    for key, val in paper_rms.EQ33_LIMITS.items():
        out.append(
            row(
                f"eq33_{key}",
                "sec. 11, eq. 33",
                f"constraint limit {key}",
                val,
                float(val),
                "paper-error" if key == "a" else "reproduced",
                "With eq. 31 as printed sigma_Fd/G >= 2.47 in the whole box, so a = 0.5 is infeasible."
                if key == "a"
                else "The working-space limit 0.05 m is inactive at every design of the box.",
                f"{NB07} section 1",
            )
        )
    for n, (lo, hi) in paper_rms.EQ33_BOUNDS.items():
        odd = n == "k1"
        out.append(
            row(
                f"eq33_{n}",
                "sec. 11, eq. 33",
                f"bounds of {n}",
                f"{lo} <= {n} <= {hi}",
                f"{O.BOUNDS[n][0]:g} .. {O.BOUNDS[n][1]:g}",
                "paper-error" if odd else "reproduced",
                "Upper bound 91000 is 10x the others' ranges, probably 9100; Tab. 3's k1 = 9100 fits neither."
                if odd
                else "Used as printed.",
                f"{NB07} section 1",
            )
        )
    sqp_exact = O.sqp(O.Problem())
    sqp_paper = O.sqp(O.Problem(objective="paper"))
    out.append(
        row(
            "tab3_x0",
            "sec. 11, Tab. 3",
            "initial values",
            "[10 10 10 10 10]",
            "outside every bound",
            "paper-error",
            "The start lies outside all bounds; SLSQP clips it to the box.",
            f"{NB07} section 1",
        )
    )
    for n in ("m1", "m2", "k2", "k1", "cs"):
        p = paper_rms.TAB3["sqp"][n]
        ok = abs(float(p) - sqp_exact.x[n]) <= 1e-6 * float(p)
        out.append(
            row(
                f"tab3_sqp_{n}",
                "sec. 11, Tab. 3",
                f"SQP optimum {n}",
                p,
                sqp_exact.x[n],
                "reproduced" if ok else "not-reproducible",
                "On its bound, as in ours."
                if ok
                else f"Exact optimum {sqp_exact.x[n]:.1f}, eq. 32 optimum {sqp_paper.x[n]:.1f}; neither is 9100.",
                f"{NB07} section 5",
            )
        )
    ga = O.ga(O.Problem(), seed=1, pop_size=30, n_gen=40)
    for n in ("m1", "m2", "k2", "k1", "cs"):
        p = paper_rms.TAB3["ga"][n]
        ok = abs(float(p) - ga.x[n]) <= 2e-3 * float(p)
        out.append(
            row(
                f"tab3_ga_{n}",
                "sec. 11, Tab. 3",
                f"GA optimum {n}",
                p,
                ga.x[n],
                "reproduced" if ok else "not-reproducible",
                "A GA optimum near the SQP vertex, to the GA's accuracy."
                if ok
                else "Our seeded GA converges to the exact vertex; the paper's value is not near it.",
                f"{NB07} section 5",
            )
        )
    tab3_sqp = QuarterCar(m1=200.0, m2=32.0, cs=1580.0, k1=9100.0, k2=200000.0)
    for label in ("sqp", "ga"):
        out.append(
            row(
                f"tab3_{label}_sigma",
                "sec. 11, Tab. 3",
                f"{label.upper()} sigma",
                paper_rms.TAB3[label]["sigma"],
                rms(tab3_sqp, q)["body_acc"] if label == "sqp" else ga.objective,
                "not-reproducible",
                "Exact 1.83, eq. 29 0.776 at the paper's design; no reading of R gives 1.267.",
                f"{NB06} section 6",
            )
        )
    out += [
        row(
            "tab3_sqp_count",
            "sec. 11, Tab. 3",
            "SQP iterations",
            "52",
            sqp_exact.nit,
            "not-reproducible",
            "Counts depend on start and implementation; the paper's own text says 51.",
            f"{NB07} section 2",
        ),
        row(
            "tab3_ga_count",
            "sec. 11, Tab. 3",
            "GA generations",
            "51",
            ga.nit - 1,
            "not-reproducible",
            "GA settings are not stated; the conclusions say 19.",
            f"{NB07} section 4",
        ),
        row(
            "sec13_sqp",
            "sec. 13",
            "SQP iterations",
            "51",
            sqp_exact.nit,
            "paper-error",
            "Contradicts Tab. 3 (52).",
            f"{NB07} section 5",
        ),
        row(
            "sec13_ga",
            "sec. 13",
            "GA generations",
            "19",
            ga.nit - 1,
            "paper-error",
            "Contradicts Tab. 3 (51).",
            f"{NB07} section 5",
        ),
    ]
    peaks = _peaks(QuarterCar.paper()), _peaks(tab3_sqp)
    out += [
        row(
            "sec13_disp",
            "sec. 13",
            "peak body displacement reduction",
            "9%",
            f"{100 * (1 - peaks[1][0] / peaks[0][0]):.1f}%",
            "not-reproducible",
            "Tab. 3's design raises the peak of |zk/zr| by 0.8 %.",
            f"{NB07} section 6",
        ),
        row(
            "sec13_acc",
            "sec. 13",
            "peak body acceleration reduction",
            "22%",
            f"{100 * (1 - peaks[1][1] / peaks[0][1]):.1f}%",
            "not-reproducible",
            "Tab. 3's design leaves the peak of |s^2 zk/zr| unchanged.",
            f"{NB07} section 6",
        ),
    ]
    return out


def _peaks(car) -> tuple[float, float]:
    import numpy as np

    from .. import linear

    w = np.linspace(0.5, 150, 30000)
    num, den = linear.transfer_function(car, "zk/zr")
    h = np.abs(np.polyval(num, 1j * w) / np.polyval(den, 1j * w))
    return float(h.max()), float((w**2 * h).max())
