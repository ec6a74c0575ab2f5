# Demo (make demo): QSS lap of the generic high-downforce formula car on the shipped Bahrain-like
# circuit (tracks/bahrain.yaml, thesis Table 6-2), driven along its centreline.
car: ../cars/generic_formula.yaml
track: ../../tracks/bahrain.yaml
method: qss
step: 5 m
seed: 1
qss:
  lateral_check: loaded
