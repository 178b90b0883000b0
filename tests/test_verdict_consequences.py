"""Severities computed by running the consequence of correcting a row (issue 19 item 3), each
expectation computed here by hand (NumPy/SciPy, the formulas typed from the paper's physics),
never read back from :mod:`qcar_sym.paper.reproduction.consequences`."""

from __future__ import annotations

import re

import numpy as np
import pytest
import scipy.signal as ss

from qcar_sym.paper import printed as paper
from qcar_sym.paper import printed_rms as paper_rms
from qcar_sym.paper.reproduction import all_rows, all_specs

M1, M2, CS, K1, K2 = 200.0, 33.0, 1600.0, 9000.0, 200000.0
NEW = (
    "intro-natural-frequencies",
    "eq2",
    "sec3-residue",
    "eq15-wn2-formula",
    "sec6-laplace",
    "sec6-laplace-misuse",
    "sec11_R",
    "flc-rules",
)


@pytest.fixture(scope="module")
def rows():
    return {r["id"]: r for r in all_rows()}


def _w_eig(m1, m2, k1, k2):
    """Undamped frequencies [rad/s] of eig(K, M), ascending."""
    K = np.array([[k1, -k1], [-k1, k1 + k2]])
    return np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(np.diag([m1, m2]), K)).real))


def _char_poly():
    """det(M s^2 + C s + K) by hand, descending powers of s."""
    a = [M1, CS, K1]
    b = [M2, CS, K1 + K2]
    return np.polysub(np.polymul(a, b), np.polymul([CS, K1], [CS, K1]))


def test_new_computed_severities(rows):
    for rid in NEW:
        r = rows[rid]
        assert r["status"] == "paper-error" and r["severity_basis"] == "computed", rid
        assert f"Severity {r['severity']}, computed: " in r["reason"], rid


def test_default_rows_say_why_no_consequence_runs(rows):
    default = [r for r in rows.values() if r["severity_basis"] == "default"]
    assert {r["id"] for r in default} == {"sec11-ga-cost", "flc-eq35", "sec13_sqp", "sec13_ga"}
    for r in default:
        assert r["severity"] == "minor" and "Severity minor, no consequence run: " in r["reason"], r["id"]


def test_optimised_model_keeps_almost_the_same(rows):
    gaps = []
    for car in (
        {"m1": M1, "m2": M2, "cs": CS, "k1": K1, "k2": K2},
        *(paper_rms.TAB3[k] for k in ("sqp", "ga")),
    ):
        m1, m2, k1, k2 = (float(car[n]) for n in ("m1", "m2", "k1", "k2"))
        sdof = np.array([np.sqrt(k1 / m1), np.sqrt(k2 / m2)])
        gaps.append(100 * np.max(np.abs(sdof / _w_eig(m1, m2, k1, k2) - 1)))
    r = rows["intro-natural-frequencies"]
    assert r["severity"] == ("minor" if all(g <= 5 for g in gaps) else "major")
    for g in gaps:
        assert f"{g:.2f} %" in r["reason"]


def test_eq2_right_side_changes_no_printed_result(rows):
    # zk/fa = first row of adj(Z) b / det Z; adj row 0 = [Z22, -Z12], Z12 = -(cs s + k1)
    z22, z12 = np.array([M2, CS, K1 + K2]), -np.array([0.0, CS, K1])
    lead = M1 * M2
    both = np.polyadd(z22, -z12) / lead  # b = [1, 1] (eq. 2 as printed)
    derived = np.polysub(z22, -z12) / lead  # b = [1, -1]
    sec5 = np.array(paper.SEC5_TF_FA["zk/fa"])
    assert np.allclose(derived, [1 / M1, 0.0, K2 / lead]) and np.allclose(
        sec5, derived, rtol=1e-3, atol=1e-12
    )
    assert not np.allclose(sec5, both, rtol=1e-2)
    r = rows["eq2"]
    assert r["severity"] == "minor" and f"{both[1]:.4f}" in r["reason"]


