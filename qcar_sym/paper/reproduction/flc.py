"""Specs of sec. 12-13 (FLC): Fig. 9 rule table, eq. 35, universes, the Fig. 19 claim.

The paper prints the rules and the universes, not the membership shapes.  Ours are a
choice (triangles whose half-base is ``input_width`` peak spacings); the verdicts on the
closed loop are therefore given per shape, and an RMS over a window that contains a limit
cycle states the window.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from qcar_sym.paper import printed as paper
from qcar_sym.simulation.limit_cycle import THRESHOLD as LC_THRESHOLD
from qcar_sym.simulation.limit_cycle import WINDOW_S as LC_WINDOW_S

from . import GIVEN, NOT_REPRODUCIBLE, AtMost, Same, Spec

ORDER = 60
NB08 = "notebooks/08-fuzzy-controller.ipynb"
NB10 = "notebooks/10-paper-errata.ipynb"

#: MATLAB's FIS-editor default for a new variable: three triangles on [0, 1] (trimf parameters).
MATLAB_DEFAULT_MF = ((-0.4, 0.0, 0.4), (0.1, 0.5, 0.9), (0.6, 1.0, 1.4))
#: Windows [s] over which the bump response is measured (the bump is over within the first).
WINDOWS = (3.0, 10.0)
FS = 1000.0


def matlab_default_width() -> float:
    """Half-base of MATLAB's default triangles in peak spacings (0.4 / 0.5)."""
    a, b, c = MATLAB_DEFAULT_MF[1]
    spacing = MATLAB_DEFAULT_MF[1][1] - MATLAB_DEFAULT_MF[0][1]
    return round((c - a) / 2 / spacing, 12)


def widths() -> dict[str, float]:
    """The membership shapes compared: MATLAB's default layout and ours (neighbours cross at 0.5)."""
    from qcar_sym.control.flc import FuzzyController

    return {"MATLAB default": matlab_default_width(), "ours": FuzzyController().params["input_width"]}


@cache
def _passive_bump(duration: float):
    """The passive car on the bump (shared by the shapes compared)."""
    from qcar_sym.models.vehicle import Vehicle
    from qcar_sym.simulation.model_simulate import simulate_model_road

    return simulate_model_road(Vehicle.default("quarter"), "bump", "passive", duration=duration, fs=FS)


#: One-at-a-time variants of MATLAB's default family (the paper prints no scaling or output shape either).
VARIANTS = {
    "output half-base 0.5": {"output_width": 0.5},
    "acceleration gain 0.5": {"input_gains": (0.5, 1.0, 1.0)},
    "deflection-velocity gain 0.5": {"input_gains": (1.0, 1.0, 0.5)},
    "output gain 0.5": {"output_gain": 0.5},
}


@cache
def variant_study(label: str) -> dict:
    """Body-acceleration and tyre-force RMS change [%] vs passive over the longest window, for MATLAB's
    default input shapes with one :data:`VARIANTS` change.

    Parameters
    ----------
    label : str
        A key of :data:`VARIANTS`.
    """
    return bump_study(matlab_default_width(), max(WINDOWS), tuple(sorted(VARIANTS[label].items())))


@cache
def bump_study(width: float, duration: float = max(WINDOWS), options: tuple = ()) -> dict:
    """Passive vs FLC (``input_width=width``) on the bump: RMS/peak per window, limit cycle, tyre load.

    Parameters
    ----------
    width : float
        Input triangle half-base in peak spacings.
    duration : float
        Run length [s].
    options : tuple of (str, value)
        Further ``FuzzyController`` arguments (none: the family as named).
    """
    from qcar_sym.control.baselines import Fuzzy
    from qcar_sym.control.flc import FuzzyController
    from qcar_sym.models.vehicle import Vehicle
    from qcar_sym.simulation.limit_cycle import limit_cycle
    from qcar_sym.simulation.model_simulate import simulate_model_road

    car = Vehicle.default("quarter")
    p = _passive_bump(duration)
    f = simulate_model_road(
        car, "bump", Fuzzy(FuzzyController(input_width=width, **dict(options))), duration=duration, fs=FS
    )
    out = {"width": width, "windows": {}}
    for T in WINDOWS:
        n = int(round(T * FS))
        a, b = p.outputs["body_acc"][:n], f.outputs["body_acc"][:n]
        ta, tb = p.outputs["tyre_force"][:n], f.outputs["tyre_force"][:n]
        rms = lambda x: float(np.sqrt(np.mean(x**2)))  # noqa: E731
        out["windows"][T] = {
            "rms_change": 100 * (rms(b) / rms(a) - 1),
            "peak_change": 100 * (np.abs(b).max() / np.abs(a).max() - 1),
            "tyre_rms_change": 100 * (rms(tb) / rms(ta) - 1),
        }
    out["force"] = f.u[:, 0]  # fa [N]
    out["cycle"] = limit_cycle(out["force"], FS)  # the one test (notebooks 09, 10)
    return out


