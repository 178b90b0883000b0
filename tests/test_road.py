"""Road input (eq. 28, ISO 8608) against hand arithmetic and sample statistics."""

import math

import numpy as np
import pytest
from scipy.signal import welch

from qcar_sym.paper import printed_rms as paper_rms
from qcar_sym.road import psd as road


def test_iso8608_classes_are_geometric_means_factor_four_apart():
    expected = dict(zip("ABCDEFGH", [16, 64, 256, 1024, 4096, 16384, 65536, 262144], strict=True))
    for cls, micro in expected.items():
        assert road.iso8608(cls) == pytest.approx(micro * 1e-6, rel=1e-15)
        assert road.iso8608(cls.lower()) == road.iso8608(cls)
        assert road.parse_road(f"iso8608:{cls}") == road.iso8608(cls)
    # class B spans 32e-6 .. 128e-6 m^3: the geometric mean is 64e-6
    assert math.sqrt(32e-6 * 128e-6) == pytest.approx(road.iso8608("B"))


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: road.iso8608("Z"), "road class 'Z' is unknown"),
        (lambda: road.parse_road("iso:C"), "road must be iso8608:A"),
        (lambda: road.velocity_intensity(1e-4, 0.0), "speed = 0.0 is out of range"),
        (lambda: road.velocity_intensity(float("nan"), 10.0), "gq_n0 = nan is out of range"),
        (lambda: road.gq_from_coefficient(-1.0), "road coefficient R = -1.0 is out of range"),
        (lambda: road.spatial_psd([0.0, 0.1], 1e-4), "n is out of range"),
        (lambda: road.synthesise_profile(1e-4, 20, 10, 100, 0), "rng must be a numpy.random.Generator"),
    ],
)
def test_bad_input_names_field_and_range(call, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        call()


def test_eq28_by_hand():
    gq = road.iso8608("C")
    assert road.spatial_psd(0.1, gq) == pytest.approx(gq)
    assert road.spatial_psd(0.2, gq) == pytest.approx(gq / 4)
    # at V = 20 m/s, f = 2 Hz is n = 0.1: G(f) = Gq(n0) / V
    assert road.temporal_psd(2.0, gq, 20.0) == pytest.approx(gq / 20.0)


def test_velocity_is_white_with_the_stated_intensity():
    gq, v = road.iso8608("D"), 25.0
    f = np.array([0.3, 1.0, 7.0, 40.0])
    one_sided = (2 * np.pi * f) ** 2 * road.temporal_psd(f, gq, v)
    np.testing.assert_allclose(one_sided, 4 * np.pi**2 * 0.01 * gq * v, rtol=1e-13)
    q = road.velocity_intensity(gq, v)
    assert q == pytest.approx(one_sided[0] / 2)  # two-sided per Hz
    r = road.coefficient_from_gq(gq)
    assert math.pi * r * v == pytest.approx(q)
    assert road.gq_from_coefficient(r) == pytest.approx(gq)
    # the paper's R = 6.5e-6 m is Gq(n0) = 6.5e-6 / (2 pi 0.01) = 1.0345e-4 m^3
    assert road.gq_from_coefficient(paper_rms.PAPER_R) == pytest.approx(1.0345e-4, rel=1e-4)


def test_profile_variance_is_the_integral_of_the_psd():
    gq, v, fs, dur = road.iso8608("C"), 20.0, 200.0, 400.0
    _, z = road.synthesise_profile(gq, v, dur, fs, np.random.default_rng(3))
    lo, hi = road.ISO8608_BAND
    f1, f2 = lo * v, min(hi * v, fs / 2)
    expected = gq * 0.01 * v * (1 / f1 - 1 / f2)  # int G(f) df with G = Gq n0^2 V / f^2
    # random phases: the variance is the Riemann sum of the PSD, exact to the grid spacing
    assert np.var(z) == pytest.approx(expected, rel=0.01)
    assert abs(np.mean(z)) < 1e-12


def test_sample_psd_matches_the_target():
    gq, v, fs = road.iso8608("B"), 30.0, 256.0
    _, z = road.synthesise_profile(gq, v, 600.0, fs, np.random.default_rng(7), gaussian=True)
    f, p = welch(z, fs=fs, nperseg=2048)
    band = (f > 1.0) & (f < 80.0)
    ratio = p[band] / road.temporal_psd(f[band], gq, v)
    # Welch with ~150 averaged segments: each ratio scatters by ~ 1/sqrt(75) ~ 12 %
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.03)
    assert np.median(ratio) == pytest.approx(1.0, abs=0.1)


def test_seeded_and_never_the_global_rng():
    np.random.seed(123)  # noqa: NPY002 (the legacy global state must stay untouched)
    state = np.random.get_state()[1].copy()  # noqa: NPY002
    a = road.synthesise_profile(1e-4, 20, 10, 100, np.random.default_rng(5))[1]
    b = road.synthesise_profile(1e-4, 20, 10, 100, np.random.default_rng(5))[1]
    c = road.synthesise_profile(1e-4, 20, 10, 100, np.random.default_rng(6))[1]
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    np.testing.assert_array_equal(np.random.get_state()[1], state)  # noqa: NPY002
