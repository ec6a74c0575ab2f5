# A generic high-downforce formula car for inerter's lap-time stage (thesis chapter 6 uses "a
# generic racing car with high downforce levels" but prints no parameter table for it).
# Sources, cited per line:
#   [T]  the thesis (/work/shared/seed), tables and sections named in the line
#   [P]  H. B. Pacejka, Tyre and Vehicle Dynamics, 2nd ed. (2006): MF 5.2 coefficient names,
#        appendix 3 sample car tyre (combined-slip and relaxation coefficients)
#   [BNP] E. Bakker, L. Nyborg, H. B. Pacejka, Tyre modelling for use in vehicle dynamics
#        studies, SAE 870421 (1987): typical Magic Formula shape factors
#   [MM] W. F. Milliken, D. L. Milliken, Race Car Vehicle Dynamics, SAE (1995)
#   [K]  J. Katz, Race Car Aerodynamics, Bentley (1995)
#   [G]  T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992)
# "estimate" marks a number no source gives for this car; the basis is stated.
name: generic formula car (thesis chassis)
source: thesis tables 5-7..5-9 chassis and suspension; public references for tyres, aero, engine
gravity: 9.81 m/s^2                 # standard gravity

mass:
  total: 308 kg                     # [T] table 5-7: sprung 250 kg + 2 x 14 kg + 2 x 15 kg unsprung
  pitch_inertia: 30.5 kg*m^2        # [T] table 5-7
  yaw_inertia: 58.5 kg*m^2          # estimate: pitch + roll inertia of table 5-7 (perpendicular-axis rule)
  unsprung_front: 28 kg             # [T] table 5-7: 2 x 14 kg
  unsprung_rear: 30 kg              # [T] table 5-7: 2 x 15 kg

geometry:
  wheelbase: 1.565 m                # [T] table 5-7
  cog_to_front_axle: 0.7747 m       # [T] table 5-7: 50.5 % front weight -> lf = 0.495 l
  cog_height: 0.28 m                # estimate: typical low formula-car CoG, [MM] ch. 18 (0.25-0.30 m)
  track_front: 1.32 m               # [T] table 5-7
  track_rear: 1.21 m                # [T] table 5-7
  lltd_front: 0.52                  # estimate: slightly front-biased roll stiffness, [MM] ch. 18 guidance

aero:
  model: ride_height_map            # [T] sec. 6.2.4, fig. 6-8: C_L, C_D, balance vs front/rear ride height
  rho: 1.225 kg/m^3                 # ISA sea-level air density
  area: 1.0 m^2                     # estimate: frontal area of a small formula car with wings
  polynomial:                       # c0 + c1 dhf + c2 dhr + c3 dhf^2 + c4 dhf dhr + c5 dhr^2
    h_front_ref: 0.050 m            # = static front ride height below
    h_rear_ref: 0.065 m             # = static rear ride height below
    # C_L 3.0 and C_D 1.1 at static height: [K] ch. 1, open-wheel high-downforce cars C_L 2.5-3.5,
    # C_D 1.0-1.2.  Slopes: C_L rises ~17 % (i.e. it is ~15 % lower at static height) when both
    # ends sink 25 mm, as the thesis reports for low- vs high-speed corners ([T] sec. 6.5.2);
    # the negative curvature makes the map peak below the reference (ground-effect stall, fig. 6-8).
    cl: [3.0, -8.0, -13.0, -60.0, 0.0, -100.0]   # [K] level, [T] sec. 6.5.2 slope (see above)
    cd: [1.1, -1.5, -2.5, 0.0, 0.0, 0.0]        # estimate: drag follows downforce (induced drag), [K] ch. 1
    balance: [0.45, -2.0, 2.0, 0.0, 0.0, 0.0]    # estimate: front share 45 %, rises as the nose drops

ride_height:
  front: 0.050 m                    # estimate: static ride height of a small formula car
  rear: 0.065 m                     # estimate: with 15 mm rake
  # axle heave rate: 2 x (wheel rate k_s in series with installation stiffness k_i, [T] table 5-11,
  # and the tyre k_t, [T] table 5-8): front 2 / (1/38000 + 1/1225000 + 1/171000) = 60.6 kN/m
  heave_rate_front: 60.6 kN/m       # [T] tables 5-11, 5-8 (formula above)
  heave_rate_rear: 58.3 kN/m        # 2 / (1/35500 + 1/1950000 + 1/178000)

