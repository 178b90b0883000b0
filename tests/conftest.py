import os

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

os.environ.setdefault("PYTHONHASHSEED", "0")


def _no_constants_from_loaded_modules() -> None:
    """Hypothesis (6.155 here, and since some 6.1xx) also draws numbers and strings it mines from the source
    of every local module loaded so far (``providers._get_local_constants``), so a test file
    run alone drew other examples than the whole suite did (issue 21: ``5e-324`` only in
    the full run).  There is no setting for it: the pool of mined constants is made empty
    here, so the examples depend only on the test, its strategies and Hypothesis' own
    constants.  (Only where this Hypothesis has the mechanism; see
    ``tests/test_cli_fuzz.py::test_examples_do_not_depend_on_the_modules_loaded``.)"""
    try:
        from hypothesis.internal.conjecture import providers
        from hypothesis.internal.constants_ast import Constants
    except ImportError:  # another layout: nothing to turn off (the test above says if not)
        return
    if hasattr(providers, "_get_local_constants"):
        empty = Constants()
        providers._get_local_constants = lambda: empty


_no_constants_from_loaded_modules()
settings.register_profile(
    "ci",
    max_examples=40,
    deadline=None,
    derandomize=True,
    database=None,  # no replay of local examples: every machine runs the same ones
    # derandomize: the examples are a function of the test alone (with the constants above)
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("ci")

# Physically plausible but wide ranges (SI): passenger cars to light trucks.
RANGES = {
    "m1": (50.0, 2000.0),
    "m2": (10.0, 200.0),
    "cs": (50.0, 2e4),
    "k1": (1e3, 1e6),
    "k2": (1e4, 5e6),
}


@st.composite
def cars(draw):
    from qcar_sym import QuarterCar

    vals = {
        k: draw(st.floats(lo, hi, allow_nan=False, allow_infinity=False)) for k, (lo, hi) in RANGES.items()
    }
    return QuarterCar(**vals)


def random_designs(rng: np.random.Generator, n: int):
    """Arrays of n random designs in RANGES (log-uniform), parameter-table order."""
    return tuple(np.exp(rng.uniform(np.log(lo), np.log(hi), n)) for lo, hi in RANGES.values())


def error_of(argv, capsys):
    """(exit code, stdout, stderr) of ``qcar_sym.cli.main(argv)`` in process (argparse exits)."""
    from qcar_sym.cli import main

    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    cap = capsys.readouterr()
    return code, cap.out, cap.err
