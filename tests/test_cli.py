import json
import subprocess
import sys

import numpy as np
import pytest

from qcar_sym.cli import main


def run(*args):
    p = subprocess.run([sys.executable, "-m", "qcar_sym", *args], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def test_analyse_json_contract(capsys):
    assert main(["analyse", "--json", "--m1", "250"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["parameters"] == {"m1": 250.0, "m2": 33.0, "cs": 1600.0, "k1": 9000.0, "k2": 200000.0}
    assert set(out["transfer_functions"]) >= {"zk/zr", "zp/zr", "zk/fa", "zp/fa"}
    for tf in out["transfer_functions"].values():
        assert set(tf) == {"num", "den"}
    # hand arithmetic for m1 = 250: den = m1 m2, (m1+m2) cs, k2 m1 + (m1+m2) k1, k2 cs, k2 k1
    expected = [250 * 33, 283 * 1600, 2e5 * 250 + 283 * 9000, 2e5 * 1600, 2e5 * 9000]
    np.testing.assert_allclose(out["characteristic_polynomial"], expected)
    np.testing.assert_allclose(out["transfer_functions"]["zk/zr"]["num"], [2e5 * 1600, 2e5 * 9000])


def test_params_file(tmp_path, capsys):
    f = tmp_path / "car.json"
    f.write_text(json.dumps({"m1": 300, "m2": 40, "cs": 1000, "k1": 20000, "k2": 250000}))
    assert main(["analyse", "--json", "--params", str(f), "--cs", "1200"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["parameters"]["m1"] == 300.0 and out["parameters"]["cs"] == 1200.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["analyse", "--json", "--m1", "-1"], "m1 = -1.0 is out of range"),
        (["analyse", "--json", "--k2", "nan"], "k2 = nan is out of range"),
        (["analyse", "--json", "--cs", "soft"], "invalid float value"),
        (["analyse", "--bogus"], "unrecognized arguments"),
        (["nonsense"], "invalid choice"),
    ],
)
def test_bad_flags_are_one_line_and_exit_2(args, message):
    code, out, err = run(*args)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and message in err
    assert "Traceback" not in err


def test_default_is_the_report():
    code, out, err = run()
    assert code == 0 and err == ""
    assert "Quarter car (paper Tab. 1)" in out and "w1 = 6.5612 rad/s" in out
    assert "zk/zr: (3.2e+08 s + 1.8e+09)" in out


def test_version_and_help():
    code, out, _ = run("--version")
    assert code == 0 and out.startswith("qcar_sym ")
    code, out, _ = run("--help")
    assert code == 0 and "analyse" in out and "report" in out
    for cmd in ("report", "analyse"):
        code, out, _ = run(cmd, "--help")
        assert code == 0 and "example: python -m qcar_sym" in out


def test_analyse_json_analysis_keys_for_any_car(capsys):
    assert main(["analyse", "--json", "--m1", "320", "--k1", "15000", "--cs", "900"]) == 0
    out = json.loads(capsys.readouterr().out)
    w = out["natural_frequencies_rad_s"]
    assert w == sorted(w) and len(w) == 2
    # independent: eig(M^-1 K) by numpy
    M = np.diag([320.0, 33.0])
    K = np.array([[15000.0, -15000.0], [-15000.0, 215000.0]])
    np.testing.assert_allclose(w, np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)))
    u = np.array(out["mode_shapes"])
    np.testing.assert_allclose(u.T @ M @ u, np.eye(2), atol=1e-12)
    poles = np.array([p["re"] + 1j * p["im"] for p in out["poles"]])
    np.testing.assert_allclose(
        np.sort(np.abs(np.roots(out["characteristic_polynomial"]))), np.sort(np.abs(poles))
    )
    upper = poles[poles.imag > 0]
    np.testing.assert_allclose(out["damping_ratios"], -upper.real / np.abs(upper))
    np.testing.assert_allclose(out["damped_frequencies_rad_s"], upper.imag)
    assert out["asymptotically_stable"] is True
    assert out["controllable"] is True and out["observable"] is True


def test_undamped_car_is_not_asymptotically_stable(capsys):
    assert main(["analyse", "--json", "--cs", "0"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["asymptotically_stable"] is False
    # undamped: poles exactly +/- j w of eig(K, M), damping ratios exactly 0
    assert all(p["re"] == 0.0 for p in out["poles"])
    assert out["damping_ratios"] == [0.0, 0.0]
    assert [p["im"] for p in out["poles"] if p["im"] > 0] == out["natural_frequencies_rad_s"]


def test_help_lists_every_subcommand_on_one_line_and_each_has_an_example():
    from qcar_sym.cli import _command_modules

    code, out, _ = run("--help")
    assert code == 0
    names = []
    for mod in _command_modules():
        name = mod.__name__.rsplit(".", 1)[1]
        names.append(name)
        line = next(ln for ln in out.splitlines() if ln.strip().startswith(name + " "))
        assert len(line.split(name, 1)[1].strip()) > 10, f"{name} has no one-line help"
        c2, sub_help, _ = run(name, "--help")
        assert c2 == 0 and f"example: python -m qcar_sym {name}" in sub_help
    assert {"reproduce", "report", "analyse", "optimise", "simulate", "book"} <= set(names)
