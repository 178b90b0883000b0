"""Rows of sec. 1-9 and 13: ``ours`` recomputed independently, and each status derived from it.

The independent numbers are computed here with plain NumPy from Tab. 1 typed by hand; each
status is then asserted to follow from that number under the row's stated rule (half a
unit of the paper's last printed digit), so the asserts fail if either side changes.
"""

import re

import numpy as np
import pytest

from qcar_sym.paper import printed as paper
from qcar_sym.paper.reproduction import FIELDS, STATUSES, analysis, as_printed, equations, within_printed

M = np.diag([200.0, 33.0])
K = np.array([[9000.0, -9000.0], [-9000.0, 209000.0]])
C = np.array([[1600.0, -1600.0], [-1600.0, 1600.0]])


@pytest.fixture(scope="module")
def rows():
    return {r["id"]: r for r in (s.row() for s in equations.specs() + analysis.specs())}


def _status(ok: bool, fail: str = "paper-error") -> str:
    return "reproduced" if ok else fail


def _poles():
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    return A, np.linalg.eigvals(A)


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


def test_modes_and_damping_recomputed_by_hand(rows):
    w = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    e = paper.EQ10_17
    for i, rid in enumerate(("sec3-w1", "sec3-w2")):
        assert rows[rid]["ours"] == pytest.approx(w[i], rel=1e-5)
        assert rows[rid]["status"] == _status(within_printed(rows[rid]["paper"], w[i]))
    _, p = _poles()
    p1 = p[np.argmin(np.abs(p))]
    p2 = p[np.argmax(np.abs(p))]
    for rid, mine in (
        ("eq10-zeta1", -p1.real / abs(p1)),
        ("eq10-zeta2", -p2.real / abs(p2)),
        ("eq10-wd1", abs(p1.imag)),
    ):
        assert rows[rid]["ours"] == pytest.approx(mine, abs=1e-4), rid
        assert rows[rid]["status"] == _status(within_printed(rows[rid]["paper"], mine)), rid
    # eq. 12 wn = -Re/zeta is judged from its printed inputs over their rounding (half a unit)
    for i, pole in ((1, p1), (2, p2)):
        re, zeta, wn = (float(e[f"{k}{i}"]) for k in ("eq11_re", "eq10_zeta", "eq12_wn"))
        ends = [-(re + a) / (zeta + b) for a in (-5e-5, 5e-5) for b in (-5e-4, 5e-4)]
        row = rows[f"eq12-wn{i}"]
        assert row["ours"] == pytest.approx(abs(pole), abs=1e-4)
        assert row["status"] == _status(min(ends) <= wn <= max(ends))
        assert f"{w[i - 1]:.4f}" in row["reason"]  # the undamped w of eig(K, M)
    wn2 = np.sqrt(200000 / 33)
    assert rows["eq15-wn2"]["ours"] == pytest.approx(wn2, abs=1e-4)
    assert rows["eq15-wn2"]["status"] == _status(within_printed(e["eq15_wn2"], wn2))
    # eq. 17 f2 is judged, like eq. 14 f1, on its printed input 77.845 (the slip is eq. 15's)
    assert rows["eq17-f2"]["status"] == _status(
        within_printed(e["eq17_f2"], float(e["eq15_wn2"]) / (2 * np.pi))
    )
    assert rows["eq17-f2"]["ours"] == pytest.approx(wn2 / (2 * np.pi), abs=1e-4)
    # eq. 14 f1 is judged on the printed w1 (correctly rounded from ours)
    assert within_printed(e["eq12_wn1"], w[0])
    assert rows["eq14-f1"]["status"] == _status(
        within_printed(e["eq14_f1"], float(e["eq12_wn1"]) / (2 * np.pi))
    )


def test_lyapunov_rows_recomputed_by_hand(rows):
    A, _ = _poles()
    S = A + A.T
    assert rows["sec4-ans"]["ours"] == pytest.approx(np.linalg.det(S), rel=1e-5)
    eig = np.linalg.eigvalsh(S)
    assert rows["sec4-conclusion"]["status"] == _status(bool(eig.min() > 0))
    assert rows["sec4-definite"]["status"] == _status(bool(eig.min() > 0 or eig.max() < 0))
    # the printed C(1,3) = A(1,3) + A(3,1): A(3,1) it needs vs the listing's +k1/m1
    needed = float(paper.SEC4["C"][0][2]) * 1e3 - 1.0
    assert needed == pytest.approx(A[2, 0], abs=0.05)
    assert rows["sec4-A-listing"]["status"] == _status(abs(needed - 9000 / 200) <= 0.05)
    B = np.array([[0], [0], [1 / 200], [-1 / 33]])
    Kf = np.array([[float(k) for k in paper.SEC4_K]])
    cl = np.linalg.eigvals(A - B @ Kf)
    assert rows["sec4-roots"]["status"] == _status(bool(cl.real.max() < 0), "paper-error")


def test_eigenvector_sign_repair_recomputed(rows):
    """Columns 3-4 of the printed eig(A, B): restoring two real-part signs makes them eigenvectors."""
    A, p = _poles()
    V = np.array(paper.SEC3_EIG_V)
    lam = paper.SEC3_EIG_S[2]

    def resid(v):
        v = v / v[np.argmax(np.abs(v.real) + np.abs(v.imag))]
        # eigenvectors of A (state form) are those of eig(A, B) of sec. 3 up to scaling
        return np.linalg.norm((A - lam * np.eye(4)) @ v) / (
            np.linalg.norm(A - lam * np.eye(4), 2) * np.linalg.norm(v)
        )

    before = resid(V[:, 2])
    fixed = V[:, 2].copy()
    # the search's first hit (smallest residual first): "make it equal: rows 2 and 3 (residual ...)"
    first = re.search(r"equal[:,] rows ([\d and]+?) \(", rows["sec3-eigvec-34"]["reason"]).group(1)
    rows_1based = [int(x) for x in first.split(" and ")]
    for i in rows_1based:
        fixed[i - 1] = -fixed[i - 1].real + 1j * fixed[i - 1].imag
    assert resid(fixed) < before / 100
    assert rows["sec3-eigvec-34"]["status"] == _status(before <= 1e-3)


def test_mass_sensitivity_recomputed_by_finite_differences(rows):
    def w(Mx, Kx):
        return np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(Mx, Kx)).real))

    h = 1e-6
    base = np.log(w(M, K))
    sens = {}
    for name, (dm, dk) in {
        "m1": (np.diag([200 * h, 0]), 0),
        "m2": (np.diag([0, 33 * h]), 0),
        "k1": (0, 9000 * h * np.array([[1, -1], [-1, 1]])),
        "k2": (0, np.diag([0, 200000 * h])),
    }.items():
        sens[name] = (np.log(w(M + dm, K + dk)) - base) / h
    top = [max(sens, key=lambda n, i=i: abs(sens[n][i])) for i in range(2)]
    assert sens["m1"][0] == pytest.approx(-0.5, abs=1e-3) and sens["k1"][0] == pytest.approx(0.478, abs=1e-3)
    assert rows["sec13-mass"]["status"] == _status(all(t in ("m1", "m2") for t in top), "not-reproducible")


def test_listing_matrices_parsed_by_hand(rows):
    def lengths(text):
        return tuple(len(r.split()) for r in text.strip("[]").split(";"))

    assert rows["sec5-C-listing"]["status"] == _status(lengths(paper.SEC5_LISTING_C) == (4, 4))
    assert rows["sec4-Q-listing"]["status"] == _status(lengths(paper.SEC4_LISTING_Q) == (4, 4, 4, 4))
