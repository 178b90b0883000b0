"""The formulas of a model file in SymPy: names, units term by term, linearity (see :mod:`.files`).

Only :mod:`.files` imports this module (and only when a file is read), so importing
:mod:`qcar_sym.models` costs no SymPy.
"""

from __future__ import annotations

import re

import numpy as np
import sympy as sp

from ..formula.dimensions import dim, format_dimension, plus, unit_dimension
from ..formula.parser import FormulaError, Name, check_dimensions, parse
from .base import Definition, Symbols

__all__ = ["Namespace", "definition", "definition_checked", "road_positions"]

J, W = dim(1, 2, -2), dim(1, 2, -3)
_DOT = re.compile(r"\b(ddot|dot)\s*\(\s*([A-Za-z][A-Za-z0-9_]*)\s*\)")
_S = dim(0, 0, 1)
#: names each formula may use: p parameters, q coordinates, v dot(q), a ddot(q), r roads,
#: rd dot(r), u actuator forces, g gravity
_GROUPS = {
    "T": "pqv",
    "V": "pqrg",
    "D": "pvrd",
    "work": "pq",
    "point": "pq",
    "position": "p",
    "output": "pqvardug",
}


def _rewrite(text: str) -> str:
    """``dot(z)`` -> ``z__dot`` and ``ddot(z)`` -> ``z__ddot`` (names the parser accepts)."""
    return _DOT.sub(lambda m: f"{m.group(2)}__{m.group(1)}", text)


class Namespace:
    """Symbols and dimensions of a model's names, grouped as in :data:`_GROUPS`."""

    def __init__(self, params, coords, roads, acts, S: Symbols | None = None):
        self.params = params
        self.S = S or Symbols.of(params, [c.name for c in coords], roads, [a.name for a in acts])
        qd = {c.name: dim(*unit_dimension(c.unit)) for c in coords}
        ud = {a.name: dim(*unit_dimension(a.unit)) for a in acts}
        S = self.S
        self.groups = {
            "p": {p.name: Name(S.p[p.name], dim(*unit_dimension(p.unit))) for p in params},
            "q": {c: Name(S.q[c], d) for c, d in qd.items()},
            "v": {f"{c}__dot": Name(S.v[c], plus(d, _S, -1)) for c, d in qd.items()},
            "a": {f"{c}__ddot": Name(S.a[c], plus(d, _S, -2)) for c, d in qd.items()},
            "r": {r: Name(S.r[r], dim(0, 1)) for r in roads},
            "d": {f"{r}__dot": Name(S.rd[r], dim(0, 1, -1)) for r in roads},
            "u": {u: Name(S.u[u], d) for u, d in ud.items()},
            "g": {"g": Name(S.g, dim(0, 1, -2))},
        }

    def parse(self, text: str, kind: str, where: str, w):
        """The :class:`~qcar_sym.formula.parser.Formula` of ``text`` over the names of ``kind``."""
        names = {k: v for g in _GROUPS[kind] for k, v in self.groups[g].items()}
        src = _rewrite(text)
        if src.isascii() and "dot(" in src.replace(" ", ""):
            raise w.error(where, "dot(...) and ddot(...) take one coordinate or road name, e.g. dot(z)")
        try:
            return parse(src, names)
        except FormulaError as exc:
            raise w.error(where, str(exc)) from None

    def signals(self, groups: str) -> list:
        return [n.symbol for g in groups for n in self.groups[g].values()]


def _unit_check(ns: Namespace, f, expected, what: str, where: str, w) -> None:
    r = check_dimensions(f, expected)
    if r.consistent:
        return
    if r.term_dimension is None or r.term is None:
        raise w.error(where, f"unit of {what} cannot be computed: a sum mixes units")
    raise w.error(
        where,
        f"unit of {what} must be [{format_dimension(r.expected_dimension)}]: term {r.term} has unit "
        f"[{format_dimension(r.term_dimension)}]",
    )


def _quadratic(expr, xs, constant_in) -> sp.Matrix | None:
    """Hessian H of a quadratic form ``x^T H x / 2`` with H free of ``constant_in``, or None."""
    if not xs:
        return sp.zeros(0, 0) if sp.expand(expr) == 0 else None
    H = sp.hessian(expr, xs)
    x = sp.Matrix(xs)
    if sp.expand(expr - (x.T * H * x)[0] / 2) != 0 or any(H.has(c) for c in constant_in):
        return None
    return H


def _linear(expr, xs) -> bool:
    """True when ``expr`` is linear homogeneous in ``xs`` with coefficients free of them."""
    Jm = sp.Matrix([expr]).jacobian(xs) if xs else sp.zeros(1, 0)
    rest = sp.expand(expr - (Jm * sp.Matrix(xs))[0]) if xs else sp.expand(expr)
    return rest == 0 and not any(Jm.has(x) for x in xs)


def road_positions(ns: Namespace, row: dict, w) -> tuple[tuple[str, float], ...]:
    """``position`` of a road row as ``((parameter, factor), ...)`` (a linear formula in parameters)."""
    where = f"[[roads]] {row['name']!r} position"
    text = row.get("position", "0")
    if not isinstance(text, str):
        raise w.error(where, f"must be a formula in the parameters (text), got {text!r}")
    f = ns.parse(text, "position", where, w)
    _unit_check(ns, f, dim(0, 1), "a position", where, w)
    ps = ns.signals("p")
    out = []
    if not _linear(f.expr, ps):
        raise w.error(where, "must be a sum of parameters times numbers, e.g. a or -b")
    for p in ps:
        c = sp.diff(f.expr, p)
        if c != 0:
            if not c.is_number:
                raise w.error(where, "must be a sum of parameters times numbers, e.g. a or -b")
            out.append((p.name, float(c)))
    return tuple(out)


