"""``qcar_sym.course.schematic`` draws every registered model from its data.

Independent of the drawing code: what must appear is read from the model's tables
(every stiffness and damping parameter, every actuator, coordinate and road contact
by its LaTeX symbol), and the number of spring zigzags equals the number of N/m
parameters times the corners they serve, counted from the potential energy's terms.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
import sympy as sp  # noqa: E402

from qcar_sym import models  # noqa: E402
from qcar_sym.course import schematic  # noqa: E402
from qcar_sym.derivation.model import definition  # noqa: E402


def _artists(ax) -> int:
    return len(ax.lines) + len(ax.patches) + len(ax.texts) + len(ax.collections)


@pytest.mark.parametrize("name", models.names())
def test_schematic_is_a_real_drawing_of_the_model(name):
    model = models.get(name)
    fig = schematic(name)
    ax = fig.axes[0]
    texts = {t.get_text() for t in ax.texts}
    try:
        assert _artists(ax) > 20
        for p in model.parameters:
            if p.unit in ("N/m", "N s/m"):
                assert f"${p.latex}$" in texts, p.name
        for x in (*model.actuators, *model.roads, *model.coordinates):
            assert f"${x.latex}$" in texts, x.name
        springs = len(sp.Add.make_args(definition(name).V))
        zigzags = [ln for ln in ax.lines if len(ln.get_xdata()) == 15]
        assert len(zigzags) == springs
    finally:
        plt.close(fig)


def test_schematic_takes_a_model_object():
    fig = schematic(models.get("half"))
    try:
        assert fig.axes[0].get_title() == models.get("half").title
    finally:
        plt.close(fig)


def test_readme_png_is_committed_and_shown():
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    png = root / "docs" / "quarter-car.png"
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert "docs/quarter-car.png" in (root / "README.md").read_text()
    fig = schematic("quarter")  # the script saves at 100 dpi: a stale PNG has another size
    try:
        size = tuple(round(100 * v) for v in fig.get_size_inches())
    finally:
        plt.close(fig)
    assert (int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")) == size


def _boxes(fig):
    """Window extents of the labels (title included) and of the drawn lines."""
    r = fig.canvas.get_renderer()
    ax = fig.axes[0]
    texts = [t for t in (*ax.texts, ax.title) if t.get_text()]
    return [(t.get_text(), t.get_window_extent(r)) for t in texts], [
        ln.get_window_extent(r) for ln in ax.lines
    ]


@pytest.mark.parametrize("name", models.names())
def test_schematic_labels_overlap_neither_each_other_nor_the_springs(name):
    fig = schematic(name)
    try:
        fig.canvas.draw()
        texts, lines = _boxes(fig)
        for i, (a, box) in enumerate(texts):
            for b, other in texts[i + 1 :]:
                assert not box.overlaps(other), f"{name}: {a} overlaps {b}"
            hit = [k for k, ln in enumerate(lines) if box.overlaps(ln)]
            assert not hit, f"{name}: {a} overlaps line(s) {hit}"
            fx0, fy0, fx1, fy1 = fig.bbox.extents
            assert fx0 <= box.x0 and box.x1 <= fx1 and fy0 <= box.y0 and box.y1 <= fy1, f"{name}: {a} cut off"
    finally:
        plt.close(fig)


@pytest.mark.parametrize(
    "name", [n for n in models.names() if len({r.track for r in models.get(n).roads}) == 1]
)
def test_a_rigid_body_sits_at_its_centre_of_mass_with_the_contacts_distances(name):
    """Each side-view model whose body pitches: one dimension line per road contact from the
    centre-of-mass mark, of drawn length proportional to the contact's x from the model data
    (a != b shows), labelled with the parameter of that position."""
    from matplotlib.text import Annotation

    model = models.get(name)
    rotating = any(c.unit == "rad" for c in model.coordinates)
    fig = schematic(name)
    try:
        ax = fig.axes[0]
        dims = [t for t in ax.texts if isinstance(t, Annotation) and t.arrowprops.get("arrowstyle") == "<->"]
        marks = [ln for ln in ax.lines if ln.get_marker() == "o"]
        if not rotating:
            assert not dims and not marks
            return
        (mark,) = marks
        x_com = mark.get_xdata()[0]
        x = {r.name: r.x(model.defaults) for r in model.roads}
        assert len(dims) == len(x) and {round(d.xyann[0] - x_com, 12) for d in dims} == {0.0}
        lengths = sorted(d.xy[0] - x_com for d in dims)
        assert lengths == pytest.approx(
            sorted(v * lengths[-1] / max(x.values()) for v in x.values()), rel=1e-12
        )
        texts = {t.get_text() for t in ax.texts}
        for r in model.roads:
            assert f"${model.parameter(r.position[0][0]).latex}$" in texts
    finally:
        plt.close(fig)
