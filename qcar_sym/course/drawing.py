"""A model's schematic drawn from its data: bodies, springs, dampers, actuators, roads.

Nothing here knows a model by name.  The springs are the terms ``k (a - b)^2 / 2`` of
the potential energy V, the dampers the terms of the dissipation D, the actuators the
displacements of ``works``; the bodies are the translational coordinates, each with
its mass (and inertias) read off the kinetic energy T.  A rotation belongs to the body
whose coordinate appears with it in every element.  Levels are counted up from the
road; a wheel stands above its road contact (``Road.x`` forward; ``Road.track`` left or
right drawn beside it, a developed view), a body above the points it rests on.  The
figure is sized from the drawing (``_INCH`` per drawing unit), so labels keep their size
against the springs whatever the model.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from ..derivation.model import definition, symbols
from ..models import get as get_model
from .figures import finish

__all__ = ["schematic"]

_LEVEL = 1.9  # drawing units between levels
_BOX = 0.5  # body box height
_PITCH = 0.95  # between elements side by side (each labelled on its right)
_SIDE = {"left": 2.1, "right": -2.1, "centre": 0.0}  # a track offset y draws at x + y
_COLUMN = 4.2  # between neighbouring corners
_INCH = 0.5  # figure inches per drawing unit


@dataclass(frozen=True)
class _Element:
    kind: str  # "spring", "damper" or "actuator"
    label: str  # LaTeX of its parameter (or actuator force)
    upper: str  # node names (coordinate or road)
    lower: str
    zero: bool  # default value 0 (drawn dashed)


def _linear_ends(lin, names: dict, rotations: set) -> tuple[list[str], list[str]]:
    """Translational and rotational node names that a linear expression involves."""
    used = [names[s] for s in lin.free_symbols if s in names]
    return sorted(n for n in used if n not in rotations), sorted(n for n in used if n in rotations)


def _terms(energy, names: dict, params: dict):
    """``(parameter names, linear expression)`` of each ``coef * lin**2`` term."""
    for term in sp.Add.make_args(energy):
        coef, dep = term.as_independent(*names)
        if dep.is_Pow and dep.exp == 2:
            yield [params[s] for s in coef.free_symbols if s in params], dep.base


def _grounded(work, raw, roads):
    """An actuator's work displacement; one that moves a single body (no wheel under it, as in
    ``bounce-pitch``) reacts on the road under the spring at the same point."""
    for _, _, lin in raw:
        rest = sp.expand(lin - work)
        if len(rest.free_symbols) == 1 and rest.free_symbols <= roads:
            return lin
    return work


def _elements(model) -> tuple[list[_Element], dict[str, str]]:
    """The elements of a model and the owner body of each rotation."""
    S, d = symbols(model), definition(model)
    rotations = {c.name for c in model.coordinates if c.unit == "rad"}
    names = {S.q[n]: n for n in S.q} | {S.r[n]: n for n in S.r}
    params = {S.p[n]: n for n in S.p}
    to_pos = {S.v[n]: S.q[n] for n in S.v} | {S.rd[n]: S.r[n] for n in S.rd}
    raw = [("spring", *t) for t in _terms(d.V, names, params)]
    raw += [("damper", *t) for t in _terms(d.D.subs(to_pos), names, params)]
    latex = {a.name: a.latex for a in model.actuators}
    raw += [("actuator", [a], _grounded(lin, raw, set(S.r.values()))) for a, lin in d.works.items()]
    owner: dict[str, set] = {}
    out = []
    for kind, pars, lin in raw:
        ends, rots = _linear_ends(sp.expand(lin), names, rotations)
        for r in rots:
            owner[r] = owner.get(r, set(ends)) & set(ends)
        if len(ends) != 2 or not pars:
            continue
        p = pars[0]
        label = latex[p] if kind == "actuator" else model.parameter(p).latex
        zero = kind != "actuator" and model.parameter(p).default == 0
        out.append(_Element(kind, label, ends[0], ends[1], zero))
    return out, {r: sorted(o)[0] for r, o in owner.items() if o}


def _levels(model, elements) -> dict[str, int]:
    """Level of each node: roads 0, then one up per element away from a road (BFS)."""
    level = {r: 0 for r in model.road_names}
    frontier = list(level)
    while frontier:
        nxt = []
        for e in elements:
            for a, b in ((e.upper, e.lower), (e.lower, e.upper)):
                if b in frontier and a not in level:
                    level[a] = level[b] + 1
                    nxt.append(a)
        frontier = nxt
    level.update({c.name: 1 for c in model.coordinates if c.unit != "rad" and c.name not in level})
    return level


def _positions(model, elements, level, owner) -> dict[str, tuple[float, float]]:
    """(x, y) of each node: roads from their data, bodies over what they rest on; a body
    that rotates at its centre of mass, the origin of ``Road.x``."""
    d = model.defaults
    xs = {r.name: r.x(d) for r in model.roads}
    gaps = np.diff(sorted(set(xs.values())))
    width = 2 * max(abs(_SIDE.get(r.track, 0.0)) for r in model.roads) + _COLUMN
    scale = max(1.0, width / gaps.min()) if len(gaps) else 1.0
    pos = {r.name: (scale * xs[r.name], _SIDE.get(r.track, 0.0)) for r in model.roads}
    for n in sorted((n for n in level if n not in pos), key=level.get):
        below = [
            pos[o]
            for e in elements
            for o, me in ((e.lower, e.upper), (e.upper, e.lower))
            if me == n and o in pos
        ]
        pos[n] = tuple(np.mean(below, axis=0)) if below else (0.0, 0.0)
        if n in owner.values():
            pos[n] = (0.0, pos[n][1])
    return pos


def _project(x: float, y: float, z: float) -> tuple[float, float]:
    return x + y, z


def _spring(ax, X, z0, z1, style):
    L = z1 - z0
    zz = np.linspace(z0 + 0.2 * L, z1 - 0.2 * L, 13)
    xx = X + 0.09 * np.array([0] + [(-1) ** i for i in range(11)] + [0])
    ax.plot([X, *xx, X], [z0, *zz, z1], **style)


def _damper(ax, X, z0, z1, style):
    L, w = z1 - z0, 0.09
    za = z0 + 0.3 * L
    ax.plot([X, X], [z0, za], **style)
    ax.plot([X - w, X - w, X + w, X + w], [za + 0.3 * L, za, za, za + 0.3 * L], **style)
    ax.plot([X, X], [za + 0.15 * L, z1], **style)
    ax.plot([X - 0.7 * w, X + 0.7 * w], [za + 0.15 * L] * 2, **style)


def _actuator(ax, X, z0, z1, style):
    import matplotlib.patches as mpatches

    zm, h = (z0 + z1) / 2, 0.12 * (z1 - z0)
    ax.plot([X, X], [z0, zm - h], **style)
    ax.plot([X, X], [zm + h, z1], **style)
    ax.add_patch(mpatches.Rectangle((X - 0.09, zm - h), 0.18, 2 * h, fill=False, **style))
    ax.annotate("", (X, zm + 0.8 * h), (X, zm - 0.8 * h), arrowprops={"arrowstyle": "->", "lw": 1})


_DRAW = {"spring": _spring, "damper": _damper, "actuator": _actuator}


def _masses(model) -> dict[str, str]:
    """LaTeX of the mass (or inertia) multiplying each coordinate's velocity squared in T."""
    S, d = symbols(model), definition(model)
    out = {}
    for n, v in S.v.items():
        coef = sp.expand(d.T).coeff(v, 2)
        pars = [model.parameter(str(s)).latex for s in coef.free_symbols if str(s) in S.p]
        out[n] = ", ".join(pars)
    return out


