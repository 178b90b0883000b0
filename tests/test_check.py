"""``check``: a formula of anyone's checked against the derivation (issue 10, item 6).

``qcar_sym.check.engine`` and ``qcar_sym.formula.parser`` are imported when a test runs, not at
collection: Hypothesis draws part of its examples from the numeric constants of the
project modules already imported, so importing them at collection would change the
examples of the property tests of every test file collected before this one.
"""

import ast
import builtins
import importlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from conftest import error_of
from hypothesis import assume, given
from hypothesis import strategies as st

from qcar_sym.cli import main
from qcar_sym.derivation import transfer_function
from qcar_sym.models.symbols import s, signal, sym, t
from qcar_sym.paper import printed as paper


def _lazy(module, name):
    def call(*args, **kwargs):
        return getattr(importlib.import_module(module), name)(*args, **kwargs)

    call.__name__ = name
    return call


check = _lazy("qcar_sym.check.engine", "check")
list_quantities = _lazy("qcar_sym.check.engine", "list_quantities")
name_table = _lazy("qcar_sym.check.engine", "name_table")
quantities = _lazy("qcar_sym.check.engine", "quantities")
parse = _lazy("qcar_sym.formula.parser", "parse")
check_dimensions = _lazy("qcar_sym.formula.parser", "check_dimensions")

ROOT = Path(__file__).resolve().parents[1]
m1, m2, cs, k1, k2 = (sym(n) for n in ("m1", "m2", "cs", "k1", "k2"))

# eq. 25 derived by hand: Laplace transform of the two equations of motion (fa = 0),
#   (m1 s^2 + cs s + k1) Zk - (cs s + k1) Zp = 0
#   -(cs s + k1) Zk + (m2 s^2 + cs s + k1 + k2) Zp = k2 Zr
# Cramer's rule: Zk/Zr = k2 (cs s + k1) / det, the determinant left unexpanded here.
EQ25_BY_HAND = "k2*(cs*s + k1)/((m1*s**2 + cs*s + k1)*(m2*s**2 + cs*s + k1 + k2) - (cs*s + k1)**2)"
# the same as the paper prints it (expanded denominator) and the MATLAB listing's numerator
EQ25_PRINTED = (
    "k2*(k1 + cs*s)/(m2*m1*s**4 + (m1 + m2)*cs*s**3 + (k2*m1 + (m1 + m2)*k1)*s**2 + k2*cs*s + k2*k1)"
)
EQ25_LISTING = (
    "(k2*k1*cs*s + k2*k1)/(m2*m1*s**4 + (m1 + m2)*cs*s**3 + (k2*m1 + (m2 + m1)*k1)*s**2 + k2*cs*s + k2*k1)"
)
# a plausible slip: the k2 m1 s^2 term of the denominator dropped
EQ25_WRONG = "k2*(k1 + cs*s)/(m1*m2*s**4 + (m1 + m2)*cs*s**3 + (m1 + m2)*k1*s**2 + k2*cs*s + k2*k1)"
# eq. 1, body line as printed: m1 zk'' = fa - k1 (zk - zp) - cs (zp' - zk'), as lhs - rhs
EQ1_BODY_PRINTED = "m1*zk_dd - (fa - k1*(zk - zp) - cs*(zp_d - zk_d))"
EQ1_BODY_CORRECT = "m1*zk_dd - (fa - k1*(zk - zp) - cs*(zk_d - zp_d))"
EQ1_BODY_NEGATED = "fa - k1*(zk - zp) - cs*(zk_d - zp_d) - m1*zk_dd"


def run_cli(*argv):
    p = subprocess.run(
        [sys.executable, "-m", "qcar_sym", "check", *argv], capture_output=True, text=True, timeout=120
    )
    return p.returncode, p.stdout, p.stderr


def names(key="eom.zk"):
    return quantities()[key].names


def back(text, key):
    """A difference printed by check, read again with the whitelist parser."""
    return parse(text, quantities()[key].names).expr


# ---------------------------------------------------------------- eq. 25


