"""Tier 2, road: the road as a random process (eq. 28, ISO 8608, the white road velocity of
intensity q = pi R V; :mod:`~qcar_sym.road.psd`) and as signals in time (bump, step,
sine, seeded random profiles; :mod:`~qcar_sym.road.profiles`).

May import: the ground floor and ``models``.
"""
