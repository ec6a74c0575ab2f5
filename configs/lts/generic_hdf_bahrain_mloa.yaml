# Transient minimum-time lap (MLOA, thesis sec. 6.4) of the generic high-downforce formula car on the
# shipped Bahrain-like circuit over an ISO 8608 class B road, with the car's own suspension
# (generic_high_downforce_ride.yaml, named by the car's ride:).  No electric boost in the MLOA's
# powertrain; compare with the QSS of configs/lts/generic_hdf_bahrain_qss.yaml without boost.
# The NLP is solved corner by corner (solver: windows, up to four sweeps, about 2.5 minutes on 2
# cores); the lap is saved with converged = false and exits 1 unless the sweeps converged
# (docs/lts.md, "MLOA: session 4").
car: ../cars/generic_high_downforce.yaml
track: ../../tracks/bahrain.yaml
line: min_curvature
method: mloa
step: 5 m
seed: 1
mloa:
  solver: windows
  # room for the closed-loop driver's tracking error inside the track-limit constraint: at 50-60
  # m/s this car's preview driver runs up to ~1.5 m wide of the target line through the fast
  # S-bends (the default 0.5 m left its initial-guess lap off the track at 2.1 km)
  line_clearance: 1.5 m
road:
  iso_class: B
