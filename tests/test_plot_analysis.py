"""The course's analysis figures (``qcar_sym.course.plot_analysis``) draw what they return."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import scipy.linalg as sla  # noqa: E402

from qcar_sym.course import plot_analysis  # noqa: E402
from qcar_sym.models.params import QuarterCar  # noqa: E402


@pytest.mark.parametrize("mode", [1, 2])
def test_a_mode_shape_is_one_stem_per_coordinate_at_the_mass_normalised_vector(mode):
    car = QuarterCar.paper()
    M = np.diag([car.m1, car.m2])  # Tab. 1 typed into M and K by hand (eq. 3, eq. 5 as derived)
    K = np.array([[car.k1, -car.k1], [-car.k1, car.k1 + car.k2]])
    u = sla.eigh(K, M)[1][:, mode - 1]
    fig, ax = plt.subplots()
    try:
        v = plot_analysis.mode_shape(ax, car, mode)
        assert np.abs(v) == pytest.approx(np.abs(u), rel=1e-9) and v @ M @ v == pytest.approx(1.0)
        (stems,) = ax.containers
        assert np.array_equal(stems.markerline.get_ydata(), v)
        joined = [ln for ln in ax.lines if ln.get_linestyle() != "None" and np.array_equal(ln.get_ydata(), v)]
        assert not joined  # no line drawn from the body's amplitude to the wheel's
    finally:
        plt.close(fig)
