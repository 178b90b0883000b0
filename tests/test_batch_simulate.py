"""Batched closed loop (issue 12): each simulation of a batch equals the unbatched loop
(model_simulate and, for the quarter car, the loop typed by hand in tests/quarter_reference.py),
the numba engine equals the NumPy engine, and numba / dask stay unimported where unused."""

import subprocess
import sys

import numpy as np
import pytest
import quarter_reference as hand

from qcar_sym.models.vehicle import Vehicle
from qcar_sym.simulation.batch_simulate import simulate_batch, simulate_batch_roads
from qcar_sym.simulation.model_simulate import simulate_model_road

CONTROLLERS = ("passive", "skyhook", "lqr", "fuzzy")


def _designs(model):
    v = Vehicle.default(model)
    p = v.as_dict()
    first, second = v.model.parameter_names[0], v.model.parameter_names[2]
    return [v, v.replace(**{first: p[first] * 1.15}), v.replace(**{second: p[second] * 0.8 + 1.0})]


def _close(a, b):
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * max(1.0, np.abs(b).max()))


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("model", ["quarter", "quarter-seat", "half", "full"])
def test_each_simulation_of_a_batch_is_the_unbatched_loop(model, controller):
    cars, seeds = _designs(model), [3, 0, 7]
    refs = [
        simulate_model_road(v, "iso8608:C", controller, duration=1.0, seed=s)
        for v, s in zip(cars, seeds, strict=True)
    ]
    for engine in ("numpy", "numba"):
        b = simulate_batch_roads(cars, seeds, "iso8608:C", controller, duration=1.0, engine=engine)
        assert b.engine == engine and len(b) == 3
        for i, ref in enumerate(refs):
            _close(b.u[i], ref.u)
            _close(b.x[i], ref.x)
            for k, y in ref.outputs.items():
                _close(b.outputs[k][i], y)
            got, want = b.metrics(i), ref.metrics()
            assert got.keys() == want.keys()
            for k in want:
                assert got[k] == pytest.approx(want[k], rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_quarter_batch_is_the_hand_typed_loop_and_its_summary(controller):
    from qcar_sym.analysis.metrics import summary

    v = Vehicle.default("quarter")
    vehicles = [v, v.replace(cs=1100.0, k1=11000.0)]
    for road, seeds in (("bump", [0, 0]), ("iso8608:D", [5, 2])):
        b = simulate_batch_roads(vehicles, seeds, road, controller, duration=1.5)
        for i, car in enumerate(vehicles):
            p = car.as_dict()
            old = hand.closed_loop(p, b.r[i, :, 0], 1000.0, controller)
            _close(b.u[i, :, 0], old["fa"])
            for k in ("body_acc", "suspension_travel", "tyre_force", "zk", "zp"):
                _close(b.outputs[k][i], old[k])
            load = old["tyre_force"] / ((p["m1"] + p["m2"]) * hand.G)
            got = b.summary(i)
            want = summary(old["body_acc"], old["suspension_travel"], load, old["fa"], 1000.0)
            assert got.keys() == want.keys()
            for k, v in want.items():
                assert got[k] == (v if isinstance(v, str) else pytest.approx(v, rel=1e-9))


def test_numba_engine_equals_numpy_engine_on_a_tuned_flc():
    cars = _designs("quarter")
    r = np.random.default_rng(5).normal(0.0, 0.01, (3, 800, 1)).cumsum(axis=1) * 0.1
    opts = dict(input_gains=(0.7, 1.4, 2.0), output_gain=0.8, n_grid=61, missing_rule=None)
    a = simulate_batch(cars, r, 1000.0, "fuzzy", engine="numpy", **opts)
    b = simulate_batch(cars, r, 1000.0, "fuzzy", engine="numba", **opts)
    assert b.engine == "numba" and np.abs(a.u).max() > 100.0
    _close(b.u, a.u)
    _close(b.x, a.x)


def test_exact_centroid_runs_on_numpy_and_is_refused_by_numba():
    cars = _designs("quarter")[:2]
    r = np.zeros((2, 300, 1))
    r[:, 20:, 0] = 0.02
    b = simulate_batch(cars, r, 1000.0, "fuzzy", defuzz="exact")
    assert b.engine == "numpy" and np.abs(b.u).max() > 0
    with pytest.raises(ValueError, match="engine 'numba' runs the grid centroid only"):
        simulate_batch(cars, r, 1000.0, "fuzzy", engine="numba", defuzz="exact")


def test_bad_inputs():
    cars = _designs("half")
    with pytest.raises(ValueError, match=r"shape \(3, n >= 2, 2\)"):
        simulate_batch(cars, np.zeros((3, 10, 1)), 1000.0)
    with pytest.raises(ValueError, match="one model"):
        simulate_batch([cars[0], Vehicle.default("quarter")], np.zeros((2, 10, 2)), 1000.0)
    with pytest.raises(ValueError, match="controller 'pid' is unknown"):
        simulate_batch(cars, np.zeros((3, 10, 2)), 1000.0, "pid")
    with pytest.raises(ValueError, match="engine must be one of auto, numpy, numba"):
        simulate_batch(cars, np.zeros((3, 10, 2)), 1000.0, engine="gpu")
    with pytest.raises(ValueError, match="one seed per vehicle"):
        simulate_batch_roads(cars, [0], "bump")
    with pytest.raises(ValueError, match="summary metrics are the quarter car's"):
        simulate_batch(cars, np.zeros((3, 10, 2)), 1000.0).summary(0)


def test_numba_and_dask_are_imported_only_where_used():
    code = (
        "import sys, numpy as np\n"
        "import qcar_sym.cli, qcar_sym.simulation.sweep\n"
        "from qcar_sym.simulation.batch_simulate import simulate_batch\n"
        "from qcar_sym.models.vehicle import Vehicle\n"
        "from qcar_sym.cli import build_parser\n"
        "build_parser()\n"
        "simulate_batch([Vehicle.default('quarter')], np.zeros((1, 50, 1)), 1000.0, 'fuzzy', engine='numpy')\n"
        "bad = [m for m in ('numba', 'dask', 'distributed') if m in sys.modules]\n"
        "assert not bad, bad\n"
        "simulate_batch([Vehicle.default('quarter')], np.zeros((1, 50, 1)), 1000.0, 'fuzzy', engine='numba')\n"
        "assert 'numba' in sys.modules and 'distributed' not in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize("module", ["qcar_sym.simulation.batch_simulate", "qcar_sym.simulation.sweep"])
def test_doctests(module):
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0
