"""Optimal control for lap time: QSS, MLOA level 1 (racing lines) and level 2."""
