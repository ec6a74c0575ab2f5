# QSS lap of the TUM laptime-simulation F1 car on the racetrack-database Sakhir raceline, with the
# modelling assumptions of that simulator, for the comparison of docs/lts.md (89.20 s there).
# Needs the shared reference data next to the repository (../shared, not shipped).
car: ../cars/f1_shanghai.yaml
track: ../../../shared/tracks/racetrack-database/tracks/Sakhir.csv     # the circuit (widths)
line: ../../../shared/tracks/racetrack-database/racelines/Sakhir.csv   # its minimum-curvature line
method: qss
step: 5 m                        # the reference's interp_stepsize_des
smoothing_length: 0 m            # interpolate the line's points exactly (a spline, as the reference)
sectors: [2000 m, 4000 m]        # the reference's s12, s23 for Sakhir (track_pars.ini)
seed: 1
qss:
  lateral_check: static          # lateral feasibility at a_x = 0, as the reference
  curvature_filter: 10 m         # the reference's curv_filt_width
  corner_margin: 0 m/s           # no speed subtracted in corners
  boost: false                   # combustion power only
