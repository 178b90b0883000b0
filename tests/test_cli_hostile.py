"""Regression tests of the hostile-input table of issue 13, one (or more) per row."""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import error_of

from qcar_sym.errors import InputError
from qcar_sym.models.symbols import PARAMETERS
from qcar_sym.paper import optimise as O


def one_line(code, out, err, message, exit_code=2):
    assert code == exit_code, err
    assert out == "", out
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    assert message in err, err


def test_input_error_is_a_value_error_raised_by_validation():
    from qcar_sym import QuarterCar

    assert issubclass(InputError, ValueError)
    with pytest.raises(InputError, match="m1 = -1.0 is out of range"):
        QuarterCar(m1=-1, m2=33, cs=1600, k1=9000, k2=2e5)


def test_cli_does_not_disguise_a_bug_as_bad_input(monkeypatch, capsys):
    # a ValueError/KeyError that is not an InputError is a bug: it must propagate (traceback)
    from qcar_sym.analysis import summary

    def broken(car):
        raise KeyError("a bug")

    monkeypatch.setattr(summary, "analyse", broken)
    with pytest.raises(KeyError, match="a bug"):
        error_of(["analyse", "--json"], capsys)

    def broken_value(car):
        raise ValueError("another bug")

    monkeypatch.setattr(summary, "analyse", broken_value)
    with pytest.raises(ValueError, match="another bug"):
        error_of(["analyse", "--json"], capsys)


# --- row 1: GA with the printed constraints -------------------------------------------------


def test_row01_ga_infeasible_prints_least_infeasible_design_and_exits_1(capsys):
    code, out, err = error_of(
        [
            "optimise",
            "--method",
            "ga",
            "--constraints",
            "paper",
            "--pop-size",
            "30",
            "--generations",
            "40",
            "--json",
        ],
        capsys,
    )
    assert code == 1 and "Traceback" not in err
    assert "INFEASIBLE" in err and len(err.strip().splitlines()) == 1
    res = json.loads(out)
    assert res["feasible"] is False and res["success"] is False
    pr = O.Problem(constraints="paper")
    x = np.array([res["x"][n] for n in PARAMETERS])
    assert np.all(x >= pr.lower) and np.all(x <= pr.upper)
    # least infeasible: no better than 20000 random designs of the box
    z = pr.lower + np.random.default_rng(0).uniform(size=(20000, 5)) * (pr.upper - pr.lower)
    _, c, _, _ = pr.evaluate(z)
    assert max(res["constraints"].values()) <= c.max(axis=1).min()


# --- row 2: the SQP optimum does not depend on R V -----------------------------------------


@pytest.mark.parametrize(
    "flags", [["--speed", "1e-6"], ["--road-coefficient", "1e-12"], ["--road-coefficient", "1e-300"]]
)
@pytest.mark.parametrize("objective", ["exact", "paper"])
def test_row02_sqp_optimum_independent_of_road_intensity(flags, objective, capsys):
    ref = O.sqp(O.Problem(objective=objective))
    code, out, err = error_of(
        ["optimise", "--method", "sqp", "--objective", objective, "--json", *flags], capsys
    )
    assert code == 0, err
    res = json.loads(out)
    assert res["success"] is True and res["feasible"] is True
    for n in PARAMETERS:
        assert res["x"][n] == pytest.approx(ref.x[n], rel=1e-6), n
    assert res["kkt"]["stationarity"] < 1e-5


def test_row02_unnormalised_objective_would_fail():
    # the effect the normalisation removes: SLSQP's absolute ftol stops at once on a tiny objective
    from scipy.optimize import minimize

    pr = O.Problem(q=1e-300)
    lo, hi = pr.lower, pr.upper
    z0 = np.full(5, 0.5)
    res = minimize(
        lambda z: float(pr.evaluate(lo + (hi - lo) * z)[0]),
        z0,
        jac=lambda z: pr.evaluate(lo + (hi - lo) * z)[2] * (hi - lo),
        method="SLSQP",
        bounds=[(0, 1)] * 5,
        options={"ftol": 1e-12},
    )
    assert np.allclose(res.x, z0)  # never left the box centre
    assert not np.allclose(O.sqp(pr).x["k1"], 0.5 * (lo[3] + hi[3]))


# --- row 3: a parameter file that never ends ----------------------------------------------


