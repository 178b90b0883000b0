"""Issue 17 item 5, the cases the other CLI tests leave out: ``analyse --json`` and
``optimise --json`` print the same object with and without ``--model quarter``, ``--ct 0``
and ``--param m1=<its value>``, at Tab. 1 and two other cars (``simulate``: test_cli_simulate)."""

import pytest
from conftest import error_of

#: Tab. 1, a heavier car and a light one: each as the quarter-car flags, and its m1.
CARS = {
    "tab1": ([], "200"),
    "heavy": (["--m1", "320", "--m2", "45", "--cs", "2100", "--k1", "16000", "--k2", "250000"], "320"),
    "light": (["--m1", "250", "--k1", "12000", "--cs", "1000"], "250"),
}


def _out(argv, capsys):
    code, out, err = error_of(argv, capsys)
    assert code == 0, err
    return out


def _variants(base, flags, m1):
    return [
        [*base, "--model", "quarter", *flags],
        [*base, *flags, "--ct", "0"],
        [*base, *flags, "--model", "quarter", "--ct", "0"],
        [*base, *[f for f in flags if f not in ("--m1", m1)], "--param", f"m1={m1}"],
        [*base, "--model", "quarter", *[f for f in flags if f not in ("--m1", m1)], "--param", f"m1={m1}"],
    ]


@pytest.mark.parametrize("car", CARS)
def test_analyse_prints_the_same_bytes_whatever_flag_names_the_same_car(car, capsys):
    flags, m1 = CARS[car]
    base = ["analyse", "--json"]
    plain = _out([*base, *flags], capsys)
    for argv in _variants(base, flags, m1):
        assert _out(argv, capsys) == plain, argv


def _as_params(flags):
    return [x for k, v in zip(flags[::2], flags[1::2], strict=True) for x in ("--param", f"{k[2:]}={v}")]


@pytest.mark.parametrize("car", CARS)
def test_optimise_prints_the_same_bytes_whatever_flag_names_the_same_car(car, capsys):
    flags, m1 = CARS[car]
    params = _as_params(flags)
    rest = [
        x for k, v in zip(params[::2], params[1::2], strict=True) if not v.startswith("m1=") for x in (k, v)
    ]
    base = ["optimise", "--method", "sqp", "--json"]
    plain = _out([*base, *rest, "--param", f"m1={m1}"], capsys)
    if car == "tab1":
        assert _out(base, capsys) == plain  # m1 = 200 is Tab. 1's
    for argv in (
        [*base, "--model", "quarter", "--param", f"m1={m1}", *rest],
        [*base, "--param", f"m1={m1}", *rest, "--ct", "0"],
        [*base, "--model", "quarter", *rest, "--param", f"m1={m1}", "--ct", "0"],
    ):
        assert _out(argv, capsys) == plain, argv
