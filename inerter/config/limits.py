"""Plausibility bounds shared by the loaders of cars and rig sessions.

Wide bounds around every racing car (an F1 car: wheelbase 3.6 m, tracks 1.5-1.6 m, C_L A ~5 m^2,
C_D A ~1.5 m^2, tyre radius 0.33 m), so a value past them is a unit slip or a typo, not a car:
values in parsecs or of 1e12 once ran into NaN tracebacks or into results with exit code 0
(docs/lts.md, session 29).  All SI.
"""

#: wheelbase [m]
MAX_WHEELBASE = 10.0
#: track width, front or rear [m]
MAX_TRACK = 5.0
#: static ride height, or an aero map's reference height [m]
MAX_RIDE_HEIGHT = 1.0
#: aero area: |C_L A|, C_D A, a map's reference area [m^2]
MAX_AERO_AREA = 20.0
#: tyre radius [m]
MAX_TYRE_RADIUS = 1.5
#: aero balance (front share of the downforce) [-]: one axle may lift by up to half the total
#: downforce (a real car's share lies within about 0.3-0.6; a map near the ground may leave 0-1)
BALANCE_RANGE = (-0.5, 1.5)
