# The generic high-downforce formula car (issue #5): an open-wheel car of the class the thesis's
# chapter 6 Bahrain lap implies ("a generic racing car with high downforce levels", Table 6-3:
# 85.34 s on the 5412 m circuit, which is F1 pace; the thesis prints no parameters for it).
# Every number is cited or marked "estimate" with its basis; none was tuned to a lap time.
# Sources:
#   [T]     the thesis (/work/shared/seed): sec. 6.2.2 (RWD, 6-speed gearbox by speed with final
#           drive, engine torque map, brake bias), sec. 6.2.4 / fig. 6-8 (ride-height aero maps),
#           sec. 6.5.2 / fig. 6-30 (about 15 % lower C_L in slow corners than in fast ones)
#   [TUM]   TUMFTM/laptime-simulation, laptimesim/input/vehicles/F1_Shanghai.ini (copy at
#           /work/shared/reference/vehicles/F1_Shanghai.ini): geometry, aero areas, tyre
#           friction, gearbox efficiency and rotating-mass factors, MGU-K, rolling resistance
#   [FIA14] FIA 2014 Formula One Technical Regulations: art. 4.1 (minimum mass 691 kg with
#           driver), art. 5.1 (1.6 l V6, 15000 rpm limit, fuel mass flow at most 100 kg/h, and
#           below 10500 rpm at most Q = 0.009 N + 5.5 kg/h with N in rpm), art. 5.2 (MGU-K
#           120 kW, 200 N m, 4 MJ per lap from the energy store)
#   [P]     H. B. Pacejka, Tyre and Vehicle Dynamics, 2nd ed. (2006): MF 5.2 coefficient names,
#           appendix 3 sample tyre (combined-slip and relaxation coefficients)
#   [BNP]   E. Bakker, L. Nyborg, H. B. Pacejka, SAE 870421 (1987): Magic Formula shape factors
#   [MM]    W. F. Milliken, D. L. Milliken, Race Car Vehicle Dynamics, SAE (1995)
#   [K]     J. Katz, Race Car Aerodynamics, Bentley (1995): induced drag grows with downforce
#   [H]     J. B. Heywood, Internal Combustion Engine Fundamentals, McGraw-Hill (1988)
# The suspension (ride model) is configs/cars/generic_high_downforce_ride.yaml; its masses add up
# to this file's and its quasi-static axle rates are the ride_height heave rates below.
name: generic high-downforce formula car
source: "F1-class public figures (FIA 2014 regulations, TUM F1_Shanghai.ini, textbooks), cited per line"
gravity: 9.81 m/s^2                 # standard gravity ([TUM] g)
ride: generic_high_downforce_ride.yaml

mass:
  total: 700 kg                     # [FIA14] art. 4.1: 691 kg with driver, + ~9 kg qualifying fuel (estimate)
  yaw_inertia: 1800 kg*m^2          # estimate: dynamic index k^2/(lf lr) = 0.8 ([MM]: near 1, below it for mid-engined cars): 0.8 x 700 x 1.968 x 1.632
  pitch_inertia: 1320 kg*m^2        # the sprung mass's, as in the ride file (basis there)
  unsprung_front: 56 kg             # 2 x 28 kg (ride file, basis there)
  unsprung_rear: 64 kg              # 2 x 32 kg (ride file)

geometry:
  wheelbase: 3.6 m                  # [TUM] lf + lr = 1.968 + 1.632
  cog_to_front_axle: 1.968 m        # [TUM] lf (45.3 % of the weight on the front axle)
  cog_height: 0.335 m               # [TUM] h_cog
  track_front: 1.6 m                # [TUM] sf
  track_rear: 1.6 m                 # [TUM] sr
  # lltd_front defaults to lr/l, as [TUM] does

