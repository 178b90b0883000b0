import json
import subprocess
import sys

import pytest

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
    ("args", "message"),
    [
        (["--road", "gravel", "--controller", "fuzzy"], "road 'gravel' is unknown"),
        (["--road", "bump", "--controller", "pid"], "controller 'pid' is unknown"),
        (["--road", "iso8608:Z"], "road class"),
        (["--road", "bump", "--speed", "-3"], "must be > 0"),
    ],
)
def test_bad_input_one_line_exit_2(args, message):
    p = subprocess.run([sys.executable, "-m", "qcar_sym", "simulate", *args], capture_output=True, text=True)
    assert p.returncode == 2 and p.stdout == ""
    assert len(p.stderr.strip().splitlines()) == 1 and message in p.stderr


def test_help_ends_with_example(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    assert capsys.readouterr().out.strip().splitlines()[-1].startswith("example: python -m qcar_sym simulate")
