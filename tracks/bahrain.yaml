# A Bahrain-like circuit matching Table 6-2 of the thesis (Bahrain International Circuit):
# 5412 m, 15 corners (9 right, 6 left), 4 straights, longest straight 1090 m, 18 m wide.
# The layout follows the real circuit's corner sequence (clockwise; T1 R, T2 L, T3 R, T4 R, T5 L,
# T6 R, T7 L, T8 R, T9 L, T10 L, T11 L, T12 R, T13 R, T14 R, T15 R); radii and angles are
# estimates of the centreline, not survey data.  Every corner is entered and left through a
# clothoid (curvature linear in distance); an arc's `angle` is the arc's own heading change, the
# corner turns by that plus length/(2 R) for each of its clothoids.
# The start/finish line lies on the main straight, whose two parts (finish + start, 1086 m) make
# the 1090 m longest straight (a straight, as counted by inerter.track.features, runs into the
# clothoids until |kappa| exceeds 1/500 1/m).  The closure solve changes the parameters listed
# under closure.adjust (as little as it can) until the centreline ends where it starts, with the
# start heading minus one full turn, and the lap is 5412 m long.
name: bahrain-like
closed: true
ds: 1 m
width: 18 m
start: {x: 0 m, y: 0 m, heading: 90 deg}
segments:
  - {name: start, type: straight, length: 600 m}
  - {type: clothoid, length: 25 m}
  - {name: t1, type: arc, radius: 25 m, angle: 67.7 deg, turn: right}
  - {type: clothoid, length: 25 m}
  - {name: t1_t2, type: straight, length: 50 m}
  - {type: clothoid, length: 15 m}
  - {name: t2, type: arc, radius: 40 m, angle: 38.5 deg, turn: left}
  - {type: clothoid, length: 15 m}
  - {name: t2_t3, type: straight, length: 70 m}
  - {type: clothoid, length: 20 m}
  - {name: t3, type: arc, radius: 110 m, angle: 19.6 deg, turn: right}
  - {type: clothoid, length: 20 m}
  - {name: t3_t4, type: straight, length: 685 m}
  - {type: clothoid, length: 25 m}
  - {name: t4, type: arc, radius: 28 m, angle: 78.8 deg, turn: right}
  - {type: clothoid, length: 25 m}
  - {name: t4_t5, type: straight, length: 190 m}
  - {type: clothoid, length: 20 m}
  - {name: t5, type: arc, radius: 110 m, angle: 14.6 deg, turn: left}
  - {type: clothoid, length: 20 m}
  - {name: t5_t6, type: straight, length: 25 m}
  - {type: clothoid, length: 20 m}
  - {name: t6, type: arc, radius: 40 m, angle: 46.4 deg, turn: right}
  - {type: clothoid, length: 20 m}
  - {name: t6_t7, type: straight, length: 15 m}
  - {type: clothoid, length: 20 m}
  - {name: t7, type: arc, radius: 60 m, angle: 40.9 deg, turn: left}
  - {type: clothoid, length: 20 m}
  - {name: t7_t8, type: straight, length: 160 m}
  - {type: clothoid, length: 25 m}
  - {name: t8, type: arc, radius: 22 m, angle: 84.9 deg, turn: right}
  - {type: clothoid, length: 25 m}
  - {name: t8_t9, type: straight, length: 180 m}
  - {type: clothoid, length: 15 m}
  - {name: t9, type: arc, radius: 45 m, angle: 50.9 deg, turn: left}
  - {type: clothoid, length: 15 m}
  - {name: t9_t10, type: straight, length: 45 m}
  - {type: clothoid, length: 20 m}
  - {name: t10, type: arc, radius: 25 m, angle: 64.2 deg, turn: left}
  - {type: clothoid, length: 20 m}
  - {name: t10_t11, type: straight, length: 484 m}
  - {type: clothoid, length: 30 m}
  - {name: t11, type: arc, radius: 55 m, angle: 128.8 deg, turn: left}
  - {type: clothoid, length: 30 m}
  - {name: t11_t12, type: straight, length: 60 m}
  - {type: clothoid, length: 30 m}
  - {name: t12, type: arc, radius: 130 m, angle: 76.8 deg, turn: right}
  - {type: clothoid, length: 30 m}
  - {name: t12_t13, type: straight, length: 90 m}
  - {type: clothoid, length: 25 m}
  - {name: t13, type: arc, radius: 45 m, angle: 93.2 deg, turn: right}
  - {type: clothoid, length: 25 m}
  - {name: t13_t14, type: straight, length: 836 m}
  - {type: clothoid, length: 20 m}
  - {name: t14, type: arc, radius: 22 m, angle: 42.9 deg, turn: right}
  - {type: clothoid, length: 20 m}
  - {name: t14_t15, type: straight, length: 45 m}
  - {type: clothoid, length: 15 m}
  - {name: t15, type: arc, radius: 70 m, angle: 12.7 deg, turn: right}
  - {type: clothoid, length: 15 m}
  - {name: finish, type: straight, length: 486 m}

closure:
  adjust: [t3_t4.length, t10_t11.length, t13_t14.length, t11.angle]
  length: 5412 m
