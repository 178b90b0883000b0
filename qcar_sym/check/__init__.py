"""Tier 4, check: any formula a user types against any symbolic model's derivation
(generic, not the paper's: the course grades exercises with it).

May import: the ground floor, ``models``, ``road`` and ``derivation``.
"""
