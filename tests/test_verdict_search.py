"""Typesetting verdicts name edits FOUND BY SEARCH; the rows of the line-by-line read; severities
computed by running the consequence.  Each expectation is computed here independently (NumPy,
SciPy, SymPy typed by hand), never read back from the rows' own helpers."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import scipy.signal as ss
import sympy as sp

from qcar_sym.models.symbols import t as T
from qcar_sym.paper import printed as paper
from qcar_sym.paper.reproduction import all_rows
from qcar_sym.paper.reproduction.edit_search import (
    column_orders,
    digit_deletions,
    overdots,
    search,
    sign_flips,
)
from qcar_sym.paper.reproduction.read import matlab_elements, matlab_matrix

M1, M2, CS, K1, K2 = 200.0, 33.0, 1600.0, 9000.0, 200000.0


@pytest.fixture(scope="module")
def rows():
    return {r["id"]: r for r in all_rows()}


def _a_by_hand():
    return np.array(
        [
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [-K1 / M1, K1 / M1, -CS / M1, CS / M1],
            [K1 / M2, -(K1 + K2) / M2, CS / M2, -CS / M2],
        ]
    )


def test_candidate_generators_enumerate_their_class():
    assert [new for _, new in digit_deletions("91000")] == ["1000", "9000", "9100"]
    assert [new for _, new in digit_deletions("k21")] == ["k1", "k2"]
    assert len(list(column_orders(sp.Matrix(2, 2, [1, 2, 3, 4])))) == 2 * 2 - 1
    assert len(list(column_orders(sp.eye(3)))) == 6 * 6 - 1
    # one flip per non-zero entry
    assert len(list(sign_flips(_a_by_hand()))) == int(np.count_nonzero(_a_by_hand()))
    x = sp.symbols("x")
    f = sp.Function("f")(T)  # the package's time symbol
    # 3 timed terms: 3 single + 3 pairs
    assert len(list(overdots(f + 2 * f**2 + x * f**3 + x, 2))) == 6


def test_search_reports_every_hit_and_the_count():
    found = search("digit", digit_deletions("91000"), lambda new: new == "9100")
    assert found.tried == 3 and found.hits == ("91000 -> 9100",)
    none = search("digit", digit_deletions("91000"), lambda new: new == "1")
    assert none.hits == () and none.edits() == [] and "none of the 3" in none.text()


def test_sec4_minus_sign_is_the_only_flip_that_gives_the_printout(rows):
    """Independently: every single sign flip of the listing's A (A(3,1) = +k1/m1 as printed);
    only A(3,1) reproduces the printed C = A + A^T."""
    A = _a_by_hand()
    A[2, 0] = +K1 / M1  # the listing as printed
    printed = np.array([[float(x) for x in r] for r in paper.SEC4["C"]]) * 1e3
    ok = []
    for i, j in zip(*np.nonzero(A), strict=True):
        E = A.copy()
        E[i, j] = -E[i, j]
        if np.all(np.abs(E + E.T - printed) <= 0.05 * 1.0000001):  # half a unit of 1e-4 x 1e3
            ok.append((i + 1, j + 1))
    assert ok == [(3, 1)]
    r = rows["sec4-A-listing"]
    assert r["kind"] == "typesetting" and "exactly one" in r["reason"] and "entry (3,1)" in r["reason"]
    assert f"of the {np.count_nonzero(A)} minus sign candidates" in r["reason"]


def test_eq21_overdots_found_are_the_damper_terms(rows):
    """By hand: x3' = (fa - k1 (zk - zp) - cs (zk' - zp'))/m1; of the 5 + 10 ways to dot one or two
    of the printed terms, only dotting both cs terms gives it."""
    t = sp.Symbol("t")
    m1, cs, k1 = sp.symbols("m1 cs k1", positive=True)
    zk, zp, fa = (sp.Function(n)(t) for n in ("zk", "zp", "fa"))
    terms = [fa / m1, -k1 / m1 * zk, k1 / m1 * zp, -cs / m1 * zk, cs / m1 * zp]
    want = (fa - k1 * (zk - zp) - cs * (zk.diff(t) - zp.diff(t))) / m1
    hits = [
        combo
        for k in (1, 2)
        for combo in itertools.combinations(range(5), k)
        if sp.simplify(sum(terms[i].diff(t) if i in combo else terms[i] for i in range(5)) - want) == 0
    ]
    assert hits == [(3, 4)]
    r = rows["eq21"]
    assert r["kind"] == "typesetting" and "of the 15 overdot candidates exactly one" in r["reason"]


def test_matlab_literal_semantics():
    # MATLAB: blanks on both sides of a minus subtract; "-k1" after a blank is a new element
    assert matlab_elements("k1 - k1") == ["k1 - k1"]
    assert matlab_elements("k1 -k1") == ["k1", "-k1"]
    assert matlab_elements("k1-k1") == ["k1-k1"]
    assert matlab_elements("-k1 k1 + k2") == ["-k1", "k1 + k2"]
    k1, k2 = sp.symbols("k1 k2", positive=True)
    assert matlab_matrix("[k1 - k1; -k1 k1 + k2]") is None  # rows of 1 and 2 elements
    assert matlab_matrix("[k1 -k1; -k1 k1 + k2]") == sp.Matrix([[k1, -k1], [-k1, k1 + k2]])
    assert matlab_matrix("[cs -cs; -cscs]") is None  # 'cscs' is no name


def test_listing_rows_of_sec3(rows):
    for rid in ("sec3-k-listing", "sec3-C-listing"):
        r = rows[rid]
        assert r["status"] == "paper-error" and r["kind"] == "typesetting", rid
        assert "exactly one" in r["reason"], rid
    assert "'[k1 -k1; -k1 k1 + k2]'" in rows["sec3-k-listing"]["reason"]
    assert "'[cs -cs; -cs cs]'" in rows["sec3-C-listing"]["reason"]


def test_ssdata_printout_realises_g_by_scipy(rows):
    """SciPy's ss2tf of the printed (A, B, C, D) against the printed G, within the printout's rounding."""
    A = np.zeros((4, 4))
    A[0] = [float(x) for x in paper.SEC6_SSDATA["A0"]]
    A[1, 0], A[2, 1], A[3, 2] = (float(x) for x in paper.SEC6_SSDATA["subdiag"])
    B = np.array([[float(paper.SEC6_SSDATA["B0"])], [0], [0], [0]])
    C = np.array([[float(x) for x in paper.SEC6_SSDATA["C"]]])
    num, den = ss.ss2tf(A, B, C, np.zeros((1, 1)))
    g_num = np.array(paper.SEC6_MATLAB_TF["num"]) / paper.SEC6_MATLAB_TF["den"][0]
    g_den = np.array(paper.SEC6_MATLAB_TF["den"]) / paper.SEC6_MATLAB_TF["den"][0]
    assert np.allclose(den, g_den, rtol=1e-5)
    # the s^0 coefficient is made of 0.0163 (4 decimals): relative half-unit 0.00005/0.0163
    assert np.allclose(num[0][-2:], g_num, rtol=0.00005 / 0.0163)
    assert rows["sec6-ssdata-realises"]["status"] == "reproduced"


def test_eq1_severity_computed_from_the_printed_model(rows):
    """By hand: eq. 1 as printed has the body damper with the wrong sign (C(1,1) = -cs, C(1,2) = +cs)."""
    M = np.diag([M1, M2])
    C = np.array([[-CS, CS], [-CS, CS]])
    K = np.array([[K1, -K1], [-K1, K1 + K2]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    printed_max = np.linalg.eigvals(A).real.max()
    derived = np.linalg.eigvals(_a_by_hand())
    tab2 = np.array(paper.TAB2_POLES)
    assert printed_max > 0  # the printed eq. 1 is an unstable car
    assert min(abs(derived - p).min() for p in tab2) < 1e-3  # Tab. 2 is the derived model's
    r = rows["eq1-body"]
    assert r["severity"] == "minor" and r["severity_basis"] == "computed"
    assert f"{printed_max:+.4f}" in r["reason"]


def test_severity_basis_names_how_each_severity_came(rows):
    for r in rows.values():
        if r["status"] == "paper-error":
            assert r["severity_basis"] in ("computed", "rule", "default"), r["id"]
            if r["kind"] == "typesetting":
                assert r["severity_basis"] == "rule" and r["severity"] == "cosmetic", r["id"]
    for rid in ("eq15-wn2", "sec8-ctrb-vacuous", "sec9-obsv-vacuous", "sec6-num", "sec4-eq19-sign"):
        assert rows[rid]["severity_basis"] == "computed" and "Severity minor, computed" in rows[rid]["reason"]
    assert rows["sec10-z2-label"]["severity_basis"] == "rule"  # notation


def test_read_rows_judge_their_statements(rows):
    # eq. 32 in (m1, m2, cs, k1, k2) and five bounds: "five chosen design parameters"
    assert rows["sec11-five"]["status"] == "reproduced"
    assert rows["tab3-original"]["status"] == "reproduced"
    assert rows["eq21-x3-states"]["status"] == "reproduced"
    # the body (m1) is the sprung mass: Tab. 1 labels m1 'Body mass'; eq. 29's subscript is 2
    assert paper.TAB1_LABELS["m1"][0] == "Body mass"
    assert rows["sec10-z2-label"]["status"] == "paper-error"
    for rid in ("eq20-zp", "eq21-x4"):
        assert rows[rid]["kind"] == "typesetting" and "exactly one" in rows[rid]["reason"], rid


def test_no_python_syntax_in_row_text(rows):
    for r in rows.values():
        for k in ("paper", "ours", "reason"):
            text = str(r[k])
            assert "**" not in text and "Derivative(" not in text, (r["id"], k)


def test_eq10_severity_reruns_the_almost_same_verdict(rows):
    """By hand: |p| of Tab. 2's poles against eig(K, M)'s frequencies, the 5 % reading of 'almost the same'."""
    wn = np.array([abs(-3.8842 + 5.5424j), abs(-24.3582 + 73.2172j)])
    w_km = np.sqrt(
        np.sort(np.linalg.eigvals(np.linalg.solve(np.diag([M1, M2]), [[K1, -K1], [-K1, K1 + K2]])).real)
    )
    d = 100 * np.max(np.abs(wn / w_km - 1))
    for rid in ("eq10-zeta1", "eq10-zeta2", "eq10-wd1", "eq10-wd2"):
        r = rows[rid]
        assert r["severity_basis"] == "computed" and r["severity"] == ("minor" if d <= 5 else "major"), rid
        assert f"within {d:.1f} %" in r["reason"], rid
