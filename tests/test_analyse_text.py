"""Issue 17: ``analyse`` prints one text for a car, with or without ``--model`` (one
renderer, :func:`qcar_sym.analysis.model_summary.summary_text`), and that text carries
what the paper-style report and the model-family summary printed before: the parameter
table, frequencies in rad/s and Hz, damping ratios, poles, ranks, transfer functions and
the stationary RMS.  The numbers are checked against independent computations."""

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from conftest import error_of

from qcar_sym.models import names

LIBRARY = Path(__file__).resolve().parents[1] / "qcar_sym" / "models" / "library"


def _text(argv, capsys):
    code, out, err = error_of(["analyse", *argv], capsys)
    assert code == 0, err
    return out


@pytest.mark.parametrize(
    ("plain", "others"),
    [
        ([], [["--model", "quarter"], ["--ct", "0"], ["--model", "quarter", "--param", "m1=200"]]),
        (["--m1", "250"], [["--param", "m1=250"], ["--model", "quarter", "--param", "m1=250"]]),
        (
            ["--m1", "250", "--road", "iso8608:C", "--speed", "20"],
            [["--model", "quarter", "--param", "m1=250", "--road", "iso8608:C", "--speed", "20"]],
        ),
    ],
)
def test_quarter_text_is_byte_identical_with_and_without_model(plain, others, capsys):
    text = _text(plain, capsys)
    for argv in others:
        assert _text(argv, capsys) == text, argv


def test_the_command_line_prints_the_same_bytes():
    def run(*argv):
        p = subprocess.run(
            [sys.executable, "-m", "qcar_sym", "analyse", *argv], capture_output=True, timeout=300
        )
        assert p.returncode == 0, p.stderr
        return p.stdout

    assert run() == run("--model", "quarter")


def test_a_model_file_prints_the_text_of_the_same_model(capsys):
    path = str(LIBRARY / "quarter-seat.toml")
    assert _text(["--model-file", path], capsys) == _text(["--model", "quarter-seat"], capsys)


def _numbers(text: str, pattern: str) -> list[float]:
    return [float(x) for x in re.findall(pattern, text)]


@pytest.mark.parametrize("name", names())
def test_every_model_text_has_its_parameters_and_independent_frequencies(name, capsys):
    from qcar_sym.analysis.lti import linear_model
    from qcar_sym.models import get
    from qcar_sym.models.vehicle import Vehicle

    text = _text(["--model", name], capsys)
    model = get(name)
    rows = {
        line.split()[0]: line for line in text.splitlines() if line.startswith("  ") and len(line.split()) > 2
    }
    for p in model.parameters:  # name, meaning, value and unit on one row
        assert p.meaning in rows[p.name] and f"{p.default:.6g} {p.unit}" in rows[p.name], p.name
    M, C, K = linear_model(Vehicle.default(name)).matrices[:3]
    w = np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True))  # generalised symmetric eigenproblem
    printed = _numbers(text, r"w\d+ = ([0-9.]+) rad/s")
    hz = _numbers(text, r"rad/s  \(([0-9.]+) Hz\)")
    assert len(printed) == len(w) == len(hz)
    assert np.allclose(printed, w, rtol=0, atol=5.1e-5) and np.allclose(
        hz, w / (2 * math.pi), rtol=0, atol=5.1e-5
    )
    n = M.shape[0]  # first-order form of M q'' + C q' + K q = 0, eigenvalues by scipy
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    upper = [p for p in scipy.linalg.eigvals(A) if p.imag > 0]
    assert len(upper) == n  # every mode underdamped at the defaults
    zeta = sorted(-p.real / abs(p) for p in upper)
    assert np.allclose(sorted(_numbers(text, r"zeta\d+ = ([0-9.]+)")), zeta, rtol=0, atol=5.1e-5)
    assert f"rank {2 * n} of {2 * n}" in text.split("controllable from")[1].splitlines()[0]


def test_quarter_text_has_the_closed_form_frequencies_and_the_json_rms(capsys):
    import json

    m1, m2, k1, k2 = 250.0, 33.0, 9000.0, 200000.0  # --m1 250 over Tab. 1
    text = _text(["--m1", "250"], capsys)
    # det(K - w^2 M) = 0: m1 m2 w^4 - (k1 (m1 + m2) + k2 m1) w^2 + k1 k2 = 0, by hand
    b = k1 * (m1 + m2) + k2 * m1
    disc = math.sqrt(b * b - 4 * m1 * m2 * k1 * k2)
    w = sorted(math.sqrt((b + s * disc) / (2 * m1 * m2)) for s in (-1, 1))
    assert [f"{x:.4f}" for x in w] == re.findall(r"w\d+ = ([0-9.]+) rad/s", text)
    assert "m1 body (sprung) mass" in text and "250 kg  (default 200)" in text
    js = json.loads(error_of(["analyse", "--json", "--m1", "250"], capsys)[1])
    for key, value in js["rms"]["exact"].items():  # the exact RMS column, then the printed eq. 29-31
        row = next(line.split() for line in text.splitlines() if line.split()[:1] == [key])
        assert row[1:] == [f"{value:.6g}", f"{js['rms']['paper'][key]:.6g}"]
    q = math.pi * 6.5e-6 * 40  # the default road: q = pi R V
    assert f"q = {q:.4g} m^2/s" in text and "tracks" not in text  # one track: no tracks named
    for tf in ("zk/zr", "zp/zr", "zk/fa", "zp/fa"):
        assert f"  {tf}: N(s) = " in text
    assert "D(s) = 8250 s^4" in text  # m1 m2 s^4 + ...: 250 * 33


def test_full_car_text_names_where_the_other_transfer_functions_are(capsys):
    text = _text(["--model", "full"], capsys)
    shown = re.findall(r"^  (\w+/\w+): N\(s\)", text, re.M)
    assert len(shown) == 12 and all(k.split("/")[0] in ("zs", "theta", "phi") for k in shown)
    assert "the other 44 (every coordinate from every input): --json, key transfer_functions" in text
    assert "tracks independent" in text