aero:
  model: ride_height_map            # [T] sec. 6.2.4, fig. 6-8: C_L, C_D, balance vs front/rear ride height
  rho: 1.18 kg/m^3                  # [TUM] rho_air
  area: 1.5 m^2                     # estimate: frontal area of a car 1.8 m wide ([FIA14] art. 3) and ~0.95 m high with wheels and rear wing, less the gaps
  polynomial:                       # c0 + c1 dhf + c2 dhr + c3 dhf^2 + c4 dhf dhr + c5 dhr^2 (dh in m)
    # Reference heights: the quasi-static ride heights at 250 km/h (a fast corner), from the static
    # heights and heave rates below and the reference downforce: front 0.065 - 6.26 kN / 165.2 kN/m,
    # rear 0.080 - 7.62 kN / 172.2 kN/m.
    h_front_ref: 0.027 m
    h_rear_ref: 0.036 m
    # Levels at the reference heights: [TUM]'s constant areas over the reference area above,
    # C_L = (2.20 + 2.68) / 1.5 = 3.253, C_D = 1.56 / 1.5 = 1.04, balance 2.20 / 4.88 = 0.451.
    # Slopes: C_L about 15 % lower at slow-corner heights (~100 km/h: 32 mm higher at the front,
    # 37 mm at the rear) than at the reference, as [T] sec. 6.5.2 reports (fig. 6-30); the front
    # (wing and floor leading edge nearest the ground) carries the larger share; the small negative
    # curvature flattens the gain as the floor nears the ground (estimate; [T] fig. 6-8 shape).
    cl: [3.253, -6.5, -4.3, -50.0, 0.0, -50.0]
    cd: [1.04, -1.3, -0.86, 0.0, 0.0, 0.0]      # estimate: drag slopes 1/5 of the C_L slopes (induced drag follows downforce, [K])
    balance: [0.451, -2.0, 2.0, 0.0, 0.0, 0.0]  # estimate: front share rises as the nose drops and the rear rises (rake)

ride_height:
  front: 0.065 m                    # estimate: static height that keeps ~8 mm at 300 km/h with the heave rate below (no heave spring)
  rear: 0.080 m                     # estimate: 15 mm rake, same clearance rule at the rear
  # axle heave rates: 2 x (wheel rate in series with the tyre) of the ride file, i.e. the
  # quasi-static rates inerter.model.vehicle.ride_link.heave_rates computes from it
  heave_rate_front: 165.2 kN/m      # 2 / (1/114 + 1/300) kN/m
  heave_rate_rear: 172.2 kN/m       # 2 / (1/116.5 + 1/330) kN/m

