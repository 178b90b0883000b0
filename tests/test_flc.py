"""FLC laws: universes, saturation, symmetry, exact vs fine-grid centroid, scalar = batch."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from qcar_sym.control.flc import MISSING, PAPER_RULES, FuzzyController, rule_table, trimf, uniform_partition
from qcar_sym.control.flc.rules import mirror

C = FuzzyController()
finite = st.floats(-50, 50, allow_nan=False, allow_infinity=False)


def test_rule_table_is_fig9():
    assert len(PAPER_RULES) == 17
    combos = {r[:3] for r in PAPER_RULES}
    assert len(combos) == 17 and MISSING not in combos
    # every printed rule but the partner of the missing one has its mirror in the table
    table = set(PAPER_RULES)
    lonely = [r for r in PAPER_RULES if mirror(r) not in table]
    assert lonely == [("P or N", "P", "P", "NM")]
    assert mirror(lonely[0])[:3] == MISSING and rule_table()[-1] == (*MISSING, "PM")


def test_trimf_matches_definition():
    x = np.linspace(-2, 2, 9)
    np.testing.assert_allclose(trimf(x, -1, 0, 1), np.clip(1 - np.abs(x), 0, 1))
    assert trimf(np.array([-1.0]), -1, -1, 0)[0] == 1.0  # shoulder
    tri = uniform_partition(-1, 1, 3)
    xs = np.linspace(-1, 1, 101)
    np.testing.assert_allclose(sum(trimf(xs, *t) for t in tri), 1.0)  # Ruspini partition


_TRIANGLES = [(-1.0, 0.0, 1.0), (-1.0, -1.0, 0.0), (0.0, 1.0, 1.0), (0.5, 0.5, 0.5), (-3.0, 0.2, 0.7)]


@given(
    st.sampled_from(_TRIANGLES), st.floats(-4, 4, allow_nan=False) | st.sampled_from([-1.0, 0.0, 0.5, 1.0])
)
def test_scalar_triangle_is_trimf_and_compiles_to_itself(t, x):
    """One triangle: the scalar source equals trimf bit for bit, and numba's build of it too."""
    from qcar_sym.control.flc.membership import trimf_scalar
    from qcar_sym.simulation import _batch_numba

    want = float(trimf(np.array([x]), *t)[0])
    assert trimf_scalar(x, *t) == want
    assert _batch_numba._tri1.py_func is trimf_scalar
    assert _batch_numba._tri1(x, *t) == want


def test_batch_memberships_are_trimf():
    """The batch path's fewer-pass memberships equal trimf bit for bit on saturated inputs."""
    for var in (*C.inputs, C.output, *FuzzyController(input_width=0.8).inputs):
        x = np.concatenate([np.linspace(var.lo, var.hi, 1001), np.ravel(var.triangles)])
        got = var.saturated_memberships(var.saturate(x))
        assert np.array_equal(got, np.stack([trimf(x, *t) for t in var.triangles]))


@given(finite, finite, finite)
def test_output_within_universe_and_odd(a, v, d):
    f = C.infer(a, v, d)
    assert np.isfinite(f) and -4000 <= f <= 4000
    assert C.infer(-a, -v, -d) == pytest.approx(-f, abs=1e-9)
    assert C(a, v, d) == pytest.approx(float(f), abs=1e-9)


def test_saturation_and_no_rule_fires():
    assert C.infer(400, 100, -100) == pytest.approx(C.infer(4, 1, -1))
    with pytest.raises(ValueError, match="NaN"):
        C.infer(np.nan, 0, 0)
    bare = FuzzyController(missing_rule=None)
    assert bare.infer(4.0, -1.0, -1.0) == 0.0 and bare(4.0, -1.0, -1.0) == 0.0
    assert C.infer(4.0, -1.0, -1.0) > 0


def test_opposes_body_velocity():
    v = np.linspace(0.01, 1, 50)
    assert np.all(C.infer(0.0, v, 0.0) < 0) and np.all(C.infer(3.0, v, 0.0) < 0)


