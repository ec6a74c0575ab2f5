# Demo (make demo): QSS lap of the generic formula car on the shipped Bahrain-like
# circuit (tracks/bahrain.yaml, thesis Table 6-2), along its minimum-curvature line (MLOA level 1,
# thesis sec. 6.4.1, planned within the track limits).
car: ../cars/generic_formula.yaml
track: ../../tracks/bahrain.yaml
line: min_curvature              # or shortest, or a racing-line CSV file
method: qss
step: 5 m
seed: 1
qss:
  lateral_check: loaded
