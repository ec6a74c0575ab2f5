# QSS lap of the generic formula car (configs/cars/generic_formula.yaml) on the
# racetrack-database Sakhir (Bahrain) raceline: the quick lap-time estimate and the MLOA's
# reference speed profile (thesis eq. 6.39 uses a cruder constant-a_y estimate).
# Needs the shared reference data next to the repository (../shared, not shipped).
car: ../cars/generic_formula.yaml
track: ../../../shared/tracks/racetrack-database/tracks/Sakhir.csv
line: ../../../shared/tracks/racetrack-database/racelines/Sakhir.csv
method: qss
step: 5 m
smoothing_length: 20 m           # the track module's default smoothing of measured lines
seed: 1
qss:
  lateral_check: loaded          # the front axle must keep cornering while the car accelerates
  curvature_filter: 0 m
mloa:                            # used with --method mloa (the MLOA stage's settings)
  f_max: 40 Hz                   # thesis: ride content up to 40 Hz
road:                            # vertical road profile for the MLOA (the QSS ignores it)
  iso_class: A
