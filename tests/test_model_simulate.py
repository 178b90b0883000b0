"""Closed loop of any model (issue 9): the quarter model reproduces a closed loop typed by hand
(tests/quarter_reference.py) for every controller, both acceleration inputs and two cars,
delays and tracks behave, the full car on one track is the half car of axle sums."""

import numpy as np
import pytest
import quarter_reference as ref

from qcar_sym.models.vehicle import Vehicle
from qcar_sym.simulation.model_simulate import road_signals, simulate_model, simulate_model_road

#: Tab. 1 and a heavier, stiffer design (ct = 0: the hand-typed reference has no tyre damping).
CARS = [{}, {"m1": 320.0, "m2": 45.0, "cs": 2100.0, "k1": 16000.0, "k2": 250000.0}]


def _close(got, want):
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * max(1.0, np.abs(want).max()))


@pytest.mark.parametrize("controller", ["passive", "skyhook", "lqr", "fuzzy"])
@pytest.mark.parametrize("road", ["bump", "iso8608:C"])
@pytest.mark.parametrize("design", range(len(CARS)))
def test_quarter_model_reproduces_the_hand_typed_closed_loop(controller, road, design):
    v = Vehicle.from_mapping("quarter", CARS[design])
    _, r, _ = road_signals(v, road, 2.0, 1000.0, None, 4)
    new = simulate_model_road(v, road, controller, duration=2.0, seed=4)
    old = ref.closed_loop(v.as_dict(), r[:, 0], 1000.0, controller)
    _close(new.u[:, 0], old["fa"])
    for k in ("zk", "zp", "body_acc", "suspension_travel", "tyre_force", "wheel_acc"):
        _close(new.outputs[k], old[k])


def test_measured_acceleration_adds_the_held_force():
    v = Vehicle.default("quarter")
    _, r, _ = road_signals(v, "bump", 1.5, 1000.0)
    new = simulate_model(v, r, 1000.0, "fuzzy", acc_input="measured")
    old = ref.closed_loop(v.as_dict(), r[:, 0], 1000.0, "fuzzy", measured=True)
    # the sampled loop fa -> zk'' -> fa has a gain above 1 at Nyquist: round-off grows into a
    # period-2 oscillation after about 0.7 s in both loops, so they are compared before it
    _close(new.u[:700, 0], old["fa"][:700])
    plain = simulate_model(v, r, 1000.0, "fuzzy")
    assert np.abs(plain.u[:700, 0] - new.u[:700, 0]).max() > 1.0  # the held force's term matters
    tail = lambda f: np.sqrt(np.mean(f[-300:] ** 2))  # noqa: E731
    assert tail(new.u[:, 0]) > 100.0 and tail(old["fa"]) > 100.0  # sustained in both


@pytest.mark.parametrize("model", ["quarter", "half"])
@pytest.mark.parametrize("controller", ["passive", "fuzzy", "lqr"])
def test_expm_matches_solver(model, controller):
    v = Vehicle.default(model)
    _, r, _ = road_signals(v, "bump", 0.8, 1000.0)
    a = simulate_model(v, r, 1000.0, controller, method="expm")
    b = simulate_model(v, r, 1000.0, controller, method="solver")
    scale = np.max(np.abs(a.x), axis=0)
    assert np.max(np.abs(a.x - b.x) / scale) < 1e-7
    np.testing.assert_allclose(a.u, b.u, atol=1e-6 * max(1.0, np.max(np.abs(a.u))))


def test_summary_is_the_metrics_of_the_hand_typed_loop():
    from qcar_sym.analysis.metrics import rms, wk_weighted

    v = Vehicle.default("quarter")
    resp = simulate_model_road(v, "iso8608:C", "skyhook", duration=2.0, seed=1)
    old = ref.closed_loop(v.as_dict(), resp.r[:, 0], 1000.0, "skyhook")
    m = resp.summary()
    static = (200.0 + 33.0) * ref.G
    assert m["tyre_load_rms_ratio"] == pytest.approx(rms(old["tyre_force"] / static), rel=1e-9)
    assert m["force_peak_N"] == pytest.approx(np.abs(old["fa"]).max(), rel=1e-9)
    assert m["body_acc_wk_rms_m_s2"] == pytest.approx(rms(wk_weighted(old["body_acc"], 1000.0)), rel=1e-9)
    with pytest.raises(ValueError, match="summary metrics need one actuator"):
        simulate_model_road(Vehicle.default("half"), "bump", duration=1.0).summary()