def test_hand_derived_eq25_is_the_derivation_and_solves_the_laplace_system():
    mine = parse(EQ25_BY_HAND, names("zk/zr")).expr
    num, den = transfer_function("zk/zr")
    assert sp.cancel(mine - num.as_expr() / den.as_expr()) == 0
    # independent of SymPy: solve (M s^2 + C s + K) z = (0, k2 zr) with numpy at Tab. 1
    p = {m1: 200.0, m2: 33.0, cs: 1600.0, k1: 9000.0, k2: 2e5}
    M = np.diag([200.0, 33.0])
    C = np.array([[1600.0, -1600], [-1600, 1600]])
    K = np.array([[9000.0, -9000], [-9000, 209000]])
    for w in (0.5, 6.0, 40.0, 300.0):
        z = np.linalg.solve(-(w**2) * M + 1j * w * C + K, np.array([0.0, 2e5]))
        val = complex(mine.subs(p).subs(s, 1j * w).evalf())
        assert abs(val - z[0]) <= 1e-12 * abs(z[0])


@pytest.mark.parametrize("formula", [EQ25_BY_HAND, EQ25_PRINTED])
def test_correct_eq25_is_equal_by_symbolic_proof(formula, capsys):
    code, out, err = error_of(["check", "--json", "--against", "zk/zr", formula], capsys)
    assert code == 0 and err == ""
    r = json.loads(out)
    assert r["equal"] is True and r["proof"] == "exact" and r["difference"] == "0"
    assert r["dimensionally_consistent"] is True and r["first_inconsistent_term"] is None
    assert r["numeric_check"] < 1e-20 and "constant_factor" not in r


def test_printed_eq25_is_the_papers():
    assert sp.simplify(parse(EQ25_PRINTED, names("zk/zr")).expr - paper.eq25()) == 0


def test_wrong_eq25_differs_and_the_difference_is_right(capsys):
    code, out, _ = error_of(["check", "--json", "--against", "zk/zr", EQ25_WRONG], capsys)
    assert code == 1
    r = json.loads(out)
    assert r["equal"] is False and r["proof"] == "exact" and r["dimensionally_consistent"] is True
    assert "constant_factor" not in r
    # yours - model's, computed here directly: same numerator over two denominators
    wrong_den = m1 * m2 * s**4 + (m1 + m2) * cs * s**3 + (m1 + m2) * k1 * s**2 + k2 * cs * s + k2 * k1
    right_den = wrong_den + k2 * m1 * s**2
    expected = k2 * (k1 + cs * s) / wrong_den - k2 * (k1 + cs * s) / right_den
    assert sp.cancel(back(r["difference"], "zk/zr") - expected) == 0
    assert r["numeric_check"] > 1e-3


def test_matlab_listing_numerator_is_dimensionally_wrong(capsys):
    code, out, _ = error_of(["check", "--json", "--against", "zk/zr", EQ25_LISTING], capsys)
    assert code == 1
    r = json.loads(out)
    assert r["equal"] is False and r["dimensionally_consistent"] is False
    # k2 k1 cs s: (kg s^-2)(kg s^-2)(kg s^-1)(s^-1); the numerator needs k2 k1's kg^2 s^-4
    assert r["first_inconsistent_term"] == "k2*k1*cs*s"
    assert r["term_dimension"] == "kg^3 s^-6" and r["expected_dimension"] == "kg^2 s^-4"


def test_constant_factor_of_a_transfer_function_is_reported_not_accepted():
    r = check("zk/zr", f"-({EQ25_PRINTED})/2")
    assert r["equal"] is False and r["constant_factor"] == -0.5


def test_ratio_in_any_arrangement():
    # numerator and denominator both divided by m1 m2: still exactly zk/zr
    text = (
        "(k2*k1/(m1*m2) + k2*cs*s/(m1*m2))/(s**4 + (1/m1 + 1/m2)*cs*s**3"
        " + (k2/m2 + k1/m1 + k1/m2)*s**2 + k2*cs*s/(m1*m2) + k2*k1/(m1*m2))"
    )
    r = check("zk/zr", text)
    assert r["equal"] is True and r["dimensionally_consistent"] is True


# ---------------------------------------------------------------- eq. 1


def test_eq1_body_as_printed_is_the_papers():
    d = sp.Derivative
    rename = {
        d(signal("zk"), (t, 2)): sp.Symbol("zk_dd"),
        d(signal("zk"), t): sp.Symbol("zk_d"),
        d(signal("zp"), t): sp.Symbol("zp_d"),
    }
    printed = paper.eq1()[0].xreplace(rename).xreplace({signal(n): sym(n) for n in ("zk", "zp", "fa")})
    assert sp.expand(parse(EQ1_BODY_PRINTED, names()).expr - printed) == 0


