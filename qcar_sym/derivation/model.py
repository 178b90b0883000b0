"""Equations of motion and linear system of any vehicle model (pure SymPy, cached).

Generic over :class:`qcar_sym.models.base.Model`: Lagrange's equations with Rayleigh
dissipation give, for coordinates q, actuator forces u and road elevations r,

    M q'' + C q' + K q = F u + Gk r + Gc r'

(:func:`matrices`).  Outputs are rows ``y = Cq q + Cv q' + Ca q'' + Dr r + Drd r' + Du u``
(:func:`output_rows`).  The Laplace-domain matrix is ``Z(s) = M s^2 + C s + K``; transfer
functions follow by Cramer's rule over det Z(s) (:func:`transfer_function`), for models
whose ``symbolic`` flag says the determinant is small enough to expand.  Nothing runs
at import; every function is cached per model name.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from ..diskcache import persistent, storable
from ..errors import InputError, UnknownName
from ..models import get as get_model
from ..models.base import HURWITZ_SYMBOLIC_MAX_DOF, Definition, Symbols

__all__ = [
    "Matrices",
    "OutputRow",
    "characteristic_polynomial",
    "definition",
    "equations_of_motion",
    "hurwitz_minors",
    "laplace_matrix",
    "matrices",
    "output_rows",
    "parameter_symbols",
    "s",
    "sensor_rows",
    "symbols",
    "transfer_function",
]

s = sp.Symbol("s")


@storable
@dataclass(frozen=True)
class Matrices:
    """``M q'' + C q' + K q = F u + Gk r + Gc r'`` (n x n, n x m_u, n x m_r)."""

    M: sp.Matrix
    C: sp.Matrix
    K: sp.Matrix
    F: sp.Matrix
    Gk: sp.Matrix
    Gc: sp.Matrix


@storable
@dataclass(frozen=True)
class OutputRow:
    """``y = Cq q + Cv q' + Ca q'' + Dr r + Drd r' + Du u`` (1 x n, 1 x m_r, 1 x m_u rows)."""

    Cq: sp.Matrix
    Cv: sp.Matrix
    Ca: sp.Matrix
    Dr: sp.Matrix
    Drd: sp.Matrix
    Du: sp.Matrix


def _name(model) -> str:
    return get_model(model).name


@cache
def _symbols(name: str) -> Symbols:
    m = get_model(name)
    return Symbols.of(m.parameters, m.coordinate_names, m.road_names, m.actuator_names)


def symbols(model) -> Symbols:
    """The symbol namespace of a model (parameters positive; ``zk_d`` = zk', ``zk_dd`` = zk'').

    Parameters
    ----------
    model : str or Model
    """
    return _symbols(_name(model))


def parameter_symbols(model) -> tuple[sp.Symbol, ...]:
    """Parameter symbols in the model's table order (the kernel argument order).

    Parameters
    ----------
    model : str or Model
    """
    S = symbols(model)
    return tuple(S.p[n] for n in get_model(model).parameter_names)


@cache
def _definition(name: str) -> Definition:
    m = get_model(name)
    d = m.build(_symbols(name))
    if set(d.works) != set(m.actuator_names):
        raise AssertionError(f"model {name}: works {sorted(d.works)} != actuators {m.actuator_names}")
    if set(d.outputs) != set(m.output_names):
        raise AssertionError(f"model {name}: outputs {sorted(d.outputs)} != table {m.output_names}")
    return d


def definition(model) -> Definition:
    """T, V, D, actuator displacements and outputs as the model's ``build`` returns them.

    Parameters
    ----------
    model : str or Model
    """
    return _definition(_name(model))


def _dt(expr: sp.Expr, S: Symbols) -> sp.Expr:
    """Total time derivative of an expression of (q, q', r) (chain rule)."""
    out = sum(sp.diff(expr, S.q[c]) * S.v[c] + sp.diff(expr, S.v[c]) * S.a[c] for c in S.q)
    out += sum(sp.diff(expr, S.r[c]) * S.rd[c] for c in S.r)
    if any(expr.has(S.rd[c]) for c in S.rd):
        raise AssertionError("kinetic energy must not depend on road velocity")
    return out


@persistent(model_arg=True)
def _eom(name: str) -> tuple[sp.Expr, ...]:
    S, d = _symbols(name), _definition(name)
    L = d.T - d.V
    res = []
    for c in S.q:
        Q = sum(S.u[k] * sp.diff(w, S.q[c]) for k, w in d.works.items())
        e = _dt(sp.diff(L, S.v[c]), S) - sp.diff(L, S.q[c]) + sp.diff(d.D, S.v[c]) - Q
        res.append(sp.expand(e))
    return tuple(res)


def equations_of_motion(model) -> tuple[sp.Expr, ...]:
    """Lagrange's equations ``d/dt dL/dq' - dL/dq + dD/dq' - Q = 0``, one residual per coordinate.

    Parameters
    ----------
    model : str or Model
    """
    return _eom(_name(model))


def _jacobian(exprs, variables) -> sp.Matrix:
    J = sp.Matrix(exprs).jacobian(sp.Matrix(variables))
    rest = (sp.Matrix(exprs) - J * sp.Matrix(variables)).applyfunc(sp.expand)
    if any(e != 0 for e in rest):
        raise AssertionError("expressions are not linear homogeneous in the given variables")
    return J


@persistent(model_arg=True)
def _matrices(name: str) -> Matrices:
    m, S = get_model(name), _symbols(name)
    n, nu, nr = len(m.coordinates), len(m.actuators), len(m.roads)
    cols = [*S.a.values(), *S.v.values(), *S.q.values(), *S.u.values(), *S.r.values(), *S.rd.values()]
    J = _jacobian(_eom(name), cols)
    i = [0, n, 2 * n, 3 * n, 3 * n + nu, 3 * n + nu + nr, 3 * n + nu + 2 * nr]
    blk = [J[:, i[k] : i[k + 1]] for k in range(6)]
    return Matrices(M=blk[0], C=blk[1], K=blk[2], F=-blk[3], Gk=-blk[4], Gc=-blk[5])


def matrices(model) -> Matrices:
    """M, C, K and the input matrices F (actuators), Gk (road elevation), Gc (road velocity).

    Parameters
    ----------
    model : str or Model
    """
    return _matrices(_name(model))


@persistent(model_arg=True)
def _output_rows(name: str) -> dict[str, OutputRow]:
    m, S, d = get_model(name), _symbols(name), _definition(name)
    groups = [S.q, S.v, S.a, S.r, S.rd, S.u]
    cols = [x for g in groups for x in g.values()]
    sizes = [len(g) for g in groups]
    out = {}
    for o in m.output_names:
        row = _jacobian([sp.expand(d.outputs[o])], cols)
        parts, k = [], 0
        for size in sizes:
            parts.append(row[:, k : k + size])
            k += size
        out[o] = OutputRow(*parts)
    return out


def output_rows(model) -> dict[str, OutputRow]:
    """Every output of the model as a linear row in (q, q', q'', r, r', u).

    Parameters
    ----------
    model : str or Model
    """
    return _output_rows(_name(model))


@persistent(model_arg=True)
def _sensor_rows(name: str) -> dict[str, tuple[sp.Matrix, sp.Matrix]]:
    m, S, d = get_model(name), _symbols(name), _definition(name)
    q = list(S.q.values())
    return {
        act: (_jacobian([sp.expand(d.body_points[act])], q), _jacobian([sp.expand(d.works[act])], q))
        for act in m.actuator_names
        if act in d.body_points
    }


def sensor_rows(model) -> dict[str, tuple[sp.Matrix, sp.Matrix]]:
    """Per actuator: rows (in q) of the body point above it and of its deflection (work).

    Parameters
    ----------
    model : str or Model
    """
    return _sensor_rows(_name(model))


@persistent(model_arg=True)
def _laplace(name: str) -> tuple[sp.Matrix, sp.Matrix]:
    X = _matrices(name)
    Z = (X.M * s**2 + X.C * s + X.K).applyfunc(sp.expand)
    E = sp.Matrix.hstack(X.F, (X.Gk + X.Gc * s).applyfunc(sp.expand))
    return Z, E


def laplace_matrix(model) -> tuple[sp.Matrix, sp.Matrix]:
    """``Z(s) q(s) = E(s) (u, r)`` with ``Z = M s^2 + C s + K`` and ``E = [F, Gk + Gc s]``.

    Parameters
    ----------
    model : str or Model
    """
    return _laplace(_name(model))


def _require_symbolic(name: str) -> None:
    if not get_model(name).symbolic:
        raise InputError(
            f"model {name!r} is evaluated numerically: its det Z(s) is too large to expand "
            "symbolically (use qcar_sym.analysis.lti for its transfer functions)"
        )


@persistent(model_arg=True)
def _charpoly(name: str) -> sp.Poly:
    _require_symbolic(name)
    Z, _ = _laplace(name)
    return sp.Poly(sp.expand(Z.det(method="berkowitz")), s)


def characteristic_polynomial(model) -> sp.Poly:
    """``det Z(s)`` as a polynomial in s (symbolic models only).

    Parameters
    ----------
    model : str or Model
    """
    return _charpoly(_name(model))


@persistent(model_arg=True)
def _adjugate(name: str) -> sp.Matrix:
    Z, _ = _laplace(name)
    return Z.adjugate(method="berkowitz").applyfunc(sp.expand)


@persistent(model_arg=True)
def _tf(name: str, key: str) -> tuple[sp.Poly, sp.Poly]:
    _require_symbolic(name)
    m = get_model(name)
    out, _, inp = key.partition("/")
    if out not in m.output_names:
        raise UnknownName(f"unknown output {out!r} of model {name!r}; known: {', '.join(m.output_names)}")
    if inp not in m.input_names:
        raise UnknownName(f"unknown input {inp!r} of model {name!r}; known: {', '.join(m.input_names)}")
    Z, E = _laplace(name)
    den_poly = _charpoly(name)  # the same Poly for every key (building it again costs seconds)
    den = den_poly.as_expr()
    j = m.input_names.index(inp)
    qn = _adjugate(name) * E[:, j]  # q(s) det Z per unit input
    row = _output_rows(name)[out]
    nu = len(m.actuators)
    direct = row.Du[0, j] if j < nu else row.Dr[0, j - nu] + row.Drd[0, j - nu] * s
    num = ((row.Cq + row.Cv * s + row.Ca * s**2) * qn)[0] + direct * den
    return sp.Poly(sp.expand(num), s), den_poly


def transfer_function(model, key: str) -> tuple[sp.Poly, sp.Poly]:
    """``"output/input"`` as (numerator, det Z) polynomials in s (symbolic models only).

    Parameters
    ----------
    model : str or Model
    key : str
        ``"output/input"``.
    """
    return _tf(_name(model), key)


@persistent(model_arg=True)
def _hurwitz(name: str) -> tuple[sp.Expr, ...]:
    if len(get_model(name).coordinates) > HURWITZ_SYMBOLIC_MAX_DOF:
        raise InputError(
            f"model {name!r}: Routh-Hurwitz minors are evaluated numerically for more than "
            f"{HURWITZ_SYMBOLIC_MAX_DOF} coordinates (qcar_sym.analysis.lti.LinearModel.hurwitz_stable)"
        )
    c = _charpoly(name).all_coeffs()
    n = len(c) - 1
    H = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            k = 2 * (j + 1) - (i + 1)
            if 0 <= k <= n:
                H[i, j] = c[k]
    # Berkowitz's division-free determinants, not expanded: expanding the 3-DOF car's
    # degree-6 minors into monomials takes over 30 s and changes no value
    return tuple(H[:k, :k].det(method="berkowitz") for k in range(1, n + 1))


def hurwitz_minors(model) -> tuple[sp.Expr, ...]:
    """Leading principal minors of the Hurwitz matrix of det Z(s) (all > 0 <=> stable).

    Symbolic for models of at most :data:`HURWITZ_SYMBOLIC_MAX_DOF` coordinates; larger
    ones use the numeric test of :meth:`qcar_sym.analysis.lti.LinearModel.hurwitz_stable`.

    Parameters
    ----------
    model : str or Model
    """
    return _hurwitz(_name(model))
