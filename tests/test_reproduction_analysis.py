"""Reproduction rows of sec. 2-9 and 13: schema, and `ours` recomputed independently."""

import numpy as np
import pytest

from qcar_sym.reproduction import FIELDS, STATUSES, analysis, as_printed, equations, within_printed


@pytest.fixture(scope="module")
def rows():
    return {r["id"]: r for r in equations.rows() + analysis.rows()}


def test_schema(rows):
    for r in rows.values():
        assert tuple(r) == FIELDS
        assert r["status"] in STATUSES
        assert r["reason"] and r["evidence"].split()[0].endswith(".ipynb")
        assert isinstance(r["paper"], str)


def test_within_printed_rule():
    assert within_printed("6.5612", 6.56116904)
    assert within_printed("1.04425", 6.5612 / (2 * np.pi))
    assert not within_printed("1.04425", 6.56116904 / (2 * np.pi))
    assert within_printed("7.0942e+10", 7.09423e10)
    assert as_printed(1.23456, "0.5963") == "1.2346"


def test_numbers_recomputed_by_hand(rows):
    # eig(K, M) by numpy directly
    M = np.diag([200.0, 33.0])
    K = np.array([[9000.0, -9000.0], [-9000.0, 209000.0]])
    w = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    assert rows["sec3-w1"]["ours"] == pytest.approx(w[0], rel=1e-5)
    assert rows["sec3-w2"]["ours"] == pytest.approx(w[1], rel=1e-5)
    # damping of the body mode from the roots of the hand-expanded polynomial
    p = np.roots([6600, 372800, 42097000, 3.2e8, 1.8e9])
    p1 = p[np.argmin(np.abs(p))]
    assert rows["eq10-zeta1"]["ours"] == pytest.approx(-p1.real / abs(p1), abs=1e-4)
    assert rows["eq10-wd1"]["ours"] == pytest.approx(abs(p1.imag), abs=1e-4)
    assert rows["eq15-wn2"]["ours"] == pytest.approx(np.sqrt(200000 / 33), abs=1e-4)
    assert rows["eq14-f1"]["status"] == "reproduced"  # 6.5612/(2 pi) from the printed w1
    assert rows["eq17-f2"]["status"] == "reproduced"  # 77.845/(2 pi) = 12.3894 from the printed wn2
    assert 77.845 / (2 * np.pi) == pytest.approx(12.389, abs=5e-4)
    assert rows["sec3-residue"]["reason"].startswith("Reproduced only by reading")
    # det(A + A^T) with A typed from eq. 22
    A = np.array(
        [[0, 0, 1, 0], [0, 0, 0, 1], [-45, 45, -8, 8], [9000 / 33, -209000 / 33, 1600 / 33, -1600 / 33]]
    )
    assert rows["sec4-ans"]["ours"] == pytest.approx(np.linalg.det(A + A.T), rel=1e-5)


def test_known_verdicts(rows):
    for rid in (
        "eq1-body",
        "eq5",
        "eq24",
        "eq25-label",
        "sec6-num",
        "sec3-residue",
        "eq10-zeta1",
        "sec4-conclusion",
    ):
        assert rows[rid]["status"] == "paper-error", rid
    for rid in (
        "eq1-wheel",
        "eq25",
        "tab2-s1",
        "sec3-w1",
        "sec8-Qc",
        "sec9-Qo",
        "sec6-ssdata",
        "sec4-eig-A-BK",
    ):
        assert rows[rid]["status"] == "reproduced", rid
