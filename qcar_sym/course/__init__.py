"""Tier 11, course: the notebook sequence, its plots and the HTML book.

May import: every tier below it, ``paper`` included.
"""
