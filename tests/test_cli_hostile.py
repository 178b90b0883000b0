"""Regression tests of the hostile-input table of issue 13, one (or more) per row."""

import contextlib
import json
import math
import os
import signal
import subprocess
import sys
import threading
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
    from qcar_sym.analysis import model_summary as summary

    def broken(vehicle, *args):
        raise KeyError("a bug")

    monkeypatch.setattr(summary, "analyse_model", broken)
    with pytest.raises(KeyError, match="a bug"):
        error_of(["analyse", "--json"], capsys)

    def broken_value(vehicle, *args):
        raise ValueError("another bug")

    monkeypatch.setattr(summary, "analyse_model", broken_value)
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
    assert max(res["constraint_margins"].values()) <= c.max(axis=1).min()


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
    from qcar_sym.models.vehicle import MAX_PARAMS_BYTES  # the one reader of --params (issue 21 C2)

    big = tmp_path / "big.json"
    with open(big, "wb") as fh:
        fh.truncate(MAX_PARAMS_BYTES + 1)  # sparse: no disk used
    one_line(
        *error_of(["analyse", "--json", "--params", str(big)], capsys),
        f"is larger than {MAX_PARAMS_BYTES} bytes",
    )
    if os.path.exists("/dev/zero"):
        # a device is refused before a byte is read (issue 21, H2)
        one_line(
            *error_of(["analyse", "--json", "--params", "/dev/zero"], capsys),
            "--params: cannot read parameter file /dev/zero: it is a character device, not a regular file",
        )


# --- row 4: a window without road content -------------------------------------------------


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--road", "bump", "--duration", "0.3"], "the bump starts at 0.5 s"),
        (["--road", "step", "--duration", "0.3"], "the step comes at 0.5 s"),
        (["--road", "iso8608:C", "--duration", "0.01"], "ISO 8608 band is 0.22-56.6 Hz"),
        (["--road", "bump", "--speed", "1e300"], "lasts 2 m / V = 2e-300 s"),
        (["--road", "iso8608:C", "--speed", "1e300", "--duration", "1"], "--speed must be < 4.545e+04 m/s"),
    ],
)
def test_row04_flat_road_window_is_an_error(args, message, capsys, tmp_path):
    plot = tmp_path / "p.png"
    code, out, err = error_of(["simulate", *args, "--json", "--plot", str(plot)], capsys)
    one_line(code, out, err, message)
    # a band wholly above fs/2 is a --speed range error (issue 21 U6); the others a flat window
    assert "the road is flat (zr = 0) in the simulated window" in err or "--speed = 1e+300" in err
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
    row = next(line.split() for line in out.splitlines() if line.split()[:1] == ["body_acc_m_s2"])
    assert row[1] == f"{acc:.6g}"  # the exact column of the RMS table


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
    # the LQR's Riccati refusal (issue 21 T3) names the field by its distance from the default
    assert "outside the range the model can evaluate" in err or "decades from its default" in err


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
    one_line(code, out, err, "m1 = inf is out of range")  # the model's range check (any subset of names)
    assert "finite" in err
    assert "set_int_max_str_digits" not in err


