"""Reproduction rows of sec. 10, 11 and 13: eq. 28-33, Tab. 3 and the conclusions' claims."""

from __future__ import annotations

import itertools
import math
from functools import cache

import numpy as np
import sympy as sp

from qcar_sym.paper import printed_rms as paper_rms
from qcar_sym.road.psd import N0 as _N0

from . import (
    GIVEN,
    NOT_REPRODUCIBLE,
    Above,
    AtMost,
    Near,
    NonZero,
    Rounds,
    Same,
    Spec,
    Zero,
    as_printed,
    math_text,
)

ORDER = 40

NB06 = "notebooks/06-random-road-and-rms.ipynb"
NB07 = "notebooks/07-design-optimisation.ipynb"


def _f(x) -> float:
    return float(f"{x:.6g}")


@cache
def _ctx() -> dict:
    from qcar_sym.paper import optimise as O

    q = paper_rms.paper_intensity()
    ga = O.ga(O.Problem(), **GA_SETTINGS)
    seeds = {
        k: ga if k == GA_SETTINGS["seed"] else O.ga(O.Problem(), **{**GA_SETTINGS, "seed": k})
        for k in GA_SEEDS
    }
    return dict(
        ga_seeds=seeds,
        q=q,
        O=O,
        sqp_exact=O.sqp(O.Problem()),
        sqp_paper=O.sqp(O.Problem(objective="paper")),
        ga=ga,
        ga_gens=ga.nit - 1,
    )


#: Our GA settings (the paper states none).
GA_SETTINGS = {"seed": 1, "pop_size": 30, "n_gen": 40}
_STATED = f"seed {GA_SETTINGS['seed']}, pop {GA_SETTINGS['pop_size']} x {GA_SETTINGS['n_gen']} gen stated"
#: The fixed seeds over which the GA's spread is measured (deterministic: pymoo seeds its own draws).
GA_SEEDS = tuple(range(1, 9))
_NAMES = ("m1", "m2", "cs", "k1", "k2")


def _design(label: str):
    from qcar_sym.models.params import QuarterCar

    return QuarterCar(**{n: float(paper_rms.TAB3[label][n]) for n in _NAMES})


def _eq28():
    from qcar_sym.road import psd as road

    n0 = road.N0
    ratio = road.spatial_psd(2 * n0, 1.0) / road.spatial_psd(n0, 1.0)  # one octave above n0
    return dict(value=ratio, ours=f"Gq({2 * n0:g})/Gq({n0:g}) = {ratio:.2f} (w = {road.W:g})")


def _sec11_R():
    from qcar_sym.formula.dimensions import format_dimension
    from qcar_sym.road import psd as road

    R_dim = format_dimension(_R_dimension())
    return dict(
        value=R_dim,
        ours=f"{paper_rms.PAPER_R:.1e} {R_dim} (Gq(n0) = {road.gq_from_coefficient(paper_rms.PAPER_R):.3e} m^3)",
    )


def _R_dimension():
    """Dimension R needs so that pi R V x (exact travel bracket, in s) is a variance in m^2."""
    from qcar_sym.formula.dimensions import DIMENSIONS, dim, dimension, plus

    from ..rms_compare import exact_bracket

    bracket = dimension(exact_bracket("suspension_travel"))  # s
    # m^2 = [R] [V] [bracket] = [R] (m/s) s  ->  [R] = m
    return plus(plus(dim(m=2), dim(*DIMENSIONS["V"]), -1), bracket, -1)


def _formula(name, eq):
    from ..rms_compare import exact_bracket

    def f():
        diff = sp.simplify(paper_rms.bracket(eq) - exact_bracket(name))
        return dict(
            value=diff,
            ours=f"pi R V [{math_text(exact_bracket(name))}]" + (" (and / g^2)" if eq == 31 else ""),
        )

    return f


def _eq32():
    return dict(
        value=sp.simplify(paper_rms.bracket(32) - paper_rms.bracket(29)), ours="eq. 29 (same expression)"
    )


def _limit_a():
    from qcar_sym.paper import optimise as O

    lim, raw = float(paper_rms.EQ33_LIMITS["a"]), _printed_tyre_min()
    out = _constraints()["out"].values()
    tab3 = min(v["exact"][0] for v in out), min(v["paper"][0] for v in out) / O.GRAVITY
    return dict(value=raw / O.GRAVITY, raw=raw, g=O.GRAVITY, tab3=tab3, lim=lim, ours=lim)


def _limit_b():
    c = _ctx()
    used = c["O"].Problem().b
    return dict(value=used, travel_max=_exact_travel_max(c["q"]), ours=used)


def _digit_bound_search(hi):
    """The digit edits of a printed upper bound found by search: every one-digit deletion of ``hi``
    that keeps the bound above the lower one, brings the range ratio within :data:`BOUND_RATIO_LIMIT`
    and makes Tab. 3's SQP and GA values round to it (they sit on the bound)."""
    from .edit_search import digit_deletions, search

    lo = float(paper_rms.EQ33_BOUNDS["k1"][0])

    def accept(new: str) -> bool:
        v = float(new)
        on_bound = all(abs(float(paper_rms.TAB3[m]["k1"]) - v) <= 0.5 for m in ("sqp", "ga"))
        return lo < v and v / lo <= BOUND_RATIO_LIMIT and on_bound

    return search("digit", digit_deletions(str(hi)), accept)


