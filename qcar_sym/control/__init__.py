"""Tier 7, control: any model's controllers, one force per actuator: passive, skyhook, LQR and
fuzzy, and their sensors (:mod:`~qcar_sym.control.baselines`); the Mamdani fuzzy controller
itself (:mod:`~qcar_sym.control.flc`).

May import: the tiers below it (ground floor to ``analysis``).
"""
