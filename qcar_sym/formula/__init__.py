"""Ground floor: the whitelist formula parser (never ``eval``) and its dimension engine.

May import: :mod:`qcar_sym.errors` only (nothing of the tiers above).
"""
