import pytest

from qcar_sym.flc import rule_table
from qcar_sym.metrics import rms
from qcar_sym.params import QuarterCar
from qcar_sym.reproduction import FIELDS, STATUSES
from qcar_sym.reproduction import flc as R
from qcar_sym.simulate import simulate_road


def test_rows_schema_and_values():
    rows = R.rows()
    assert [r["id"] for r in rows] == ["flc-rules", "flc-eq35", "flc-universes", "flc-fig19"]
    for r in rows:
        assert tuple(r) == FIELDS and r["status"] in STATUSES and r["evidence"].startswith("notebooks/")
    assert rows[0]["ours"].startswith("17 distinct of 18") and len({x[:3] for x in rule_table()}) == 18
    # recompute the Fig. 19 numbers independently of the module's helper
    car = QuarterCar.paper()
    p = simulate_road(car, "bump", "passive").outputs["body_acc"]
    f = simulate_road(car, "bump", "fuzzy").outputs["body_acc"]
    change = 100 * (rms(f) / rms(p) - 1)
    assert f"RMS {change:+.1f} %" in rows[3]["ours"]
    assert rows[3]["status"] == ("not-reproducible" if change > 0 else "reproduced")


def test_fig19_passive_reference_by_an_independent_route():
    """The passive bump response of the rows, recomputed with scipy.signal.lsim (FOH input)."""
    import numpy as np
    from scipy.signal import lsim

    from qcar_sym.road_inputs import road_profile

    car = QuarterCar.paper()
    t, zr, _ = road_profile("bump", 10.0, 1000.0)
    m1, m2, cs, k1, k2 = car.as_tuple()
    # typed by hand from the free-body equations, input zr, output zk''
    A = np.array(
        [
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [-k1 / m1, k1 / m1, -cs / m1, cs / m1],
            [k1 / m2, -(k1 + k2) / m2, cs / m2, -cs / m2],
        ]
    )
    B = np.array([[0.0], [0.0], [0.0], [k2 / m2]])
    C = A[2:3]
    _, y, _ = lsim((A, B, C, np.zeros((1, 1))), zr, t, interp=True)
    p, _ = R.fig19_numbers()
    assert p["body_acc_rms_m_s2"] == pytest.approx(np.sqrt(np.mean(y**2)), rel=1e-3)
    assert p["body_acc_peak_m_s2"] == pytest.approx(np.max(np.abs(y)), rel=1e-3)