def test_rear_wheel_meets_the_bump_a_plus_b_over_v_later():
    v = Vehicle.default("half")
    t, r, speed = road_signals(v, "bump", 3.0, 1000.0)
    d = v.as_dict()
    lag = (np.argmax(r[:, 0]) - np.argmax(r[:, 1])) / 1000.0
    assert lag == pytest.approx(-(d["a"] + d["b"]) / speed, abs=1.5e-3)
    resp = simulate_model(v, r, 1000.0, "passive")
    f, rr = resp.outputs["tyre_force_front"], resp.outputs["tyre_force_rear"]
    assert np.argmax(np.abs(rr)) > np.argmax(np.abs(f))


def test_full_car_on_one_track_is_the_half_car_of_axle_sums_in_time():
    full = Vehicle.default("full")
    d = full.as_dict()
    axle = {k: 2 * d[k] for k in ("muf", "mur", "ksf", "ksr", "csf", "csr", "ktf", "ktr", "ctf", "ctr")}
    half = Vehicle.from_mapping("half", {"ms": d["ms"], "Iy": d["Iy"], "a": d["a"], "b": d["b"], **axle})
    rf = simulate_model_road(full, "iso8608:C", "passive", duration=2.0, seed=1, tracks="correlated")
    rh = simulate_model_road(half, "iso8608:C", "passive", duration=2.0, seed=1)
    np.testing.assert_allclose(
        rf.outputs["body_acc"], rh.outputs["body_acc"], atol=1e-9 * np.abs(rh.outputs["body_acc"]).max()
    )
    assert np.abs(rf.outputs["roll_acc"]).max() < 1e-9 * np.abs(rf.outputs["pitch_acc"]).max()
    ri = simulate_model_road(full, "iso8608:C", "passive", duration=2.0, seed=1, tracks="independent")
    assert np.abs(ri.outputs["roll_acc"]).max() > 0.1


@pytest.mark.parametrize("model", ["quarter-seat", "half", "full"])
def test_every_controller_runs_on_every_model_and_lqr_beats_passive(model):
    v = Vehicle.default(model)
    m = {
        c: simulate_model_road(v, "iso8608:C", c, duration=3.0, seed=2).metrics()
        for c in ("passive", "skyhook", "lqr", "fuzzy")
    }
    acc = v.model.rms_outputs[0]
    assert m["lqr"][f"{acc}_rms"] < m["passive"][f"{acc}_rms"]
    assert m["skyhook"][f"{acc}_rms"] < m["passive"][f"{acc}_rms"]
    for a in v.model.actuator_names:
        assert m["passive"][f"{a}_rms_N"] == 0.0 and 0 < m["fuzzy"][f"{a}_peak_N"] <= 4000.0


def test_bad_inputs():
    v = Vehicle.default("half")
    with pytest.raises(ValueError, match=r"shape \(n >= 2, 2\)"):
        simulate_model(v, np.zeros((10, 3)), 1000.0)
    with pytest.raises(ValueError, match="controller 'pid' is unknown"):
        simulate_model(v, np.zeros((10, 2)), 1000.0, "pid")
    with pytest.raises(ValueError, match="road 'gravel' is unknown"):
        simulate_model_road(v, "gravel")
    with pytest.raises(ValueError, match="tracks must be one of"):
        simulate_model_road(Vehicle.default("full"), "bump", tracks="both")
    with pytest.raises(ValueError, match="method must be one of expm, solver"):
        simulate_model(v, np.zeros((10, 2)), 1000.0, method="rk4")
    with pytest.raises(ValueError, match="acc_input must be one of suspension, measured"):
        simulate_model(v, np.zeros((10, 2)), 1000.0, acc_input="ideal")
    with pytest.raises(ValueError, match="fs must be > 0 Hz"):
        simulate_model(v, np.zeros((10, 2)), -1.0)