# --- row 10: Ctrl-C ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("target", "argv"),
    [
        ("qcar_sym.simulation.model_simulate.simulate_model", ["simulate", "--road", "bump"]),
        ("qcar_sym.paper.reproduction.report.rows_in_paper_order", ["reproduce"]),
        ("qcar_sym.design.model_optimise.optimise_model", ["optimise", "--method", "sqp"]),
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


def _this_checkout_first() -> dict:
    """The environment of a child ``python -m qcar_sym`` run from another folder: this
    checkout's package first (an installed qcar_sym, e.g. an editable install of another
    checkout, would otherwise be the one tested)."""
    root = str(Path(__file__).resolve().parent.parent)
    path = os.pathsep.join(p for p in (root, os.environ.get("PYTHONPATH", "")) if p)
    return {**os.environ, "PYTHONHASHSEED": "0", "PYTHONPATH": path}


def test_row10_real_sigint_in_a_subprocess(tmp_path):
    env = _this_checkout_first()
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
    # the whole story on failure (it failed once under load with the cause unrecorded)
    assert (p.returncode, err.strip(), out) == (130, "qcar_sym: interrupted", ""), (p.returncode, err, out)


_KI_IN_EVAL = """
import runpy, sys
from qcar_sym.analysis import model_summary

def analyse(*args, **kwargs):  # a Ctrl-C that arrives while code runs from a string (SymPy's sympify)
    eval("__import__('os').kill(__import__('os').getpid(), __import__('signal').SIGINT)"
         " or __import__('time').sleep(60)")

model_summary.analyse_model = analyse
sys.argv = ["qcar_sym", "analyse", "--json"]
runpy.run_module("qcar_sym", run_name="__main__", alter_sys=True)
"""


def test_row10_a_ctrl_c_inside_eval_still_exits_130(tmp_path):
    """Why the real-SIGINT test failed under load (issue 21): with a cold cache the
    signal came while SymPy ran ``eval`` of a string; CPython then marks the interrupt
    unhandled and ``python -m`` re-raises SIGINT at exit (-2) although main caught it.
    Deterministic: the interrupt is raised inside ``eval`` here, every time."""
    (tmp_path / "ki_in_eval.py").write_text(_KI_IN_EVAL)
    p = subprocess.run(
        [sys.executable, "-m", "ki_in_eval"],
        capture_output=True,
        text=True,
        env=_this_checkout_first(),
        cwd=tmp_path,
        timeout=120,  # a guard only
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert p.returncode == 130, (p.returncode, p.stderr)
    assert p.stderr.strip() == "qcar_sym: interrupted" and p.stdout == ""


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
    reference = (Path(__file__).resolve().parent.parent / "docs" / "reference.md").read_text()
    reference = " ".join(reference.split())  # the reference page of the README and the book
    assert "population 40 x 60 generations" in reference and "30 x 40" in reference


# --- row 15: unit-suffixed names in optimise JSON ------------------------------------------


def test_row15_optimise_json_has_the_analyse_names_and_keeps_the_old(capsys):
    code, out, _ = error_of(["optimise", "--method", "sqp", "--json"], capsys)
    res = json.loads(out)
    assert code == 0
    old = {"body_acc", "suspension_travel", "tyre_load_ratio"}
    assert old | {"body_acc_m_s2", "suspension_travel_m"} <= set(res["rms"])
    assert res["rms"]["body_acc_m_s2"] == res["rms"]["body_acc"]
    assert res["rms"]["suspension_travel_m"] == res["rms"]["suspension_travel"]
    assert res["objective_m_s2"] == res["objective"] == res["objective_value"]
    assert {n: res["parameters"][n] for n in res["x"]} == res["x"] and res["parameters"]["ct"] == 0.0
    code, js, _ = error_of(["analyse", "--json"], capsys)
    car = O.Problem().rms([res["x"][n] for n in PARAMETERS])
    assert math.isclose(res["rms"]["body_acc_m_s2"], car["body_acc"])
    assert set(json.loads(js)["rms"]["exact"]) == {"body_acc_m_s2", "suspension_travel_m", "tyre_load_ratio"}


# --- issue 21 ------------------------------------------------------------------------------
# T1, T2: parameters too small for floating point (subnormal) are refused, naming the flag


@pytest.mark.parametrize("cmd", [["analyse", "--json"], ["report"], ["simulate", "--road", "bump"]])
@pytest.mark.parametrize("name", PARAMETERS)
def test_issue21_T1_subnormal_parameter_flag_is_one_line_naming_the_flag(cmd, name, capsys):
    from qcar_sym.models.symbols import info

    allowed = f"0 or >= 1e-300 {info(name).unit}" if name == "cs" else f">= 1e-300 {info(name).unit}"
    for value in ("5e-324", "2.2e-308", "1e-301"):
        code, out, err = error_of([*cmd, f"--{name}", value], capsys)
        one_line(code, out, err, f"argument --{name}: {name} = {float(value)!r} is out of range")
        assert f"{name} must be {allowed}, finite" in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["analyse", "--param", "m1=5e-324"],
            "--param: m1 = 5e-324 is out of range: m1 must be >= 1e-300 kg",
        ),
        (
            ["analyse", "--json", "--param", "cs=1e-310"],
            "--param: cs = 1e-310 is out of range: cs must be 0 or",
        ),
        (["analyse", "--model", "half", "--param", "ms=5e-324"], "--param: ms = 5e-324 is out of range"),
        (["simulate", "--road", "bump", "--param", "k2=5e-324"], "--param: k2 = 5e-324 is out of range"),
        (["analyse", "--ct", "5e-324"], "--ct: ct = 5e-324 is out of range: ct must be 0 or >= 1e-300"),
    ],
)
def test_issue21_T2_subnormal_param_is_one_line_naming_the_flag(argv, message, capsys):
    one_line(*error_of(argv, capsys), message)


