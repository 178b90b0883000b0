"""Tier 7, control: the controllers: passive, skyhook, LQR (:mod:`~qcar_sym.control.baselines`)
and the Mamdani fuzzy controller (:mod:`~qcar_sym.control.flc`).

May import: the tiers below it (ground floor to ``analysis``).
"""
