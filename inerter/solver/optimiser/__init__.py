"""Surrogate-based multi-objective optimisation (thesis section 7.5).

Modules: ``runner`` (one evaluation runner: serial, processes, Dask; retries, failures kept),
``checkpoint`` (``OUT.h5.partial``: evaluations and optimiser states, no pickle), ``surrogate``
(smt Kriging stored as plain data), ``nsga`` (pymoo NSGA-II stepped from a plain-data state),
``sqp`` (achievement-scalarising SLSQP refinement), ``pipeline`` (DoE -> Kriging -> NSGA-II ->
SQP -> true model), ``cluster`` (representative setups of a Pareto set).
"""