def test_eq1_sign_flipped_damper_differs_without_a_constant_factor(capsys):
    code, out, _ = error_of(["check", "--json", "--against", "eom.zk", EQ1_BODY_PRINTED], capsys)
    assert code == 1
    r = json.loads(out)
    assert r["equal"] is False and r["dimensionally_consistent"] is True and "constant_factor" not in r
    zk_d, zp_d = sp.symbols("zk_d zp_d")
    assert sp.expand(back(r["difference"], "eom.zk") - (-2 * cs * (zk_d - zp_d))) == 0


def test_eq1_correct_equation_and_its_negation(capsys):
    assert error_of(["check", "--against", "eom.zk", EQ1_BODY_CORRECT], capsys)[0] == 0
    code, out, _ = error_of(["check", "--json", "--against", "eom.zk", EQ1_BODY_NEGATED], capsys)
    r = json.loads(out)
    assert code == 1 and r["equal"] is False and r["constant_factor"] == -1
    # a formula starting with '-' goes after --
    code, out, _ = error_of(["check", "--against", "eom.zk", "--", f"-({EQ1_BODY_NEGATED})"], capsys)
    assert code == 0, out


def test_eq1_wheel_line_as_printed_is_right():
    r = check("eom.zp", "m2*zp_dd - (-fa + k1*(zk - zp) + cs*(zk_d - zp_d) - k2*(zp - zr))")
    assert r["equal"] is True


def test_equation_with_a_force_term_of_wrong_dimension():
    r = check("eom.zk", "m1*zk_dd + cs*(zk - zp) + k1*(zk - zp) - fa")
    assert r["equal"] is False and r["dimensionally_consistent"] is False
    assert r["first_inconsistent_term"] == "cs*(zk - zp)"
    assert r["term_dimension"] == "kg m s^-1" and r["expected_dimension"] == "kg m s^-2"


# ---------------------------------------------------------------- M, C, K and RMS


def test_matrix_entries():
    assert check("K[2,2]", "k1 + k2")["equal"] is True
    assert check("C[1,2]", "-cs")["equal"] is True
    assert check("M[1,2]", "0")["equal"] is True  # zero fits every dimension
    r = check("K[2,2]", "k2")
    assert r["equal"] is False and "constant_factor" not in r
    r = check("M[1,1]", "m1*k1")
    assert r["dimensionally_consistent"] is False and r["term_dimension"] == "kg^2 s^-2"


def test_paper_eq29_first_term_is_found_and_the_corrected_variance_is_equal():
    printed = "pi*R*V*(k2*cs/(2*m1**(3/2)*k1**(1/2)) + (m1 + m2)*k1**2/(2*cs*m1**2))"
    r = check("var.body_acc", printed)
    assert r["equal"] is False and r["dimensionally_consistent"] is False
    assert r["first_inconsistent_term"] == "k2*cs/(2*m1**(3/2)*k1**(1/2))"
    assert (r["term_dimension"], r["expected_dimension"]) == ("s^-2", "s^-3")
    fixed = "q*(k2*cs/(2*m1**2) + (m1 + m2)*k1**2/(2*cs*m1**2))"
    r = check("var.body_acc", fixed)
    assert r["equal"] is True and r["proof"] == "exact"


def test_radicals_of_positive_parameters_are_decided_symbolically():
    r = check("var.suspension_travel", "q*(m1 + m2)*sqrt(k1)*sqrt(m1)/(2*cs*sqrt(k1*m1))")
    assert r["equal"] is True and r["proof"] == "exact"
    r = check("var.suspension_travel", "q*(m1 + m2)*sqrt(m1*k1)/(2*m1*cs)")  # eq. 30 as printed
    assert r["equal"] is False and r["proof"] == "exact" and r["dimensionally_consistent"] is False


