"""Tier 8, simulation: the closed loop in time (ZOH and ``solve_ivp`` steppers), the
batched closed loop (NumPy and numba engines) and design sweeps.

May import: the tiers below it (ground floor to ``control``).
"""