def _oriented(elements, level) -> list[_Element]:
    """Each element with ``upper`` the node of the higher level."""
    return [
        replace(e, upper=e.lower, lower=e.upper) if level[e.lower] > level[e.upper] else e for e in elements
    ]


def _draw_elements(ax, elements, level, pos) -> dict[str, list[float]]:
    """Springs, dampers and actuators side by side; the projected x each body spans."""
    groups: dict[tuple[str, str], list[_Element]] = {}
    for e in elements:
        groups.setdefault((e.upper, e.lower), []).append(e)
    span: dict[str, list[float]] = {}
    for (up, lo), group in groups.items():
        x, y = pos[lo]
        z0 = level[lo] * _LEVEL + (_BOX / 2 if level[lo] else 0.0)
        Z1 = level[up] * _LEVEL - _BOX / 2
        X, Z0 = _project(x, y, z0)
        for i, e in enumerate(group):
            Xi = X + _PITCH * (i - (len(group) - 1) / 2)
            style = {"color": "0.45" if e.zero else "k", "lw": 1.2, "ls": "--" if e.zero else "-"}
            _DRAW[e.kind](ax, Xi, Z0, Z1, style)
            ax.text(Xi + 0.14, (Z0 + Z1) / 2, f"${e.label}$", fontsize=8, va="center")
            for n in (up, lo):
                span.setdefault(n, []).append(Xi)
    return span


