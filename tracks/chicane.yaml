# A chicane test track: an oval-like circuit (anticlockwise, 14 m wide) whose back straight holds
# a left-right chicane of 30 m radius arcs (40 deg each) joined by clothoids.
name: chicane
closed: true
ds: 1 m
width: 14 m
start: {x: 0 m, y: 0 m, heading: 0 deg}
segments:
  - {name: front, type: straight, length: 350 m}
  - {type: clothoid, length: 40 m}
  - {name: east, type: arc, radius: 70 m, angle: 143.8 deg, turn: left}
  - {type: clothoid, length: 40 m}
  - {name: back_a, type: straight, length: 120 m}
  - {type: clothoid, length: 15 m}
  - {name: chicane_left, type: arc, radius: 30 m, angle: 11 deg, turn: left}
  - {type: clothoid, length: 30 m}
  - {name: chicane_right, type: arc, radius: 30 m, angle: 11 deg, turn: right}
  - {type: clothoid, length: 15 m}
  - {name: back_b, type: straight, length: 164 m}
  - {type: clothoid, length: 40 m}
  - {name: west, type: arc, radius: 70 m, angle: 150.7 deg, turn: left}
  - {type: clothoid, length: 40 m}
closure:
  adjust: [back_b.length, east.angle, west.angle]
