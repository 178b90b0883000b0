"""``course.figures.finish``: each part of the figure rule fails a figure that breaks it."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

from qcar_sym.course.figures import axis_problems, finish  # noqa: E402


@pytest.fixture
def fig():
    f = plt.figure(figsize=(5, 4))
    yield f
    plt.close(f)


def _line(fig, xlabel="time $t$ [s]", ylabel="body $z_k$ [m]"):
    ax = fig.add_subplot()
    _ = ax.plot([0.0, 1.0, 2.0], [0.0, 1.0, 0.5])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return ax


def test_a_labelled_figure_passes_and_is_returned(fig):
    _line(fig)
    assert finish(fig) is fig


def test_an_unlabelled_axis_fails(fig):
    _line(fig, ylabel="")
    with pytest.raises(ValueError, match="y label '' names no unit"):
        finish(fig)


def test_a_label_without_a_unit_fails(fig):
    _line(fig, xlabel="time $t$")
    assert axis_problems(fig) == ["axes 1: x label 'time $t$' names no unit [..]"]


def test_a_log_axis_with_one_tick_label_fails(fig):
    ax = _line(fig)
    ax.set_yscale("log")
    ax.set_ylim(2.0, 8.0)  # inside one decade, minor labels switched off below
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator([5.0]))
    ax.yaxis.set_major_formatter(matplotlib.ticker.StrMethodFormatter("{x:g}"))
    with pytest.raises(ValueError, match="log y axis shows 1 tick label"):
        finish(fig)


def test_a_log_axis_over_two_decades_passes(fig):
    ax = _line(fig)
    _ = ax.plot([0.0, 2.0], [1e-2, 1.0])
    ax.set_yscale("log")
    assert axis_problems(fig) == []


def test_a_colorbar_without_a_unit_fails_and_with_one_passes(fig):
    ax = _line(fig)
    cs = ax.contourf(np.arange(4.0).reshape(2, 2))
    cb = fig.colorbar(cs, ax=ax, label="actuator force $f_a$")
    assert axis_problems(fig) == ["axes 2: colorbar long label 'actuator force $f_a$' names no unit [..]"]
    cb.set_label("actuator force $f_a$ [N]")
    assert axis_problems(fig) == []


def test_a_log_colorbar_with_one_tick_label_fails(fig):
    ax = _line(fig)
    img = ax.imshow([[2.0, 3.0], [4.0, 5.0]], norm=LogNorm(2.0, 5.0), extent=(0, 2, 0, 1))
    cb = fig.colorbar(img, ax=ax, label="PSD $S$ [m$^2$/Hz]")
    cb.ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator([3.0]))
    cb.ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    assert axis_problems(fig) == ["axes 2: colorbar log long axis shows 1 tick label(s)"]


def test_a_3d_axes_needs_a_unit_on_its_z_axis(fig):
    ax = fig.add_subplot(projection="3d")
    x, y = np.meshgrid([0.0, 1.0], [0.0, 1.0])
    _ = ax.plot_surface(x, y, x + y)
    ax.set_xlabel("$v$ [m/s]")
    ax.set_ylabel("$d$ [m]")
    ax.set_zlabel("$f_a$")
    assert axis_problems(fig) == ["axes 1: z label '$f_a$' names no unit [..]"]
    ax.set_zlabel("$f_a$ [N]")
    assert axis_problems(fig) == []


def test_an_inset_is_checked_too(fig):
    ax = _line(fig)
    ins = ax.inset_axes([0.6, 0.6, 0.35, 0.35])
    _ = ins.plot([0, 1], [0, 1])
    assert axis_problems(fig) == [
        "axes 2: x label '' names no unit [..]",
        "axes 2: y label '' names no unit [..]",
    ]


def test_a_legend_on_the_data_fails_and_off_it_passes(fig):
    ax = fig.add_subplot()
    x = np.linspace(0.0, 1.0, 200)
    _ = ax.plot(x, 0.5 + 0 * x, label="a line through the middle")
    ax.set(xlabel="$t$ [s]", ylabel="$z$ [m]", ylim=(0, 1))
    _ = ax.legend(loc="center")
    assert len(axis_problems(fig)) == 1 and "legend covers" in axis_problems(fig)[0]
    _ = ax.legend(loc="upper right")
    assert axis_problems(fig) == []


def test_shared_inner_axes_and_categories_and_switched_off_axes_are_exempt(fig):
    top, bottom = fig.subplots(2, 1, sharex=True)
    for ax in (top, bottom):
        _ = ax.plot([0, 1], [0, 1])
        ax.set_ylabel("$z$ [m]")
    top.label_outer()
    bottom.set_xlabel("$t$ [s]")
    bottom.set_xticks([0, 1], ["start", "end"])
    bottom.set_xlabel("")
    assert axis_problems(fig) == []
    top.axis("off")
    top.set_ylabel("")
    assert axis_problems(fig) == []


def test_a_figure_legend_on_the_data_fails(fig):
    ax = fig.add_subplot()
    x = np.linspace(0.0, 1.0, 200)
    _ = ax.plot(x, 0.5 + 0 * x, label="a line through the middle")
    ax.set(xlabel="$t$ [s]", ylabel="$z$ [m]", ylim=(0, 1))
    leg = fig.legend(loc="center")
    problems = axis_problems(fig)
    assert len(problems) == 1 and problems[0].startswith("axes 1: figure legend covers"), problems
    leg.remove()
    _ = fig.legend(loc="upper left")  # in the figure's corner, above the axes
    assert axis_problems(fig) == []