# issue 19 item 9: formulas a 30-digit evaluation with a 1e-12 tolerance called equal
_ZKZR = f"({EQ25_BY_HAND})"
WRONG_BUT_CLOSE = [
    # decimals rounded through a float
    EQ25_BY_HAND.replace("k2*(cs*s + k1)", "k2*(cs*s + 1.00000000000000001*k1)", 1),
    f"{_ZKZR}*1.0000000000000000000000000001",
    # relative errors below the old tolerance: with a radical, and rational
    f"{_ZKZR}*(1 + 10**-13*sqrt(2))",
    f"{_ZKZR}*(1 + 10**-13)",
    # a difference far below the old tolerance, and one concentrated near s = 12345 i
    f"{_ZKZR} + 10**-30*10**-30*k1/k2",
    f"{_ZKZR} + 10**-20/(1 + 10**30*(s**2 + 12345**2)**2)",
    # a difference confined to one corner of the parameter box
    f"{_ZKZR}*(1 + (cs/(cs + 10**12))**8)",
    # a difference in a radical that does not cancel
    f"{_ZKZR}*(1 + 10**-20*(sqrt(k1 + k2) - sqrt(k1 + 2*k2)))",
]


@pytest.mark.parametrize("formula", WRONG_BUT_CLOSE)
def test_close_but_wrong_formulas_are_not_equal(formula, capsys):
    code, out, err = error_of(["check", "--json", "--against", "zk/zr", formula], capsys)
    r = json.loads(out)
    assert code == 1 and r["equal"] is False and err == ""


def test_decimal_literals_are_read_exactly_from_their_digits():
    r = check("K[2,2]", "1.00000000000000001*k1 + k2")
    assert r["equal"] is False and r["difference"] == "k1/100000000000000000"
    assert check("K[2,2]", "0.1*k1 + 0.9*k1 + 1e0*k2")["equal"] is True


def test_a_constant_factor_other_than_one_is_never_equal():
    r = check("zk/zr", f"{_ZKZR}*(1 + 10**-13)")
    assert r["equal"] is False and r["proof"] == "exact" and r["constant_factor"] == 1.0000000000001
    r = check("zk/zr", f"{_ZKZR}*(1 + 10**-13*sqrt(2))")
    assert r["equal"] is False and r["proof"] == "numeric"
    assert r["constant_factor"] == pytest.approx(1 + 2**0.5 * 1e-13, rel=1e-15)


def test_a_factor_closer_to_one_than_a_float_is_reported_exactly():
    r = check("zk/zr", f"{_ZKZR}*1.0000000000000000000000000001")
    assert (
        r["equal"] is False
        and r["constant_factor"] == "10000000000000000000000000001/10000000000000000000000000000"
    )


def test_exact_proof_reports_its_schwartz_zippel_bound():
    r = check("zk/zr", EQ25_BY_HAND)
    assert r["equal"] is True and r["exact_points"] == 16 and r["grid"] == 2**62
    assert r["error_bound"] == pytest.approx((r["degree_bound"] / 2**62) ** 16)
    assert r["degree_bound"] >= 9  # the cross-multiplied numerator has total degree 9


def test_radical_formula_agreeing_numerically_is_not_proven_exit_3(capsys):
    formula = f"{_ZKZR}*sqrt(3 + 2*sqrt(2))/(1 + sqrt(2))"  # sqrt(3 + 2 sqrt 2) = 1 + sqrt 2
    code, out, err = error_of(["check", "--json", "--against", "zk/zr", formula], capsys)
    r = json.loads(out)
    assert code == 3 and r["equal"] is None and r["proof"] == "numeric"
    agreement = r["numeric_agreement"]
    assert agreement["digits"] == 50 and agreement["points"] == 16
    assert agreement["max_relative_difference"] < 1e-40
    code, out, _ = error_of(["check", "--against", "zk/zr", formula], capsys)
    assert code == 3 and "NOT proven" in out


def test_half_car_transfer_function_is_decided_exactly():
    from qcar_sym.check.engine import get_model
    from qcar_sym.formula import parser

    half = get_model("half")
    num, den = sp.fraction(quantities(half)["zs/zrf"].reference())
    text = f"({sp.sstr(num)})/({sp.sstr(den)})"  # 6.8 kB: within MAX_LENGTH, no patch needed
    assert len(text) <= parser.MAX_LENGTH
    r = check("zs/zrf", text, half)
    assert r["equal"] is True and r["proof"] == "exact" and r["error_bound"] < 1e-200
    r = check("zs/zrf", f"({text})*(1 + 10**-13)", half)
    assert r["equal"] is False and r["proof"] == "exact" and r["constant_factor"] == 1.0000000000001


