"""Free-body diagrams drawn from a model's data: one panel per translational body.

Each force is read off one term of the model's energies, never typed: a spring term
``V_e`` pushes coordinate q with ``-dV_e/dq``, a damper term ``D_e`` with ``-dD_e/dq'``,
an actuator with ``u d(work)/dq``.  Every force is drawn positive along q (up); it sits
on the side of the body where its element attaches (above: a body higher up, below: the
wheel or the road).  Their sum is ``m q''`` (Newton), which the tests check against the
Lagrange equations.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..derivation.model import definition, symbols
from ..models import get as get_model
from .drawing import _elements, _levels
from .figures import finish
from .mathtext import latex

__all__ = ["Force", "body_forces", "free_body_diagrams"]


@dataclass(frozen=True)
class Force:
    """One force on a body, positive along the body's coordinate."""

    kind: str  # "spring", "damper" or "actuator"
    expr: sp.Expr  # the force [N]
    other: str  # the coordinate or road at the element's other end ("" for none)


def _other(expr, nodes: dict, own: str) -> str:
    found = sorted(nodes[x] for x in expr.free_symbols if x in nodes and nodes[x] != own)
    return found[0] if found else ""


def body_forces(model, coordinate: str) -> list[Force]:
    """The forces of springs, dampers and actuators on one body (one per element).

    Parameters
    ----------
    model : Model or str
        A model or its CLI name.
    coordinate : str
        The body's coordinate (``"zk"``).

    Examples
    --------
    >>> [(f.kind, str(f.expr), f.other) for f in body_forces("quarter", "zk")]
    [('spring', '-k1*(zk - zp)', 'zp'), ('damper', '-cs*(zk_d - zp_d)', 'zp'), ('actuator', 'fa', 'zp')]
    """
    S, d = symbols(model), definition(model)
    nodes = {S.q[n]: n for n in S.q} | {S.r[n]: n for n in S.r}
    nodes |= {S.v[n]: n for n in S.v} | {S.rd[n]: n for n in S.rd}
    out = []
    for kind, energy, var in (("spring", d.V, S.q[coordinate]), ("damper", d.D, S.v[coordinate])):
        for term in sp.Add.make_args(energy):
            f = sp.factor(-sp.diff(term, var))
            if f != 0:
                out.append(Force(kind, f, _other(term, nodes, coordinate)))
    for name, work in d.works.items():
        f = sp.factor(S.u[name] * sp.diff(work, S.q[coordinate]))
        if f != 0:
            out.append(Force("actuator", f, _other(work, nodes, coordinate)))
    return out


def _panel(ax, model, coordinate: str, forces: list[Force], level: dict) -> None:
    """One body: its box, mass, coordinate arrow and the forces above and below it."""
    import matplotlib.patches as mpatches

    sym = {c.name: c.latex for c in model.coordinates}[coordinate]
    zero = {symbols(model).p[p.name] for p in model.parameters if p.default == 0}
    mass = sp.expand(definition(model).T).coeff(symbols(model).v[coordinate], 2) * 2
    ax.add_patch(mpatches.Rectangle((-1.2, -0.35), 2.4, 0.7, fc="0.88", ec="k", lw=1.3))
    ax.text(0, 0, f"${latex(mass, model)}$", ha="center", va="center", fontsize=11)
    ax.annotate("", (1.45, 0.5), (1.45, 0.0), arrowprops={"arrowstyle": "->", "lw": 1.2})
    ax.text(1.52, 0.3, f"${sym}$ (+)", fontsize=10)
    above = [f for f in forces if f.other and level.get(f.other, -1) > level[coordinate]]
    below = [f for f in forces if f not in above]
    for side, group in ((1, above), (-1, below)):
        for i, f in enumerate(group):
            x = 1.8 * ((i + 0.5) / len(group) - 0.5)
            y0, y1 = (0.35, 1.05) if side > 0 else (-1.05, -0.35)
            colour = "0.6" if f.expr.free_symbols & zero else "C0"
            ax.annotate("", (x, y1), (x, y0), arrowprops={"arrowstyle": "-|>", "lw": 1.3, "color": colour})
            y, va = (1.1 + 0.28 * (i % 2), "bottom") if side > 0 else (-1.1 - 0.28 * (i % 2), "top")
            ax.text(x, y, f"${latex(f.expr, model)}$", ha="center", va=va, fontsize=9, color=colour)
    ax.set_xlim(-2.6, 2.6)
    ax.set_ylim(-1.9, 1.9)
    ax.set_aspect("equal")
    ax.axis("off")
    total = latex(sum(f.expr for f in forces), model)
    ax.set_title(f"${latex(mass, model)}\\,\\ddot{{{sym}}} = {total}$", fontsize=9)


def free_body_diagrams(model):
    """Draw the free body of each translational coordinate, forces positive along it (up).

    Parameters
    ----------
    model : Model or str
        A model or its CLI name.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per body, highest first; its title is Newton's law for the body.

    Examples
    --------
    >>> fig = free_body_diagrams("quarter")
    >>> len(fig.axes), fig.axes[0].get_title()[:19]
    (2, '$m_1\\\\,\\\\ddot{z_k} = ')
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    import matplotlib.pyplot as plt

    model = get_model(model)
    elements, _ = _elements(model)
    level = _levels(model, elements)
    bodies = [c.name for c in model.coordinates if c.unit != "rad" and c.name in level]
    bodies.sort(key=lambda n: -level[n])
    fig, axes = plt.subplots(1, len(bodies), figsize=(4.6 * len(bodies), 3.4), squeeze=False)
    for ax, n in zip(axes[0], bodies, strict=True):
        _panel(ax, model, n, body_forces(model, n), level)
    fig.suptitle(f"Free bodies of the {model.title} (forces positive up)", fontsize=10)
    fig.tight_layout()
    return finish(fig)
