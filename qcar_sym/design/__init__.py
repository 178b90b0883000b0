"""Tier 9, design: SQP and GA optimisation (eq. 32-33 and any model's), Pareto fronts
and controller tuning; bounds and limits are arguments.

May import: the tiers below it (ground floor to ``simulation``).
"""
