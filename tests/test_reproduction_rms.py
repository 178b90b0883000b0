"""Reproduction rows of sec. 10, 11, 13: schema, and ``ours`` of every row recomputed independently.

Independent routes: RMS values by ``scipy.integrate.quad`` of a hand-built 2-DOF transfer
function (velocity input, two-sided white intensity q: variance = q / pi int_0^inf |H|^2);
eq. 29-31 typed by hand; optimum coordinates by the monotonicity argument and by pymoo /
scipy driven directly with hand-typed NumPy variances; sec. 13 peaks by a bounded scalar
maximisation around a fine grid.  Every status is then asserted to follow from those numbers
under the stated rule (within half a unit of the paper's last printed digit).
"""

import itertools
import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import quad
from scipy.optimize import minimize, minimize_scalar
from sympy.parsing.sympy_parser import (
    convert_xor,
    implicit_multiplication,
    parse_expr,
    standard_transformations,
)

from qcar_sym.paper.reproduction import FIELDS, STATUSES
from qcar_sym.paper.reproduction import rms as rep

R, V, G, N0 = 6.5e-6, 40.0, 9.81, 0.1
Q = math.pi * R * V
TAB1 = dict(m1=200.0, m2=33.0, cs=1600.0, k1=9000.0, k2=200000.0)
BOX = dict(m1=(150, 200), m2=(32, 40), cs=(1580, 1861), k1=(8500, 91000), k2=(200000, 220000))
NAMES = ("m1", "m2", "cs", "k1", "k2")
PAPER_SQP = dict(m1=200.0, m2=32.0, cs=1580.0, k1=9100.0, k2=200000.0)
PAPER_GA = dict(
    m1=199.918612498565,
    m2=32.04226032330942,
    cs=1591.7473971815848,
    k1=9099.82776078753,
    k2=200305.81925474654,
)


def half_unit(printed: str) -> float:
    mant = printed.rstrip("%")
    return 0.5 * 10.0 ** (-len(mant.split(".")[1]) if "." in mant else 0)


def rounds_to(printed: str, x: float) -> bool:
    return abs(x - float(printed.rstrip("%"))) <= half_unit(printed) * (1 + 1e-9)


def response(c, w):
    """(zb, zw) per unit road displacement at frequencies w (hand-built 2x2 solve)."""
    s = 1j * np.asarray(w, dtype=float)
    a = np.array(
        [
            [c["m1"] * s**2 + c["cs"] * s + c["k1"], -(c["cs"] * s + c["k1"])],
            [-(c["cs"] * s + c["k1"]), c["m2"] * s**2 + c["cs"] * s + c["k1"] + c["k2"]],
        ]
    )
    a = np.moveaxis(a, -1, 0) if a.ndim == 3 else a
    rhs = np.stack([np.zeros_like(s), c["k2"] * np.ones_like(s)], axis=-1)
    x = np.linalg.solve(a, rhs[..., None])[..., 0]
    return x[..., 0], x[..., 1]


def rms_quad(c, q=Q):
    """RMS body acceleration, working space, tyre-load ratio by quad (velocity input)."""

    def h2(w, which):
        zb, zw = response(c, np.array([w]))
        zb, zw = zb[0], zw[0]
        h = {"acc": -(w**2) * zb, "travel": zb - zw, "tyre": c["k2"] * (zw - 1) / ((c["m1"] + c["m2"]) * G)}[
            which
        ]
        return abs(h / (1j * w)) ** 2

    out = {}
    for which in ("acc", "travel", "tyre"):
        val = sum(
            quad(h2, a, b, args=(which,), limit=400)[0] for a, b in ((1e-9, 10), (10, 200), (200, np.inf))
        )
        out[which] = math.sqrt(q / math.pi * val)
    return out


def eq29_by_hand(c, q=Q):
    m1, m2, cs, k1, k2 = (c[n] for n in NAMES)
    return math.sqrt(q * (k2 * cs / (2 * m1**1.5 * k1**0.5) + (m1 + m2) * k1**2 / (2 * cs * m1**2)))


def eq31_by_hand(c, q=Q):
    m1, m2, cs, k1, k2 = (c[n] for n in NAMES)
    b = (
        k2**2 * m2 / (2 * cs * (m1 + m2) ** 2)
        + (m1 + m2) * k1**2 / (2 * m1**2 * cs)
        - k2 * k1 * m2 / (cs * m1 * (m1 + m2))
        + cs * k1 / (2 * m1 * m2)
    )
    return np.sqrt(q * b)


