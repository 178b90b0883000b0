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
