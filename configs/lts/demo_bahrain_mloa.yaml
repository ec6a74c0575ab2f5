# Demo: the transient minimum-time lap (MLOA, thesis sec. 6.4) of the generic formula car on the
# shipped Bahrain-like circuit over an ISO 8608 class B road, driven by the suspension of --params
# (the estimated or refined ride model).  The iteration budget is cut to 20 (thesis Table 6-1 uses
# 100) so the demo lap takes about 100 s on 2 cores; the run stops at the budget and reports the
# best lap found with converged = false (exit code 1, which the Makefile accepts for this target).
car: ../cars/generic_formula.yaml
track: ../../tracks/bahrain.yaml
line: min_curvature
method: mloa
step: 5 m
seed: 1
mloa:
  max_iter: 20
road:
  iso_class: B