def _bounds(n):
    def f():
        from qcar_sym.paper import optimise as O

        ratios = {m: float(hi) / float(lo) for m, (lo, hi) in paper_rms.EQ33_BOUNDS.items()}
        others = max(v for m, v in ratios.items() if m != n)
        return dict(
            value=ratios[n],
            others=others,
            used=tuple(O.BOUNDS[n]),
            ours=f"{O.BOUNDS[n][0]:g} .. {O.BOUNDS[n][1]:g}",
        )

    return f


def _given_bounds(n):
    def f():
        from qcar_sym.paper import optimise as O

        return dict(value=tuple(O.BOUNDS[n]), ours=f"{O.BOUNDS[n][0]:g} .. {O.BOUNDS[n][1]:g}")

    return f


def _x0():
    c = _ctx()
    from qcar_sym.paper import optimise as O

    x0 = float(paper_rms.TAB3["sqp"]["initial"].strip("[]").split()[0])
    outside = [n for n, (lo, hi) in O.BOUNDS.items() if not lo <= x0 <= hi]
    r = O.sqp(O.Problem(), x0=np.full(5, x0))  # SLSQP clips the start to the box
    d = max(abs(r.x[n] - c["sqp_exact"].x[n]) / (O.BOUNDS[n][1] - O.BOUNDS[n][0]) for n in O.BOUNDS)
    return dict(
        value=d,
        x0=x0,
        outside=outside,
        ours="outside every bound"
        if len(outside) == len(O.BOUNDS)
        else f"outside the bounds of {', '.join(outside)}",
    )


def _design_consequence(_ctx_row=None) -> str:
    """``"major"`` when the SQP design with the printed eq. 29-32 differs from the exact one
    (by more than 0.1 % in a parameter): the printed formulas change the design."""
    c = _ctx()
    ex, pa = c["sqp_exact"].x, c["sqp_paper"].x
    return "major" if max(abs(pa[n] / ex[n] - 1) for n in ex) > 1e-3 else "minor"


def _sqp(n):
    def f():
        c = _ctx()
        return dict(value=c["sqp_exact"].x[n], paper_obj=c["sqp_paper"].x[n], ours=_f(c["sqp_exact"].x[n]))

    return f


def _ga(n, printed: str):
    """The GA optimum of ``n`` over :data:`GA_SEEDS`: ``value`` is how far the printed number lies
    outside the seeds' range (widened by half its last digit), as a fraction of the eq. 33 box."""

    def f():
        from qcar_sym.paper import optimise as O

        from . import half_unit

        c = _ctx()
        xs = [r.x[n] for r in c["ga_seeds"].values()]
        lo, hi = min(xs), max(xs)
        p, hu = float(printed), half_unit(printed)
        box = O.BOUNDS[n][1] - O.BOUNDS[n][0]
        outside = max(lo - hu - p, p - hi - hu, 0.0)
        return dict(value=outside / box, lo=lo, hi=hi, seed1=c["ga"].x[n], box=box, ours=_f(c["ga"].x[n]))

    return f


def _k1_ends(c: dict, p: float) -> str:
    """k1 against the box with eq. 33's upper bound as the digit search of row eq33_k1 reads it."""
    lo, hi = paper_rms.EQ33_BOUNDS["k1"]
    found = _digit_bound_search(hi)
    if len(found.hits) != 1:
        return ""
    new = float(found.hits[0].split(" -> ")[1])
    span = new - float(lo)
    return (
        f"; with the upper bound read as {new:g} (row eq33_k1) the paper's k1 is {100 * (new - p) / span:.2g} % of "
        f"that range below the upper bound and every seed of ours within {100 * (c['hi'] - float(lo)) / span:.2g} % "
        "of the lower one: the two GAs end at opposite ends of the k1 range"
    )


def _ga_reason(n: str, p: str):
    def f(c) -> str:
        where = (
            "inside it: at the precision the run supports the printed value is reproduced"
            if c["value"] == 0
            else f"{100 * c['value']:.2g} % of the box outside it"
        )
        text = (
            f"Ours {c['seed1']:.6g} ({_STATED}); over seeds {GA_SEEDS[0]}-{GA_SEEDS[-1]} the optimum spans "
            f"{c['lo']:.6g} .. {c['hi']:.6g} ({100 * (c['hi'] - c['lo']) / c['box']:.2g} % of the eq. 33 range), the "
            f"printed {float(p):.6g} lies {where}; ours {_bound_text(n, c['lo'])} .. {_bound_text(n, c['hi'])}, the "
            f"paper's {_bound_text(n, float(p))}"
        )
        sides = {_bound_text(n, x).split(" the ")[-1] for x in (c["lo"], c["hi"])}
        paper_side = _bound_text(n, float(p)).split(" the ")[-1]
        if paper_side not in sides:
            text += ": the paper's GA sits at the opposite end of the box from every seed of ours"
        if n == "k1":
            text += _k1_ends(c, float(p))
        return text + "."

    return f