def _parsed(ns: Namespace, texts: dict, w) -> dict:
    """Every formula parsed, units checked first (energies, works, outputs)."""
    f = {}
    for key, unit in (("T", J), ("V", J), ("D", W)):
        f[key] = ns.parse(texts[key], key, f"[energies] {key}", w)
        _unit_check(ns, f[key], unit, f"the energy {key} (J for T and V, W for D)", f"[energies] {key}", w)
    for name, text in texts["works"].items():
        where = f"[[actuators]] {name!r} work"
        f[("work", name)] = ns.parse(text, "work", where, w)
        force = ns.groups["u"][name].dimension
        _unit_check(ns, f[("work", name)], plus(J, force, -1), "the work (J per unit force)", where, w)
    for name, text in texts["body_points"].items():
        where = f"[[actuators]] {name!r} body_point"
        f[("point", name)] = ns.parse(text, "point", where, w)
        _unit_check(ns, f[("point", name)], None, "the body point", where, w)
    for name, (text, unit) in texts["outputs"].items():
        where = f"[[outputs]] {name!r} expr"
        f[("output", name)] = ns.parse(text, "output", where, w)
        _unit_check(ns, f[("output", name)], dim(*unit_dimension(unit)), f"output {name} ({unit})", where, w)
    return f


def _inertia(ns: Namespace, H: sp.Matrix, w) -> None:
    """T positive definite: every coordinate has inertia, and H > 0 at the defaults."""
    coords = list(ns.S.q)
    for i, c in enumerate(coords):
        if H[i, i] == 0:
            raise w.error(
                "[energies] T",
                f"T is not positive definite in the velocities: coordinate {c!r} has no inertia "
                f"(no dot({c})**2 term)",
            )
    at = {ns.S.p[p.name]: p.default for p in ns.params}
    Hn = np.array(H.subs(at).evalf(), dtype=float)
    vals, vecs = np.linalg.eigh(Hn)
    if vals[0] <= 1e-12 * max(1.0, abs(vals[-1])):
        c = coords[int(np.argmax(np.abs(vecs[:, 0])))]
        raise w.error(
            "[energies] T",
            f"T is not positive definite in the velocities at the defaults: no inertia along dot({c})",
        )


def definition_checked(ns: Namespace, texts: dict, w) -> Definition:
    """The model's :class:`~.base.Definition`, every check of :mod:`.files` passed."""
    f = _parsed(ns, texts, w)
    S = ns.S
    sig_q, sig_v = ns.signals("qr"), ns.signals("vd")
    H = _quadratic(f["T"].expr, ns.signals("v"), ns.signals("qr"))
    if H is None:
        raise w.error(
            "[energies] T", "T must be quadratic in dot(q) with constant coefficients (linear models only)"
        )
    _inertia(ns, H, w)
    if _quadratic(f["V"].expr, sig_q, sig_q + [S.g]) is None:
        raise w.error("[energies] V", "V is not quadratic in the coordinates and roads (linear models only)")
    if _quadratic(f["D"].expr, sig_v, sig_v) is None:
        raise w.error(
            "[energies] D", "D is not quadratic in the velocities dot(q), dot(r) (linear models only)"
        )
    for key, fx in f.items():
        if isinstance(key, tuple) and key[0] in ("work", "point"):
            if not _linear(fx.expr, ns.signals("q")):
                raise w.error(
                    f"[[actuators]] {key[1]!r} {key[0]}",
                    "must be linear in the coordinates (linear models only)",
                )
        elif isinstance(key, tuple) and not _linear(fx.expr, ns.signals("qvardu")):
            raise w.error(
                f"[[outputs]] {key[1]!r} expr", "must be linear in the signals (linear models only)"
            )
    return _definition(f)


def _definition(f: dict) -> Definition:
    pick = lambda kind: {k[1]: v.expr for k, v in f.items() if isinstance(k, tuple) and k[0] == kind}  # noqa: E731
    return Definition(
        T=f["T"].expr,
        V=f["V"].expr,
        D=f["D"].expr,
        works=pick("work"),
        outputs=pick("output"),
        body_points=pick("point"),
    )


class _Raise:
    def error(self, where, problem):  # formulas were checked when the file was read
        return AssertionError(f"{where}: {problem}")


def definition(S: Symbols, texts: dict) -> Definition:
    """The :class:`~.base.Definition` of checked formula ``texts`` over the symbols ``S``."""
    ns = Namespace.__new__(Namespace)
    ns.S = S
    zero = dim()
    ns.groups = {
        "p": {k: Name(v, zero) for k, v in S.p.items()},
        "q": {k: Name(v, zero) for k, v in S.q.items()},
        "v": {f"{k}__dot": Name(v, zero) for k, v in S.v.items()},
        "a": {f"{k}__ddot": Name(v, zero) for k, v in S.a.items()},
        "r": {k: Name(v, zero) for k, v in S.r.items()},
        "d": {f"{k}__dot": Name(v, zero) for k, v in S.rd.items()},
        "u": {k: Name(v, zero) for k, v in S.u.items()},
        "g": {"g": Name(S.g, zero)},
    }
    w = _Raise()
    f = {k: ns.parse(texts[k], k, k, w) for k in ("T", "V", "D")}
    f |= {("work", n): ns.parse(t, "work", n, w) for n, t in texts["works"].items()}
    f |= {("point", n): ns.parse(t, "point", n, w) for n, t in texts["body_points"].items()}
    f |= {("output", n): ns.parse(t, "output", n, w) for n, (t, _) in texts["outputs"].items()}
    return _definition(f)
