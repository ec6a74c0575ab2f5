# Demo: QSS with ride-dynamics grip ("qss-ride", docs/lts.md) of the generic high-downforce formula
# car on the shipped Bahrain-like circuit (tracks/bahrain.yaml), minimum-curvature line.  The road
# roughness below makes the axle loads and ride heights fluctuate through the car's half-car FRFs
# (the suspension of --params or the car's ride: section); the expected tyre grip and aero forces
# enter the g-g-V envelope, so dampers and inerters change the lap time.
car: ../cars/generic_formula.yaml
track: ../../tracks/bahrain.yaml
line: min_curvature
method: qss-ride
step: 5 m
seed: 1
qss-ride:
  lateral_check: loaded          # the QSS options apply (see configs/lts/demo_bahrain_qss.yaml)
  f_min: 0.2 Hz                  # FRF band of the ride model (log grid of n_f points)
  f_max: 60 Hz
  n_f: 400
  sigma_dv: 2 m/s                # speed step of the sigma tables
  tyre_nodes: 4                  # Gauss-Hermite points of the load expectation (exact: quadratic)
  aero_nodes: 2                  # per ride height (exact for a quadratic or cubic aero map)
road:                            # the roughness the sigmas are computed for (the profile's PSD)
  iso_class: B
