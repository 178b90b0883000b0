"""The course's rule for figures, checked on the figure itself before it is shown.

Every axis of a plot is labelled with its unit in brackets (``[rad/s]``, ``[1]`` for a
ratio): x and y, the z axis of a 3-D axes, the long axis of a colorbar and the axes of an
inset.  Every logarithmic axis shows at least two tick labels (one label cannot tell a
decade).  No legend (an axes' or the figure's) covers a plotted point.  Exempt: an axes
switched off (a schematic, a text panel), an axis whose ticks are categories (no tick label
is a number: ``body z_k``, ``iso8608:C``) and an unlabelled axis that shows no tick labels (the inner axis of subplots
sharing it: its values are read off the neighbour).
"""

from __future__ import annotations

import re

import numpy as np

__all__ = ["axis_problems", "finish"]

_UNIT = re.compile(r"\[[^\]]+\]")
#: A tick label that is a number (``0.5``, ``-2``, ``1e3``, ``$\\mathdefault{10^{-2}}$``).
_NUMBER = re.compile(
    r"\$?(\\mathdefault\{)?[-+]?[\d.]+(\\times)?([eE][-+]?\d+|10\^\{[-+]?\d+\}|\^\{[-+]?\d+\})?\}?\$?"
)


def _shown_ticks(axis) -> list[str]:
    """Texts of the tick labels (major and minor) drawn inside the axis' view interval."""
    lo, hi = sorted(axis.get_view_interval())
    tol = 1e-9 * max(abs(lo), abs(hi), 1e-300)
    out = []
    for locs, labels, ticks in (
        (axis.get_majorticklocs(), axis.get_majorticklabels, axis.get_major_ticks),
        (axis.get_minorticklocs(), axis.get_minorticklabels, axis.get_minor_ticks),
    ):
        labels()  # updates the tick texts
        for loc, tick in zip(locs, ticks(len(locs)), strict=True):
            shown = [t.get_text() for t in (tick.label1, tick.label2) if t.get_visible() and t.get_text()]
            if shown and lo - tol <= loc <= hi + tol:
                out.append(shown[0])
    return out


def _axes(fig):
    """Every axes of ``fig`` with its insets (child axes), in order."""
    out = []
    for ax in fig.axes:
        out += [ax, *(c for c in ax.child_axes if c not in fig.axes)]
    return out


def _axis_checks(name: str, axis) -> list[str]:
    ticks = _shown_ticks(axis)
    label = axis.get_label_text()
    out = []
    if not ticks and not label:
        return out
    categorical = ticks and not any(_NUMBER.fullmatch(t.replace("\N{MINUS SIGN}", "-")) for t in ticks)
    if not categorical and not _UNIT.search(label):
        out.append(f"{name} label {label!r} names no unit [..]")
    if axis.get_scale() == "log" and len(ticks) < 2:
        out.append(f"log {name} axis shows {len(ticks)} tick label(s)")
    return out


def _points(ax) -> np.ndarray:
    """Display coordinates of every plotted point of ``ax`` (lines and scatter offsets)."""
    pts = [ln.get_transform().transform(ln.get_xydata()) for ln in ax.lines if ln.get_visible()]
    for c in ax.collections:
        off = c.get_offsets()
        if c.get_visible() and len(off) and c.get_offset_transform() is not None:
            pts.append(c.get_offset_transform().transform(off))
    return np.vstack(pts) if pts else np.empty((0, 2))


def _legend_problem(ax, legends, renderer) -> list[str]:
    """A line per legend (the axes' own, the figure's) that lies on a plotted point of ``ax``."""
    out = []
    for leg in legends:
        if leg is None or not leg.get_visible():
            continue
        box = leg.get_window_extent(renderer)
        inside = box.intersection(box, ax.get_window_extent(renderer))
        if inside is None:
            continue
        p = _points(ax)
        hit = (p[:, 0] > inside.x0) & (p[:, 0] < inside.x1) & (p[:, 1] > inside.y0) & (p[:, 1] < inside.y1)
        if hit.any():
            whose = "legend" if leg is ax.get_legend() else "figure legend"
            out.append(f"{whose} covers {int(hit.sum())} plotted point(s)")
    return out


def axis_problems(fig) -> list[str]:
    """What breaks the course's figure rule, one line per axis (empty: none).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (drawn here, so that tick labels exist).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> _ = ax.semilogy([0, 1], [2, 5]); _ = ax.set_xlabel("w"); _ = ax.set_ylabel("|H| [1]")
    >>> ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())  # no 2, 3, 4, 5
    >>> print("\\n".join(axis_problems(fig)))
    axes 1: x label 'w' names no unit [..]
    axes 1: log y axis shows 0 tick label(s)
    >>> plt.close(fig)
    """
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    out = []
    for i, ax in enumerate(_axes(fig), 1):
        cbar = getattr(ax, "_colorbar", None)
        if cbar is not None:
            out += [f"axes {i}: colorbar {p}" for p in _axis_checks("long", cbar.long_axis)]
            continue
        if not getattr(ax, "_axis3don", ax.axison) or not ax.has_data():  # 3-D axes: _axis3don
            continue
        names = ("x", "y", "z") if hasattr(ax, "zaxis") else ("x", "y")
        for name in names:
            out += [f"axes {i}: {p}" for p in _axis_checks(name, getattr(ax, f"{name}axis"))]
        out += [f"axes {i}: {p}" for p in _legend_problem(ax, [ax.get_legend(), *fig.legends], renderer)]
    return out


def finish(fig):
    """Check ``fig`` against the figure rule (``ValueError`` listing the problems) and return it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> _ = ax.plot([0, 1], [0, 2]); _ = ax.set_xlabel("t [s]"); _ = ax.set_ylabel("z [m]")
    >>> finish(fig) is fig
    True
    >>> plt.close(fig)
    """
    problems = axis_problems(fig)
    if problems:
        raise ValueError("figure breaks the course's rule: " + "; ".join(problems))
    return fig
