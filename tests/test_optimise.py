"""Eq. 32-33 optimisation: the optimum checked by hand (monotonicity), KKT, GA, CLI."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from qcar_sym.cli import main
from qcar_sym.paper import optimise as O


@pytest.fixture(scope="module")
def exact():
    return O.Problem()


def test_exact_optimum_is_the_vertex_found_by_hand(exact):
    # var/q = k2 cs/(2 m1^2) + (m1+m2) k1^2/(2 cs m1^2): increasing in m2, k1, k2, decreasing in m1;
    # in cs minimal at cs* = k1 sqrt((m1+m2)/k2) = 290 N s/m < 1580: every variable sits on a bound
    cs_star = 8500 * math.sqrt(232 / 2e5)
    assert cs_star < 1580
    r = O.sqp(exact)
    np.testing.assert_allclose(list(r.x.values()), [200, 32, 1580, 8500, 2e5], rtol=1e-9)
    by_hand = math.sqrt(exact.q * (2e5 * 1580 / (2 * 200**2) + 232 * 8500**2 / (2 * 1580 * 200**2)))
    assert r.objective == pytest.approx(by_hand, rel=1e-12)
    assert r.success and r.kkt["stationarity"] < 1e-8
    assert len(r.active) == 5 and all(v >= 0 for v in r.kkt["multipliers"].values())
    assert all(v < 0 for v in r.constraints.values())  # constraints inactive
    assert r.history[0] > r.history[-1] == pytest.approx(r.objective)


def test_paper_objective_interior_k1_by_hand():
    # d/dk1 of eq. 29's bracket = 0: k1^(5/2) = k2 cs^2 m1^(1/2) / (4 (m1 + m2)) at the other bounds
    k1 = (2e5 * 1580**2 * math.sqrt(200) / (4 * 232)) ** 0.4
    r = O.sqp(O.Problem(objective="paper"))
    assert r.x["k1"] == pytest.approx(k1, rel=1e-6)
    assert r.x["m1"] == pytest.approx(200) and r.x["cs"] == pytest.approx(1580)


def test_unscaled_slsqp_with_finite_differences_stops_at_a_wrong_point():
    p = O.Problem(objective="paper")
    best = O.sqp(p).objective
    x0 = p.lower + 0.75 * (p.upper - p.lower)
    bad = O.sqp(p, x0=x0, scaled=False, gradient="fd")
    good = O.sqp(p, x0=x0, scaled=True, gradient="fd")
    assert bad.success  # SLSQP reports success ...
    assert bad.objective > best * (1 + 1e-3)  # ... at a point that is not the optimum
    assert bad.kkt["stationarity"] > 1e-2
    assert good.objective == pytest.approx(best, rel=1e-7)


def test_printed_constraints_are_infeasible_everywhere():
    p = O.Problem(objective="paper", constraints="paper")
    rng = np.random.default_rng(0)
    x = p.lower + rng.uniform(size=(20000, 5)) * (p.upper - p.lower)
    _, c, _, _ = p.evaluate(x)
    assert np.all(c[:, 0] > 0)  # eq. 31 as printed > a = 0.5 at every sampled design
    assert not O.sqp(p).success


def test_ga_is_seeded_and_reaches_the_sqp_optimum(exact):
    a = O.ga(exact, seed=4, pop_size=30, n_gen=40)
    b = O.ga(exact, seed=4, pop_size=30, n_gen=40)
    assert a.x == b.x and a.history == b.history
    assert len(a.history) == 40 and a.nfev == 30 * 40
    assert np.all(np.diff(a.history) <= 0)
    assert a.objective == pytest.approx(O.sqp(exact).objective, rel=1e-3)  # GA: within 0.1 %


def test_gradients_exact_vs_fd_same_optimum(exact):
    e, f = O.sqp(exact, gradient="exact"), O.sqp(exact, gradient="fd")
    np.testing.assert_allclose(list(e.x.values()), list(f.x.values()), rtol=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"objective": "nonsense"}, "objective = 'nonsense' is unknown"),
        ({"q": -1.0}, "q = -1.0 is out of range"),
        ({"bounds": {"m1": (1, 2)}}, "bounds must give"),
    ],
)
def test_bad_problem(kwargs, message):
    with pytest.raises(ValueError, match=message):
        O.Problem(**kwargs)


def test_cli_optimise_json(capsys):
    assert main(["optimise", "--method", "sqp", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["x"]["k1"] == pytest.approx(8500) and out["history_length"] == out["nit"] + 1
    assert (
        main(
            ["optimise", "--method", "ga", "--seed", "2", "--generations", "5", "--pop-size", "10", "--json"]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert out["history_length"] == 5 and out["nfev"] == 50


def test_cli_analyse_rms(capsys):
    assert main(["analyse", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["rms"]) == {"exact", "paper", "infinite", "tracks"}
    for variant in ("exact", "paper"):
        assert set(out["rms"][variant]) == {"body_acc_m_s2", "suspension_travel_m", "tyre_load_ratio"}
    assert out["rms"]["infinite"] == {}
    q = math.pi * 6.5e-6 * 40
    assert out["rms"]["exact"]["suspension_travel_m"] == pytest.approx(math.sqrt(q * 233 / 3200))
    assert main(["analyse", "--json", "--road", "iso8608:C", "--speed", "20"]) == 0
    out = json.loads(capsys.readouterr().out)
    q = 2 * math.pi**2 * 0.01 * 256e-6 * 20
    assert out["rms"]["exact"]["suspension_travel_m"] == pytest.approx(math.sqrt(q * 233 / 3200))


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["analyse", "--json", "--speed", "0"], "speed = 0.0 is out of range"),
        (["analyse", "--json", "--road", "iso8608:Z"], "road class 'Z' is unknown"),
        (["analyse", "--json", "--cs", "0", "--road", "iso8608:A"], "cs = 0 is out of range"),
        (["analyse", "--json", "--road-coefficient", "nan"], "road coefficient R = nan is out of range"),
        (["optimise", "--method", "bfgs"], "--method 'bfgs' is unknown: --method must be one of sqp, ga"),
        (["optimise", "--method", "ga", "--generations", "0"], "n_gen = 0 is out of range"),
    ],
)
def test_cli_errors_one_line_exit_2(args, message):
    p = subprocess.run([sys.executable, "-m", "qcar_sym", *args], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and p.stdout == ""
    assert len(p.stderr.strip().splitlines()) == 1 and message in p.stderr


@pytest.mark.parametrize("cmd", ["analyse", "optimise"])
def test_help_ends_with_example(cmd, capsys):
    with pytest.raises(SystemExit):
        main([cmd, "--help"])
    assert capsys.readouterr().out.strip().splitlines()[-1].startswith(f"example: python -m qcar_sym {cmd}")


def test_infeasible_result_is_not_reported_active_or_stationary(capsys):
    # eq. 31 as printed: the tyre constraint is violated by +3.82 (382 % above a) at SLSQP's stop
    r = O.sqp(O.Problem(objective="paper", constraints="paper"))
    c = r.constraints["tyre_load_ratio/a - 1"]
    assert c > 3 and not r.feasible and not r.success
    assert "tyre_load_ratio <= a" not in r.active  # violated, not active
    assert r.kkt["max_violation"] == pytest.approx(c)
    assert main(["optimise", "--method", "sqp", "--constraints", "paper", "--json"]) == 1  # INFEASIBLE
    out = json.loads(capsys.readouterr().out)
    assert out["feasible"] is False and out["kkt"]["max_violation"] == pytest.approx(c)
    assert out["success"] is False and "tyre_load_ratio <= a" not in out["active"]


def test_feasible_result_reports_zero_violation(exact):
    r = O.sqp(exact)
    assert r.feasible and r.kkt["max_violation"] == 0.0
