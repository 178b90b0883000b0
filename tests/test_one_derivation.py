"""One derivation of the quarter car (issue 17): :mod:`qcar_sym.derivation` is a view of the
generic Lagrange derivation of the model ``quarter`` at ct = 0.  Compared here with the
quarter car derived independently by hand (energies in signals of time, Lagrange's
equations, the Jacobians, Cramer's rule): the same SymPy objects (``==`` and ``srepr``)
and the same LaTeX the notebooks display."""

import pytest
import sympy as sp

from qcar_sym import derivation as D
from qcar_sym.models.symbols import s, signal, sym, t

P = m1, m2, cs, k1, k2 = [sym(n) for n in ("m1", "m2", "cs", "k1", "k2")]
zk, zp, zr, fa = (signal(n) for n in ("zk", "zp", "zr", "fa"))
Q_ = (zk, zp)


def _jac(exprs, variables):
    J = sp.Matrix(exprs).jacobian(sp.Matrix(variables))
    assert all(sp.simplify(r) == 0 for r in sp.Matrix(exprs) - J * sp.Matrix(variables))
    return J


def by_hand():
    """The 2-DOF quarter car from its energies, independently of the model file."""
    T = m1 * zk.diff(t) ** 2 / 2 + m2 * zp.diff(t) ** 2 / 2
    V = k1 * (zk - zp) ** 2 / 2 + k2 * (zp - zr) ** 2 / 2
    R = cs * (zk.diff(t) - zp.diff(t)) ** 2 / 2
    Q = tuple(sp.diff(fa * (zk - zp), q) for q in Q_)
    L = T - V
    eom = tuple(
        sp.expand(sp.diff(L, q.diff(t)).diff(t) - sp.diff(L, q) + sp.diff(R, q.diff(t)) - Qi)
        for q, Qi in zip(Q_, Q, strict=True)
    )
    cols = [*(q.diff(t, 2) for q in Q_), *(q.diff(t) for q in Q_), *Q_, fa, zr]
    J = _jac(eom, cols)
    M, C, K, E = J[:, 0:2], J[:, 2:4], J[:, 4:6], -J[:, 6:8]
    Minv = M.inv()
    A = sp.Matrix(sp.BlockMatrix([[sp.zeros(2), sp.eye(2)], [-Minv * K, -Minv * C]])).applyfunc(sp.simplify)
    B = sp.Matrix(sp.BlockMatrix([[sp.zeros(2, 2)], [Minv * E]])).applyfunc(sp.simplify)
    outputs = {
        "zk": zk,
        "zp": zp,
        "body_acc": zk.diff(t, 2),
        "suspension_travel": zk - zp,
        "tyre_deflection": zp - zr,
        "tyre_force": k2 * (zr - zp),
    }
    return dict(energies=(T, V, R, Q), eom=eom, mck=(M, C, K, E), ss=(A, B), outputs=outputs)


HAND = by_hand()


def _same(a, b):
    assert a == b
    assert sp.srepr(a) == sp.srepr(b)
    assert sp.latex(a) == sp.latex(b)


def test_energies_equations_and_matrices_are_the_hand_derived_objects():
    T, V, R, Q = D.energies()
    for a, b in zip((T, V, R, *Q), (*HAND["energies"][:3], *HAND["energies"][3]), strict=True):
        _same(a, b)
    for a, b in zip(D.equations_of_motion(), HAND["eom"], strict=True):
        _same(a, b)
    for a, b in zip(D.mck(), HAND["mck"], strict=True):
        _same(a, b)
    for a, b in zip(D.state_space(), HAND["ss"], strict=True):
        _same(a, b)