def exact_np(x, q=Q):
    """Exact variances typed by hand (NumPy, x (..., 5) in NAMES order): acc, travel, tyre ratio RMS."""
    m1, m2, cs, k1, k2 = np.moveaxis(np.asarray(x, dtype=float), -1, 0)
    acc = q * (cs**2 * k2 + k1**2 * (m1 + m2)) / (2 * cs * m1**2)
    travel = q * (m1 + m2) / (2 * cs)
    M = m1 + m2
    tyre = (
        q
        * (cs**2 * k2 * M**2 + k1**2 * M**3 - 2 * k1 * k2 * m1 * m2 * M + k2**2 * m1**2 * m2)
        / (2 * cs * m1**2 * M**2)
    )
    return np.sqrt(acc), np.sqrt(travel), np.sqrt(tyre) / G


def peaks_fine(c):
    """Peaks of |zk/zr| and w^2 |zk/zr|: fine grid, then a bounded maximisation around the best node."""
    w = np.linspace(0.5, 150, 200001)
    zb = np.abs(response(c, w)[0])
    out = []
    for f in (
        lambda w: np.abs(response(c, np.atleast_1d(w))[0])[0],
        lambda w: w**2 * np.abs(response(c, np.atleast_1d(w))[0])[0],
    ):
        vals = np.array([zb, w**2 * zb])[len(out)]
        i = int(vals.argmax())
        r = minimize_scalar(
            lambda x, f=f: -f(x), bounds=(w[max(i - 1, 0)], w[min(i + 1, len(w) - 1)]), method="bounded"
        )
        out.append(max(-r.fun, vals[i]))
    return out


@pytest.fixture(scope="module")
def rows():
    return {r["id"]: r for r in (s.row() for s in rep.specs())}


@pytest.fixture(scope="module")
def ga_by_hand():
    """pymoo's GA with the row's settings on the hand-typed NumPy problem."""
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize as pymoo_minimize

    class P(Problem):
        def __init__(self):
            lo = [BOX[n][0] for n in NAMES]
            hi = [BOX[n][1] for n in NAMES]
            super().__init__(n_var=5, n_obj=1, n_ieq_constr=2, xl=np.array(lo, float), xu=np.array(hi, float))

        def _evaluate(self, x, out, *args, **kwargs):
            acc, travel, tyre = exact_np(x)
            out["F"] = acc[:, None]
            out["G"] = np.stack([tyre / 0.5 - 1, travel / 0.05 - 1], axis=1)

    out = {}
    for seed in range(1, 9):  # the GA's spread over fixed seeds (deterministic)
        res = pymoo_minimize(P(), GA(pop_size=30), ("n_gen", 40), seed=seed, verbose=False)
        out[seed] = dict(zip(NAMES, np.asarray(res.opt[0].X, dtype=float), strict=True))
    return out[1], int(res.algorithm.n_gen) - 1, out


@pytest.fixture(scope="module")
def slsqp_by_hand():
    """scipy SLSQP from the box centre, hand-typed objective and gradient."""
    return slsqp_from(None, full=True)


def slsqp_from(x0_si, q=Q, full=False):
    """SLSQP on [0, 1]-scaled variables from x0 (SI; default the box centre), hand-typed problem."""
    lo = np.array([BOX[n][0] for n in NAMES], float)
    span = np.array([BOX[n][1] for n in NAMES], float) - lo

    def f(z):
        return float(exact_np(lo + span * z, q)[0])

    def grad(z):
        m1, m2, cs, k1, k2 = lo + span * z
        var = q * (cs**2 * k2 + k1**2 * (m1 + m2)) / (2 * cs * m1**2)
        dvar = q * np.array(
            [
                -(cs**2 * k2 + k1**2 * (m1 + m2)) / (cs * m1**3) + k1**2 / (2 * cs * m1**2),
                k1**2 / (2 * cs * m1**2),
                k2 / (2 * m1**2) - k1**2 * (m1 + m2) / (2 * cs**2 * m1**2),
                k1 * (m1 + m2) / (cs * m1**2),
                cs / (2 * m1**2),
            ]
        )
        return dvar / (2 * math.sqrt(var)) * span

    def cons(z):
        _, travel, tyre = exact_np(lo + span * z, q)
        return np.array([1 - tyre / 0.5, 1 - travel / 0.05])

    r = minimize(
        f,
        np.full(5, 0.5) if x0_si is None else np.clip((np.asarray(x0_si) - lo) / span, 0, 1),
        jac=grad,
        method="SLSQP",
        bounds=[(0, 1)] * 5,
        constraints=[{"type": "ineq", "fun": cons}],
        options={"maxiter": 200, "ftol": 1e-12},
    )
    x = dict(zip(NAMES, lo + span * r.x, strict=True))
    return (x, r) if full else x


