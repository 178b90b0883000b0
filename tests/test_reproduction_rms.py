"""Reproduction rows of sec. 10, 11, 13: schema and ``ours`` recomputed independently."""

import math

import pytest

from qcar_sym.reproduction import FIELDS, STATUSES
from qcar_sym.reproduction import rms as rep


@pytest.fixture(scope="module")
def rows():
    return {r["id"]: r for r in rep.rows()}


def test_schema(rows):
    assert rep.ORDER == 40
    for r in rows.values():
        assert tuple(r) == FIELDS and r["status"] in STATUSES
        assert r["reason"].strip() and r["evidence"].startswith("notebooks/0")
    for key in (
        "eq28",
        "eq29",
        "eq30",
        "eq31",
        "eq32",
        "eq33_a",
        "eq33_b",
        "tab3_x0",
        "sec13_disp",
        "sec13_acc",
    ):
        assert key in rows


def test_ours_recomputed(rows):
    # exact optimum k1 on its lower bound; exact sigma at Tab. 3's SQP design by hand
    assert rows["tab3_sqp_k1"]["ours"] == pytest.approx(8500)
    q = math.pi * 6.5e-6 * 40
    by_hand = math.sqrt(q * (2e5 * 1580 / (2 * 200**2) + 232 * 9100**2 / (2 * 1580 * 200**2)))
    assert rows["tab3_sqp_sigma"]["ours"] == pytest.approx(by_hand, rel=1e-12)
    assert rows["tab3_sqp_sigma"]["status"] == "not-reproducible"
    assert rows["eq29"]["status"] == rows["eq30"]["status"] == rows["eq31"]["status"] == "paper-error"
