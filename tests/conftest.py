import os

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

os.environ.setdefault("PYTHONHASHSEED", "0")
settings.register_profile(
    "ci",
    max_examples=40,
    deadline=None,
    derandomize=True,
    database=None,  # no replay of local examples: every machine runs the same ones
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
