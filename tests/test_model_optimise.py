"""Optimisation of any model over any parameter subset (issue 9), against the quarter car's
own SQP (exact symbolic gradients) and a seeded GA."""

import numpy as np
import pytest

from qcar_sym.analysis.road_rms import rms
from qcar_sym.design.model_optimise import optimise_model
from qcar_sym.models.vehicle import Vehicle
from qcar_sym.paper import optimise as QO
from qcar_sym.paper import printed_rms as paper_rms

LIMITS = {"tyre_load_ratio": QO.LIMITS["a"], "suspension_travel": QO.LIMITS["b"]}


def test_quarter_model_finds_the_eq33_optimum_of_the_symbolic_sqp():
    old = QO.sqp(QO.Problem())
    new = optimise_model(
        Vehicle.default("quarter"), QO.BOUNDS, limits=LIMITS, q=paper_rms.paper_intensity(), speed=40.0
    )
    assert new.success and new.feasible
    assert new.objective_value == pytest.approx(old.objective, rel=1e-9)
    for k, v in old.x.items():
        assert new.parameters[k] == pytest.approx(v, rel=1e-9)
    assert new.parameters["ct"] == 0.0  # not varied: stays at the design given


def test_the_optimum_does_not_depend_on_the_road_intensity_until_a_limit_binds():
    a = optimise_model(
        Vehicle.default("quarter"), QO.BOUNDS, limits=LIMITS, q=paper_rms.paper_intensity(), speed=40.0
    )
    b = optimise_model(Vehicle.default("quarter"), QO.BOUNDS, limits=LIMITS, q=1e-12, speed=40.0)
    assert a.parameters == pytest.approx(b.parameters, rel=1e-9)
    assert b.objective_value == pytest.approx(
        a.objective_value * np.sqrt(1e-12 / paper_rms.paper_intensity()), rel=1e-9
    )


def test_half_car_constrained_optimum_is_feasible_and_no_sampled_feasible_design_beats_it():
    vary = {"ksf": (5e3, 4e4), "ksr": (5e3, 4e4), "csf": (500.0, 8000.0), "csr": (500.0, 8000.0)}
    limits = {"suspension_travel_front": 0.006, "suspension_travel_rear": 0.006}
    r = optimise_model(Vehicle.default("half"), vary, limits=limits, q=8e-4, speed=20.0)
    assert r.success and r.feasible
    v = Vehicle.from_mapping("half", r.parameters)
    check = rms(v, 8e-4, 20.0)  # the single-design SciPy route, independent of the batch
    assert check["body_acc"].value == pytest.approx(r.objective_value, rel=1e-9)
    assert check["suspension_travel_front"].value <= 0.006 * (1 + 1e-6)
    rng = np.random.default_rng(5)
    from qcar_sym.analysis.road_rms import rms_batch

    n = 4000
    params = {k: rng.uniform(lo, hi, n) for k, (lo, hi) in vary.items()}
    vals = rms_batch("half", params, 8e-4, 20.0, outputs=("body_acc", *limits))
    ok = np.all(vals[:, 1:] <= 0.006, axis=1)
    assert ok.sum() > 100 and vals[ok, 0].min() >= r.objective_value * (1 - 1e-9)
    ga = optimise_model(
        Vehicle.default("half"),
        vary,
        limits=limits,
        q=8e-4,
        speed=20.0,
        method="ga",
        seed=1,
        pop_size=30,
        n_gen=30,
    )
    assert ga.feasible and ga.objective_value >= r.objective_value * (1 - 1e-6)


def test_an_impossible_limit_is_reported_infeasible_with_the_least_infeasible_design():
    r = optimise_model(
        Vehicle.default("full"),
        {"ksf": (5e3, 4e4)},
        limits={"suspension_travel_fl": 1e-4},
        q=8e-4,
        speed=20.0,
        method="ga",
        pop_size=10,
        n_gen=5,
    )
    assert not r.success and not r.feasible and r.max_violation > 1 and "infeasible" in r.message
    s = optimise_model(
        Vehicle.default("full"),
        {"ksf": (5e3, 4e4)},
        limits={"suspension_travel_fl": 1e-4},
        q=8e-4,
        speed=20.0,
    )
    assert not s.success and not s.feasible


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"vary": {}}, "at least one parameter"),
        ({"vary": {"zz": (1, 2)}}, "unknown parameter 'zz'"),
        ({"vary": {"ksf": (4e4, 5e3)}}, "must be below upper bound"),
        ({"vary": {"ksf": (-1, 5e3)}}, "ksf = -1.0 is out of range"),
        ({"vary": {"ksf": (5e3, 4e4)}, "objective": "speed"}, "unknown output 'speed'"),
        ({"vary": {"ksf": (5e3, 4e4)}, "limits": {"body_acc": 0.0}}, "limit of body_acc"),
        ({"vary": {"ksf": (5e3, 4e4)}, "method": "newton"}, "method must be sqp or ga"),
    ],
)
def test_bad_inputs_name_the_field(kwargs, message):
    with pytest.raises((ValueError, KeyError), match=message):
        optimise_model(Vehicle.default("half"), q=8e-4, speed=20.0, **kwargs)


def test_tyre_damping_objective_that_is_infinite_is_refused():
    bus = Vehicle.default("quarter").replace(ct=1000.0)
    with pytest.raises(ValueError, match="no stationary RMS"):
        optimise_model(bus, {"k1": (5e3, 2e4)}, objective="tyre_load_ratio", q=8e-4, speed=20.0)


def test_quarter_sqp_exact_gradients_agree_with_central_differences_and_report_kkt():
    kw = QO.arguments(QO.Problem())
    exact = optimise_model(Vehicle.default("quarter"), **kw)
    central = optimise_model(Vehicle.default("quarter"), **kw, gradient="central")
    assert exact.method == "sqp (scaled, exact gradient)" and exact.evaluations == 10
    assert central.method == "sqp (scaled, central gradient)" and central.evaluations > 10
    for k in exact.varied:
        assert exact.parameters[k] == pytest.approx(central.parameters[k], rel=1e-6), k
    assert exact.kkt["stationarity"] < 1e-9 and central.kkt["stationarity"] < 1e-6
    assert set(exact.active) == {"m1 <= upper", "m2 >= lower", "cs >= lower", "k1 >= lower", "k2 >= lower"}
    # a bus (tyre damping) has no closed form: finite differences, chosen automatically
    bus = optimise_model(
        Vehicle.default("quarter").replace(ct=100.0), {"cs": (800, 3000)}, q=8e-4, speed=20.0
    )
    assert bus.method == "sqp (scaled, central gradient)"
    with pytest.raises(ValueError, match="no symbolic RMS gradient"):
        optimise_model(Vehicle.default("half"), {"csf": (500, 6000)}, q=8e-4, speed=20.0, gradient="exact")


def test_half_car_kkt_report_names_the_binding_limit():
    r = optimise_model(
        Vehicle.default("half"),
        {"csf": (500.0, 8000.0), "csr": (500.0, 8000.0)},
        limits={"suspension_travel_front": 0.006},
        q=8e-4,
        speed=20.0,
    )
    assert r.feasible and r.kkt["stationarity"] < 1e-4
    binding = r.constraints["suspension_travel_front"]["rms"] >= 0.006 * (1 - 1e-6)
    assert ("suspension_travel_front <= limit" in r.active) == binding