def test_schema(rows):
    assert rep.ORDER == 40
    for r in rows.values():
        assert tuple(r) == FIELDS and r["status"] in STATUSES
        assert (r["kind"] is not None) == (r["status"] == "paper-error")
        assert r["reason"].strip() and r["evidence"].startswith("notebooks/0")


def test_quadrature_route_matches_the_closed_forms():
    # the quad route (independent of the package) against the closed form of the travel variance
    got = rms_quad(TAB1)
    assert got["travel"] == pytest.approx(math.sqrt(Q * 233 / 3200), rel=1e-7)
    acc, travel, tyre = exact_np([TAB1[n] for n in NAMES])
    assert (got["acc"], got["travel"], got["tyre"]) == pytest.approx((acc, travel, tyre), rel=1e-7)


def _formula_rows(rows):
    """eq. 29-31 rows: the bracket of ``ours`` evaluated at Tab. 1 equals the quad variance / q."""
    got = rms_quad(TAB1)
    syms = {n: sp.Symbol(n) for n in NAMES}
    for eq, key in ((29, "acc"), (30, "travel"), (31, "tyre")):
        text = rows[f"eq{eq}"]["ours"]
        # the row shows readable mathematics (products as spaces, powers as ^): parsed back as such
        tr = standard_transformations + (implicit_multiplication, convert_xor)
        bracket = parse_expr(
            text[text.index("[") + 1 : text.rindex("]")], local_dict=syms, transformations=tr
        )
        val = float(bracket.subs({syms[n]: TAB1[n] for n in NAMES}))
        want = got[key] ** 2 / Q * (G**2 if eq == 31 else 1)
        assert val == pytest.approx(want, rel=1e-7), eq
    # the printed formulas typed by hand differ numerically from the exact ones: paper-error
    assert eq29_by_hand(TAB1) != pytest.approx(got["acc"], rel=1e-3)
    assert eq31_by_hand(TAB1) != pytest.approx(got["tyre"], rel=1e-3)
    m1, m2, cs, k1 = (TAB1[n] for n in ("m1", "m2", "cs", "k1"))
    assert math.sqrt(Q * (m1 + m2) * math.sqrt(m1 * k1) / (2 * m1 * cs)) != pytest.approx(
        got["travel"], rel=1e-3
    )
    return {f"eq{eq}": "paper-error" for eq in (29, 30, 31)}


