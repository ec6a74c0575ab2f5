"""Setup objectives and the optimise / decide stages (thesis chapter 7).

Modules: ``weighting`` (modal weights, eq. 7.5-7.8), ``criteria`` (J1-J3, eq. 7.4-7.16),
``road`` (road-spectrum RMS, ISO 8608 / eq. 4.10, registry ``ROADS``), ``model`` (true-model
objectives of a car parameter set from the half-car FRFs), ``study`` (optimise config),
``optimise`` (the ``inerter optimise`` stage), ``decide`` (the ``inerter decide`` stage,
registry ``LAP_SIMULATORS``), ``plots``.  See docs/optimise.md.
"""
