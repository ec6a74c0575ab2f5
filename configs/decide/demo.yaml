# inerter decide: small settings for `make demo` (4 candidates per layout, QSS laps).
#   inerter decide configs/decide/demo.yaml results/pareto.h5 -o results/decision.h5
# QSS is quasi-static: dampers and inerters do not enter it, so its laps are equal for every
# setup; use thesis.yaml (MLOA, with the suspension dynamics) for a decision that means something.
seed: 1
candidates: 4
cluster: kmeans            # or maxmin (deterministic spread)
lts:
  config: configs/lts/demo_bahrain_qss.yaml
  method: qss
