# A hairpin test track (a teardrop): a 300 m straight into a 160 deg right hairpin of 18 m
# radius, a 380 m return straight and a fast 200 deg right sweeper of 90 m radius onto a link
# straight back to the start line; 10 m wide, clockwise.  Closure adjusts the return and link
# straights and the sweeper's angle.
name: hairpin
closed: true
ds: 1 m
width: 10 m
start: {x: 0 m, y: 0 m, heading: 0 deg}
segments:
  - {name: approach, type: straight, length: 300 m}
  - {type: clothoid, length: 20 m}
  - {name: hairpin, type: arc, radius: 18 m, angle: 96.3 deg, turn: right}
  - {type: clothoid, length: 20 m}
  - {name: return, type: straight, length: 380 m}
  - {type: clothoid, length: 30 m}
  - {name: sweeper, type: arc, radius: 90 m, angle: 180.9 deg, turn: right}
  - {type: clothoid, length: 30 m}
  - {name: link, type: straight, length: 80 m}
closure:
  adjust: [return.length, link.length, sweeper.angle]
