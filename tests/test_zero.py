"""``derivation.zero.is_zero``: identities are zero, differences that vanish nowhere are not
(the numeric probe only ever proves non-zero; zeros are decided by cancel or simplify)."""

import pytest
import sympy as sp

from qcar_sym.derivation.zero import is_zero

x, y = sp.symbols("x y", positive=True)
zk = sp.Function("zk", real=True)(sp.Symbol("t", real=True))


@pytest.mark.parametrize(
    "expr",
    [
        (x + y) ** 2 - x**2 - 2 * x * y - y**2,
        x * (sp.log(x * y) - sp.log(x) - sp.log(y)),  # a single product: round-off only
        y * (sp.sin(x) ** 2 + sp.cos(x) ** 2 - 1),
        sp.sqrt(x) * sp.sqrt(y) - sp.sqrt(x * y),
        x / (x + y) + y / (x + y) - 1,
        sp.Matrix([[x - x, (x * y) / y - x]]),
        zk.diff() * x - x * sp.Derivative(zk, zk.args[0]),
    ],
)
def test_identities_are_zero(expr):
    assert is_zero(expr)


@pytest.mark.parametrize(
    "expr",
    [
        x / y - y / x,  # zero on x = y, not identically
        x * sp.Rational(1, 10**50),  # tiny but not zero
        (x + y) ** 2 - x**2 - y**2,
        sp.sqrt(x**2 + y**2) - x - y,
        zk.diff() - zk,
        sp.Matrix([[0, x - y]]),
    ],
)
def test_non_zero_expressions_are_not(expr):
    assert not is_zero(expr)