tyres:
  front:
    model: pacejka                  # [T] sec. 6.2.3, eq. 6.7-6.9
    fz0: 1000 N                     # estimate: nominal load ~ static corner load with some downforce
    radius: 0.26 m                  # 20.5 in diameter formula slick on a 13 in rim (manufacturer size)
    pCx1: 1.65                      # [BNP] C for Fx
    pDx1: 1.60                      # [MM] ch. 2: racing slicks mu 1.5-1.8
    pDx2: -0.10                     # [MM] ch. 2: load sensitivity, ~10 % mu loss per Fz0
    pKx1: 35.0                      # estimate: slip stiffness 35 Fz, peak near 10 % slip ([MM] ch. 2: 8-12 %)
    pEx1: 0.0                       # E = 0: the plain sine-arctangent shape, [P] ch. 4
    pCy1: 1.30                      # [BNP] C for Fy
    pDy1: 1.60                      # [MM] ch. 2
    pDy2: -0.10                     # [MM] ch. 2
    pKy1: 75.0                      # estimate: peak slip angle ~7 deg at Fz0 (racing slicks 4-8 deg, [MM] ch. 2)
    pKy2: 3.0                       # estimate: stiffness keeps rising up to ~3 Fz0 (loads reach 2.7 Fz0 with downforce)
    pEy1: 0.0                       # E = 0, as pEx1
    rBx1: 12.35                     # [P] appendix 3 sample tyre
    rBx2: 10.77                     # [P] appendix 3 (|value|; the sign does not matter in cos(atan()))
    rCx1: 1.092                     # [P] appendix 3
    rBy1: 6.461                     # [P] appendix 3
    rBy2: 4.196                     # [P] appendix 3
    rCy1: 1.081                     # [P] appendix 3
    pTx1: 2.3657                    # [P] appendix 3 relaxation (eq. 6.9)
    pTx2: 1.4112                    # [P] appendix 3
    pTx3: 0.56626                   # [P] appendix 3
    pTy1: 2.1439                    # [P] appendix 3
    pTy2: 1.9829                    # [P] appendix 3
  rear:                             # the same tyre as the front: every number and source as above
    model: pacejka
    fz0: 1000 N
    radius: 0.26 m
    pCx1: 1.65
    pDx1: 1.60
    pDx2: -0.10
    pKx1: 35.0
    pEx1: 0.0
    pCy1: 1.30
    pDy1: 1.60
    pDy2: -0.10
    pKy1: 75.0
    pKy2: 3.0
    pEy1: 0.0                       # E = 0, as pEx1
    rBx1: 12.35
    rBx2: 10.77
    rCx1: 1.092
    rBy1: 6.461
    rBy2: 4.196
    rCy1: 1.081
    pTx1: 2.3657
    pTx2: 1.4112
    pTx3: 0.56626
    pTy1: 2.1439
    pTy2: 1.9829

powertrain:
  drive: rear                       # [T] sec. 6.2.2: RWD
  engine:
    model: torque_map               # [T] sec. 6.2.2, fig. 6-5: torque vs throttle and engine speed
    # a 600 cm^3 four-cylinder motorcycle engine (the class used in small formula cars):
    # ~65 N m from 8000 to 11000 rpm, ~85 kW near 13000 rpm (class figures from manufacturers'
    # data); part throttle scales the full-load curve, closed throttle gives engine braking.
    throttle: [0.0, 0.5, 1.0]       # breakpoints of the map (rows of torque below)
    speed: [3000 rpm, 6000 rpm, 8000 rpm, 11000 rpm, 13000 rpm, 14500 rpm]  # 14500 rpm: rev limit (class figure)
    torque:
      - [-8.0, -10.0, -12.0, -15.0, -18.0, -20.0]
      - [20.0, 25.0, 32.0, 33.0, 31.0, 25.0]
      - [40.0, 52.0, 64.0, 66.0, 62.0, 50.0]
    power_limit: 86 kW              # class figure (see above)
    limiter_band: 145 rpm           # estimate: the torque fades out over 145 rpm (1 %) above the rev limit
                                    # (an ignition-cut limiter hunts over some 100-200 rpm); no jump for the
                                    # MLOA's optimiser (docs/lts.md session 26; default 0: the cut)
  gearbox:                          # [T] sec. 6.2.2: 6-speed, shifted by speed, with final drive
    ratios: [2.750, 2.000, 1.667, 1.444, 1.304, 1.208]   # 600 cm^3 sports-bike gearbox ratios
    final_drive: 6.33               # estimate: primary 2.111 x chain 3.0, top speed ~180 km/h
    shift_speed: 13500 rpm          # estimate: upshift just past peak power
    efficiency: 0.92                # [G] ch. 2: chain/gear driveline 0.90-0.95
    mass_factors: [1.30, 1.18, 1.12, 1.09, 1.07, 1.06]  # estimate: [G] ch. 2 rule 1 + 0.04 + 0.0025 G^2

brakes:
  max_torque: 2400 N*m              # estimate: enough to lock all four wheels at full downforce
  bias: 0.68                        # estimate: below the no-aero ideal lr/l + mu h/l = 0.79 because the aero load is rear-biased
  weak_side_limit: both             # equal pressure left/right on both axles

rolling_resistance:
  model: constant
  coefficient: 0.015                # [G] ch. 4: racing tyres on smooth asphalt 0.01-0.02