def test_row03_params_file_size_cap(tmp_path, capsys):
    from qcar_sym.models.params import MAX_FILE_BYTES

    big = tmp_path / "big.json"
    with open(big, "wb") as fh:
        fh.truncate(MAX_FILE_BYTES + 1)  # sparse: no disk used
    one_line(*error_of(["analyse", "--json", "--params", str(big)], capsys), "is too large: must be <=")
    if os.path.exists("/dev/zero"):
        one_line(*error_of(["analyse", "--json", "--params", "/dev/zero"], capsys), "is too large")


# --- row 4: a window without road content -------------------------------------------------


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--road", "bump", "--duration", "0.3"], "the bump starts at 0.5 s"),
        (["--road", "step", "--duration", "0.3"], "the step comes at 0.5 s"),
        (["--road", "iso8608:C", "--duration", "0.01"], "ISO 8608 band is 0.22-56.6 Hz"),
        (["--road", "bump", "--speed", "1e300"], "lasts 2 m / V = 2e-300 s"),
        (["--road", "iso8608:C", "--speed", "1e300", "--duration", "1"], "the road is flat"),
    ],
)
def test_row04_flat_road_window_is_an_error(args, message, capsys, tmp_path):
    plot = tmp_path / "p.png"
    code, out, err = error_of(["simulate", *args, "--json", "--plot", str(plot)], capsys)
    one_line(code, out, err, message)
    assert "the road is flat (zr = 0) in the simulated window" in err
    assert not plot.exists()


def test_row04_help_documents_the_rule(capsys):
    code, out, _ = error_of(["simulate", "--help"], capsys)
    assert code == 0 and "road stays flat" in " ".join(out.split())


def test_row04_window_with_content_still_runs(capsys):
    code, out, err = error_of(["simulate", "--road", "bump", "--duration", "0.6", "--json"], capsys)
    assert code == 0, err
    assert json.loads(out)["metrics"]["body_acc_peak_m_s2"] > 0


# --- row 5: infeasible problem, text and JSON alike ---------------------------------------


def test_row05_infeasible_text_and_json_exit_1(capsys):
    argv = ["optimise", "--method", "sqp", "--objective", "paper", "--constraints", "paper"]
    code, out, err = error_of(argv, capsys)
    assert code == 1 and "Traceback" not in err
    assert "INFEASIBLE" in out.splitlines()[-1]
    code, out, err = error_of([*argv, "--json"], capsys)
    assert code == 1 and "INFEASIBLE" in err
    assert json.loads(out)["feasible"] is False


# --- row 6: analyse text mode checks the road flags ---------------------------------------


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--road", "iso8608:Z"], "road class 'Z' is unknown"),
        (["--road", "iso8608:C", "--road-coefficient", "1e-6"], "give either --road or --road-coefficient"),
        (["--road", "iso8608:C", "--cs", "0"], "an RMS needs damping"),
    ],
)
@pytest.mark.parametrize("json_flag", [[], ["--json"]])
def test_row06_analyse_text_and_json_refuse_the_same(args, message, json_flag, capsys):
    one_line(*error_of(["analyse", *json_flag, *args], capsys), message)


def test_row06_analyse_text_prints_the_rms_it_was_asked_for(capsys):
    code, out, _ = error_of(["analyse", "--road", "iso8608:C", "--speed", "20"], capsys)
    assert code == 0
    code, js, _ = error_of(["analyse", "--json", "--road", "iso8608:C", "--speed", "20"], capsys)
    acc = json.loads(js)["rms"]["exact"]["body_acc_m_s2"]
    assert f"body_acc_m_s2 {acc:.6g}" in out


# --- row 7: an empty parameter-file name ---------------------------------------------------


def test_row07_empty_params_name(capsys):
    one_line(
        *error_of(["analyse", "--json", "--params", ""], capsys), "--params: parameter file name is empty"
    )


# --- row 8: negative non-integers as flag values ------------------------------------------


@pytest.mark.parametrize("value", ["-inf", "-1e5", "-.5", "-Infinity"])
def test_row08_negative_values_get_the_range_message(value, capsys):
    one_line(*error_of(["analyse", "--json", "--m1", value], capsys), "is out of range")
    one_line(*error_of(["analyse", "--json", f"--m1={value}"], capsys), "m1 must be > 0 kg")


# --- row 9: beyond what the model can evaluate ---------------------------------------------