def test_issue21_T1_subnormal_in_a_params_file_and_the_python_api(tmp_path, capsys):
    from qcar_sym import QuarterCar
    from qcar_sym.models.vehicle import Vehicle, check_model_arrays

    f = tmp_path / "car.json"
    f.write_text('{"m1": 5e-324, "m2": 33, "cs": 1600, "k1": 9000, "k2": 200000}')
    one_line(*error_of(["analyse", "--params", str(f)], capsys), "--params: m1 = 5e-324 is out of range")
    one_line(
        *error_of(["analyse", "--model", "quarter", "--params", str(f)], capsys),
        "--params: m1 = 5e-324 is out of range",
    )
    with pytest.raises(InputError, match="m2 = 1e-320 is out of range: m2 must be >= 1e-300 kg"):
        QuarterCar(m1=200, m2=1e-320, cs=1600, k1=9000, k2=2e5)
    with pytest.raises(InputError, match="ms = 5e-324 is out of range"):
        Vehicle.from_mapping("half", {"ms": 5e-324})
    vals = dict(m1=[200.0, 5e-324], m2=33.0, cs=1600.0, k1=9000.0, k2=2e5)
    with pytest.raises(InputError, match="m1 = 5e-324 is out of range"):
        check_model_arrays("quarter", vals)
    # the boundary and zero (where allowed) still pass
    assert QuarterCar(m1=1e-300, m2=33, cs=0.0, k1=9000, k2=2e5).m1 == 1e-300
    check_model_arrays("quarter", {**vals, "m1": [200.0, 1e-300], "cs": [0.0, 1e-300]})


def test_issue21_T1_the_out_of_range_message_survives_underflowing_ratios(capsys):
    from qcar_sym import QuarterCar
    from qcar_sym.cli.common import out_of_model_range

    # m1 / 200 underflows to a subnormal: the decades are still computed (no math domain error)
    err = out_of_model_range(QuarterCar(m1=1e-300, m2=1e-300, cs=1e-300, k1=1e-300, k2=1e-300), "x")
    assert "k2 = 1e-300 N/m is outside the range" in str(err)


# H2: file arguments are read without blocking: a FIFO, a device or a folder is refused at once


@contextlib.contextmanager
def _fifo(path):
    """A FIFO without a writer at ``path``.  Guard (not a timing assert): should a command
    block in opening it, a writer opens and closes it after 20 s, so the read ends (empty
    content, a different message) and the test fails instead of hanging."""
    os.mkfifo(path)
    done = threading.Event()

    def unblock():
        if not done.wait(20.0):
            try:
                os.close(os.open(path, os.O_WRONLY | os.O_NONBLOCK))
            except OSError:
                pass

    t = threading.Thread(target=unblock, daemon=True)
    t.start()
    try:
        yield path
    finally:
        done.set()
        t.join()


@pytest.mark.parametrize(
    "cmd",
    [
        ["analyse", "--json"],
        ["report"],
        ["simulate", "--road", "bump"],
        ["analyse", "--model", "half"],
        ["simulate", "--road", "bump", "--model", "quarter"],
        ["optimise", "--method", "sqp", "--model", "quarter", "--vary", "cs=500:3000"],
    ],
)
def test_issue21_H2_a_fifo_device_or_folder_as_params_is_refused_at_once(cmd, tmp_path, capsys):
    with _fifo(tmp_path / "car.json") as fifo:
        one_line(
            *error_of([*cmd, "--params", str(fifo)], capsys),
            f"--params: cannot read parameter file {fifo.as_posix()}: it is a FIFO (named pipe), not a regular file",
        )
    one_line(*error_of([*cmd, "--params", str(tmp_path)], capsys), "it is a directory, not a regular file")
    if os.path.exists("/dev/zero"):
        one_line(*error_of([*cmd, "--params", "/dev/zero"], capsys), "--params: cannot read parameter file")