def _sigma(label):
    def f():
        from qcar_sym.paper.printed_rms import rms

        q = _ctx()["q"]
        design = _design(label)
        exact = rms(design, q)["body_acc"]
        eq29 = rms(design, q, variant="paper")["body_acc"]
        printed = float(paper_rms.TAB3[label]["sigma"])
        need = {k: paper_rms.PAPER_R * (printed / v) ** 2 for k, v in (("exact", exact), ("eq. 29", eq29))}
        best = min(
            (
                (k, name, v * math.sqrt(fac))
                for k, v in (("exact", exact), ("eq. 29", eq29))
                for name, fac in _R_READINGS.items()
            ),
            key=lambda t: abs(t[2] / printed - 1),
        )
        return dict(value=exact, eq29=eq29, need=need, best=best, printed=printed, ours=_f(exact))

    return f


def _sigma_reason(label):

    def f(c):
        natural = abs(c["best"][2] / c["printed"] - 1) <= 1e-3
        best = c["best"]
        return (
            f"At the paper's {label.upper()} design the exact RMS is {c['value']:.4f} and eq. 29 gives "
            f"{c['eq29']:.4f} m/s^2 (R = {paper_rms.PAPER_R:.1e}, V = {paper_rms.PAPER_SPEED:g}), not {c['printed']:.4f}; "
            f"sigma scales with sqrt(R), and {'the reading' if natural else 'no natural reading of R'} (m vs m^3, "
            f"one- vs two-sided PSD, 2 pi factors) gives {c['printed']:.3f}"
            + (
                f" ({best[1]}, {best[0]}: {best[2]:.4f})"
                if natural
                else f" (nearest: {best[1]} with {best[0]}, {best[2]:.4f}); it would need R = "
                f"{c['need']['exact']:.3g} (exact) or {c['need']['eq. 29']:.3g} (eq. 29) instead of "
                f"{paper_rms.PAPER_R:.1e}."
            )
        )

    return f


def _counts(which):
    def f():
        c = _ctx()
        ours = c["sqp_exact"].nit if which == "sqp" else c["ga_gens"]
        return dict(value=ours, ours=ours)

    return f


def _sec13_count(which):
    key = {"sqp": "sqp_iterations", "ga": "ga_generations"}[which]
    return lambda: dict(value=paper_rms.SEC13_CLAIMS[key], ours=_counts(which)()["ours"])


def _peak(i):
    def f():
        from qcar_sym.models.params import QuarterCar

        base, opt = _peaks(QuarterCar.paper()), _peaks(_design("sqp"))
        red = round(100 * (1 - opt[i] / base[i]), 1) + 0.0  # no -0.0
        return dict(value=red, ours=f"{red:.1f}%")

    return f


def _peak_reason(i, what, claim):
    def f(c):
        change = -c["value"]
        verb = (
            "leaves the peak of " + what + " unchanged (to 0.1 %)"
            if change == 0
            else f"{'raises' if change > 0 else 'lowers'} the peak of {what} by {abs(change):.1f} %"
        )
        return f"Tab. 3's SQP design {verb} against Tab. 1, not the claimed {claim} reduction."

    return f


def _decrease():
    from qcar_sym.models.params import QuarterCar
    from qcar_sym.paper.printed_rms import rms

    q = _ctx()["q"]
    base = rms(QuarterCar.paper(), q)["body_acc"]
    out = {lab: 100 * (rms(_design(lab), q)["body_acc"] / base - 1) for lab in ("sqp", "ga")}
    return dict(
        value=max(out.values()), change=out, base=base, ours=f"SQP {out['sqp']:+.2f} %, GA {out['ga']:+.2f} %"
    )


def _constraints():
    from qcar_sym.paper.printed_rms import rms

    q = _ctx()["q"]
    a, b = (float(paper_rms.EQ33_LIMITS[k]) for k in ("a", "b"))
    out = {}
    for lab in ("sqp", "ga"):
        ex, pa = rms(_design(lab), q), rms(_design(lab), q, variant="paper")
        out[lab] = dict(
            exact=(ex["tyre_load_ratio"], ex["suspension_travel"]),
            paper=(pa["tyre_load_ratio"], pa["suspension_travel"]),
        )
    worst = max(max(v["exact"][0] / a, v["exact"][1] / b) for v in out.values())
    worst_paper = max(max(v["paper"][0] / a, v["paper"][1] / b) for v in out.values())
    g = _ctx()["O"].GRAVITY
    worst_paper_g = max(max(v["paper"][0] / g / a, v["paper"][1] / b) for v in out.values())
    return dict(
        value=worst,
        worst_paper=worst_paper,
        worst_paper_g=worst_paper_g,
        out=out,
        a=a,
        b=b,
        ours=f"largest constraint ratio {worst:.3f} (exact), {worst_paper:.2f} (eq. 30-31 as printed)",
    )


#: (speed, road-coefficient) factors on the paper's V and R at which the sec. 13 claim is checked.
#: Start of the R V scan [x the paper's R V] and the bisection steps (precision 2 / 2^12 < 1e-3).
SCAN, SCAN_STEPS = (1.0, 4.0), 12
_TYRE, _TRAVEL = "tyre_load_ratio/a - 1", "suspension_travel/b - 1"


