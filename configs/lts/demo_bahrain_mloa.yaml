# Demo: the transient minimum-time lap (MLOA, thesis sec. 6.4) of the generic formula car on the
# shipped Bahrain-like circuit over an ISO 8608 class B road, driven by the suspension of --params
# (the estimated or refined ride model).  The NLP is solved corner by corner (solver: windows, up to
# six sweeps of up to 100 iterations per window, until a sweep lowers the lap's cost by less than
# tol; docs/lts.md "MLOA: session 4"; the first sweep split over both cores, "session 5"),
# then on the whole lap (up to 250 L-BFGS-B iterations, "session 11"), about 1.5 minutes on 2
# cores.  A lap that did not converge is saved with converged = false (exit code 1, which the
# Makefile accepts here).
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