def test_issue21_H2_a_fifo_among_the_notebooks_is_refused_before_any_runs(tmp_path, capsys):
    nb = tmp_path / "nb"
    nb.mkdir()
    with _fifo(nb / "00-overview.ipynb") as fifo:
        code, out, err = error_of(
            ["book", "--stored", "--notebooks", str(nb), "--out", str(tmp_path / "o")], capsys
        )
        one_line(code, out, err, f"--notebooks: cannot read {fifo.as_posix()}: it is a FIFO")
    assert not (tmp_path / "o").exists()


def test_issue21_H2_read_regular_is_the_one_reader(tmp_path):
    from qcar_sym.io import FileTooLarge, NotRegularFile, read_regular

    f = tmp_path / "a.json"
    f.write_bytes(b"12345")
    assert read_regular(f, 5) == b"12345"
    with pytest.raises(FileTooLarge):
        read_regular(f, 4)
    link = tmp_path / "link.json"
    link.symlink_to(f)
    assert read_regular(link, 5) == b"12345"
    with pytest.raises(NotRegularFile, match="symbolic link"):
        read_regular(link, 5, follow_symlinks=False)
    with _fifo(tmp_path / "p") as fifo, pytest.raises(NotRegularFile, match="FIFO"):
        read_regular(fifo, 5)


# ------------------------------------------------ issue 21 S3: road intensities below what floats resolve


@pytest.mark.parametrize("flag", ["--road-coefficient", "--speed"])
@pytest.mark.parametrize("value", ["1e-320", "5e-324", "1e-301"])
def test_issue21_S3_a_road_below_what_floating_point_resolves_is_one_line(flag, value, capsys):
    code, _, err = error_of(["analyse", "--json", flag, value], capsys)
    assert code == 2 and err.count("\n") == 1 and f"argument {flag}:" in err and ">= 1e-300" in err


def test_issue21_S3_the_smallest_accepted_road_still_scales_as_sqrt_r(capsys):
    def rms(r):
        code, out, _ = error_of(["analyse", "--json", "--road-coefficient", repr(r)], capsys)
        assert code == 0
        return json.loads(out)["rms"]["exact"]

    big, small = rms(6.5e-6), rms(1e-300)
    for k, v in big.items():  # variances are linear in q = pi R V: RMS scales as sqrt(R)
        assert small[k] == pytest.approx(v * math.sqrt(1e-300 / 6.5e-6), rel=1e-12), k


def test_issue21_S3_the_road_api_refuses_subnormal_intensities():
    from qcar_sym.road import psd

    with pytest.raises(InputError, match=r"R must be >= 1e-300"):
        psd.gq_from_coefficient(1e-320)
    with pytest.raises(InputError, match=r"gq_n0 = 5e-324 is out of range"):
        psd.velocity_intensity(5e-324, 20.0)