@pytest.mark.parametrize(
    ("cmd", "flags", "field"),
    [
        (["analyse", "--json"], ["--m1", "1e-300"], "m1 = 1e-300 kg"),
        (["report"], ["--k2", "1e300"], "k2 = 1e+300 N/m"),
        (["simulate", "--road", "bump", "--json"], ["--m1", "1e-300"], "m1 = 1e-300 kg"),
        (["simulate", "--road", "bump", "--json", "--duration", "1"], ["--k2", "1e300"], "k2 = 1e+300 N/m"),
        (["analyse", "--json"], ["--cs", "1e-300"], "cs = 1e-300 N s/m"),
        (["analyse", "--road", "iso8608:C"], ["--cs", "1e-300"], "cs = 1e-300 N s/m"),
        (
            ["simulate", "--road", "bump", "--controller", "lqr", "--duration", "1"],
            ["--m1", "1e300"],
            "m1 = 1e+300 kg",
        ),
    ],
)
def test_row09_extreme_parameters_name_the_field(cmd, flags, field, capsys):
    code, out, err = error_of([*cmd, *flags], capsys)
    one_line(code, out, err, field)
    assert "outside the range the model can evaluate" in err


@pytest.mark.parametrize("value", ["1e300", "1e-300"])
def test_row09_road_intensity_beyond_floating_point_names_the_flags(value, capsys):
    one_line(
        *error_of(["optimise", "--method", "sqp", "--speed", value, "--road-coefficient", value], capsys),
        f"--road-coefficient {float(value):g} and --speed {float(value):g} give q = pi R V",
    )


def test_row04_negligible_road_counts_as_flat(capsys):
    one_line(*error_of(["simulate", "--road", "bump", "--speed", "1e-300"], capsys), "max |zr| = 7.46e-301 m")


def test_row09_huge_integer_in_params_file(tmp_path, capsys):
    f = tmp_path / "car.json"
    f.write_text('{"m1": ' + "9" * 5000 + ', "m2": 33, "cs": 1600, "k1": 9000, "k2": 200000}')
    code, out, err = error_of(["analyse", "--json", "--params", str(f)], capsys)
    one_line(code, out, err, "m1 = inf is out of range (beyond the floating-point range")
    assert "set_int_max_str_digits" not in err


# --- row 10: Ctrl-C ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("target", "argv"),
    [
        ("qcar_sym.simulation.model_simulate.simulate_model", ["simulate", "--road", "bump"]),
        ("qcar_sym.paper.reproduction.report.rows_in_paper_order", ["reproduce"]),
        ("qcar_sym.paper.optimise.sqp", ["optimise", "--method", "sqp"]),
    ],
)
def test_row10_ctrl_c_is_one_line_exit_130(target, argv, monkeypatch, capsys, tmp_path):
    import importlib

    mod, name = target.rsplit(".", 1)

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(importlib.import_module(mod), name, interrupted)
    monkeypatch.chdir(tmp_path)
    one_line(*error_of(argv, capsys), "qcar_sym: interrupted", exit_code=130)
    assert list(tmp_path.iterdir()) == []


def _wait_until_running(p, lib="scipy/linalg", limit=60.0):
    """Return once the command is past start-up, inside its work (it has loaded SciPy's
    linear algebra, which building the parser does not), plus a moment; without /proc the
    old fixed 4 s wait."""
    maps = Path(f"/proc/{p.pid}/maps")
    if not maps.exists():
        time.sleep(4.0)
        return
    end = time.monotonic() + limit
    while time.monotonic() < end and p.poll() is None:
        try:
            if lib in maps.read_text():
                break
        except OSError:
            pass
        time.sleep(0.05)
    time.sleep(0.3)


SIGINT_ARGS = ["simulate", "--road", "iso8608:C", "--duration", "900", "--controller", "fuzzy", "--json"]


