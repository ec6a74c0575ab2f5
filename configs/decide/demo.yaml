# inerter decide: small settings for `make demo` (4 candidates per layout).
#   inerter decide configs/decide/demo.yaml results/pareto.h5 -o results/decision.h5
# Laps by qss-ride (docs/lts.md): the QSS on the expected tyre grip and aero of the car on the
# lts config's rough road (ISO 8608 class B), through the candidate's half-car FRFs, so the
# dampers and inerters change the lap time (the plain qss gives every setup the same lap).
# A second or two per lap; thesis.yaml uses the transient MLOA instead.
seed: 1
candidates: 4
cluster: kmeans            # or maxmin (deterministic spread)
lts:
  config: ../lts/demo_bahrain_qss_ride.yaml
  method: qss-ride
