# A small oval test track: two 300 m straights joined by 180 deg corners of 80 m radius entered and
# left through 40 m clothoids; 12 m wide, anticlockwise.  The closure solve lengthens the back
# straight and trims the corner angles so the centreline closes exactly.
name: oval
closed: true
ds: 1 m
width: 12 m
start: {x: 0 m, y: 0 m, heading: 0 deg}
segments:
  - {name: front, type: straight, length: 300 m}
  - {type: clothoid, length: 40 m}
  - {name: east, type: arc, radius: 80 m, angle: 151.4 deg, turn: left}
  - {type: clothoid, length: 40 m}
  - {name: back, type: straight, length: 300 m}
  - {type: clothoid, length: 40 m}
  - {name: west, type: arc, radius: 80 m, angle: 151.4 deg, turn: left}
  - {type: clothoid, length: 40 m}
closure:
  adjust: [back.length, east.angle, west.angle]