@pytest.mark.parametrize("name", list(D.OUTPUTS))
def test_output_definitions_and_rows_are_the_hand_derived_objects(name):
    _same(D.output_definitions()[name], HAND["outputs"][name])
    A, B = HAND["ss"]
    xs = [*Q_, *(q.diff(t) for q in Q_)]
    xd = A * sp.Matrix(xs) + B * sp.Matrix([fa, zr])
    expr = sp.expand(HAND["outputs"][name].subs({q.diff(t, 2): xd[2 + i] for i, q in enumerate(Q_)}))
    row = _jac([expr], [*xs, fa, zr])
    Cm, Dm = D.state_space_outputs(name)
    _same(Cm, row[:, :4])
    _same(Dm, row[:, 4:])


def _laplace(expr):
    sub = {f.diff(t, k): s**k * sym(str(f.func)) for f in (zk, zp, zr, fa) for k in (2, 1)}
    return expr.subs(sub).subs({f: sym(str(f.func)) for f in (zk, zp, zr, fa)})


@pytest.mark.parametrize(
    "key",
    [*D.TRANSFER_FUNCTIONS, "body_acc/zr", "suspension_travel/zr", "tyre_force/zr", "tyre_deflection/fa"],
)
def test_laplace_matrix_and_transfer_functions_are_the_hand_derived_objects(key):
    M, C, K, E = HAND["mck"]
    Z = (M * s**2 + C * s + K).applyfunc(sp.expand)
    den = sp.Poly(sp.expand(Z.det()), s)
    for a, b in zip(D.laplace_matrix(), (Z, E), strict=True):
        _same(a, b)
    _same(D.characteristic_polynomial(), den)
    out, inp = key.split("/")
    j = ("fa", "zr").index(inp)
    q_num = Z.adjugate() * E[:, j]
    amp = {sym("zk"): q_num[0], sym("zp"): q_num[1], sym(inp): den.as_expr(), sym(("zr", "fa")[j]): 0}
    num = sp.Poly(sp.expand(_laplace(HAND["outputs"][out]).subs(amp, simultaneous=True)), s)
    got_num, got_den = D.transfer_function(key)
    _same(got_num, num)
    _same(got_den, den)
    # as the notebooks display them (notebook 01: factored over det Z; notebook 04: numerators)
    assert sp.latex(sp.factor(got_num.as_expr()) / got_den.as_expr()) == sp.latex(
        sp.factor(num.as_expr()) / den.as_expr()
    )
    assert sp.simplify(got_num.as_expr() / got_den.as_expr() - num.as_expr() / den.as_expr()) == 0


def test_the_view_is_the_generic_quarter_model_at_zero_tyre_damping():
    from qcar_sym.derivation import model as DM

    X = DM.matrices("quarter")
    S = DM.symbols("quarter")
    M, C, K, E = D.mck()
    assert M == X.M and K == X.K and C == X.C.subs(S.p["ct"], 0)
    assert E == sp.Matrix.hstack(X.F, X.Gk) and X.Gc.subs(S.p["ct"], 0) == sp.zeros(2, 1)


def test_unknown_names_keep_their_messages():
    with pytest.raises(KeyError, match="unknown output 'wheel_acc'; choose one of zk, zp"):
        D.state_space_outputs("wheel_acc")
    with pytest.raises(KeyError, match="transfer function must be 'output/input'"):
        D.transfer_function("zk")
    with pytest.raises(KeyError, match="unknown input 'ct'; choose one of fa, zr"):
        D.transfer_function("zk/ct")


def test_hurwitz_determinants_are_the_hand_built_hurwitz_minors():
    from qcar_sym.derivation import analysis as X

    M, C, K, _ = HAND["mck"]
    a4, a3, a2, a1, a0 = sp.Poly(sp.expand((M * s**2 + C * s + K).det()), s).all_coeffs()
    H = sp.Matrix([[a3, a1, 0, 0], [a4, a2, a0, 0], [0, a3, a1, 0], [0, a4, a2, a0]])
    for k, h in enumerate(X.hurwitz_determinants(), start=1):
        _same(h, sp.factor(H[:k, :k].det()))
