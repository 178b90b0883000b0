"""Tier 10, the reference paper (as python-control's ``control.matlab`` sits above its
core): what the paper prints, typed once (:mod:`~qcar_sym.paper.printed`,
:mod:`~qcar_sym.paper.printed_rms`), its routes, and the reproduction table
(:mod:`~qcar_sym.paper.reproduction`). The core (``models`` .. ``design``) never imports it.

May import: every core tier (ground floor to ``design``).
"""

from . import printed_rms as _printed_rms  # noqa: F401 (registers the RMS variant "paper")
