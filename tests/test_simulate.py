"""Closed loop: expm stepping vs solver, deterministic roads, metrics and the Wk filter."""

import math

import numpy as np
import pytest
from scipy import signal

from qcar_sym import QuarterCar
from qcar_sym.analysis import linear
from qcar_sym.analysis.metrics import comfort_class, summary, wk_filter, wk_response, wk_weighted
from qcar_sym.control.baselines import LQR, make_controller, relative_model
from qcar_sym.road.profiles import bump, road_profile
from qcar_sym.simulation.simulate import simulate, simulate_road

CAR = QuarterCar.paper()


@pytest.mark.parametrize("name", ["passive", "fuzzy", "lqr"])
def test_expm_matches_solver(name):
    _, zr, _ = road_profile("bump", 0.8, 1000.0)
    ctrl = make_controller(name, CAR)
    a = simulate(CAR, zr, 1000.0, ctrl, method="expm")
    b = simulate(CAR, zr, 1000.0, ctrl, method="solver")
    scale = np.max(np.abs(a.x), axis=0)
    assert np.max(np.abs(a.x - b.x) / scale) < 1e-7
    np.testing.assert_allclose(a.fa, b.fa, atol=1e-6 * max(1.0, np.max(np.abs(a.fa))))


def test_passive_matches_lsim():
    t, zr, _ = road_profile("sine", 2.0, 1000.0)
    r = simulate(CAR, zr, 1000.0, make_controller("passive", CAR))
    A, B = linear.state_space(CAR)
    sys = signal.StateSpace(A, B[:, 1:], np.eye(4), np.zeros((4, 1)))
    _, _, x = signal.lsim(sys, zr, t, interp=True)
    np.testing.assert_allclose(r.x, x, atol=1e-9 * np.max(np.abs(x)) + 1e-12)


def test_bump_and_roads():
    t = np.linspace(0, 1, 1001)
    z = bump(t, speed=10.0)
    assert z.max() == pytest.approx(0.05) and t[np.argmax(z)] == pytest.approx(0.6)
    with pytest.raises(ValueError, match="road 'gravel' is unknown"):
        road_profile("gravel", 1, 1000)
    with pytest.raises(ValueError, match="controller 'pid' is unknown"):
        make_controller("pid", CAR)
    a = road_profile("iso8608:C", 2, 500, rng=np.random.default_rng(1))[1]
    b = road_profile("iso8608:C", 2, 500, rng=np.random.default_rng(1))[1]
    np.testing.assert_array_equal(a, b)


def test_wk_against_the_standard_formula():
    f = np.array([0.5, 1.0, 2.0, 5.0, 8.0, 16.0, 31.5])
    w = 2 * np.pi * np.array([0.4, 100, 12.5, 12.5, 2.37, 3.35])
    s = 2j * np.pi * f
    hh = 1 / (1 + math.sqrt(2) * w[0] / s + (w[0] / s) ** 2)
    hl = 1 / (1 + math.sqrt(2) * s / w[1] + (s / w[1]) ** 2)
    ht = (1 + s / w[2]) / (1 + s / (0.63 * w[3]) + (s / w[3]) ** 2)
    hs = (
        (1 + s / (0.91 * w[4]) + (s / w[4]) ** 2)
        / (1 + s / (0.91 * w[5]) + (s / w[5]) ** 2)
        * (w[4] / w[5]) ** 2
    )
    np.testing.assert_allclose(wk_response(f), np.abs(hh * hl * ht * hs), rtol=1e-12)
    # ISO 2631-1 Table 3 (Wk x 1000, rounded): 0.5 Hz 418, 1 Hz 482, 2 Hz 531, 16 Hz 768
    np.testing.assert_allclose(wk_response([0.5, 1, 2, 16]), [0.418, 0.482, 0.531, 0.768], atol=1.5e-3)
    # the digital filter: steady sine RMS = |H| A / sqrt(2)
    fs = 1000.0
    _, h = signal.sosfreqz(wk_filter(fs), worN=f, fs=fs)
    np.testing.assert_allclose(np.abs(h), wk_response(f), rtol=5e-3)
    t = np.arange(int(40 * fs)) / fs
    y = wk_weighted(np.sin(2 * np.pi * 4.0 * t), fs)[int(20 * fs) :]
    assert np.sqrt(np.mean(y**2)) == pytest.approx(wk_response(4.0) / math.sqrt(2), rel=2e-3)


def test_metrics_and_comfort():
    r = simulate_road(CAR, "bump", "passive", duration=3.0)
    m = summary(r)
    assert m["force_rms_N"] == 0.0 and m["body_acc_peak_m_s2"] > m["body_acc_rms_m_s2"] > 0
    assert comfort_class(0.2) == "not uncomfortable"
    assert comfort_class(0.9) == "fairly uncomfortable / uncomfortable"
    with pytest.raises(ValueError, match="aw"):
        comfort_class(-1)


def test_lqr_relative_model_is_road_free():
    A, B = linear.state_space(CAR)
    Ax, _, T = relative_model(CAR)
    t = np.array([0.0, -1.0, 0.0, 0.0])
    # xi' = T x' + t zr' must not depend on zr: T B_zr - Ax t = 0
    np.testing.assert_allclose(T @ B[:, 1] - Ax @ t, 0, atol=1e-9)
    K = LQR(CAR).K
    assert np.all(np.linalg.eigvals(Ax - relative_model(CAR)[1] @ K[None, :]).real < 0)
