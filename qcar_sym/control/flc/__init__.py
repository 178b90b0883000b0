"""Fuzzy-logic controller of the active suspension (paper sec. 12).

:mod:`.membership` (membership functions and fuzzy variables), :mod:`.rules` (the
Fig. 9 rule table as data), :mod:`.controller` (Mamdani inference, eq. 34).
"""

from .controller import MATLAB_GRID_POINTS, FuzzyController
from .membership import INPUT_LABELS, OUTPUT_LABELS, FuzzyVariable, trimf, uniform_partition
from .rules import MISSING, PAPER_RULES, rule_table

__all__ = [
    "INPUT_LABELS",
    "MATLAB_GRID_POINTS",
    "MISSING",
    "OUTPUT_LABELS",
    "PAPER_RULES",
    "FuzzyController",
    "FuzzyVariable",
    "rule_table",
    "trimf",
    "uniform_partition",
]
