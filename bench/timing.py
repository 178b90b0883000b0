"""Shared timing helper of the bench scripts (run them as ``python bench/NAME.py``)."""

import time

import numpy as np


def best_times(fs, repeat):
    """Best wall time of each function, runs interleaved so machine drift hits all alike."""
    best = [np.inf] * len(fs)
    for _ in range(repeat):
        for i, f in enumerate(fs):
            t0 = time.perf_counter()
            f()
            best[i] = min(best[i], time.perf_counter() - t0)
    return best
