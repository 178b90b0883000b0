"""Closed loop through the model family: lsim, deterministic roads, the controllers by their
definitions, metrics and the Wk filter (expm vs solver: tests/test_model_simulate.py)."""

import math

import numpy as np
import pytest
import quarter_reference as ref
from scipy import signal

from qcar_sym.analysis.lti import linear_model
from qcar_sym.analysis.metrics import comfort_class, wk_filter, wk_response, wk_weighted
from qcar_sym.control.baselines import LQR, Skyhook, make_controller
from qcar_sym.models.vehicle import Vehicle
from qcar_sym.road.profiles import bump, road_profile
from qcar_sym.simulation.model_simulate import simulate_model, simulate_model_road

CAR = Vehicle.default("quarter")


def test_passive_matches_lsim():
    t, zr, _ = road_profile("sine", 2.0, 1000.0)
    r = simulate_model(CAR, zr[:, None], 1000.0, "passive")
    A, _, bz = ref.plant(CAR.as_dict())
    sys = signal.StateSpace(A, bz[:, None], np.eye(4), np.zeros((4, 1)))
    _, _, x = signal.lsim(sys, zr, t, interp=True)
    for k, i in (("zk", 0), ("zp", 1)):
        np.testing.assert_allclose(r.outputs[k], x[:, i], atol=1e-9 * np.max(np.abs(x[:, i])) + 1e-12)


def test_bump_and_roads():
    t = np.linspace(0, 1, 1001)
    z = bump(t, speed=10.0)
    assert z.max() == pytest.approx(0.05) and t[np.argmax(z)] == pytest.approx(0.6)
    with pytest.raises(ValueError, match="road 'gravel' is unknown"):
        road_profile("gravel", 1, 1000)
    with pytest.raises(ValueError, match="controller 'pid' is unknown"):
        make_controller("pid", linear_model(CAR))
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
    m = simulate_model_road(CAR, "bump", "passive", duration=3.0).summary()
    assert m["force_rms_N"] == 0.0 and m["body_acc_peak_m_s2"] > m["body_acc_rms_m_s2"] > 0
    assert comfort_class(0.2) == "not uncomfortable"
    assert comfort_class(0.9) == "fairly uncomfortable / uncomfortable"
    with pytest.raises(ValueError, match="aw"):
        comfort_class(-1)


@pytest.mark.parametrize(
    "params", [{}, {"m1": 320.0, "m2": 45.0, "cs": 2100.0, "k1": 16000.0, "k2": 250000.0}]
)
def test_quarter_lqr_is_brysons_relative_state_lqr_and_skyhook_is_critical(params):
    v = Vehicle.from_mapping("quarter", params)
    lm = linear_model(v)
    p = v.as_dict()
    # x = (zk - zr, zp - zr, zk', zp') here, xi = (zk - zp, zp - zr, zk', zp') = T x there
    T = np.array([[1.0, -1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(LQR(lm).K[0], ref.lqr_gain(p) @ T, rtol=1e-8)
    A, Bu, _, _ = lm.state_space
    assert np.all(np.linalg.eigvals(A - Bu @ LQR(lm).K).real < 0)
    assert Skyhook(lm).c_sky[0] == pytest.approx(2 * math.sqrt(p["k1"] * p["m1"]), rel=1e-12)
    assert Skyhook(lm, c_sky=100.0).c_sky.tolist() == [100.0]
    with pytest.raises(ValueError, match="c_sky must be >= 0"):
        Skyhook(lm, c_sky=-1.0)
