import json
import subprocess
import sys

import numpy as np
import pytest
from conftest import error_of

from qcar_sym.cli import main

KEYS = {
    "body_acc_rms_m_s2",
    "body_acc_peak_m_s2",
    "suspension_travel_rms_m",
    "tyre_load_rms_ratio",
    "force_rms_N",
    "force_peak_N",
    "body_acc_wk_rms_m_s2",
}


@pytest.mark.parametrize("road", ["bump", "iso8608:C"])
def test_simulate_json_contract(road, capsys, tmp_path):
    png = tmp_path / "r.png"
    args = ["simulate", "--road", road, "--controller", "fuzzy", "--duration", "2", "--seed", "3", "--json"]
    assert main([*args, "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert KEYS <= set(out["metrics"]) and png.read_bytes()[:4] == b"\x89PNG"
    assert main(args) == 0
    assert json.loads(capsys.readouterr().out)["metrics"] == out["metrics"]  # seeded


@pytest.mark.parametrize(
    ("args", "message", "process"),
    [
        # a real process for an error found by the command and one found by the parser; the
        # other two are the same paths, in process
        (["--road", "gravel", "--controller", "fuzzy"], "road 'gravel' is unknown", True),
        (["--road", "bump", "--controller", "pid"], "controller 'pid' is unknown", False),
        (["--road", "iso8608:Z"], "road class", False),
        (["--road", "bump", "--speed", "-3"], "must be > 0", True),
    ],
)
def test_bad_input_one_line_exit_2(args, message, process, capsys):
    if process:
        p = subprocess.run(
            [sys.executable, "-m", "qcar_sym", "simulate", *args], capture_output=True, text=True
        )
        code, out, err = p.returncode, p.stdout, p.stderr
    else:
        code, out, err = error_of(["simulate", *args], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and message in err


def test_help_ends_with_example(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    assert capsys.readouterr().out.strip().splitlines()[-1].startswith("example: python -m qcar_sym simulate")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--seed", "-1"], "argument --seed: seed = -1 is out of range: must be an integer 0..4294967295"),
        (["--seed", str(2**32)], "argument --seed"),
        (["--duration", "1e9"], "--duration * --fs = 1e+12 samples is out of range: must be <= 1e+06"),
        (["--duration", "1e5"], "--duration * --fs = 1e+08 samples is out of range"),
        (["--duration", "100", "--fs", "1e5"], "--duration <= 10 s at --fs 100000"),
        (["--duration", "-1"], "argument --duration: duration = -1.0 is out of range: must be > 0 s"),
        (["--duration", "nan"], "argument --duration"),
        (["--duration", "1e400"], "duration = inf is out of range"),
        (["--duration", "0.001"], "samples is too few"),
        (["--fs", "nan"], "argument --fs: fs = nan is out of range"),
        (["--fs", "-5"], "argument --fs"),
        (["--fs", "100"], "--fs = 100 is out of range: --fs must be > 200 Hz"),
        (["--speed", "0"], "argument --speed: speed = 0.0 is out of range"),
        (["--speed", "inf"], "argument --speed"),
        (["--plot", "out.jpg"], "--plot must end in .png"),
        (["--plot", "out"], "--plot must end in .png"),
        (
            ["--controller", "lqr", "--m1", "1e300", "--duration", "1"],
            "m1 = 1e+300 kg is 298 decades from its default",
        ),
    ],
)
def test_bad_numbers_and_files_one_line(args, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = error_of(["simulate", "--road", "bump", *args], capsys)
    assert code == 2 and out == "", err
    assert len(err.strip().splitlines()) == 1 and message in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_limits_are_stated_in_help(capsys):
    from qcar_sym.analysis.metrics import WK
    from qcar_sym.cli.simulate import MAX_SAMPLES, MIN_FS

    assert MIN_FS == 2 * WK["f2"]
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert f"duration * fs <= {MAX_SAMPLES:g} samples" in out and "> 200 (default 1000)" in out
    assert "0..4294967295" in out and "must end in .png" in out


def test_largest_allowed_run_is_accepted(capsys):
    # exactly MAX_SAMPLES is allowed (checked before any work: short fs, long duration)
    from qcar_sym.cli.simulate import MAX_SAMPLES, _check_args

    class A:
        fs, duration, plot = 1000.0, MAX_SAMPLES / 1000.0, None

    _check_args(A)
    A.duration *= 1.000001
    with pytest.raises(ValueError, match="--duration"):
        _check_args(A)


def test_plot_is_written_atomically_with_the_usual_mode(tmp_path, capsys):
    import os
    import stat

    png = tmp_path / "sub" / "R.PNG"
    png.parent.mkdir()  # a missing folder is refused (issue 21 C11)
    old = os.umask(0o022)
    try:
        assert main(["simulate", "--road", "bump", "--duration", "1", "--plot", str(png)]) == 0
    finally:
        os.umask(old)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert stat.S_IMODE(png.stat().st_mode) == 0o644
    assert [p.name for p in png.parent.iterdir()] == ["R.PNG"]  # no temporary left


def test_plot_into_a_folder_is_one_line(tmp_path, capsys):
    d = tmp_path / "d.png"
    d.mkdir()
    code, out, err = error_of(["simulate", "--road", "bump", "--duration", "1", "--plot", str(d)], capsys)
    assert code == 2 and err == f"qcar_sym: error: cannot write {d}: Is a directory\n"
    assert list(d.iterdir()) == [] and list(tmp_path.iterdir()) == [d]


@pytest.mark.skipif(not __import__("os").path.isdir("/proc/self"), reason="needs Linux /proc")
def test_plot_into_proc_is_one_line_not_a_traceback():
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "qcar_sym",
            "simulate",
            "--road",
            "bump",
            "--duration",
            "1",
            "--plot",
            "/proc/x.png",
        ],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.startswith("qcar_sym: error: cannot write /proc/x.png: ")
    assert len(p.stderr.strip().splitlines()) == 1


def test_plot_puts_body_acceleration_on_its_own_labelled_axis():
    import matplotlib.pyplot as plt

    from qcar_sym.cli.simulate import _figure
    from qcar_sym.models.vehicle import Vehicle
    from qcar_sym.simulation.model_simulate import simulate_model_road

    r = simulate_model_road(Vehicle.default("quarter"), "iso8608:C", "passive", duration=1.0, seed=1)
    fig = _figure(r)
    try:
        assert fig._suptitle is not None and "passive" in fig._suptitle.get_text()
        axes = fig.axes
        assert all("[" in ax.get_ylabel() and "]" in ax.get_ylabel() for ax in axes)
        assert axes[-1].get_xlabel() == "time t [s]"
        body = next(ax for ax in axes if any("(body_acc)" in ln.get_label() for ln in ax.get_lines()))
        assert [ln.get_label() for ln in body.get_lines()] == ["body acceleration zk'' (body_acc)"]
        assert body.get_ylabel() == "acceleration\n[m/s^2]"
        lo, hi = body.get_ylim()
        peak = float(np.max(np.abs(r.outputs["body_acc"])))
        assert max(abs(lo), abs(hi)) < 1.5 * peak  # scaled to the body, not to the wheel's +/-150
        assert float(np.max(np.abs(r.outputs["wheel_acc"]))) > 3 * peak
    finally:
        plt.close(fig)


@pytest.mark.parametrize("name", ["quarter-seat", "half", "full", "bounce-pitch"])
def test_plot_draws_every_model(name, tmp_path, capsys):
    """``--plot`` is generic: every displacement, acceleration and travel output, each road
    and each actuator force is drawn once, as simulated, and the figure passes the course's
    figure rule (it used to be written for the quarter car only, silently skipped else)."""
    import matplotlib.pyplot as plt

    from qcar_sym.cli.simulate import PLOT_KINDS, _figure
    from qcar_sym.course.figures import finish
    from qcar_sym.models.vehicle import Vehicle
    from qcar_sym.simulation.model_simulate import simulate_model_road

    png = tmp_path / "out.png"
    argv = ["simulate", "--model", name, "--road", "bump", "--duration", "1", "--plot", str(png)]
    assert main(argv) == 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    capsys.readouterr()
    r = simulate_model_road(Vehicle.default(name), "bump", "passive", duration=1.0, seed=1)
    fig = _figure(r)
    try:
        finish(fig)
        drawn = {
            ln.get_label().rsplit(" ", 1)[-1].strip("()"): ln.get_ydata()
            for ax in fig.axes
            for ln in ax.get_lines()
        }
        model = r.vehicle.model
        want = {o.name: r.outputs[o.name] for o in model.outputs if o.kind in PLOT_KINDS}
        want |= {a.name: r.u[:, i] for i, a in enumerate(model.actuators)}
        want |= {road.name: r.r[:, i] for i, road in enumerate(model.roads)}
        assert sorted(drawn) == sorted(want)
        for k, y in want.items():
            np.testing.assert_array_equal(drawn[k], y)
    finally:
        plt.close(fig)


# --- one JSON shape (issue 17 item 5): keys never depend on the other flags -------------------

TOP = [
    "model",
    "metrics",
    "road",
    "controller",
    "speed_m_s",
    "duration_s",
    "fs_Hz",
    "seed",
    "tracks",
    "parameters",
]
SUMMARY = [
    "body_acc_rms_m_s2",
    "body_acc_peak_m_s2",
    "suspension_travel_rms_m",
    "suspension_travel_peak_m",
    "tyre_load_rms_ratio",
    "tyre_load_peak_ratio",
    "force_rms_N",
    "force_peak_N",
    "body_acc_wk_rms_m_s2",
    "comfort_class",
]
#: Tab. 1, a heavier car, the CMU bus (tyre damping): each by the quarter-car flags and by --param.
CARS = [
    ([], [], []),
    (
        ["--m1", "320", "--m2", "45", "--cs", "2100", "--k1", "16000", "--k2", "250000"],
        [
            "--param",
            "m1=320",
            "--param",
            "m2=45",
            "--param",
            "cs=2100",
            "--param",
            "k1=16000",
            "--param",
            "k2=250000",
        ],
        [],
    ),
    (
        ["--m1", "2500", "--m2", "320", "--cs", "350", "--k1", "80000", "--k2", "500000", "--ct", "15020"],
        ["--param", "m1=2500", "--param", "m2=320", "--param", "cs=350", "--param", "k1=80000"]
        + ["--param", "k2=500000", "--param", "ct=15020"],
        ["--ct", "15020"],
    ),
]


def _json(argv, capsys):
    assert main(argv) == 0
    return capsys.readouterr().out


def _quarter_metric_keys():
    from qcar_sym.models import get

    m = get("quarter")
    return SUMMARY + [f"{o}_{s}" for o in m.output_names for s in ("rms", "peak")] + ["fa_rms_N", "fa_peak_N"]


@pytest.mark.parametrize("car", range(len(CARS)))
def test_simulate_prints_one_object_with_or_without_model_ct_and_param(car, capsys):
    flags, params, ct = CARS[car]
    base = [
        "simulate",
        "--road",
        "iso8608:C",
        "--controller",
        "fuzzy",
        "--duration",
        "1",
        "--seed",
        "2",
        "--json",
    ]
    variants = [
        [*base, *flags],
        [*base, "--model", "quarter", *flags],
        [*base, *params],
        [*base, "--model", "quarter", *params],
        [*base, *flags, "--ct", ct[-1] if ct else "0"],
        [*base, *flags, "--param", f"m1={flags[1] if flags else '200'}"],
    ]
    outs = [_json(v, capsys) for v in variants]
    assert all(o == outs[0] for o in outs[1:])  # the same object, byte for byte
    out = json.loads(outs[0])
    assert list(out) == TOP and list(out["metrics"]) == _quarter_metric_keys()
    assert out["model"] == "quarter" and out["speed_m_s"] == 20.0 and out["tracks"] == "independent"
    m = out["metrics"]
    assert m["body_acc_rms_m_s2"] == m["body_acc_rms"] and m["force_peak_N"] == m["fa_peak_N"]
    assert m["tyre_load_rms_ratio"] == m["tyre_load_ratio_rms"] and isinstance(m["comfort_class"], str)
    assert out["parameters"]["ct"] == (15020.0 if ct else 0.0)


@pytest.mark.parametrize("road", ["bump", "step", "sine", "iso8608:C"])
def test_simulate_keys_are_the_same_for_every_road_and_controller(road, capsys):
    want = _quarter_metric_keys()
    for controller in ("passive", "fuzzy", "skyhook", "lqr"):
        argv = ["simulate", "--road", road, "--controller", controller, "--duration", "1", "--json"]
        out = json.loads(_json(argv, capsys))
        assert list(out) == TOP and list(out["metrics"]) == want, (road, controller)
        assert all(v is not None for v in out["metrics"].values())
        assert out["controller"] == controller and out["road"] == road


def test_a_model_without_the_summary_outputs_has_them_null(capsys):
    out = json.loads(
        _json(["simulate", "--model", "half", "--road", "bump", "--duration", "1", "--json"], capsys)
    )
    assert list(out) == TOP and out["model"] == "half" and out["speed_m_s"] == 10.0
    assert list(out["metrics"])[: len(SUMMARY)] == SUMMARY
    assert all(out["metrics"][k] is None for k in SUMMARY)
    assert out["metrics"]["pitch_acc_rms"] > 0 and out["metrics"]["faf_rms_N"] == 0.0
    seat = json.loads(
        _json(["simulate", "--model", "quarter-seat", "--road", "bump", "--duration", "1", "--json"], capsys)
    )
    assert seat["metrics"]["body_acc_rms_m_s2"] == seat["metrics"]["body_acc_rms"]