@cache
def design_at(factor: float):
    """The exact SQP optimum (eq. 32-33) at ``factor`` x the paper's R V.  R and V enter the
    exact RMS only through the intensity q = pi R V, so one factor scans both.

    Parameters
    ----------
    factor : float
        Multiple of the paper's R V.
    """
    from qcar_sym.paper import optimise as O

    return O.sqp(O.Problem(q=factor * paper_rms.paper_intensity()))


def bisect_factor(pred, lo: float = SCAN[0], hi: float = SCAN[1], steps: int = SCAN_STEPS):
    """(lo, hi) bracketing where ``pred(design_at(f))`` turns true (False at lo, True at hi);
    None when it is already true at lo or still false at hi.

    Parameters
    ----------
    pred : callable
        Result of :func:`design_at` -> bool, False at ``lo``, True at ``hi``.
    lo : float
        Lower end of the bracket.
    hi : float
        Upper end of the bracket.
    steps : int
        Bisection steps.
    """
    if pred(design_at(lo)) or not pred(design_at(hi)):
        return None
    for _ in range(steps):
        mid = round((lo + hi) / 2, 12)
        lo, hi = (lo, mid) if pred(design_at(mid)) else (mid, hi)
    return lo, hi


def feasibility_limit() -> tuple[float, dict]:
    """The largest factor of the paper's R V at which some design in the eq. 33 box meets the
    tyre-load limit: every ratio grows as sqrt(q), so it is 1 / (min over the box of the tyre
    ratio at the paper's q)^2 (bounded L-BFGS-B from the SQP optimum, exact gradients)."""
    from scipy.optimize import minimize

    from qcar_sym.paper import optimise as O

    pr = O.Problem()
    lo, hi = pr.lower, pr.upper
    start = (np.array([design_at(1.0).x[n] for n in O.PARAMETERS]) - lo) / (hi - lo)

    def tyre(u):
        _, c, _, dc = pr.evaluate(lo + u * (hi - lo))
        return float(c[0]) + 1.0, dc[0] * (hi - lo)

    r = minimize(tyre, start, jac=True, bounds=[(0.0, 1.0)] * len(lo), method="L-BFGS-B")
    return 1.0 / r.fun**2, dict(zip(O.PARAMETERS, lo + r.x * (hi - lo), strict=True))


def _speed_road():
    from qcar_sym.paper import optimise as O

    base = design_at(1.0)
    limit, best = feasibility_limit()
    end = limit * (1 - 1e-3)
    events = {
        "tyre-load constraint binds": lambda r: r.constraints[_TYRE] >= -1e-6,
        "cs leaves its lower bound": lambda r: r.x["cs"] > O.BOUNDS["cs"][0] * (1 + 1e-6),
        "travel constraint binds": lambda r: r.constraints[_TRAVEL] >= -1e-6,
    }
    at = {name: bisect_factor(pred, SCAN[0], end) for name, pred in events.items()}
    probe = [*np.linspace(SCAN[0], end, 7), *(f for pair in at.values() if pair for f in pair)]
    xs = [design_at(f).x for f in probe if design_at(f).feasible]
    rel = {
        n: (max(x[n] for x in xs) - min(x[n] for x in xs)) / (O.BOUNDS[n][1] - O.BOUNDS[n][0]) for n in _NAMES
    }
    return dict(
        value=rel["m2"],
        rel=rel,
        at=at,
        closed=1 / (1 + base.constraints[_TYRE]) ** 2,
        limit=limit,
        confirmed=design_at(end).feasible,
        base=base.x,
        beyond=design_at(end).x,
        travel_at_end=1 + design_at(end).constraints[_TRAVEL],
        ours="R V (bisection): "
        + "; ".join(f"{k} at x{v[1]:.4f}" if v else f"{k}: never" for k, v in at.items())
        + f"; infeasible beyond x{limit:.4f}",
    )


def _speed_road_reason(c) -> str:
    at, b, e = c["at"], c["base"], c["beyond"]
    moved = [n for n, r in c["rel"].items() if r > SPREAD_TOL]
    fmt = lambda x: ", ".join(f"{n} {x[n]:.6g}" for n in ("k1", "cs", "m2"))  # noqa: E731
    when = lambda k: f"x{at[k][0]:.4f}-{at[k][1]:.4f}" if at[k] else "never before that limit"  # noqa: E731
    return (
        f"The exact RMS depends on R and V only through q = pi R V; scanning R V continuously from the paper's "
        f"up to where no design is feasible (bisection to 1e-3): the optimum ({fmt(b)}) is the same design until the "
        f"tyre-load constraint starts to bind at {when('tyre-load constraint binds')} (closed form for the fixed "
        f"design: x{c['closed']:.4f}); beyond it k1 rises off its lower bound, cs leaves its lower bound at "
        f"{when('cs leaves its lower bound')}, and beyond x{c['limit']:.4f} no design in the eq. 33 box meets the "
        f"tyre-load limit (1 / min over the box of the tyre ratio^2; SLSQP "
        f"{'feasible' if c['confirmed'] else 'infeasible'} at 0.1 % below it: {fmt(e)}); the travel "
        f"constraint binds {when('travel constraint binds')} (ratio {c['travel_at_end']:.3f} at the last point). "
        f"Speed and road move {', '.join(moved) if moved else 'nothing'}"
        + ("; the un-sprung mass m2 stays at its lower bound." if "m2" not in moved else ".")
    )