def test_every_row_recomputed(rows, ga_by_hand, slsqp_by_hand):
    vertex = dict(m1=200.0, m2=32.0, cs=1580.0, k1=8500.0, k2=200000.0)  # monotonicity, see test_optimise
    sqp_x, sqp_res = slsqp_by_hand
    assert sqp_x == pytest.approx(vertex, rel=1e-9)
    ga_x, ga_gens, ga_seeds = ga_by_hand
    # printed eq. 31 over the box: minimum from the vertices (multi-start L-BFGS-B) and sampled check
    lo = np.array([BOX[n][0] for n in NAMES], float)
    span = np.array([BOX[n][1] for n in NAMES], float) - lo
    # eq. 31 as printed has no 1/g: the printed ratio is sqrt(pi R V [...]) itself
    tyre31 = lambda z: float(eq31_by_hand(dict(zip(NAMES, lo + span * z, strict=True))))  # noqa: E731
    tyre_min = min(
        minimize(tyre31, np.array(v, float), method="L-BFGS-B", bounds=[(0, 1)] * 5).fun
        for v in itertools.product((0, 1), repeat=5)
    )
    sample = np.random.default_rng(3).uniform(size=(20000, 5))
    assert tyre_min <= min(tyre31(z) for z in sample[:2000]) + 1e-9 and tyre_min > 0.5
    travel_max = max(exact_np(lo + span * np.array(v))[1] for v in itertools.product((0, 1), repeat=5))
    assert travel_max == pytest.approx(math.sqrt(Q * 240 / (2 * 1580)), rel=1e-12)
    base, opt = peaks_fine(TAB1), peaks_fine(PAPER_SQP)
    red = [100 * (1 - o / b) for o, b in zip(opt, base, strict=True)]
    sigma = {
        label: (rms_quad(d)["acc"], eq29_by_hand(d)) for label, d in (("sqp", PAPER_SQP), ("ga", PAPER_GA))
    }

    # id -> (independent ours, check(ours_row, ours_independent), status that follows)
    approx = lambda rel: lambda got, want: got == pytest.approx(want, rel=rel)  # noqa: E731
    same = lambda got, want: got == want  # noqa: E731
    expected = {
        "eq28": (f"Gq(0.2)/Gq(0.1) = {(0.2 / 0.1) ** -2:.2f} (w = 2)", same, "reproduced"),
        "sec11_R": (f"{R:.1e} m (Gq(n0) = {R / (2 * math.pi * N0**2):.3e} m^3)", same, "paper-error"),
        "sec11_V": (V, same, "given"),
        "eq32": ("eq. 29 (same expression)", same, "paper-error"),
        # eq. 31 read with the 1/g its name sigma_Fd/G needs (the missing g is row eq31's slip)
        "eq33_a": (0.5, same, "paper-error" if tyre_min / 9.81 > 0.5 else "reproduced"),
        "eq33_b": (0.05, same, "given"),
        # the start 10 is outside every bound; SLSQP clips it and reaches the box-centre optimum
        "tab3_x0": (
            "outside every bound" if all(not lo_ <= 10 <= hi for lo_, hi in BOX.values()) else "?",
            same,
            "reproduced"
            if slsqp_from(np.full(5, 10.0)) == pytest.approx(vertex, rel=1e-6)
            else "not-reproducible",
        ),
        "tab3_sqp_count": (sqp_res.nit, same, "reproduced" if sqp_res.nit == 52 else "not-reproducible"),
        "tab3_ga_count": (ga_gens, same, "reproduced" if ga_gens == 51 else "not-reproducible"),
        "sec13_sqp": (sqp_res.nit, same, "paper-error"),  # "51" != Tab. 3's "52"
        "sec13_ga": (ga_gens, same, "paper-error"),  # "19" != Tab. 3's "51"
        # eq. 33 bounds sigma_fd from above: the SWS sentence of sec. 1 has the wrong direction
        # SWS read as the available rattle space b: sigma_fd <= b bounds b from below
        "intro-sws": ("eq. 33: sigma_fd <= b, i.e. b >= sigma_fd", same, "reproduced"),
        # a relative limit a <= 1 keeps the RMS dynamic load below the static load
        "intro-dtl": (
            f"eq. 33: sigma_Fd/G <= {rows['eq33_a']['paper']}",
            same,
            "reproduced" if float(rows["eq33_a"]["paper"]) <= 1 else "paper-error",
        ),
        "sec11-ga-cost": (
            f"GA {30 * 40} evaluations, SQP {sqp_res.nfev}",
            same,
            "reproduced" if 30 * 40 <= sqp_res.nfev else "paper-error",
        ),
    }
    for n, (lo_, hi) in BOX.items():
        odd = hi / lo_ > 5 * max(h / lw for m, (lw, h) in BOX.items() if m != n)
        expected[f"eq33_{n}"] = (f"{lo_:g} .. {hi:g}", same, "paper-error" if odd else "given")
    # sec. 13: the acceleration decreases / the constraints hold at Tab. 3's designs (exact RMS)
    base_acc = exact_np([TAB1[n] for n in NAMES])[0]
    change = {
        lab: 100 * (exact_np([d[n] for n in NAMES])[0] / base_acc - 1)
        for lab, d in (("sqp", PAPER_SQP), ("ga", PAPER_GA))
    }
    expected["sec13-decrease"] = (
        f"SQP {change['sqp']:+.2f} %, GA {change['ga']:+.2f} %",
        same,
        "reproduced" if max(change.values()) < 0 else "not-reproducible",
    )
    worst = max(
        max(exact_np([d[n] for n in NAMES])[2] / 0.5, exact_np([d[n] for n in NAMES])[1] / 0.05)
        for d in (PAPER_SQP, PAPER_GA)
    )
    expected["sec13-constraints"] = (
        worst,
        lambda got, want: f"largest constraint ratio {want:.3f} (exact)" in got,
        "reproduced" if worst <= 1 else "not-reproducible",
    )
    # sec. 13: does the optimum m2 depend on speed and road? SLSQP by hand across the scanned
    # R V band (below, inside and beyond where the tyre-load constraint binds)
    m2s = []
    for f in (1.0, 2.0, 2.74, 2.8, 2.88):
        x = slsqp_from(None, q=math.pi * R * V * f)
        _, travel, tyre = exact_np([x[n] for n in NAMES], q=math.pi * R * V * f)
        assert tyre <= 0.5 * (1 + 1e-6) and travel <= 0.05, f  # feasible in the whole band
        m2s.append(x["m2"])
    spread = (max(m2s) - min(m2s)) / (BOX["m2"][1] - BOX["m2"][0])
    expected["sec13-speed-road"] = (
        spread,
        lambda got, want: "tyre-load constraint binds at x2.71" in got and "infeasible beyond x2.8" in got,
        "reproduced" if spread > 1e-6 else "not-reproducible",
    )
    for n in NAMES:
        p_sqp, p_ga = rows[f"tab3_sqp_{n}"]["paper"], rows[f"tab3_ga_{n}"]["paper"]
        expected[f"tab3_sqp_{n}"] = (
            vertex[n],
            approx(1e-9),
            "reproduced" if rounds_to(p_sqp, vertex[n]) else "not-reproducible",
        )
        lo_s, hi_s = min(x[n] for x in ga_seeds.values()), max(x[n] for x in ga_seeds.values())
        inside = lo_s - half_unit(p_ga) <= float(p_ga) <= hi_s + half_unit(p_ga)
        expected[f"tab3_ga_{n}"] = (
            ga_x[n],
            approx(1e-5),  # shown to 6 significant digits
            "reproduced" if inside else "not-reproducible",  # within the spread over seeds 1-8
        )
    for label in ("sqp", "ga"):
        printed = rows[f"tab3_{label}_sigma"]["paper"]
        exact, eq29 = sigma[label]
        ok = rounds_to(printed, exact) or rounds_to(printed, eq29)
        expected[f"tab3_{label}_sigma"] = (exact, approx(1e-5), "reproduced" if ok else "not-reproducible")
    for key, r, claim in (("sec13_disp", red[0], "9%"), ("sec13_acc", red[1], "22%")):
        expected[key] = (
            r,
            lambda got, want: abs(float(got.rstrip("%")) - want) <= 0.05 + 1e-9 and got != "-0.0%",
            "reproduced" if rounds_to(claim, r) else "not-reproducible",
        )
    formula_status = _formula_rows(rows)

    assert set(expected) | set(formula_status) == set(rows), "every row must be recomputed"
    for key, (want, check, status) in expected.items():
        assert check(rows[key]["ours"], want), (key, rows[key]["ours"], want)
        assert rows[key]["status"] == status, (key, rows[key]["status"], status)
    for key, status in formula_status.items():
        assert rows[key]["status"] == status