def test_every_half_car_quantity_can_be_typed_on_the_command_line(capsys):
    """The length limit admits each half-car reference in expanded form; the CLI decides the longest exactly."""
    from qcar_sym.check.engine import get_model
    from qcar_sym.formula import parser

    half = quantities(get_model("half"))
    lengths = {k: len(sp.sstr(q.reference())) for k, q in half.items()}
    assert max(lengths.values()) <= parser.MAX_LENGTH < 131072  # one argv string on Linux
    key = max(lengths, key=lengths.get)
    code, out, _ = error_of(
        ["check", "--json", "--model", "half", "--against", key, sp.sstr(half[key].reference())], capsys
    )
    r = json.loads(out)
    assert code == 0 and r["equal"] is True and r["proof"] == "exact"


def test_g_is_a_name_where_a_tyre_load_ratio_needs_it():
    from qcar_sym.check.engine import formula_text, get_model

    seat = get_model("quarter-seat")
    ref = quantities(seat)["tyre_load_ratio/fa"].reference()
    assert "g" in quantities(seat)["tyre_load_ratio/fa"].names
    assert check("tyre_load_ratio/fa", formula_text(ref), seat)["equal"] is True
    g = next(x for x in ref.free_symbols if x.name == "g")
    assert check("tyre_load_ratio/fa", formula_text(ref.subs(g, 10)), seat)["equal"] is False


def test_numeric_check_is_seeded():
    a = check("zk/zr", EQ25_WRONG)["numeric_check"]
    assert a == check("zk/zr", EQ25_WRONG)["numeric_check"]
    assert a != check("zk/zr", EQ25_WRONG, seed=1)["numeric_check"]


# ---------------------------------------------------------------- the quantity list


def test_list_names_every_quantity_kind(capsys):
    code, out, _ = error_of(["check", "--list", "--json"], capsys)
    assert code == 0
    keys = {r["key"] for r in json.loads(out)}
    assert {"zk/zr", "zp/zr", "zk/fa", "zp/fa", "body_acc/zr", "tyre_force/fa", "eom.zk", "eom.zp"} <= keys
    assert {f"{x}[{i},{j}]" for x in "MCK" for i in (1, 2) for j in (1, 2)} <= keys
    assert {"var.body_acc", "var.suspension_travel", "var.tyre_load_ratio"} <= keys
    code, text, _ = error_of(["check", "--list"], capsys)
    assert code == 0 and "eom.zk" in text and "zk_dd" in text and "M[1,1]" in text


def test_every_listed_residual_convention_is_the_model_residual():
    for row in list_quantities():
        if row["kind"] == "equation":
            residual = row["convention"].removeprefix("residual ").removesuffix(" = 0")
            assert check(row["key"], residual)["equal"] is True


def test_every_reference_checks_equal_against_itself_and_is_consistent():
    for key, q in quantities().items():
        r = check(key, sp.sstr(q.reference()), points=3)
        assert r["equal"] is True and r["dimensionally_consistent"] is True, key


def _rational_dimension(expr):
    """Dimension of num/den from the monomials of the expanded numerator and denominator."""
    from qcar_sym.formula.dimensions import term_dimensions

    num, den = sp.fraction(sp.together(expr))
    (d_num,), (d_den,) = ({d for _, d in term_dimensions(part)} for part in (num, den))
    return tuple(a - b for a, b in zip(d_num, d_den, strict=True))


def test_quantity_dimensions_agree_term_by_term():
    """The quantity table's dimensions (output over input, from the outputs' definitions)
    against those of the reference's expanded numerator and denominator, monomial by monomial."""
    for key, q in quantities().items():
        ref = q.reference()
        if q.kind in ("transfer_function", "variance", "matrix_entry") and ref != 0:
            assert _rational_dimension(ref) == q.dimension, key


