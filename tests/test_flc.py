"""FLC laws: universes, saturation, symmetry, exact vs fine-grid centroid, scalar = batch."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from qcar_sym.flc import MISSING, PAPER_RULES, FuzzyController, rule_table, trimf, uniform_partition
from qcar_sym.flc.rules import mirror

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
