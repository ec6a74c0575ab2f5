# inerter optimise: small settings for `make demo` (a minute or two on 2 cores).
seed: 1
design:
  front.c_s: {design: [850 N*s/m, 3500 N*s/m], doe: [750 N*s/m, 4000 N*s/m]}
  rear.c_s:  {design: [850 N*s/m, 3500 N*s/m], doe: [750 N*s/m, 4000 N*s/m]}
  front.b_s: {design: [1 kg, 40 kg], doe: [0 kg, 45 kg]}
  rear.b_s:  {design: [1 kg, 40 kg], doe: [0 kg, 45 kg]}
layouts:
  conventional: {inerter: false}
  inerter: {inerter: true}
objectives:
  speed: 70 m/s
  frequency: {min: 0.5 Hz, max: 25 Hz, points: 200}
  road: {kind: iso8608, class: A}
doe: {points: [30, 30, 40], validation: 20, kriging_starts: 2}
nsga: {population: 40, generations: 30}
sqp: {enabled: true, maxiter: 30}