def _ga_cost():
    c = _ctx()
    ratio = c["ga"].nfev / c["sqp_exact"].nfev
    return dict(
        value=ratio,
        ga=c["ga"].nfev,
        sqp=c["sqp_exact"].nfev,
        ours=f"GA {c['ga'].nfev} evaluations, SQP {c['sqp_exact'].nfev}",
    )


def _intro_sws():
    """The direction in which eq. 33 bounds the available rattle space b (SWS read as b)."""
    on_b = {"<=": ">=", ">=": "<="}[paper_rms.EQ33_DIRECTION["b"]]  # sigma_fd <= b is b >= sigma_fd
    return dict(
        value=on_b, ours=f"eq. 33: sigma_fd {paper_rms.EQ33_DIRECTION['b']} b, i.e. b {on_b} sigma_fd"
    )


def specs() -> list[Spec]:
    """One spec per printed number or equation of sec. 10, 11 and 13 (``ours`` computed at run time)."""
    from qcar_sym.road import psd as road

    claims = paper_rms.SEC13_CLAIMS
    tab3 = paper_rms.TAB3
    out = [
        Spec(
            "intro-sws",
            "sec. 1",
            "'if the SWS is too small, the sprung mass will strike the un-sprung mass'",
            paper_rms.INTRO_SWS,
            _intro_sws,
            Same(">="),
            lambda c: (
                f"Read with SWS the available rattle space b, eq. 33 (b {c['value']} sigma_fd) bounds it from below: "
                "too small a b lets the masses strike, as the sentence says. (Read as the RMS working space "
                "sigma_fd, which eq. 33 bounds from above, the sentence would contradict eq. 33.)"
            ),
            lambda c: f"Eq. 33 bounds the available rattle space b from above (b {c['value']} sigma_fd).",
            f"{NB07} section 1",
            checks="statements",
            basis="reading",
        ),
        Spec(
            "intro-dtl",
            "sec. 1",
            "'if the DTL is greater than the static tire load, the tires will bounce off the road'",
            paper_rms.INTRO_DTL,
            lambda: dict(
                value=float(paper_rms.EQ33_LIMITS["a"]),
                ours=f"eq. 33: sigma_Fd/G <= {paper_rms.EQ33_LIMITS['a']}",
            ),
            AtMost(1.0),
            lambda c: (
                f"Consistent with eq. 33: the RMS dynamic load is kept below {c['value']:g} of the static load "
                "G, so the tyre stays on the road."
            ),
            lambda c: f"Eq. 33 allows an RMS dynamic load of {c['value']:g} G, above the static load.",
            f"{NB07} section 1",
            checks="statements",
        ),
        Spec(
            "eq28",
            "sec. 10, eq. 28",
            "road PSD Gq(n) = Gq(n0) (n/n0)^-w",
            "Gq(n0)(n/n0)^-w",
            _eq28,
            Near(2.0**-road.W, 1e-12),  # Gq(2 n0)/Gq(n0) = 2^-w
            f"Standard ISO 8608 form; with w = {road.W:g} it is white road velocity of intensity "
            "2 pi^2 n0^2 Gq(n0) V.",
            "Our road PSD does not have the printed form.",
            f"{NB06} section 1",
            checks="formula",
        ),
    ]
    out += [
        Spec(
            "sec11_R",
            "sec. 11",
            "irregularity coefficient R",
            f"{paper_rms.SEC11_R} {paper_rms.SEC11_R_UNIT}",
            _sec11_R,
            Same(paper_rms.SEC11_R_UNIT),
            "The printed unit gives the variances their units.",
            lambda c: (
                f"In pi R V, R must have the unit {c['value']} for the variances to have their units; the "
                f"printed {paper_rms.SEC11_R_UNIT} is wrong."
            ),
            f"{NB06} section 4",
            checks="formula",
        ),
        Spec(
            "sec11_V",
            "sec. 11",
            "speed V",
            paper_rms.SEC11_SPEED + " m/s",
            lambda: dict(value=paper_rms.PAPER_SPEED),
            Same(float(paper_rms.SEC11_SPEED)),
            "Used as given.",
            "Our speed differs from the printed one.",
            f"{NB06} section 6",
            on_hold=GIVEN,
            on_fail=NOT_REPRODUCIBLE,
        ),
    ]
    for name, eq in paper_rms.EQUATION.items():
        out.append(
            Spec(
                f"eq{eq}",
                f"sec. 10, eq. {eq}",
                f"RMS {name} formula",
                f"pi R V [{math_text(paper_rms.bracket(eq))}]",
                _formula(name, eq),
                Zero(),
                "Equal to the exact variance.",
                _formula_reason(name, eq),
                f"{NB06} section 4",
                checks="formula",
                consequence=_design_consequence,
            )
        )
    out += [
        Spec(
            "eq32",
            "sec. 11, eq. 32",
            "objective",
            "eq. 29",
            _eq32,
            NonZero(),
            "The objective is a new expression.",
            "The objective repeats eq. 29 and its wrong first term.",
            f"{NB06} section 4",
            checks="formula",
            consequence=_design_consequence,
        ),
        Spec(
            "eq33_a",
            "sec. 11, eq. 33",
            "constraint limit a",
            paper_rms.EQ33_LIMITS["a"],
            _limit_a,
            AtMost(float(paper_rms.EQ33_LIMITS["a"])),
            lambda c: (
                f"With eq. 31 read as the ratio sigma_Fd/G it names (its missing 1/g is counted once, on row eq31), "
                f"its minimum over the eq. 33 box is {c['raw']:.4f}/{c['g']:g} = {c['value']:.3f} <= a = {c['lim']:g}, "
                f"and the Tab. 3 designs give {c['tab3'][1]:.3f} (eq. 31 with 1/g) and {c['tab3'][0]:.3f} (exact RMS): the "
                "limit is attainable. Read without "
                f"the 1/g the minimum is {c['raw']:.3f} and a would be infeasible."
            ),
            lambda c: (
                f"Even with eq. 31's 1/g restored, sigma_Fd/G >= {c['value']:.3f} in the whole box (its minimum "
                f"over the bounds), so a = {c['lim']:g} is infeasible, yet Tab. 3 reports optima."
            ),
            f"{NB07} section 1",
            checks="statements",
            basis="reading",
        ),
        Spec(
            "eq33_b",
            "sec. 11, eq. 33",
            "constraint limit b",
            paper_rms.EQ33_LIMITS["b"],
            _limit_b,
            Same(float(paper_rms.EQ33_LIMITS["b"])),
            lambda c: (
                f"Used as printed; the working-space limit {c['value']:g} m is "
                f"{'inactive at every design of the box' if c['travel_max'] < c['value'] else 'active somewhere in the box'}"
                f": the exact RMS travel is at most {c['travel_max']:.4f} m there (m1, m2 upper, cs lower)."
            ),
            "Our limit differs from the printed one.",
            f"{NB07} section 1",
            on_hold=GIVEN,
            on_fail=NOT_REPRODUCIBLE,
        ),
    ]
    for n, (lo, hi) in paper_rms.EQ33_BOUNDS.items():
        if n == "k1":
            out.append(
                Spec(
                    f"eq33_{n}",
                    "sec. 11, eq. 33",
                    f"bounds of {n}",
                    f"{lo} <= {n} <= {hi}",
                    _bounds(n),
                    AtMost(BOUND_RATIO_LIMIT),
                    "Used as printed.",
                    lambda c, hi=hi: (
                        f"As printed in our copy the upper bound {hi} is {c['value']:.1f} x the lower one "
                        f"(the others at most {c['others']:.2f} x); Tab. 3's SQP k1 = {tab3['sqp']['k1']} and GA k1 = "
                        f"{float(tab3['ga']['k1']):.1f} sit on a bound; deleting one digit of {hi}, "
                        f"{_digit_bound_search(hi).text()} (above the lower bound, a range ratio at most "
                        f"{BOUND_RATIO_LIMIT:g} and Tab. 3's k1 on it): a digit too many."
                    ),
                    f"{NB07} section 1",
                    checks="formula",
                    edits=lambda c, hi=hi: _digit_bound_search(hi).edits(),
                )
            )
        else:
            out.append(
                Spec(
                    f"eq33_{n}",
                    "sec. 11, eq. 33",
                    f"bounds of {n}",
                    f"{lo} <= {n} <= {hi}",
                    _given_bounds(n),
                    Same((float(lo), float(hi))),
                    "Used as printed.",
                    "Our bounds differ from the printed ones.",
                    f"{NB07} section 1",
                    on_hold=GIVEN,
                    on_fail=NOT_REPRODUCIBLE,
                )
            )
    out.append(
        Spec(
            "tab3_x0",
            "sec. 11, Tab. 3",
            "initial values",
            tab3["sqp"]["initial"],
            _x0,
            AtMost(SPREAD_TOL),
            lambda c: (
                f"The start {c['x0']:g} lies outside the bounds of {len(c['outside'])} of 5 variables: poor "
                "practice that fmincon repairs (it moves the start into the box); from the clipped start SLSQP reaches "
                f"the same optimum (within {SPREAD_TOL:.0e} of each range), so the result does not depend on it."
            ),
            lambda c: (
                f"From the clipped start {c['x0']:g} SLSQP ends {c['value']:.1e} of the range away from the "
                "optimum found from the box centre: the start matters."
            ),
            f"{NB07} section 1",
            on_fail=NOT_REPRODUCIBLE,
        )
    )
    for n in ("m1", "m2", "k2", "k1", "cs"):
        p = tab3["sqp"][n]
        out.append(
            Spec(
                f"tab3_sqp_{n}",
                "sec. 11, Tab. 3",
                f"SQP optimum {n}",
                p,
                _sqp(n),
                Rounds(p),
                lambda c, p=p, n=n: (
                    f"Ours {as_printed(c['value'], p)} rounds to the printed {p}; "
                    f"{_bound_text(n, c['value'])}."
                ),
                lambda c, p=p, n=n: (
                    f"Exact optimum {c['value']:.1f} ({_bound_text(n, c['value'])}), eq. 32 optimum "
                    f"{c['paper_obj']:.1f}; neither rounds to the printed {p}."
                ),
                f"{NB07} section 5",
                on_fail=NOT_REPRODUCIBLE,
            )
        )
    for n in ("m1", "m2", "k2", "k1", "cs"):
        p = tab3["ga"][n]
        out.append(
            Spec(
                f"tab3_ga_{n}",
                "sec. 11, Tab. 3",
                f"GA optimum {n}",
                p,
                _ga(n, p),
                AtMost(0.0),
                _ga_reason(n, p),
                _ga_reason(n, p),
                f"{NB07} section 5",
                on_fail=NOT_REPRODUCIBLE,
            )
        )
    for label in ("sqp", "ga"):
        out.append(
            Spec(
                f"tab3_{label}_sigma",
                "sec. 11, Tab. 3",
                f"{label.upper()} sigma (at the paper's {label.upper()} design)",
                tab3[label]["sigma"],
                _sigma(label),
                Rounds(tab3[label]["sigma"]),
                _sigma_reason(label),
                _sigma_reason(label),
                f"{NB06} section 6",
                on_fail=NOT_REPRODUCIBLE,
            )
        )
    out += [
        Spec(
            "tab3_sqp_count",
            "sec. 11, Tab. 3",
            "SQP iterations",
            tab3["sqp"]["count"],
            _counts("sqp"),
            Same(int(tab3["sqp"]["count"])),
            "Same count.",
            lambda c: (
                f"Ours {c['value']} SLSQP iterations from the box centre (scaled, exact gradients); counts "
                f"depend on start and implementation; the paper's own conclusions say {claims['sqp_iterations']}."
            ),
            f"{NB07} section 2",
            on_fail=NOT_REPRODUCIBLE,
        ),
        Spec(
            "tab3_ga_count",
            "sec. 11, Tab. 3",
            "GA generations",
            tab3["ga"]["count"],
            _counts("ga"),
            Same(int(tab3["ga"]["count"])),
            "Same count.",
            lambda c: (
                f"Ours runs a fixed {c['value']} generations (pop {GA_SETTINGS['pop_size']}); the paper states "
                f"no GA settings or stopping rule; the conclusions say {claims['ga_generations']}."
            ),
            f"{NB07} section 4",
            on_fail=NOT_REPRODUCIBLE,
        ),
        Spec(
            "sec11-ga-cost",
            "sec. 11",
            "'the GA ... finds the global optimum with minimum number of computational operations'",
            paper_rms.GA_CLAIMS["sec11"],
            _ga_cost,
            AtMost(1.0),
            lambda c: f"Our GA needs {c['ga']} evaluations, SQP {c['sqp']}.",
            lambda c: (
                f"Our GA needs {c['ga']} objective evaluations, SLSQP {c['sqp']} ({c['value']:.0f} x fewer), "
                f"as the introduction itself says ('{paper_rms.GA_CLAIMS['intro']}'); and Tab. 3's GA sigma "
                f"{float(tab3['ga']['sigma']):.5f} is above the SQP's {float(tab3['sqp']['sigma']):.5f}."
            ),
            f"{NB07} section 4",
            checks="statements",
        ),
        Spec(
            "sec13_sqp",
            "sec. 13",
            "SQP iterations",
            claims["sqp_iterations"],
            _sec13_count("sqp"),
            Same(tab3["sqp"]["count"]),
            "Agrees with Tab. 3.",
            lambda c: f"Contradicts Tab. 3 ({tab3['sqp']['count']}); ours {c['ours']}.",
            f"{NB07} section 5",
            checks="statements",
        ),
        Spec(
            "sec13_ga",
            "sec. 13",
            "GA generations",
            claims["ga_generations"],
            _sec13_count("ga"),
            Same(tab3["ga"]["count"]),
            "Agrees with Tab. 3.",
            lambda c: f"Contradicts Tab. 3 ({tab3['ga']['count']}); ours {c['ours']}.",
            f"{NB07} section 5",
            checks="statements",
        ),
        Spec(
            "sec13-decrease",
            "sec. 13",
            f"'{claims['acceleration_decreases']}' (RMS, Tab. 3 vs Tab. 1)",
            claims["acceleration_decreases"],
            _decrease,
            AtMost(0.0, strict=True),
            lambda c: (
                f"The exact RMS body acceleration falls from {c['base']:.4f} m/s^2 by "
                f"{-c['change']['sqp']:.2f} % (SQP) and {-c['change']['ga']:.2f} % (GA): a decrease, if a small one."
            ),
            lambda c: (
                f"The exact RMS body acceleration changes by {c['change']['sqp']:+.2f} % (SQP) and "
                f"{c['change']['ga']:+.2f} % (GA)."
            ),
            f"{NB07} section 6",
            on_fail=NOT_REPRODUCIBLE,
        ),
        Spec(
            "sec13-constraints",
            "sec. 13",
            "'the working space and dynamic tire load satisfy the constraints' (Tab. 3 designs)",
            claims["constraints_satisfied"],
            _constraints,
            AtMost(1.0),
            lambda c: (
                f"With the exact RMS both Tab. 3 designs satisfy them (largest ratio to its limit "
                f"{c['value']:.3f}). Eq. 30-31 as printed, read with eq. 31's missing 1/g restored (the slip counted "
                f"on row eq31), also satisfy them (largest ratio {c['worst_paper_g']:.3f}); read without it "
                f"{c['worst_paper']:.2f} x a limit."
            ),
            lambda c: f"A constraint is violated ({c['value']:.3f} x its limit).",
            f"{NB07} section 6",
            on_fail=NOT_REPRODUCIBLE,
            basis="reading",
        ),
        Spec(
            "sec13-speed-road",
            "sec. 13",
            "'different speed and road irregularity have different requirements ..., in particular the un-sprung mass'",
            claims["speed_road"],
            _speed_road,
            Above(SPREAD_TOL),
            _speed_road_reason,
            _speed_road_reason,
            f"{NB07} section 7",
            on_fail=NOT_REPRODUCIBLE,
        ),
    ]
    peaks = (
        ("sec13_disp", "|zk/zr|", claims["body_displacement_peak_reduction"]),
        ("sec13_acc", "|s^2 zk/zr|", claims["body_acceleration_peak_reduction"]),
    )
    for i, (key, what, claim) in enumerate(peaks):
        out.append(
            Spec(
                key,
                "sec. 13",
                f"peak body {'displacement' if i == 0 else 'acceleration'} reduction",
                claim,
                _peak(i),
                Rounds(claim),
                _peak_reason(i, what, claim),
                _peak_reason(i, what, claim),
                f"{NB07} section 6",
                on_fail=NOT_REPRODUCIBLE,
            )
        )
    return out


