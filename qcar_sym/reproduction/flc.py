"""Reproduction rows of sec. 12 (FLC): Fig. 9 rule table, eq. 34-35, universes, Fig. 19 claim."""

from __future__ import annotations

ORDER = 60
NB08 = "notebooks/08-fuzzy-controller.ipynb"
NB09 = "notebooks/09-active-suspension-simulation.ipynb"


def fig19_numbers(road="bump"):
    """(passive, fuzzy) RMS and peak body acceleration [m/s^2] on ``road`` (10 s, 1 kHz)."""
    from ..metrics import summary
    from ..params import QuarterCar
    from ..simulate import simulate_road

    car = QuarterCar.paper()
    p = summary(simulate_road(car, road, "passive"))
    f = summary(simulate_road(car, road, "fuzzy"))
    return p, f


def rows() -> list[dict]:
    from ..flc import MISSING, PAPER_RULES, FuzzyController
    from . import row

    c = FuzzyController()
    combos = {r[:3] for r in PAPER_RULES}
    p, f = fig19_numbers()
    change = 100 * (f["body_acc_rms_m_s2"] / p["body_acc_rms_m_s2"] - 1)
    change_pk = 100 * (f["body_acc_peak_m_s2"] / p["body_acc_peak_m_s2"] - 1)
    universes = ", ".join(f"{v.name} [{v.lo:g}, {v.hi:g}] {v.unit}" for v in (*c.inputs, c.output))
    return [
        row(
            "flc-rules",
            "sec. 12, Fig. 9",
            "rule combinations listed (3 x 2 x 3 = 18 possible)",
            "17 rules",
            f"{len(combos)} distinct of 18; missing {' / '.join(MISSING)}",
            "paper-error",
            "The table omits (P or N, N, N); its antisymmetric partner (P or N, P, P) -> NM gives PM, used as the 18th rule.",
            f"{NB08} sec. 2",
        ),
        row(
            "flc-eq35",
            "sec. 12, eq. 35",
            "order of the antecedents A, B, C",
            "A: zb'-zt', B: zb', C: zb'' (dots lost in eq. 35)",
            "Fig. 9 column order zk'', zk', zk'-zp' (only the acceleration can be 'P or N')",
            "paper-error",
            "Eq. 35's legend lists the inputs in the reverse of Fig. 9's column order; the table is taken as authoritative.",
            f"{NB08} sec. 2",
        ),
        row(
            "flc-universes",
            "sec. 12, eq. 35 legend",
            "input and output universes",
            "-1<=zb-zt<=1; -1<=zb'<=1; -4<=zb''<=4; -4000<=fa<=4000",
            universes,
            "reproduced",
            "Used as printed (the deflection universe is read as a velocity, as the rule inputs are velocities).",
            f"{NB08} sec. 1",
        ),
        row(
            "flc-fig19",
            "sec. 12, Fig. 19 and sec. 13",
            "FLC reduces vertical (body) acceleration; bump, RMS and peak change vs passive",
            "reduced (figure only, no numbers)",
            f"RMS {change:+.1f} %, peak {change_pk:+.1f} %",
            "not-reproducible" if change > 0 else "reproduced",
            "With the printed rules and universes the FLC cancels the passive damping and self-excites wheel hop, so the RMS rises although the peak falls; tuned gains do reduce it.",
            f"{NB09} sec. 3-4",
        ),
    ]