def _rules():
    from qcar_sym.control.flc import MISSING, PAPER_RULES

    vel = ("P", "ZE", "N")
    order = [(a, v, d) for a in ("ZE", "P or N") for v in vel for d in vel]
    printed = [r[:3] for r in PAPER_RULES]
    positions = [order.index(r) for r in printed]
    missing = [k for k in range(len(order)) if k not in positions]
    return dict(
        value=len(set(printed)),
        total=len(order),
        in_order=positions == sorted(positions),
        missing_pos=missing,
        missing=MISSING,
        ours=f"{len(set(printed))} distinct of {len(order)}; missing {' / '.join(MISSING)}",
    )


def _labels():
    from qcar_sym.control.flc import PAPER_RULES

    used = sorted({x for r in PAPER_RULES for x in r if x != "P or N"} | {"P", "N"})
    extra = [x for x in used if x not in paper.SEC12_LABELS]
    return dict(
        value=not extra, used=used, extra=extra, ours=f"{len(used)} labels used, {len(extra)} unlisted"
    )


def _universes():
    from qcar_sym.control.flc import FuzzyController

    c = FuzzyController()
    used = {v.name: (v.lo, v.hi) for v in (*c.inputs, c.output)}
    ours = ", ".join(f"{v.name} [{v.lo:g}, {v.hi:g}] {v.unit}" for v in (*c.inputs, c.output))
    return dict(value=used, ours=ours)


def _case_text(study: dict) -> str:
    ws = study["windows"]
    parts = [
        f"{T:g} s: RMS {ws[T]['rms_change']:+.1f} %, peak {ws[T]['peak_change']:+.1f} %" for T in WINDOWS
    ]
    return f"half-base {study['width']:g} ({'; '.join(parts)}; {_cycle_text(study['cycle'])})"


def _cycle_text(lc) -> str:
    return (
        f"limit cycle, RMS {lc.tail_rms:.0f} N over the last {lc.window_s:g} s"
        if lc.sustained
        else "no limit cycle"
    )


def _fig19():
    w = widths()
    studies = {k: bump_study(v) for k, v in w.items()}
    # the claim holds for a shape when RMS and peak both fall in every window
    holds = {
        k: all(s["windows"][T]["rms_change"] < 0 and s["windows"][T]["peak_change"] < 0 for T in WINDOWS)
        for k, s in studies.items()
    }
    d = studies["MATLAB default"]["windows"][max(WINDOWS)]
    return dict(
        value=d["rms_change"],
        studies=studies,
        holds=holds,
        ours=f"MATLAB default: RMS {d['rms_change']:+.1f} %, peak {d['peak_change']:+.1f} % ({max(WINDOWS):g} s)",
    )


def _fig19_reason(c) -> str:
    s = c["studies"]
    yes = [k for k, h in c["holds"].items() if h]
    no = [k for k, h in c["holds"].items() if not h]
    text = (
        "The paper prints rules and universes, not membership shapes (ours are a choice). With MATLAB's default "
        f"layout, {_case_text(s['MATLAB default'])}; with ours, {_case_text(s['ours'])}. "
    )
    if yes:
        text += f"The claim (RMS and peak both lower in every window) holds for: {', '.join(yes)}"
    if no:
        text += (
            "; " if yes else ""
        ) + f"not for: {', '.join(no)} (an RMS containing a limit cycle depends on its window)"
    return text + "."


def _limit_cycle():
    w = widths()
    lc = {k: bump_study(v)["cycle"] for k, v in w.items()}
    return dict(
        value=lc["MATLAB default"].tail_rms,
        lc=lc,
        ours=", ".join(f"{k}: RMS {v.tail_rms:.3g} N over the last {v.window_s:g} s" for k, v in lc.items()),
    )


def _limit_cycle_reason(c) -> str:
    parts = []
    names = {"MATLAB default": "MATLAB's default shapes", "ours": "our shapes"}
    for k, v in c["lc"].items():
        k = names.get(k, k)
        if v.sustained:
            parts.append(
                f"with {k} the FLC sustains a wheel-hop limit cycle (RMS {v.tail_rms:.0f} N over the last {v.window_s:g} s)"
            )
        else:
            parts.append(
                f"with {k} the force dies out (RMS {v.tail_rms:.2g} N over the last {v.window_s:g} s)"
            )
    thr = next(iter(c["lc"].values())).threshold
    text = (
        "; ".join(parts)
        + f" (qcar_sym.simulation.limit_cycle, threshold {thr:g} N): the membership shapes decide."
    )
    return text[0].upper() + text[1:]