def test_reasons_carry_computed_numbers(rows):
    r = rows["tab3_sqp_sigma"]
    exact = rms_quad(PAPER_SQP)["acc"]
    assert f"{exact:.4f}" in r["reason"] and f"{eq29_by_hand(PAPER_SQP):.4f}" in r["reason"]
    need = R * (1.2673254442031 / exact) ** 2  # sigma ~ sqrt(R)
    assert f"R = {need:.3g}" in r["reason"] and "no natural reading of R" in r["reason"]
    assert "seed 1, pop 30 x 40 gen" in rows["tab3_ga_m2"]["reason"]
    assert "0.8 %" in rows["sec13_disp"]["reason"] and "raises" in rows["sec13_disp"]["reason"]


def test_speed_road_scan_brackets_the_closed_forms():
    """Before a constraint binds the design is fixed and each ratio grows as sqrt(q): the
    bisected bracket must hold 1/(tyre ratio)^2 of the paper's optimum, and SLSQP must find no
    feasible design just beyond the feasibility limit (and one just below it)."""
    c = rep._speed_road()
    lo, hi = c["at"]["tyre-load constraint binds"]
    assert hi - lo < 1e-3 and lo <= c["closed"] <= hi
    assert lo < c["at"]["cs leaves its lower bound"][0] < c["limit"]
    assert c["at"]["travel constraint binds"] is None and c["confirmed"]
    assert not rep.design_at(round(c["limit"] * 1.01, 12)).feasible
    assert rep.bisect_factor(lambda r: False) is None and rep.bisect_factor(lambda r: True) is None
