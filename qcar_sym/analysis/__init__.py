"""Tier 6, analysis: the linear model of any car (poles, damping, modes, stability,
controllability and observability, frequency response), sensitivities, the exact
random-road RMS and the metrics of time signals.

May import: the ground floor, ``models``, ``road``, ``derivation``, ``check`` and ``kernels``.
"""
