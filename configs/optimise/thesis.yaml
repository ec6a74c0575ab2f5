# inerter optimise: the full thesis settings (chapter 7).
#   inerter optimise configs/optimise/thesis.yaml --params results/params.h5 -o results/pareto.h5
seed: 1
# setup: "1"              # optional: a setup id of the params file (default: its /car)

# Design variables <axle>.<network parameter> (any parameter of the params file's network may be
# added).  design: optimisation box, Table 7-6; doe: the larger DoE box, Table 7-7.  Springs are
# not design variables (section 7.3: the softest spring always wins the dynamic objectives).
design:
  front.c_s: {design: [850 N*s/m, 3500 N*s/m], doe: [750 N*s/m, 4000 N*s/m]}
  rear.c_s:  {design: [850 N*s/m, 3500 N*s/m], doe: [750 N*s/m, 4000 N*s/m]}
  front.b_s: {design: [1 kg, 40 kg], doe: [0 kg, 45 kg]}
  rear.b_s:  {design: [1 kg, 40 kg], doe: [0 kg, 45 kg]}

# Layouts (section 7.6.1): conventional = the network with its inerter branch removed (the b_s
# variables drop out), inerter = the network as estimated.
layouts:
  conventional: {inerter: false}
  inerter: {inerter: true}

objectives:
  target: weighted          # optimise J1-J3 (eq. 7.4-7.16); "spectrum" optimises S1-S3 instead
  speed: 70 m/s             # V of the modal weights (fig. 7-5) and of the road spectrum
  q_front: 0.5              # q_f = q_r: both axles count alike (eq. 7.4, 7.12)
  q_rear: 0.5
  frequency: {min: 0.5 Hz, max: 25 Hz, points: 300}
  road: {kind: iso8608, class: A}   # for S1-S3; or {kind: power_law, gf0: ..., n: ...} (eq. 4.10)

doe:
  points: [80, 80, 120]     # LHS sizes for J1, J2, J3 (section 7.5.1)
  validation: 50            # random points for Table 7-3
  validation_space: doe     # the thesis samples the DoE box
  kriging_starts: 5         # smt KRG multistart of the theta optimisation
  chunk: 8                  # design points per true-model task (runner / Dask task size)

nsga:                       # Table 7-8
  population: 100
  generations: 100
  crossover: 0.8            # crossover fraction 80 % -> SBX probability

sqp: {enabled: true, maxiter: 50}
runner: {retries: 1}