def _road_holding():
    w = widths()
    studies = {k: bump_study(v) for k, v in w.items()}
    d = studies["MATLAB default"]["windows"]
    return dict(
        value=max(d[T]["tyre_rms_change"] for T in WINDOWS),
        studies=studies,
        ours=", ".join(
            f"{k}: " + ", ".join(f"{T:g} s {s['windows'][T]['tyre_rms_change']:+.1f} %" for T in WINDOWS)
            for k, s in studies.items()
        ),
    )


def _road_holding_reason(c, verdict: str) -> str:
    """Conditional on the membership family: both families' body-acceleration and tyre-force
    RMS changes per window and their limit-cycle verdicts (:func:`qcar_sym.simulation.limit_cycle`)."""
    parts = []
    for name, st in c["studies"].items():
        ws = st["windows"]
        per = ", ".join(
            f"{T:g} s: body acc {ws[T]['rms_change']:+.1f} %, tyre force {ws[T]['tyre_rms_change']:+.1f} %"
            for T in WINDOWS
        )
        parts.append(
            f"{name} (input half-base {st['width']:g}, 9 output sets): {per}; {_cycle_text(st['cycle'])}"
        )
    worse = [
        n for n, st in c["studies"].items() if max(w["tyre_rms_change"] for w in st["windows"].values()) > 0
    ]
    T = max(WINDOWS)
    var = {k: variant_study(k)["windows"][T] for k in VARIANTS}
    tyre = [
        v["tyre_rms_change"] for k, v in var.items() if VARIANTS[k].keys() & {"input_gains", "output_gain"}
    ]
    scan = "; ".join(
        f"{k}: body acc {v['rms_change']:+.1f} %, tyre force {v['tyre_rms_change']:+.1f} %"
        for k, v in var.items()
    )
    return (
        "Conditional on the membership family, which the paper does not print (RMS change vs passive on the "
        f"bump): {'; '.join(parts)}. Read with MATLAB's default shapes road holding {verdict}; the tyre force "
        f"rises in {len(worse)} of {len(c['studies'])} families tried ({', '.join(worse) or 'none'}), so where it "
        "does, comfort is bought with road holding, which the paper does not show. Why another Mamdani controller "
        "with the same input half-base and 9 output sets can report a lower tyre force: one change at a time to "
        f"MATLAB's default family ({T:g} s): {scan}. The output shape moves the tyre force by "
        f"{abs(var['output half-base 0.5']['tyre_rms_change'] - c['studies']['MATLAB default']['windows'][T]['tyre_rms_change']):.1f} "
        f"points, the input and output scalings (which the paper does not print either) move it from "
        f"{min(tyre):+.1f} % to {max(tyre):+.1f} %: its sign follows the scaling, not the membership family or the "
        "window."
    )


def _flc_verdicts(options: tuple = ()) -> dict:
    """Per membership family: limit cycle and sign of the comfort change per window, FLC vs passive."""
    out = {}
    for name, w in widths().items():
        s = bump_study(w, max(WINDOWS), options)
        out[name] = (s["cycle"].sustained, tuple(s["windows"][T]["rms_change"] < 0 for T in WINDOWS), s)
    return out


def _flc_17_rules(ctx) -> tuple[str, str]:
    """Fig. 9: the 17 printed rules alone vs our 18 (the missing combination -> PM)."""
    ours, printed = _flc_verdicts(), _flc_verdicts((("missing_rule", None),))
    same = all(ours[k][:2] == printed[k][:2] for k in ours)
    T = max(WINDOWS)
    parts = [
        f"{k}: limit cycle {ours[k][0]} / {printed[k][0]}, body-acceleration RMS change over {T:g} s "
        f"{ours[k][2]['windows'][T]['rms_change']:+.1f} % / {printed[k][2]['windows'][T]['rms_change']:+.1f} %"
        for k in ours
    ]
    return ("minor" if same else "major"), (
        "the bump run with 18 rules / with the 17 printed ones only: "
        + "; ".join(parts)
        + f"; the limit-cycle and comfort verdicts (windows {', '.join(f'{t:g}' for t in WINDOWS)} s) "
        + ("hold." if same else "change.")
    )