def _draw_bodies(ax, model, level, pos, span, owner):
    """A box per body with its masses, an arrow per coordinate, a curved one per rotation."""
    import matplotlib.patches as mpatches

    masses = _masses(model)
    latex = {c.name: c.latex for c in model.coordinates}
    for c in model.coordinates:
        n = c.name
        if n in owner or n not in level:
            continue
        X, Z = _project(pos[n][0], pos[n][1], level[n] * _LEVEL)
        lo, hi = min(span.get(n, [X])) - 0.35, max(span.get(n, [X])) + 0.35
        rots = [r for r, o in owner.items() if o == n]
        if rots:  # a rigid body reaches its centre of mass, wherever that lies
            lo, hi = min(lo, X - 0.3), max(hi, X + 0.3)
        ax.add_patch(mpatches.Rectangle((lo, Z - _BOX / 2), hi - lo, _BOX, fc="0.88", ec="k", lw=1.3))
        text = ", ".join(m for m in [masses[n], *(masses[r] for r in rots)] if m)
        if rots:  # a rigid body: its centre of mass, the masses beside it, the contacts' distances
            ax.plot([X], [Z], marker="o", ms=7, mfc="w", mec="k", ls="none")
            ax.plot([X], [Z], marker="+", ms=7, color="k", ls="none")
            ax.text(X + 0.22, Z, f"${text}$", ha="left", va="center", fontsize=10)
            _draw_distances(ax, model, pos, X, Z + _BOX / 2 + 0.8)
        else:
            ax.text((lo + hi) / 2, Z, f"${text}$", ha="center", va="center", fontsize=10)
        ax.annotate("", (hi + 0.2, Z + 0.45), (hi + 0.2, Z), arrowprops={"arrowstyle": "->", "lw": 1.2})
        ax.text(hi + 0.27, Z + 0.3, f"${latex[n]}$", fontsize=10)
        for i, r in enumerate(rots):
            xc = X + 0.6 * (i - (len(rots) - 1) / 2)
            arc = mpatches.FancyArrowPatch(
                (xc - 0.22, Z + _BOX / 2 + 0.08),
                (xc + 0.22, Z + _BOX / 2 + 0.08),
                connectionstyle="arc3,rad=-0.6",
                arrowstyle="->",
                mutation_scale=10,
            )
            ax.add_patch(arc)
            ax.text(xc, Z + _BOX / 2 + 0.32, f"${latex[r]}$", ha="center", fontsize=10)


def _draw_distances(ax, model, pos, X, Z):
    """Dimension lines from the centre of mass (projected x ``X``) to the road contacts of a
    side view (one track), labelled with the parameter of each contact's position."""
    tracks = {r.track for r in model.roads}
    if len(tracks) != 1:
        return
    roads = [r for r in model.roads if len(r.position) == 1]
    for r in roads:
        Xr = _project(*pos[r.name], 0.0)[0]
        ax.annotate(
            "", (Xr, Z), (X, Z), arrowprops={"arrowstyle": "<->", "lw": 0.8, "shrinkA": 0, "shrinkB": 0}
        )
        ax.plot([Xr, Xr], [Z - 0.12, Z + 0.12], color="k", lw=0.8)
        label = model.parameter(r.position[0][0]).latex
        ax.text((X + Xr) / 2, Z + 0.08, f"${label}$", ha="center", va="bottom", fontsize=10)
    if roads:
        ax.plot([X, X], [Z - 0.12, Z + 0.12], color="k", lw=0.8)


def _draw_roads(ax, model, pos, span):
    """Hatched ground under each contact (as wide as its elements), with the road
    elevation's arrow and symbol on its left."""
    for r in model.roads:
        X, Z = _project(*pos[r.name], 0.0)
        lo, hi = min(span.get(r.name, [X])) - 0.4, max(span.get(r.name, [X])) + 0.4
        ax.plot([lo, hi], [Z, Z], color="k", lw=1.5)
        for h in np.linspace(lo + 0.05, hi - 0.05, max(4, round(4 * (hi - lo)))):
            ax.plot([h, h - 0.08], [Z, Z - 0.1], color="k", lw=0.8)
        ax.annotate("", (lo - 0.12, Z + 0.45), (lo - 0.12, Z), arrowprops={"arrowstyle": "->", "lw": 1.0})
        ax.text(lo - 0.2, Z + 0.22, f"${r.latex}$", fontsize=10, ha="right", va="center")


def schematic(model):
    """Draw a model from its data: bodies, springs, dampers, actuators, roads, coordinates.

    Parameters
    ----------
    model : Model or str
        A model or its CLI name (``"quarter"``, ``"half"``, ...).

    Returns
    -------
    matplotlib.figure.Figure
        One axes, equal scale, no frame; dashed elements have the default value 0.

    Examples
    --------
    >>> from qcar_sym.course import schematic
    >>> fig = schematic("quarter")
    >>> sorted(t.get_text() for t in fig.axes[0].texts if t.get_text())[:4]
    ['$c_s$', '$c_t$', '$f_a$', '$k_1$']
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    import matplotlib.pyplot as plt

    model = get_model(model)
    elements, owner = _elements(model)
    level = _levels(model, elements)
    elements = _oriented(elements, level)
    pos = _positions(model, elements, level, owner)
    fig, ax = plt.subplots()
    span = _draw_elements(ax, elements, level, pos)
    _draw_bodies(ax, model, level, pos, span, owner)
    _draw_roads(ax, model, pos, span)
    ax.autoscale_view(tight=True)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    x0, x1, y0, y1 = x0 - 1.0, x1 + 1.1, y0 - 0.2, y1 + 0.7  # room for the labels outside
    ax.set(xlim=(x0, x1), ylim=(y0, y1), aspect="equal")
    fig.set_size_inches(round(max(6.4, _INCH * (x1 - x0)), 2), round(_INCH * (y1 - y0) + 0.4, 2))
    fig.subplots_adjust(left=0, right=1, bottom=0, top=1 - 0.4 / fig.get_figheight())
    ax.axis("off")
    ax.set_title(model.title, fontsize=10)
    return finish(fig)