# ------------------------------------------------ issue 21 T3: LQR designs beyond floating point


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--road", "bump", "--controller", "lqr", "--k2", "1e20", "--json"],
        [
            "sweep",
            "--vary",
            "k2=1e100:1e101",
            "--designs",
            "2",
            "--road",
            "bump",
            "--controller",
            "lqr",
            "--workers",
            "1",
        ],
    ],  # fmt: skip
    ids=["simulate-k2-1e20", "sweep-k2-1e100"],
)
def test_issue21_T3_an_lqr_design_beyond_floating_point_is_one_line(argv, capsys):
    code, _, err = error_of(argv, capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert "--controller lqr" in err and "k2 = " in err and "decades from its default" in err


# ------------------------------------------------ issue 21 S1, S2: scale-invariant rank and stability


def _quarter_exact(p):
    """The hand-typed quarter plant (tests/quarter_reference) in exact rationals (SymPy)."""
    import sympy as sp

    m1, m2, cs, k1, k2 = (sp.Rational(p[k]) for k in ("m1", "m2", "cs", "k1", "k2"))
    A = sp.Matrix(
        [
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [-k1 / m1, k1 / m1, -cs / m1, cs / m1],
            [k1 / m2, -(k1 + k2) / m2, cs / m2, -cs / m2],
        ]
    )
    return A, sp.Matrix([0, 0, 1 / m1, -1 / m2]), sp.Matrix([[1, 0, 0, 0]])


def _analyse(argv, capsys):
    code, out, err = error_of(["analyse", "--json", *argv], capsys)
    assert code == 0, err
    return json.loads(out)


@pytest.mark.parametrize(
    "argv", [["--model", "quarter", "--k2", "2e12"], ["--k2", "1e9"], ["--m1", "0.1", "--m2", "1e5"]]
)
def test_issue21_S1_quarter_ranks_are_what_the_exact_determinant_proves(argv, capsys):
    import sympy as sp

    from qcar_sym.models.params import QuarterCar

    p = QuarterCar.paper().as_dict()  # Tab. 1, then the flags
    p.update({a[2:]: float(v) for a, v in zip(argv[::2], argv[1::2], strict=True) if a != "--model"})
    A, b, c = _quarter_exact(p)
    det_c = sp.Matrix.hstack(*[A**k * b for k in range(4)]).det()
    det_o = sp.Matrix.vstack(*[c * A**k for k in range(4)]).det()
    assert det_c != 0 and det_o != 0  # full rank, proved exactly
    out = _analyse(argv, capsys)
    assert out["controllability"]["rank"] == 4 and out["observability"]["rank"] == 4
    assert out["controllable"] is True and out["observable"] is True


def test_issue21_S1_half_car_ranks_match_sympy_exact_rank(capsys):
    import sympy as sp

    from qcar_sym.analysis.lti import linear_model
    from qcar_sym.models.vehicle import Vehicle

    v = Vehicle.from_mapping("half", {**Vehicle.default("half").as_dict(), "Iy": 1e12})
    A, Bu, *_ = linear_model(v).state_space
    Aq = sp.Matrix(A.shape[0], A.shape[1], [sp.Rational(x) for x in A.ravel()])
    Bq = sp.Matrix(Bu.shape[0], Bu.shape[1], [sp.Rational(x) for x in Bu.ravel()])
    exact = sp.Matrix.hstack(*[Aq**k * Bq for k in range(8)]).rank()
    out = _analyse(["--model", "half", "--param", "Iy=1e12"], capsys)
    assert exact == 8 and out["controllability"]["rank"] == exact and out["observability"]["rank"] == 8


def test_issue21_S1_a_structural_rank_loss_is_kept():
    # the full car's default is not observable from zs, theta, phi (warp): 12 of 14, exactly
    from qcar_sym.analysis.lti import linear_model
    from qcar_sym.analysis.poles import exact_rank, pair_rank
    from qcar_sym.models.vehicle import Vehicle

    lm = linear_model(Vehicle.default("full"))
    A, C = lm.state_space[0], lm.outputs(lm.model.observe_from).Cx
    assert lm.observability_rank() == pair_rank(A.T, C.T) == exact_rank(A.T, C.T) == 12
    assert exact_rank(np.diag([2.0, 2.0]), np.array([[1.0], [5.0]])) == 1  # repeated pole, one input


def test_issue21_S2_stability_by_exact_routh_hurwitz_where_poles_cannot_decide(capsys):
    import mpmath
    import sympy as sp

    p = {"m1": 0.01, "m2": 2e6, "cs": 1600.0, "k1": 9000.0, "k2": 2e5}  # Tab. 1 but m1, m2
    A, _, _ = _quarter_exact(p)
    s = sp.Symbol("s")
    c = sp.Poly((s * sp.eye(4) - A).det(), s).all_coeffs()
    H = sp.Matrix(4, 4, lambda i, j: c[2 * j - i + 1] if 0 <= 2 * j - i + 1 <= 4 else 0)
    assert all(H[:k, :k].det() > 0 for k in range(1, 5))  # Routh-Hurwitz holds exactly
    with mpmath.workdps(60):
        re = max(mpmath.re(e) for e in mpmath.eig(mpmath.matrix(A.tolist()))[0])
    assert -1e-17 < re < 0  # true real part about -4.9e-18: below the round-off of eig in doubles
    for argv in (["--m1", "0.01", "--m2", "2e6"], ["--model", "quarter", "--m1", "0.01", "--m2", "2e6"]):
        out = _analyse(argv, capsys)
        assert out["asymptotically_stable"] is True and out["asymptotically_stable_reason"] is None
        assert all(math.isfinite(v) and v > 0 for v in out["rms"]["exact"].values())


def test_issue21_S2_undecided_stability_is_null_with_a_reason_in_json_and_text(capsys):
    argv = ["--model", "full", "--param", "Ix=1e14"]
    out = _analyse(argv, capsys)
    assert out["asymptotically_stable"] is None and out["rms"] is None
    assert "round-off" in out["asymptotically_stable_reason"]
    code, text, _ = error_of(["analyse", *argv], capsys)
    assert code == 0 and "asymptotically stable: undecided (the real part of a pole" in text


# ------------------------------------------------ issue 21 U1-U6: the message names the flag typed


@pytest.mark.parametrize(
    "argv, flag",
    [
        (["analyse", "--json", "--speed", "1e308"], "--speed"),  # U1: not m1
        (["analyse", "--speed", "1e308", "--road-coefficient", "1e-5"], "--speed"),
        (["analyse", "--json", "--road-coefficient", "1e308"], "--road-coefficient"),  # U2: not gq_n0
    ],
)
def test_issue21_U1_U2_an_overflowing_road_names_the_road_flag_and_its_range(argv, flag, capsys):
    code, _, err = error_of(argv, capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert f"{flag} = " in err and f"{flag} must be <= " in err and "m1" not in err and "gq_n0" not in err
    limit = float(err.split(f"{flag} must be <= ")[1].split()[0])
    i = argv.index(flag)
    ok = [*argv[:i], flag, repr(limit / 2), *argv[i + 2 :]]  # half the stated limit is accepted
    code, out, err = error_of(["analyse", "--json", *[a for a in ok[1:] if a != "--json"]], capsys)
    assert code == 0, err
    assert all(math.isfinite(v) for v in json.loads(out)["rms"]["exact"].values())


@pytest.mark.parametrize("vary", ["k2=1e300:1e301", "m1=1e-300:1e-299", "k1=1e250:1e251"])
def test_issue21_U3_a_sweep_beyond_floating_point_names_vary_not_aw(vary, capsys):
    argv = ["sweep", "--vary", vary, "--designs", "2", "--road", "bump", "--controller", "passive"]
    code, _, err = error_of([*argv, "--workers", "1", "--duration", "1"], capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert "--vary" in err and "narrow --vary" in err and "aw must be" not in err and "nan" not in err


@pytest.mark.parametrize(
    "argv, name",
    [
        (["--model", "half", "--param", "ms=1e308"], "--param ms=1e+308"),
        (["--param", "m1=1e308"], "m1 = 1e+308 kg"),
        (["--model", "quarter", "--param", "m1=1e308"], "m1 = 1e+308 kg"),
    ],
)
def test_issue21_U4_an_overflowing_param_names_the_parameter(argv, name, capsys):
    code, _, err = error_of(["analyse", "--json", *argv], capsys)
    assert code == 2 and err.count("\n") == 1 and name in err, err
    assert "transfer_functions" not in err and "within a few decades" in err


def test_issue21_U5_optimise_at_extreme_stiffness_is_not_called_undamped(capsys):
    code, out, err = error_of(["optimise", "--method", "sqp", "--vary", "k2=1e300:1e301", "--json"], capsys)
    assert "zero damping" not in err
    if code == 2:
        assert err.count("\n") == 1 and "--vary" in err, err
    else:  # the car is damped and stable: the optimum is a finite number
        assert code == 0 and 1e300 <= json.loads(out)["parameters"]["k2"] <= 1e301


def test_issue21_U6_simulate_at_a_speed_no_duration_can_help_names_speed(capsys):
    code, _, err = error_of(["simulate", "--road", "iso8608:C", "--speed", "1e308", "--json"], capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert "--speed must be < " in err and "--duration" not in err
    from qcar_sym.road.psd import ISO8608_BAND

    limit = float(err.split("--speed must be < ")[1].split()[0])
    assert limit == pytest.approx(500.0 / ISO8608_BAND[0], rel=1e-3)  # fs/2 over the band's low end
    code, _, err = error_of(["simulate", "--road", "iso8608:C", "--speed", "1e-3", "--duration", "1"], capsys)
    assert code == 2 and "--duration >= 353 s" in err  # 1 / (2.83 cycles/m * 1e-3 m/s)


def test_issue21_U_lqr_weights_beyond_floating_point_are_a_typed_error(capsys):
    from qcar_sym.analysis.lti import linear_model
    from qcar_sym.control.baselines import LQR
    from qcar_sym.errors import NotFinite
    from qcar_sym.models.vehicle import Vehicle

    v = Vehicle.from_mapping("quarter", {**Vehicle.default("quarter").as_dict(), "m1": 1e-200})
    with pytest.raises(NotFinite, match="LQR weights are not finite"), np.errstate(all="ignore"):
        LQR(linear_model(v))
    argv = ["simulate", "--road", "bump", "--controller", "lqr", "--model", "quarter", "--param", "m1=1e-200"]
    code, _, err = error_of(argv, capsys)  # the CLI catches the type and names the parameter
    assert code == 2 and err.count("\n") == 1 and "m1 = 1e-200 kg" in err, err
    src = Path(__file__).parents[1].joinpath("qcar_sym", "control", "baselines.py").read_text()
    assert "infs or NaNs" not in src


# ------------------------------------------------ issue 21 C2-C11: numbers and flags as a user types them


@pytest.mark.parametrize("cmd", [["analyse", "--json"], ["report"]])
def test_issue21_C2_a_params_file_with_some_names_needs_no_model(cmd, tmp_path, capsys):
    f = tmp_path / "p.json"
    f.write_text('{"m1": 250}')
    code, out, err = error_of([*cmd, "--params", str(f)], capsys)
    assert code == 0, err
    code2, out2, _ = error_of([*cmd, "--m1", "250"], capsys)  # the same car as the flag gives
    assert code2 == 0 and out == out2
    f.write_text('{"m1": 250, "ct": 5}')
    code, _, err = error_of([*cmd, "--params", str(f)], capsys)
    assert code == 2 and "--params: ct" in err and "--model quarter" in err


@pytest.mark.parametrize("value", ["١٢٣", "２００", "1_000", "1e1_0", "٣e2"])
@pytest.mark.parametrize(
    "argv",
    [
        ["analyse", "--json", "--m1", "{}"],
        ["analyse", "--json", "--param", "m1={}"],
        ["analyse", "--json", "--ct", "{}"],
        ["analyse", "--json", "--speed", "{}"],
        ["simulate", "--road", "bump", "--duration", "{}"],
        ["simulate", "--road", "bump", "--seed", "{}"],
        ["optimise", "--method", "sqp", "--vary", "cs=1:{}"],
        ["optimise", "--method", "ga", "--pop-size", "{}"],
        ["optimise", "--method", "sqp", "--limit", "suspension_travel={}"],
        ["sweep", "--vary", "cs=1:2", "--designs", "{}", "--road", "bump", "--controller", "passive"],
    ],
)
def test_issue21_C4_numbers_are_ascii_decimal_in_every_numeric_flag(argv, value, capsys):
    assert float(value.replace("٣", "3").replace("_", "")) or True  # Python's float would take most
    code, out, err = error_of([a.replace("{}", value) for a in argv], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1, err


def test_issue21_C4_ascii_float_is_the_one_reader():
    from qcar_sym.cli.common import ascii_float, ascii_int

    assert [ascii_float(t) for t in ("1e5", "-.5", "+2.", " 7 ", "inf", "-Infinity")] == [
        1e5,
        -0.5,
        2.0,
        7.0,
        math.inf,
        -math.inf,
    ]
    for bad in ("١٢٣", "２００", "1_000", "0x10", "", "1e", "e5", "1 2"):
        with pytest.raises(ValueError, match="ASCII decimal"):
            ascii_float(bad)
    assert ascii_int("-12") == -12
    with pytest.raises(ValueError, match="ASCII decimal"):
        ascii_int("١")


@pytest.mark.parametrize(
    "argv, message",
    [
        (["analyse", "--json", "--param", "m1=250", "--m1", "300"], "give m1 two values (300 and 250)"),
        (["simulate", "--road", "bump", "--param", "m1=250", "--param", "m1=260"], "give m1 two values"),
        (
            ["optimise", "--method", "sqp", "--vary", "k2=1e5:2e5", "--vary", "k2=1e5:3e5"],
            "give k2 two values",
        ),
        (
            [
                "sweep",
                "--vary",
                "cs=1:2",
                "--param",
                "cs=3",
                "--designs",
                "2",
                "--road",
                "bump",
                "--controller",
                "passive",
            ],
            "either varied or fixed",
        ),
        (
            [
                "sweep",
                "--vary",
                "cs=1:2",
                "--vary",
                "cs=1:3",
                "--designs",
                "2",
                "--road",
                "bump",
                "--controller",
                "passive",
            ],
            "give cs two values (1:2 and 1:3)",
        ),
        (
            [
                "optimise",
                "--method",
                "sqp",
                "--limit",
                "suspension_travel=0.1",
                "--limit",
                "suspension_travel=0.2",
            ],
            "two values",
        ),
    ],  # fmt: skip
)
def test_issue21_C5_a_name_given_twice_is_refused_in_every_command(argv, message, capsys):
    code, out, err = error_of(argv, capsys)
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err, err


def test_issue21_C5_the_same_value_twice_changes_nothing(capsys):
    code, out, _ = error_of(["analyse", "--json", "--m1", "250", "--param", "m1=250"], capsys)
    code2, out2, _ = error_of(["analyse", "--json", "--m1", "250"], capsys)
    assert code == code2 == 0 and out == out2


@pytest.mark.parametrize("flag, value", [("--seed", "3"), ("--pop-size", "30"), ("--generations", "5")])
def test_issue21_C6_ga_flags_are_refused_with_sqp(flag, value, capsys):
    code, out, err = error_of(["optimise", "--method", "sqp", flag, value], capsys)
    assert code == 2 and out == "" and f"{flag} applies to --method ga only" in err, err


def test_issue21_C7_simulate_help_names_any_model(capsys):
    from qcar_sym.cli import main

    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "of the quarter car" not in text and "simulation of a model (default the quarter car)" in text


def test_issue21_C8_a_missing_notebook_in_book_is_exit_2(tmp_path, capsys):
    nb = tmp_path / "nb"
    nb.mkdir()
    (nb / "00-overview.ipynb").write_bytes(
        (Path(__file__).parents[1] / "notebooks" / "00-overview.ipynb").read_bytes()
    )
    code, out, err = error_of(
        ["book", "--stored", "--notebooks", str(nb), "--out", str(tmp_path / "o")], capsys
    )
    assert code == 2 and err.count("\n") == 1, err  # stdout: the notebooks built before it
    assert "--notebooks: notebook 01-equations-of-motion.ipynb is missing" in err


@pytest.mark.parametrize("argv", [["report", "--cs", "-0.0"], ["analyse", "--json", "--param", "cs=-0.0"]])
def test_issue21_C10_minus_zero_is_zero(argv, capsys):
    code, out, err = error_of(argv, capsys)
    assert code == 0, err
    if argv[0] == "report":
        assert " -0 " not in out and "cs  suspension damping coefficient              0 N s/m" in out
    else:
        cs = json.loads(out)["parameters"]["cs"]
        assert cs == 0.0 and math.copysign(1.0, cs) == 1.0


@pytest.mark.parametrize(
    "argv, flag",
    [
        (["simulate", "--road", "bump", "--plot", "{}/out.png"], "--plot"),
        (
            [
                "sweep",
                "--vary",
                "cs=1:2",
                "--designs",
                "2",
                "--road",
                "bump",
                "--controller",
                "passive",
                "--out",
                "{}/x.csv",
            ],
            "--out",
        ),
    ],  # fmt: skip
)
def test_issue21_C11_a_file_output_in_a_missing_folder_is_refused(argv, flag, tmp_path, capsys):
    missing = tmp_path / "nodir"
    code, out, err = error_of([a.replace("{}", str(missing)) for a in argv], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert f"cannot write {missing}" in err and "no such folder" in err
    assert not missing.exists()


# ------------------------------------------------ issue 21 S4: a response the stepper does not resolve


@pytest.mark.parametrize(
    "m1, why",
    [("1e-9", "beyond what the stepper resolves at --fs 1000"), ("1e300", "underflows floating point")],
)
def test_issue21_S4_an_unresolved_response_is_refused_naming_the_parameter(m1, why, capsys):
    code, out, err = error_of(["simulate", "--road", "bump", "--json", "--m1", m1], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert f"m1 = {float(m1):g} kg is out of range" in err and why in err


def test_issue21_S4_the_accepted_range_follows_the_trend(capsys):
    def travel(m1):
        code, out, err = error_of(["simulate", "--road", "bump", "--json", "--m1", m1], capsys)
        assert code == 0, err
        return json.loads(out)["metrics"]["suspension_travel_rms_m"]

    # for m1 -> 0 the travel is proportional to m1 (1e-1 .. 1e-5); the smallest accepted value on it
    t3, t5 = travel("1e-3"), travel("1e-5")
    assert t5 == pytest.approx(t3 / 100, rel=1e-3)
    from qcar_sym.cli.simulate import MAX_POLE_TIMES_DT

    assert 1600.0 / 1e-5 / 1000.0 <= MAX_POLE_TIMES_DT < 1600.0 / 1e-6 / 1000.0  # cs/m1 over fs