def test_exact_centroid_vs_fine_grid_within_bound():
    rng = np.random.default_rng(3)
    x = [rng.uniform(-1.1, 1.1, 400) * r for r in (4, 1, 1)]
    for params in ({}, {"output_width": 1.4}):
        c = FuzzyController(**params)
        H = c.clip_levels(*x)
        exact, _ = c.centroid_exact(H)
        for n in (101, 2001, 40001):
            g = c.replace(n_grid=n)
            grid, _ = g.centroid_grid(H)
            bound = g.grid_error_bound(H)
            assert np.all(np.abs(grid - exact) <= bound + 1e-9)
        assert np.max(bound) < 1e-2  # the fine grid converges to the exact centroid


def test_bad_parameters_name_the_field():
    for kw, msg in (
        ({"defuzz": "mom"}, "defuzz"),
        ({"input_gains": (1, -1, 1)}, "input_gains"),
        ({"missing_rule": "XX"}, "missing"),
        ({"n_grid": 2}, "n_grid"),
        ({"acc_range": 0}, "acc_range"),
    ):
        with pytest.raises(ValueError, match=msg):
            FuzzyController(**kw)


def test_batch_shape():
    a = np.zeros((4, 5))
    assert C.infer(a, a + 0.1, a).shape == (4, 5)


def _general(c):
    """The same controller with the closed-form (Ruspini) fast path switched off."""
    g = c.replace()
    g._fast_out = g._fast_grid = False
    return g


@pytest.mark.parametrize(
    "params",
    [
        {},
        {"n_grid": 161},
        {"n_grid": 17},
        {"n_grid": 2001},
        {"missing_rule": None},
        {"input_width": 1.5},
        {"input_width": 0.5},
        {"input_gains": (0.5, 3.0, 2.0), "output_gain": 0.7, "force_range": 1234.5, "n_grid": 77},
    ],
)
def test_fast_path_equals_general_path(params):
    c = FuzzyController(**params)
    assert c._fast_out and c._fast_grid  # Ruspini output partition, fine enough grid
    g = _general(c)
    rng = np.random.default_rng(11)
    n = 20_000  # several blocks of the fast path
    x = [rng.uniform(-1.3, 1.3, n) * r / k for r, k in zip((4, 1, 1), c.input_gains, strict=True)]
    for xi, edges in zip(x, ((-4, -2, 0, 2, 4), (-1, -0.5, 0, 0.5, 1), (-1, -0.5, 0, 0.5, 1)), strict=True):
        xi[:500] = rng.choice(edges, 500)  # set vertices and crossings exactly
    for method in ("grid", "exact"):
        np.testing.assert_allclose(c.infer(*x, defuzz=method), g.infer(*x, defuzz=method), rtol=0, atol=1e-9)
    # clip levels of any size, including tiny ones (the grid path falls back where they are)
    H = rng.uniform(0, 1, (6000, 9)) * np.repeat([1.0, 1e-2, 1e-4, 1e-6, 1e-9, 0.0], 1000)[:, None]
    H[rng.uniform(size=H.shape) < 0.5] = 0.0
    cen, area = c.centroid_grid(H)
    cen_g, area_g = g.centroid_grid(H)
    np.testing.assert_allclose(cen, cen_g, rtol=0, atol=1e-9)
    np.testing.assert_allclose(area, area_g, rtol=1e-12, atol=1e-12)
    cen, area = c.centroid_exact(H[:1000])  # the general exact path loses digits at tiny levels
    cen_g, area_g = g.centroid_exact(H[:1000])
    np.testing.assert_allclose(cen, cen_g, rtol=0, atol=1e-9)
    np.testing.assert_allclose(area, area_g, rtol=1e-12)


def test_fast_path_selection():
    assert not FuzzyController(output_width=1.3)._fast_out  # sets overlap more: general path
    coarse = FuzzyController(n_grid=9)  # grid coarser than 2 cells per set: sampled grid path
    assert coarse._fast_out and not coarse._fast_grid
    x = np.random.default_rng(2).uniform(-1.2, 1.2, (3, 3000)) * np.array([[4], [1], [1]])
    for c in (coarse, FuzzyController(n_grid=3)):
        np.testing.assert_allclose(c.infer(*x), _general(c).infer(*x), rtol=0, atol=1e-9)