def test_another_model_plugs_in():
    """A 1-DOF mass-spring-damper as a QuantitySource: quantities and check work unchanged."""
    from qcar_sym.check.engine import QUARTER, QuantitySource
    from qcar_sym.formula.parser import FormulaError

    zk = signal("zk")
    eom = (m1 * zk.diff(t, 2) + cs * zk.diff(t) + k1 * zk - signal("fa"),)
    one = QuantitySource(
        name="one-dof",
        description="1-DOF body on a spring and damper",
        parameters=("m1", "cs", "k1"),
        coordinates=("zk",),
        inputs=("fa",),
        outputs={"zk": "body displacement [m]"},
        road=(),
        dimensions=QUARTER.dimensions,
        ranges=QUARTER.ranges,
        equations_of_motion=lambda: eom,
        matrices=lambda: {"M": sp.Matrix([[m1]]), "C": sp.Matrix([[cs]]), "K": sp.Matrix([[k1]])},
        transfer_function=lambda key: (sp.Poly(1, s), sp.Poly(m1 * s**2 + cs * s + k1, s)),
        output_definitions=lambda: {"zk": zk},
        variances={},
        variance_meanings={},
        identities=lambda: {},
    )
    assert set(quantities(one)) == {"zk/fa", "eom.zk", "M[1,1]", "C[1,1]", "K[1,1]"}
    assert check("zk/fa", "1/(m1*s**2 + cs*s + k1)", one)["equal"] is True
    assert check("eom.zk", "m1*zk_dd + cs*zk_d + k1*zk - fa", one)["equal"] is True
    with pytest.raises(FormulaError, match="unknown name 'zp'"):
        check("eom.zk", "m1*zk_dd + zp", one)


# ---------------------------------------------------------------- bad input


def _assert_bad(code, out, err, message):
    assert code == 2, (out, err)
    assert out == "" and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert message in err, err


@pytest.mark.parametrize(
    ("formula", "message"),
    [
        ("__import__('os').system('echo hi')", "function call other than sqrt"),
        ("m1.__class__", "attribute access"),
        ("(lambda: m1)()", "function call other than sqrt"),
        ("lambda: m1", "lambda"),
        ("m1[0]", "subscripts"),
        ("[m1 for m1 in (1, 2)]", "comprehensions"),
        ("(m1 for m1 in (1,))", "comprehensions"),
        ("2**2**2**99", "exponent 99"),
        ("k1**100", "exponent 100 is too large"),
        ("((k1**30)**30)**30", "nested exponents multiply"),
        ("k1**m1", "an exponent must be a constant number"),
        ("m1 + " * 5000 + "m1", "formula too long"),  # 25002 characters > MAX_LENGTH
        ("-" * 150 + "m1", "nested too deeply"),
        ("k1^2", "write ** (e.g. s**2"),
        ("m1*zk_dd = fa", "lhs - rhs"),
        ("2s", "not a valid formula"),
        ("m1 // 2", "'//'"),
        ("open('x')", "function call other than sqrt"),
        ("1/(k1 - k1)", "division by zero"),
        ("'m1'", "the constant 'm1'"),
        ("9" * 60, "more than 50 digits"),
        ("", "empty formula"),
        ("m1*zk_dd # + fa", "comments (#)"),
    ],
)
def test_bad_formulas_are_one_line_errors(formula, message, capsys):
    _assert_bad(*error_of(["check", "--against", "eom.zk", "--", formula], capsys), message)


def test_unknown_name_lists_the_allowed_names(capsys):
    code, out, err = error_of(["check", "--against", "zk/zr", "k2*(k1 + c*s)"], capsys)
    _assert_bad(code, out, err, "unknown name 'c'; allowed names: ")
    assert all(n in err for n in ("m1", "m2", "cs", "k1", "k2", "s", "pi", "sqrt"))


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--against", "zk/zz", "k1"], "unknown quantity 'zk/zz'"),
        (["--model", "full", "--against", "zk/zr", "k1"], "invalid choice: 'full'"),
        (["--against", "zk/zr"], "give the formula"),
        (["k1"], "give --against QUANTITY"),
        (["--list", "--against", "zk/zr"], "--list takes no"),
    ],
)
def test_bad_arguments_are_one_line_errors(argv, message, capsys):
    _assert_bad(*error_of(["check", *argv], capsys), message)


def test_code_injection_has_no_side_effect(tmp_path):
    marker = tmp_path / "INJECTED"
    attempts = [
        f"__import__('os').system('touch {marker}')",
        f"__import__('pathlib').Path('{marker}').touch()",
        f"(lambda: __import__('os').system('touch {marker}'))()",
        f"[__import__('os').system('touch {marker}') for _ in (1,)]",
        f"m1.__class__.__base__.__subclasses__()[0]('{marker}')",
    ]
    for text in attempts:
        code, out, err = run_cli("--against", "zk/zr", text)
        _assert_bad(code, out, err, "not allowed in a formula")
    assert not marker.exists()


