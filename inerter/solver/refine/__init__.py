"""``inerter refine``: close the loop between the declared model and the rig data.

Pipeline: fit the declared model (:func:`inerter.solver.estimation.pipeline.estimate`, then a
joint frequency-domain polish, :mod:`.fit`) -> residuals on every run (eq. 5.11/5.12 metrics)
-> diagnosis (:mod:`.diagnose`: band, channel, amplitude, setup and mode dependence) ->
candidate effects (:mod:`.effects`, a registry of small classes named as in
docs/interfaces.md) refitted and scored on held-out runs with a parameter penalty
(:mod:`.loop`) -> the refined parameter file (:mod:`.command`, inerter-params/1).

The frequency-domain model (:mod:`.kernel`) is the full car (heave, pitch, roll, four hubs,
optional sprung submass) driven by each run's measured post FRFs; nonlinear parts (tyre
eq. 5.7-5.8, digressive damper) enter through describing-function linearisation at the
run's measured amplitudes.
"""