#: Relative spread (of the variable's range) below which an optimum coordinate counts as unchanged.
SPREAD_TOL = 1e-6
#: k1's range ratio above which eq. 33's bound is judged a misprint (the others are at most 1.33).
BOUND_RATIO_LIMIT = 5.0


def _formula_reason(name: str, eq: int):
    """Reason for eq. 29-31 from the term-by-term comparison (terms, dimensions, ratio)."""

    def f(c) -> str:
        from qcar_sym.formula.dimensions import DIMENSIONS, dim, dimension, format_dimension, plus

        from ..rms_compare import EQUATION, compare, exact_bracket, printed_over_exact

        terms = compare(name)
        only = lambda side: ", ".join(  # noqa: E731 (the terms of one side the other lacks)
            f"{math_text(t['term'])} [{t['dimension']}]"
            for t in terms
            if t["side"] == side and not t["in_other"]
        )
        text = f"Printed {only('paper')} where the exact bracket has {only('exact')}"
        if EQUATION[name] != eq:
            raise AssertionError(f"eq. {eq} is not the printed formula of {name}")
        ratio = printed_over_exact(name)
        if not any(isinstance(sp.expand(part), sp.Add) for part in sp.fraction(ratio)):
            text += f" (printed / exact = {math_text(ratio)})"
        if name == "tyre_load_ratio":
            # pi R V [bracket]: the intensity q = pi R V (R in m) is in m^2/s
            var = format_dimension(plus(dimension(exact_bracket(name)), dim(*DIMENSIONS["q"])))
            text += f"; pi R V [...] has the dimension {var}, an acceleration squared: the ratio needs 1/g^2"
        return text + "."

    return f