def test_user_text_never_reaches_eval_or_sympify(monkeypatch):
    from sympy.parsing import sympy_parser

    seen = []
    targets = [(builtins, "eval"), (builtins, "exec"), (sympy_parser, "parse_expr"), (sp, "parse_expr")]
    for mod, name in [*targets, (sp, "sympify")]:
        real = getattr(mod, name)

        def spy(*args, _real=real, **kwargs):
            seen.extend(a for a in args if isinstance(a, str))
            return _real(*args, **kwargs)

        monkeypatch.setattr(mod, name, spy)
    text = "k2*(k1 + cs*s)/(m1*m2*s**4 + 1) + 17*k1/k2"
    check("zk/zr", text)
    assert not any("17*k1" in a for a in seen)


def test_parser_modules_name_no_evaluator():
    for path in ("qcar_sym/formula/parser.py", "qcar_sym/check/engine.py", "qcar_sym/cli/check.py"):
        tree = ast.parse((ROOT / path).read_text())
        called = {
            (n.func.attr if isinstance(n.func, ast.Attribute) else getattr(n.func, "id", None))
            for n in ast.walk(tree)
            if isinstance(n, ast.Call)
        }
        assert not called & {"eval", "exec", "parse_expr", "lambdify", "compile", "S"}, path
        if path != "qcar_sym/check/engine.py":
            assert "sympify" not in called, path


# ---------------------------------------------------------------- parser properties


def test_a_formula_over_several_lines_is_one_formula():
    r = check("eom.zk", "m1*zk_dd\n  + cs*(zk_d - zp_d)\n\t+ k1*(zk - zp) - fa")
    assert r["equal"] is True
    r = check("eom.zk", "m1*zk_dd\n  + cs*(zk_d - zp_d)\n+ k1*(zk - zp) - fa*m1")
    assert r["first_inconsistent_term"] == "fa*m1"


def test_precedence_is_pythons():
    x = names("zk/zr")
    ks = x["s"].symbol
    assert parse("-s**2", x).expr == -(ks**2)
    assert parse("2**3**2", x).expr == 512
    assert parse("k1 - k2 - m1", x).expr == (k1 - k2) - m1
    assert parse("k1/k2/m1", x).expr == (k1 / k2) / m1
    assert parse("s**-1", x).expr == 1 / ks
    assert parse("s**(1/2) * 0.25", x).expr == sp.sqrt(ks) / 4


#: The names of an equation-of-motion formula (checked against the engine's list below).
_EOM_NAMES = ("cs", "fa", "k1", "k2", "m1", "m2", "zk", "zk_d", "zk_dd", "zp", "zp_d", "zp_dd", "zr")
_LEAF = st.one_of(
    st.integers(0, 1000).map(lambda n: ("int", n)),
    st.sampled_from(_EOM_NAMES).map(lambda n: ("name", n)),
    st.just(("pi",)),
)


def _extend(children):
    return st.one_of(
        st.tuples(st.sampled_from("+-*"), children, children),
        st.tuples(st.just("**"), children, st.integers(0, 3)),
        st.tuples(st.just("neg"), children),
        st.tuples(st.just("/"), children, st.integers(1, 9)),
    )


def _render(tree):
    op = tree[0]
    if op == "int":
        return str(tree[1])
    if op in ("name", "pi"):
        return tree[1] if op == "name" else "pi"
    if op == "neg":
        return f"-({_render(tree[1])})"
    if op in ("**", "/"):
        return f"({_render(tree[1])}){op}{tree[2]}"
    return f"({_render(tree[1])}) {op} ({_render(tree[2])})"


def _direct(tree, symbols):
    """The SymPy expression of a tree, built with SymPy's own operators."""
    op = tree[0]
    if op == "int":
        return sp.Integer(tree[1])
    if op == "name":
        return symbols[tree[1]]
    if op == "pi":
        return sp.pi
    if op == "neg":
        return -_direct(tree[1], symbols)
    if op == "**":
        return _direct(tree[1], symbols) ** tree[2]
    if op == "/":
        return _direct(tree[1], symbols) / sp.Integer(tree[2])
    a, b = _direct(tree[1], symbols), _direct(tree[2], symbols)
    return a + b if op == "+" else a - b if op == "-" else a * b


def test_property_names_are_the_equation_names():
    assert set(_EOM_NAMES) | {"g"} == set(quantities()["eom.zk"].names)
    assert set(_EOM_NAMES) < set(name_table())


