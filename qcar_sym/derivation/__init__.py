"""The paper's 2-DOF quarter car as signals of time (pure SymPy; paper sec. 2, 5, 6).

One derivation: every result here is a view of the generic Lagrange derivation
(:mod:`qcar_sym.derivation.model`) of the model ``quarter`` at tyre damping ct = 0 (the
paper's car), written in the paper's notation: ``zk(t)``, ``zp(t)``, ``zr(t)``,
``fa(t)`` as functions of time instead of the model's symbols, the inputs stacked as
``u = (fa, zr)``.  Nothing is derived at import; results are kept on disk as before.

Conventions (SI): ``zk`` body and ``zp`` wheel displacement (m, up positive, from
static equilibrium), ``zr`` road elevation (m), ``fa`` actuator force (N) acting
upward on the body and downward on the wheel.  State ``x = (zk, zp, zk', zp')``
(eq. 20), inputs ``u = (fa, zr)``.

Examples
--------
>>> from qcar_sym import derivation as D
>>> D.mck()[2]
Matrix([
[ k1,     -k1],
[-k1, k1 + k2]])
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from qcar_sym.models.quarter_names import COORDINATES, INPUTS, OUTPUTS, STATES, TRANSFER_FUNCTIONS
from qcar_sym.models.symbols import s, signal, t

from ..diskcache import persistent
from . import model as DM

__all__ = [
    "COORDINATES",
    "INPUTS",
    "OUTPUTS",
    "STATES",
    "TRANSFER_FUNCTIONS",
    "characteristic_polynomial",
    "energies",
    "equations_of_motion",
    "laplace_matrix",
    "mck",
    "output_definitions",
    "state_space",
    "state_space_outputs",
    "transfer_function",
]

_MODEL = "quarter"


@cache
def _to_signals() -> dict:
    """The model's symbols -> the paper's signals of time, and ct -> 0 (the paper's car)."""
    S = DM.symbols(_MODEL)
    subs = {S.p["ct"]: 0}
    for group, names in ((S.q, COORDINATES), (S.r, ("zr",)), (S.u, ("fa",))):
        for n in names:
            subs[group[n]] = signal(n)
    for group, names in ((S.v, COORDINATES), (S.rd, ("zr",))):
        for n in names:
            subs[group[n]] = signal(n).diff(t)
    subs.update({S.a[n]: signal(n).diff(t, 2) for n in COORDINATES})
    return subs


def _view(expr):
    """A generic-derivation expression or matrix in the paper's notation."""
    return expr.subs(_to_signals(), simultaneous=True)


def _poly(p: sp.Poly) -> sp.Poly:
    return sp.Poly(sp.expand(_view(p.as_expr())), s)


@cache
def energies() -> tuple[sp.Expr, sp.Expr, sp.Expr, tuple[sp.Expr, sp.Expr]]:
    """Kinetic energy T, potential V, Rayleigh dissipation R, generalised forces Q.

    Springs and damper are linear; ``fa`` does virtual work ``fa (d zk - d zp)``.
    """
    d, S = DM.definition(_MODEL), DM.symbols(_MODEL)
    Q = tuple(sum(S.u[k] * sp.diff(w, S.q[c]) for k, w in d.works.items()) for c in COORDINATES)
    return _view(d.T), _view(d.V), _view(d.D), tuple(_view(q) for q in Q)


@persistent
def equations_of_motion() -> tuple[sp.Expr, sp.Expr]:
    """Lagrange's equations with Rayleigh dissipation, as residuals ``= 0``.

    ``d/dt(dL/dq') - dL/dq + dR/dq' - Q = 0`` for q = zk, zp (the corrected eq. 1).
    """
    return tuple(_view(e) for e in DM.equations_of_motion(_MODEL))


@persistent
def mck() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix]:
    """Mass, damping, stiffness and input matrices (eq. 2-6).

    ``M z'' + C z' + K z = E u`` with z = (zk, zp), u = (fa, zr).
    """
    X = DM.matrices(_MODEL)
    return _view(X.M), _view(X.C), _view(X.K), _view(sp.Matrix.hstack(X.F, X.Gk))


@persistent
def state_space() -> tuple[sp.Matrix, sp.Matrix]:
    """``x' = A x + B u`` with x = (zk, zp, zk', zp'), u = (fa, zr) (eq. 20-22)."""
    M, C, K, E = mck()
    Minv = M.inv()
    A = sp.Matrix(sp.BlockMatrix([[sp.zeros(2), sp.eye(2)], [-Minv * K, -Minv * C]]))
    B = sp.Matrix(sp.BlockMatrix([[sp.zeros(2, 2)], [Minv * E]]))
    return A.applyfunc(sp.simplify), B.applyfunc(sp.simplify)


@cache
def output_definitions() -> dict[str, sp.Expr]:
    """Each output as a time-domain expression of the signals (see :data:`OUTPUTS`)."""
    outputs = DM.definition(_MODEL).outputs
    return {name: _view(outputs[name]) for name in OUTPUTS}


def _check_output(name: str) -> None:
    if name not in OUTPUTS:
        raise KeyError(f"unknown output {name!r}; choose one of {', '.join(OUTPUTS)}")


@persistent
def state_space_outputs(name: str) -> tuple[sp.Matrix, sp.Matrix]:
    """Output row ``y = C x + D u`` for one output name (accelerations eliminated).

    Parameters
    ----------
    name : str
        Output name (``zk``, ``zp``, ...).
    """
    _check_output(name)
    row = DM.output_rows(_MODEL)[name]
    A, B = state_space()
    Cq, Cv, Ca = (_view(m) for m in (row.Cq, row.Cv, row.Ca))
    C = sp.Matrix.hstack(Cq, Cv) + Ca * A[2:, :]
    Dm = sp.Matrix.hstack(_view(row.Du), _view(row.Dr)) + Ca * B[2:, :]
    return C.applyfunc(sp.expand), Dm.applyfunc(sp.expand)


@persistent
def laplace_matrix() -> tuple[sp.Matrix, sp.Matrix]:
    """``Z(s) q(s) = E u(s)`` with ``Z = M s^2 + C s + K`` (the corrected eq. 24)."""
    Z, _ = DM.laplace_matrix(_MODEL)
    return _view(Z), mck()[3]


@persistent
def characteristic_polynomial() -> sp.Poly:
    """``det Z(s)`` as a polynomial in s (the denominator of eq. 25)."""
    return _poly(DM.characteristic_polynomial(_MODEL))


@persistent
def transfer_function(key: str) -> tuple[sp.Poly, sp.Poly]:
    """Transfer function ``"output/input"`` as (numerator, denominator) polynomials.

    Solved from the Laplace matrix by Cramer's rule, so every transfer function
    shares the denominator ``det Z(s)`` (eq. 25 for ``zk/zr``).

    Parameters
    ----------
    key : str
        ``"output/input"``, e.g. ``"zk/zr"``.
    """
    try:
        out, inp = key.split("/")
    except ValueError:
        raise KeyError(f"transfer function must be 'output/input', got {key!r}") from None
    _check_output(out)
    if inp not in INPUTS:
        raise KeyError(f"unknown input {inp!r}; choose one of {', '.join(INPUTS)}")
    num, _ = DM.transfer_function(_MODEL, key)
    return _poly(num), characteristic_polynomial()