def test_residue_call_poles_are_the_models(rows):
    poles = np.roots(_char_poly())
    printed = np.array(paper.SEC3_RESIDUE["p"])
    d = max(np.abs(poles - p).min() / abs(p) for p in printed)
    assert d < 1e-4
    assert rows["sec3-residue"]["severity"] == "minor"


def test_eq15_formula_as_evaluated(rows):
    w2 = _w_eig(M1, M2, K1, K2)[1]
    gap_m1, gap_m2 = (100 * abs(np.sqrt(K2 / m) / w2 - 1) for m in (M1, M2))
    assert gap_m2 <= 5 < gap_m1
    r = rows["eq15-wn2-formula"]
    assert r["severity"] == "minor" and f"{gap_m1:.2f} %" in r["reason"] and f"{gap_m2:.2f} %" in r["reason"]


def test_sec6_tf_denominator_carries_the_verdicts(rows):
    den = np.array(paper.SEC6_MATLAB_TF["den"])
    roots, hand = np.roots(den), np.roots(_char_poly())
    assert max(np.abs(roots - p).min() / abs(p) for p in hand) < 1e-2
    A, B, C, _ = ss.tf2ss(np.array(paper.SEC6_MATLAB_TF["num"]), den)
    ctrb = np.hstack([np.linalg.matrix_power(A, k) @ B for k in range(4)])
    obsv = np.vstack([C @ np.linalg.matrix_power(A, k) for k in range(4)])
    assert np.linalg.matrix_rank(ctrb) == 4 and np.linalg.matrix_rank(obsv) == 4
    for rid in ("sec6-laplace", "sec6-laplace-misuse"):
        assert rows[rid]["severity"] == "minor" and "ranks 4 (ctrb) and 4 (obsv)" in rows[rid]["reason"], rid


def test_sec11_R_reading_scales_rms_only(rows):
    """Every RMS is linear in sqrt(q) with q = pi R V; R = 2 pi n0^2 Gq(n0), n0 = 0.1 cycles/m (ISO 8608)."""
    r = rows["sec11_R"]
    a, b = (
        float(x) for x in re.search(r"body acceleration ([\d.]+) -> ([\d.]+) m/s\^2", r["reason"]).groups()
    )
    assert b / a == pytest.approx(np.sqrt(2 * np.pi * 0.1**2), rel=1e-3)
    assert r["severity"] == "minor" and "feasible True -> True" in r["reason"]


def test_flc_rules_severity_follows_its_verdicts(rows):
    from qcar_sym.control.flc import FuzzyController

    assert len(FuzzyController(missing_rule=None).rules) == 17 and len(FuzzyController().rules) == 18
    r = rows["flc-rules"]
    cycles = re.findall(r"limit cycle (True|False) / (True|False)", r["reason"])
    changes = re.findall(r"over [\d.]+ s ([+-][\d.]+) % / ([+-][\d.]+) %", r["reason"])
    assert len(cycles) == len(changes) == 2
    same = all(a == b for a, b in cycles) and all((float(a) < 0) == (float(b) < 0) for a, b in changes)
    assert r["severity"] == ("minor" if same else "major")


def test_a_major_consequence_makes_the_row_major(monkeypatch):
    from qcar_sym.paper.reproduction import consequences

    spec = next(s for s in all_specs() if s.id == "sec11_R")
    monkeypatch.setitem(consequences.CONSEQUENCES, "sec11_R", lambda ctx: ("major", "flipped."))
    r = spec.row()
    assert (
        r["severity"] == "major"
        and r["severity_basis"] == "computed"
        and "Severity major, computed: flipped." in r["reason"]
    )
    monkeypatch.delitem(consequences.CONSEQUENCES, "sec11_R")
    monkeypatch.setitem(consequences.NOT_RUN, "sec11_R", "a test clause")
    r = spec.row()
    assert (
        r["severity_basis"] == "default"
        and "Severity minor, no consequence run: a test clause." in r["reason"]
    )
