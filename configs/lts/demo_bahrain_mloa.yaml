# Demo: the transient minimum-time lap (MLOA, thesis sec. 6.4) of the generic formula car on the
# shipped Bahrain-like circuit over an ISO 8608 class B road, driven by the suspension of --params
# (the estimated or refined ride model).  The NLP is solved corner by corner (solver: windows, one
# sweep of up to 100 iterations per window; docs/lts.md "MLOA: the window solver"), about 90 s on
# 2 cores; one sweep is not a proven optimum of the whole lap, so the lap is reported with
# converged = false (exit code 1, which the Makefile accepts for this target).
car: ../cars/generic_formula.yaml
track: ../../tracks/bahrain.yaml
line: min_curvature
method: mloa
step: 5 m
seed: 1
mloa:
  solver: windows
road:
  iso_class: B