def specs() -> list[Spec]:
    u = paper.SEC12_UNIVERSES
    universes = {k: (float(lo), float(hi)) for k, (lo, hi) in u.items()}
    return [
        Spec(
            "flc-rules",
            "sec. 12, Fig. 9",
            "rule combinations listed (3 x 2 x 3 = 18 possible)",
            "17 rules",
            _rules,
            Same(18),
            "All 18 combinations are listed.",
            lambda c: (
                f"As printed in our copy the table has {c['value']} distinct rows, in the table's own "
                f"enumeration order{'' if c['in_order'] else ' (not in order)'}; the missing combination "
                f"({' / '.join(c['missing'])}) is position {', '.join(str(k + 1) for k in c['missing_pos'])} of "
                f"{c['total']}, exactly the last row: a plausible truncation. Its antisymmetric partner gives PM, "
                "used as the 18th rule."
            ),
            f"{NB08} sec. 2",
            checks="formula",
            consequence=_flc_17_rules,
        ),
        Spec(
            "flc-eq35",
            "sec. 12, eq. 35",
            "order of the antecedents A, B, C",
            "A: zb'-zt', B: zb', C: zb''",
            lambda: dict(
                value=paper.EQ35_LEGEND_ORDER, ours="Fig. 9 columns: " + ", ".join(paper.FIG9_COLUMN_ORDER)
            ),
            Same(paper.FIG9_COLUMN_ORDER),
            "Eq. 35's legend and Fig. 9 list the inputs in the same order.",
            lambda c: (
                f"Eq. 35's legend lists the inputs as {', '.join(c['value'])}, the reverse of Fig. 9's columns "
                f"({', '.join(paper.FIG9_COLUMN_ORDER)}); the table is taken as authoritative (only the acceleration "
                "can be 'P or N')."
            ),
            f"{NB08} sec. 2",
            checks="statements",
        ),
        Spec(
            "flc-labels",
            "sec. 12",
            "labels used by Fig. 9 vs the labels listed in the text",
            ", ".join(paper.SEC12_LABELS),
            _labels,
            Same(True),
            lambda c: f"Every label of Fig. 9 ({', '.join(c['used'])}) is among the listed ones.",
            lambda c: f"Fig. 9 uses labels not listed in the text: {', '.join(c['extra'])}.",
            f"{NB08} sec. 1",
            checks="statements",
        ),
        Spec(
            "flc-universes",
            "sec. 12, eq. 35 legend",
            "input and output universes",
            "; ".join(f"{lo} <= {k} <= {hi}" for k, (lo, hi) in u.items()),
            _universes,
            Same(universes),
            "Used as printed (the deflection universe is read as a velocity, as the rule inputs are velocities).",
            "Our universes differ from the printed ones.",
            f"{NB08} sec. 1",
            on_hold=GIVEN,
            on_fail=NOT_REPRODUCIBLE,
        ),
        Spec(
            "flc-fig19",
            "sec. 12, Fig. 19 and sec. 13",
            "FLC reduces vertical (body) acceleration; bump, RMS and peak vs passive, per membership shape and window",
            "reduced (figure only, no numbers)",
            _fig19,
            AtMost(0.0, strict=True),
            _fig19_reason,
            _fig19_reason,
            f"{NB10} sec. 1",
            on_fail=NOT_REPRODUCIBLE,
        ),
        Spec(
            "flc-limit-cycle",
            "sec. 12, Fig. 19",
            f"sustained oscillation after the bump (RMS fa over the last {LC_WINDOW_S:g} s of {max(WINDOWS):g} s)",
            "none shown",
            _limit_cycle,
            AtMost(LC_THRESHOLD),
            _limit_cycle_reason,
            _limit_cycle_reason,
            f"{NB10} sec. 1",
            on_fail=NOT_REPRODUCIBLE,
        ),
        Spec(
            "sec13-flc-road-holding",
            "sec. 13",
            "'ride comfort and road holding were achieved' (RMS dynamic tyre force on the bump vs passive)",
            paper.SEC13_FLC_CLAIMS["road_holding"],
            _road_holding,
            AtMost(0.0),
            lambda c: _road_holding_reason(c, "does not get worse"),
            lambda c: _road_holding_reason(c, "gets worse"),
            f"{NB10} sec. 1",
            on_fail=NOT_REPRODUCIBLE,
            basis="reading",
        ),
    ]


__all__ = [
    "MATLAB_DEFAULT_MF",
    "VARIANTS",
    "WINDOWS",
    "bump_study",
    "matlab_default_width",
    "specs",
    "variant_study",
    "widths",
]