tyres:
  front:
    model: pacejka                  # [T] sec. 6.2.3, eq. 6.7-6.9
    fz0: 3000 N                     # [TUM] tires.f.fz_0
    radius: 0.330 m                 # [TUM] circ_ref 2.073 m / 2 pi (13 in wheel, 660 mm tyre)
    radius_growth: 8.1e-4 s/m       # [TUM] car.py: 0.045/200 per km/h
    radius_growth_ref_speed: 60 km/h  # [TUM] car.py
    pCx1: 1.65                      # [BNP] C for Fx
    pDx1: 1.65                      # [TUM] tires.f.mux
    pDx2: -0.15                     # [TUM] dmux_dfz x fz_0 = -5e-5 1/N x 3000 N (mu linear in Fz, as [TUM])
    pKx1: 38.0                      # estimate: peak slip ratio 10 % at Fz0 ([MM] ch. 2: 8-12 %): 2.29 pDx1 / 0.10 for C = 1.65
    pEx1: 0.0                       # E = 0: plain sine-arctangent shape, [P] ch. 4
    pCy1: 1.30                      # [BNP] C for Fy
    pDy1: 1.85                      # [TUM] tires.f.muy
    pDy2: -0.15                     # [TUM] dmuy_dfz x fz_0
    pKy1: 100.0                     # estimate: peak slip angle 6 deg at Fz0 (racing slicks 4-8 deg, [MM] ch. 2)
    pKy2: 3.0                       # estimate: cornering stiffness rises up to ~3 Fz0 (loads reach ~2.5 Fz0 at top speed)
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
  rear:
    model: pacejka
    fz0: 3000 N                     # [TUM] tires.r.fz_0
    radius: 0.330 m                 # [TUM] tires.r.circ_ref / 2 pi
    radius_growth: 8.1e-4 s/m       # [TUM]
    radius_growth_ref_speed: 60 km/h  # [TUM]
    pCx1: 1.65                      # [BNP]
    pDx1: 1.95                      # [TUM] tires.r.mux
    pDx2: -0.15                     # [TUM] dmux_dfz x fz_0
    pKx1: 45.0                      # estimate: peak slip ratio 10 % at Fz0, 2.29 pDx1 / 0.10 (as front)
    pEx1: 0.0                       # as front
    pCy1: 1.30                      # [BNP]
    pDy1: 2.15                      # [TUM] tires.r.muy
    pDy2: -0.15                     # [TUM] dmuy_dfz x fz_0
    pKy1: 117.0                     # estimate: peak slip angle 6 deg at Fz0 (as front, with the rear's higher mu)
    pKy2: 3.0                       # as front
    pEy1: 0.0                       # as front
    rBx1: 12.35                     # [P] appendix 3, as front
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
  drive: rear                       # [T] sec. 6.2.2: RWD ([FIA14] too)
  engine:
    model: torque_map               # [T] sec. 6.2.2, fig. 6-5: torque vs throttle and engine speed
    # Full load: the [FIA14] fuel-flow limit times a brake efficiency, P = eta LHV Q(N) with
    # eta = 0.40 (estimate: published figures for the 2014 power units' engines are about 40 %,
    # rising towards 50 % by 2017; [TUM]'s 575 kW in 2017 implies 0.48) and LHV = 43 MJ/kg
    # (estimate: gasoline 43-44 MJ/kg, [H] app. D, a little less with the bio-components F1 fuel
    # must contain): 477.8 kW from 10500 rpm up, and below it
    # Q = 0.009 N + 5.5 kg/h.  Torque = P / omega.  This is the fuel-limited upper bound; the
    # air-limited torque at low speed (turbo lag) is not modelled.
    # Part throttle scales the full load (estimate); closed throttle is engine braking with a
    # friction mean effective pressure of 1.5 bar at 4000 rpm rising to 3 bar at 15000 rpm on the
    # 1.6 l swept volume, fmep Vd / (4 pi) ([H] ch. 13: fmep 1-3 bar at these speeds).
    throttle: [0.0, 0.5, 1.0]
    speed: [4000 rpm, 6000 rpm, 8000 rpm, 10500 rpm, 12000 rpm, 13500 rpm, 15000 rpm]  # 15000 rpm: [FIA14] limit
    torque:
      - [-19.1, -22.6, -26.0, -30.4, -33.0, -35.6, -38.2]
      - [236.7, 226.2, 221.0, 217.3, 190.1, 169.0, 152.1]
      - [473.4, 452.4, 442.0, 434.5, 380.2, 338.0, 304.2]
    power_limit: 477.8 kW           # eta LHV x 100 kg/h (above)
    limiter_band: 0 rpm             # the cut (the default).  A 150-rpm fade chatters at the lap's RK4 step
                                    # (98.14 s on the Bahrain-like lap against 95.82 s); the hold
                                    # (limiter_time: 30 ms) gave 95.41 / 95.64 s on Bahrain-like / Monza
                                    # (and make demo's lap 94.89 s against 96.51 s)
                                    # but 78.34 s unconverged on Spielberg (the cut 75.88 s converged):
                                    # docs/lts.md session 27
  gearbox:                          # [T] sec. 6.2.2: 6-speed, shifted by speed, with final drive
    # Overall ratios G_i = eta_i eta_F (engine / wheel speed): top gear reaches the 15000 rpm limit
    # at 320 km/h (r = 0.330 m), a few % above the drag-limited top speed with the MGU-K
    # (~307 km/h), and geometric steps of 15000/12000 = 1.25, so that an upshift at the limit lands
    # at 12000 rpm, inside the 10500-15000 rpm constant-power band of the fuel-flow limit (design
    # rule, estimate).  G = 17.80, 14.24, 11.39, 9.11, 7.29, 5.83.
    ratios: [5.932, 4.746, 3.797, 3.037, 2.430, 1.944]   # G_i / final drive
    final_drive: 3.0                # estimate: bevel-gear final drive of a longitudinal transaxle
    shift_speed: 14800 rpm          # estimate: upshift just below the limit (power is flat above 10500 rpm)
    efficiency: 0.96                # [TUM] eta_g
    mass_factors: [1.13, 1.11, 1.10, 1.08, 1.08, 1.08]  # [TUM] e_i interpolated at these overall ratios
  electric:                         # MGU-K deployment; used only when the lts config sets boost: true
    power: 120 kW                   # [FIA14] art. 5.2, [TUM] pow_e_motor
    max_torque: 200 N*m             # [FIA14] art. 5.2, [TUM] torque_e_motor_max (at the engine shaft)
    min_speed: 27.777 m/s           # [TUM] vel_min_e_motor
    energy: 4 MJ                    # [FIA14] art. 5.2: 4 MJ per lap from the store to the MGU-K
    efficiency: 0.9                 # [TUM] eta_e_motor

brakes:
  # estimate: enough torque to lock all four wheels at 300 km/h: the tyres' longitudinal
  # potentials there (weight, downforce and load transfer of this file) add up to 48 kN,
  # i.e. 15.9 kN m at r = 0.33 m; rounded up
  max_torque: 18000 N*m
  # estimate: the front share of those potentials at the braking limit, computed from this
  # file's loads and tyres: 0.60 at 300 km/h, 0.61 at 200 km/h, 0.59 at 110 km/h
  bias: 0.60
  weak_side_limit: front            # [TUM] limit_braking_weak_side = 'FA'

rolling_resistance:
  model: constant
  coefficient: 0.03                 # [TUM] f_roll