def test_row10_real_sigint_in_a_subprocess(tmp_path):
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    p = subprocess.Popen(
        # the fuzzy loop steps in Python: 900 s of road take far longer than the wait below
        # (the passive car's exact ZOH stepping can finish first with a warm kernel cache)
        [sys.executable, "-m", "qcar_sym", *SIGINT_ARGS],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        cwd=tmp_path,
        # a shell's background job inherits SIGINT ignored, and Python then installs no
        # KeyboardInterrupt handler: give the child the default disposition, as a terminal would
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    _wait_until_running(p)
    assert p.poll() is None, "the command ended before it could be interrupted"
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert err.strip() == "qcar_sym: interrupted" and out == ""


# --- row 11: one rule for the case of names ------------------------------------------------


def test_row11_names_are_case_insensitive(capsys):
    pairs = [
        (["simulate", "--road", "BUMP", "--controller", "FUZZY", "--duration", "1", "--json"],
         ["simulate", "--road", "bump", "--controller", "fuzzy", "--duration", "1", "--json"]),
        (["simulate", "--road", "ISO8608:c", "--controller", "Lqr", "--duration", "1", "--json"],
         ["simulate", "--road", "iso8608:C", "--controller", "lqr", "--duration", "1", "--json"]),
        (["optimise", "--method", "SQP", "--objective", "Paper", "--constraints", "EXACT", "--json"],
         ["optimise", "--method", "sqp", "--objective", "paper", "--constraints", "exact", "--json"]),
        (["analyse", "--json", "--road", "ISO8608:c"], ["analyse", "--json", "--road", "iso8608:C"]),
    ]  # fmt: skip
    for upper, lower in pairs:
        c1, o1, e1 = error_of(upper, capsys)
        c2, o2, e2 = error_of(lower, capsys)
        assert c1 == c2 == 0, (e1, e2)
        a, b = json.loads(o1), json.loads(o2)
        if upper[0] == "analyse":
            assert a["rms"] == b["rms"]
        else:
            assert a.get("metrics", a.get("x")) == b.get("metrics", b.get("x"))


def test_row11_unknown_names_list_the_allowed_ones(capsys):
    one_line(
        *error_of(["simulate", "--road", "bump", "--controller", "PID"], capsys),
        "--controller 'pid' is unknown: --controller must be one of passive, fuzzy, skyhook, lqr",
    )
    one_line(
        *error_of(["optimise", "--method", "BFGS"], capsys), "--method must be one of sqp, ga (any case)"
    )


# --- row 12: ranges in --help ----------------------------------------------------------------


@pytest.mark.parametrize("cmd", ["report", "analyse", "simulate"])
def test_row12_help_states_the_parameter_ranges(cmd, capsys):
    from qcar_sym.models.params import range_text

    code, out, _ = error_of([cmd, "--help"], capsys)
    assert code == 0
    flat = " ".join(out.split())
    for n in PARAMETERS:
        assert f"--{n} {n.upper()}" in flat
        assert range_text(n).replace(", finite", "") in flat, n


# --- row 13: a command's flag before the command ------------------------------------------


@pytest.mark.parametrize(
    ("argv", "hint"),
    [
        (["--m1", "5"], "put it after the command, e.g. 'python -m qcar_sym report --m1 5'"),
        (["--json", "analyse"], "e.g. 'python -m qcar_sym analyse --json' (commands taking --json: "),
        (["--road=bump"], "--road is an option of a command"),
    ],
)
def test_row13_flag_before_the_command_gets_a_hint(argv, hint, capsys):
    one_line(*error_of(argv, capsys), hint)


def test_row13_top_level_flags_still_work(capsys):
    code, out, _ = error_of(["--version"], capsys)
    assert code == 0 and out.startswith("qcar_sym ")
    code, out, _ = error_of(["--help"], capsys)
    assert code == 0 and "Options of a command go after it" in " ".join(out.split())
    one_line(*error_of(["--bogus"], capsys), "unrecognized arguments")


# --- row 14: GA defaults said where they are used -----------------------------------------


def test_row14_ga_defaults_and_the_reproduction_settings_are_stated(capsys):
    from pathlib import Path

    code, out, _ = error_of(["optimise", "--help"], capsys)
    flat = " ".join(out.split())
    assert "defaults to population 40 x 60 generations" in flat
    assert "30 x 40" in flat
    readme = " ".join((Path(__file__).resolve().parent.parent / "README.md").read_text().split())
    assert "population 40 x 60 generations" in readme and "30 x 40" in readme


# --- row 15: unit-suffixed names in optimise JSON ------------------------------------------


def test_row15_optimise_json_has_the_analyse_names_and_keeps_the_old(capsys):
    code, out, _ = error_of(["optimise", "--method", "sqp", "--json"], capsys)
    res = json.loads(out)
    assert code == 0
    old = {"body_acc", "suspension_travel", "tyre_load_ratio"}
    assert old | {"body_acc_m_s2", "suspension_travel_m"} <= set(res["rms"])
    assert res["rms"]["body_acc_m_s2"] == res["rms"]["body_acc"]
    assert res["rms"]["suspension_travel_m"] == res["rms"]["suspension_travel"]
    assert res["objective_m_s2"] == res["objective"] and res["parameters"] == res["x"]
    code, js, _ = error_of(["analyse", "--json"], capsys)
    car = O.Problem().rms([res["x"][n] for n in PARAMETERS])
    assert math.isclose(res["rms"]["body_acc_m_s2"], car["body_acc"])
    assert set(json.loads(js)["rms"]["exact"]) == {"body_acc_m_s2", "suspension_travel_m", "tyre_load_ratio"}
