"""Solvers: estimation from rig data, lap-time optimal control, setup optimisation."""