@given(st.recursive(_LEAF, _extend, max_leaves=12))
def test_parser_builds_what_sympy_builds(tree):
    from qcar_sym.formula.parser import FormulaError

    names = quantities()["eom.zk"].names
    direct = _direct(tree, {n: v.symbol for n, v in names.items()})
    try:
        parsed = parse(_render(tree), names).expr
    except FormulaError as exc:  # only the size limits may refuse a whitelisted formula
        assert "too" in str(exc) or "exponents multiply" in str(exc), exc
        assume(False)
    assert parsed == direct


_PARAMS = ("m1", "m2", "cs", "k1", "k2")


@given(st.lists(st.tuples(st.sampled_from(_PARAMS), st.integers(-3, 3)), min_size=1, max_size=5))
def test_dimension_of_a_monomial_is_the_sum_of_its_factors(factors):
    from qcar_sym.formula.dimensions import DIMENSIONS

    text = "*".join(f"{n}**({e})" for n, e in factors)
    expected = tuple(sum(e * DIMENSIONS[n][i] for n, e in factors) for i in range(3))
    f = parse(text, names())
    assert check_dimensions(f, expected).consistent
    wrong = (expected[0] + 1, *expected[1:])
    r = check_dimensions(parse(f"{text} + m1*({text})", names()), expected)
    assert not r.consistent and r.term == f"m1*({text})" and r.term_dimension == wrong


def test_text_verdict_is_short(capsys):
    code, out, _ = error_of(["check", "--against", "zk/zr", EQ25_LISTING], capsys)
    assert code == 1 and out.startswith("zk/zr: NOT equal") and "k2*k1*cs*s" in out
    assert len(out.splitlines()) <= 6
    code, out, _ = error_of(["check", "--against", "zk/zr", EQ25_PRINTED], capsys)
    assert code == 0 and out.startswith("zk/zr: equal")


def test_help_has_examples(capsys):
    code, out, _ = error_of(["check", "--help"], capsys)
    assert code == 0 and "example: python -m qcar_sym check --against zk/zr" in out


def test_main_cli_exit_codes_end_to_end():
    code, out, _ = run_cli("--json", "--against", "zk/zr", EQ25_LISTING)
    assert code == 1 and json.loads(out)["dimensionally_consistent"] is False
    code, out, _ = run_cli("--against", "zk/zr", EQ25_PRINTED)
    assert code == 0 and "equal" in out
    assert main(["check", "--list"]) == 0


def test_check_works_on_every_symbolic_model_of_the_registry(capsys):
    from qcar_sym.check.engine import get_model, model_names

    assert model_names() == ("quarter", "bounce-pitch", "quarter-seat", "half")
    # the half car's pitch stiffness and a wheel equation, typed by hand (ISO pitch: front at zs - a theta)
    code, out, _ = error_of(
        ["check", "--model", "half", "--against", "K[2,2]", "a**2*ksf + b**2*ksr", "--json"], capsys
    )
    assert code == 0 and json.loads(out)["proof"] == "exact"
    hand = "muf*zuf_dd + csf*(zuf_d - zs_d + a*theta_d) + ksf*(zuf - zs + a*theta) + ktf*(zuf - zrf) + ctf*(zuf_d - zrf_d) + faf"
    code, _, _ = error_of(["check", "--model", "half", "--against", "eom.zuf", hand], capsys)
    assert code == 0
    # a sign slip in the coupling term differs, with the factor reported
    code, out, _ = error_of(
        ["check", "--model", "half", "--against", "K[1,2]", "a*ksf - b*ksr", "--json"], capsys
    )
    res = json.loads(out)
    assert code == 1 and res["constant_factor"] == -1
    # the seat model: the seat row of K is (k3, -k3, 0)
    code, _, _ = error_of(["check", "--model", "quarter-seat", "--against", "K[1,2]", "--", "-k3"], capsys)
    assert code == 0
    assert get_model("QUARTER-SEAT").name == "quarter-seat"
    code, _, err = error_of(["check", "--model", "full", "--list"], capsys)
    assert code == 2 and "invalid choice" in err


def test_a_flat_sum_of_many_terms_is_one_level_of_nesting():
    formula = " + ".join(["k1/150"] * 150) + " + k2"
    assert check("K[2,2]", formula)["equal"] is True
