"""Closed loop of any model (issue 9): the quarter model reproduces qcar_sym.simulation.simulate,
delays and tracks behave, the full car on one track is the half car of axle sums."""

import numpy as np
import pytest

from qcar_sym.models.params import QuarterCar
from qcar_sym.models.vehicle import Vehicle
from qcar_sym.simulation import simulate as S
from qcar_sym.simulation.model_simulate import road_signals, simulate_model, simulate_model_road


@pytest.mark.parametrize("controller", ["passive", "skyhook", "lqr", "fuzzy"])
@pytest.mark.parametrize("road", ["bump", "iso8608:C"])
def test_quarter_model_reproduces_todays_closed_loop(controller, road):
    old = S.simulate_road(QuarterCar.paper(), road, controller, duration=2.0, seed=4)
    new = simulate_model_road(Vehicle.default("quarter"), road, controller, duration=2.0, seed=4)
    np.testing.assert_allclose(new.u[:, 0], old.fa, rtol=0, atol=1e-9 * max(1.0, np.abs(old.fa).max()))
    for k in ("zk", "zp", "body_acc", "suspension_travel", "tyre_force", "wheel_acc"):
        np.testing.assert_allclose(
            new.outputs[k], old.outputs[k], rtol=0, atol=1e-9 * np.abs(old.outputs[k]).max()
        )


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