#: Factors on R (variance factors) of the natural readings of "R = 6.5e-6 m^3" and the PSD.
_R_READINGS = {
    "as printed": 1.0,
    "R read as Gq(n0) [m^3]": 2 * math.pi * _N0**2,
    "one- vs two-sided PSD (x 2)": 2.0,
    "one- vs two-sided PSD (/ 2)": 0.5,
    "2 pi (Hz vs rad/s)": 2 * math.pi,
    "1 / (2 pi)": 1 / (2 * math.pi),
    "1 / pi (R V instead of pi R V)": 1 / math.pi,
    "Gq(n0) and / 2": math.pi * _N0**2,
    "Gq(n0) and x 2": 4 * math.pi * _N0**2,
}


def _bound_text(name: str, value: float) -> str:
    """Where ``value`` sits in the eq. 33 box: distance to its nearest bound, % of the range."""
    from qcar_sym.paper import optimise as O

    lo, hi = O.BOUNDS[name]
    d_lo, d_hi = (value - lo) / (hi - lo), (hi - value) / (hi - lo)
    side, d = ("lower", d_lo) if d_lo <= d_hi else ("upper", d_hi)
    if d <= 1e-6:
        return f"at the {side} bound"
    return f"{100 * d:.2g} % of the range from the {side} bound"


def _printed_tyre_min() -> float:
    """Minimum of eq. 31 as printed (sigma_Fd/G) over the eq. 33 box (SLSQP from the vertices)."""
    from scipy.optimize import minimize

    from qcar_sym.paper import optimise as O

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
    from qcar_sym.paper import optimise as O

    p = O.Problem(q=q)
    verts = np.array(list(itertools.product(*[O.BOUNDS[n] for n in p.bounds])))
    order = [list(p.bounds).index(n) for n in ("m1", "m2", "cs", "k1", "k2")]
    return float(max(p.rms(v[order])["suspension_travel"] for v in verts))


def _peaks(car) -> tuple[float, float]:
    from qcar_sym.analysis.lti import linear_model

    w = np.linspace(0.5, 150, 30000)
    num, den = linear_model(car).transfer_function("zk/zr")
    h = np.abs(np.polyval(num, 1j * w) / np.polyval(den, 1j * w))
    return float(h.max()), float((w**2 * h).max())
