"""Rows of sec. 12-13 (FLC): schema, and the closed-loop numbers by an independent route.

The independent route: the 2-DOF model typed by hand from the free-body equations, its
exact zero-order-hold discretisation for the force and first-order hold for the road built
here with ``scipy.linalg.expm`` (not :mod:`qcar_sym.simulation.model_simulate`), the bump typed by hand, and
an explicit loop calling the controller.  Passive RMS/peak also by ``scipy.signal.lsim``.
"""

import numpy as np
import pytest
import quarter_reference as hand
from scipy.linalg import expm
from scipy.signal import lsim

from qcar_sym.control.flc import FuzzyController, rule_table
from qcar_sym.models.params import QuarterCar
from qcar_sym.paper.reproduction import FIELDS, STATUSES
from qcar_sym.paper.reproduction import flc as R

FS = 1000.0


def bump(duration):
    """Half-sine 0.05 m high, 2 m long, at 10 m/s from t = 0.5 s."""
    t = np.arange(int(round(duration * FS))) / FS
    x = 10.0 * (t - 0.5)
    return t, np.where((x >= 0) & (x <= 2.0), 0.05 * np.sin(np.pi * x / 2.0), 0.0)


def closed_loop(car, flc, duration=10.0, tyre=False):
    """Body acceleration and force: own exact discretisation (ZOH force, FOH road) and loop."""
    A, bf, bz = hand.plant(car.as_dict())
    h = 1 / FS
    # augmented exponential: d/dt [x, f, z0, s] with f, z0, s constant over a step, z = z0 + s t
    n = 4
    Aa = np.zeros((n + 3, n + 3))
    Aa[:n, :n], Aa[:n, n], Aa[:n, n + 1] = A, bf, bz
    Aa[n + 1, n + 2] = 1.0  # z' = s
    E = expm(Aa * h)
    Phi, Gf, Gz, Gs = E[:n, :n], E[:n, n], E[:n, n + 1], E[:n, n + 2]
    _, zr = bump(duration)
    slope = np.append(np.diff(zr) * FS, 0.0)
    x = np.zeros(4)
    acc, fa, ft = np.empty(zr.size), np.empty(zr.size), np.empty(zr.size)
    for k in range(zr.size):
        a_susp = A[2] @ x  # acceleration from the suspension forces (the FLC's input)
        f = 0.0 if flc is None else float(flc(a_susp, x[2], x[2] - x[3]))
        acc[k], fa[k], ft[k] = a_susp + bf[2] * f, f, car.k2 * (zr[k] - x[1])  # dynamic tyre force
        x = Phi @ x + Gf * f + Gz * zr[k] + Gs * slope[k]
    return (acc, fa, ft) if tyre else (acc, fa)


def test_rows_schema():
    rows = [s.row() for s in R.specs()]
    assert {"flc-rules", "flc-eq35", "flc-labels", "flc-universes", "flc-fig19"} <= {r["id"] for r in rows}
    for r in rows:
        assert tuple(r) == FIELDS and r["status"] in STATUSES and r["evidence"].startswith("notebooks/")
    assert rows[0]["ours"].startswith("17 distinct of 18") and len({x[:3] for x in rule_table()}) == 18


def test_matlab_default_layout_is_half_base_08():
    assert R.matlab_default_width() == pytest.approx(0.8)
    c = FuzzyController(input_width=R.matlab_default_width(), acc_range=1.0)
    # on [-1, 1] with 3 sets the MATLAB default on [0, 1] maps to a = -1, peak spacing 1
    tri = c.inputs[0].triangles
    assert tri[1] == pytest.approx((-0.8, 0.0, 0.8))


@pytest.mark.parametrize("which", ["MATLAB default", "ours"])
def test_fig19_numbers_by_an_independent_loop(which):
    car = QuarterCar.paper()
    width = R.widths()[which]
    study = R.bump_study(width)
    acc_p, _ = closed_loop(car, None)
    acc_f, fa = closed_loop(car, FuzzyController(input_width=width))
    for T in R.WINDOWS:
        n = int(T * FS)
        rms = lambda x, n=n: np.sqrt(np.mean(x[:n] ** 2))  # noqa: E731
        mine = 100 * (rms(acc_f) / rms(acc_p) - 1)
        peak = 100 * (np.abs(acc_f[:n]).max() / np.abs(acc_p[:n]).max() - 1)
        assert study["windows"][T]["rms_change"] == pytest.approx(mine, abs=0.05), (which, T)
        assert study["windows"][T]["peak_change"] == pytest.approx(peak, abs=0.05), (which, T)
    # the one limit-cycle test: RMS force over the last second (1000 samples at FS) against 1 N
    tail_rms = np.sqrt(np.mean(fa[-1000:] ** 2))
    assert study["cycle"].tail_rms == pytest.approx(tail_rms, abs=1.0)
    assert study["cycle"].sustained == (tail_rms > 1.0)
    # the row's verdict follows from these numbers: the claim holds when RMS and peak fall in every window
    row = next(s for s in R.specs() if s.id == "flc-fig19").row()
    holds = all(
        study["windows"][T]["rms_change"] < 0 and study["windows"][T]["peak_change"] < 0 for T in R.WINDOWS
    )
    if holds:
        assert which in row["reason"].split("holds for: ")[1].split(";")[0]
    else:
        assert which in row["reason"].split("not for: ")[1]
    if which == "MATLAB default":  # the row's status is the verdict for MATLAB's default layout
        assert row["status"] == ("reproduced" if holds else "not-reproducible")


def test_passive_reference_by_lsim():
    car = QuarterCar.paper()
    A, bf, bz = hand.plant(car.as_dict())
    t, zr = bump(10.0)
    _, y, _ = lsim((A, bz[:, None], A[2:3], np.zeros((1, 1))), zr, t, interp=True)
    acc_p, _ = closed_loop(car, None)
    assert np.sqrt(np.mean(acc_p**2)) == pytest.approx(np.sqrt(np.mean(y**2)), rel=1e-6)
    assert np.abs(acc_p).max() == pytest.approx(np.abs(y).max(), rel=1e-6)


def test_road_holding_reason_scans_the_scalings_by_an_independent_loop():
    """The tyre-force verdict follows the (unprinted) scalings: halving the deflection-velocity input gain
    of MATLAB's default family, run by the independent loop here, lowers the tyre-force RMS below passive."""
    car = QuarterCar.paper()
    w = R.matlab_default_width()
    _, _, tyre_p = closed_loop(car, None, tyre=True)
    _, _, tyre_f = closed_loop(car, FuzzyController(input_width=w, input_gains=(1.0, 1.0, 0.5)), tyre=True)
    mine = 100 * (np.sqrt(np.mean(tyre_f**2)) / np.sqrt(np.mean(tyre_p**2)) - 1)
    got = R.variant_study("deflection-velocity gain 0.5")["windows"][max(R.WINDOWS)]["tyre_rms_change"]
    assert got == pytest.approx(mine, abs=0.1)
    row = next(s for s in R.specs() if s.id == "sec13-flc-road-holding").row()
    assert (
        "deflection-velocity gain 0.5: body acc" in row["reason"]
        and f"tyre force {got:+.1f} %" in row["reason"]
    )
