# Formula 1 car (2017-ish hybrid) of the open TUM laptime-simulation, reproduced for inerter.
# Source of EVERY number below, unless a line says otherwise:
#   [TUM] TUMFTM/laptime-simulation, laptimesim/input/vehicles/F1_Shanghai.ini
#         (a copy is kept for validation at /work/shared/reference/vehicles/F1_Shanghai.ini;
#          the .ini is not copied into this repository).
# Conventions of that file translated here:
#   * its gear ratios i_trans go "from tyre to engine" (n_engine = v / (circ * i_trans)), so our
#     engine/wheel ratios are 1 / i_trans;
#   * its tyre circumference circ_ref grows with speed: circ (1 + (3.6 v - 60) 0.045/200), i.e.
#     8.1e-4 per m/s above 60 km/h;
#   * its tyres are load-sensitive friction ellipses, mu = mu0 + dmu/dFz (Fz - Fz0), exponent 2.
name: F1 Shanghai (TUM laptime-simulation)
source: TUMFTM/laptime-simulation laptimesim/input/vehicles/F1_Shanghai.ini
gravity: 9.81 m/s^2                 # [TUM] g

mass:
  total: 733 kg                     # [TUM] m (with driver, without fuel)

geometry:
  wheelbase: 3.6 m                  # [TUM] lf + lr = 1.968 + 1.632
  cog_to_front_axle: 1.968 m        # [TUM] lf
  cog_height: 0.335 m               # [TUM] h_cog
  track_front: 1.6 m                # [TUM] sf
  track_rear: 1.6 m                 # [TUM] sr
  # lltd_front defaults to lr/l (lateral transfer in proportion to the axle weights), as [TUM] does

aero:
  model: constant
  rho: 1.18 kg/m^3                  # [TUM] rho_air
  cd_a: 1.56 m^2                    # [TUM] c_w_a
  cl_a_front: 2.20 m^2              # [TUM] c_z_a_f
  cl_a_rear: 2.68 m^2               # [TUM] c_z_a_r
  # DRS (drs_factor 0.17 in [TUM]) is not modelled: Sakhir has no DRS zones in [TUM]'s track_pars.ini

tyres:
  front:
    model: friction_ellipse
    fz0: 3000 N                     # [TUM] tires.f.fz_0
    mu_x: 1.65                      # [TUM] tires.f.mux
    mu_y: 1.85                      # [TUM] tires.f.muy
    dmu_x_dfz: -5.0e-5 1/N          # [TUM] tires.f.dmux_dfz
    dmu_y_dfz: -5.0e-5 1/N          # [TUM] tires.f.dmuy_dfz
    ellipse_exponent: 2.0           # [TUM] tires.tire_model_exp
    radius: 2.073 m / (2 * pi)      # [TUM] tires.f.circ_ref (loaded circumference at 60 km/h)
    radius_growth: 8.1e-4 s/m       # [TUM] car.py: 0.045/200 per km/h
    radius_growth_ref_speed: 60 km/h  # [TUM] car.py: reference speed of circ_ref
  rear:
    model: friction_ellipse
    fz0: 3000 N                     # [TUM] tires.r.fz_0
    mu_x: 1.95                      # [TUM] tires.r.mux
    mu_y: 2.15                      # [TUM] tires.r.muy
    dmu_x_dfz: -5.0e-5 1/N          # [TUM] tires.r.dmux_dfz
    dmu_y_dfz: -5.0e-5 1/N          # [TUM] tires.r.dmuy_dfz
    ellipse_exponent: 2.0           # [TUM] tires.tire_model_exp
    radius: 2.073 m / (2 * pi)      # [TUM] tires.r.circ_ref
    radius_growth: 8.1e-4 s/m       # [TUM] car.py
    radius_growth_ref_speed: 60 km/h  # [TUM] car.py: reference speed of circ_ref

powertrain:
  drive: rear                       # [TUM] topology RWD
  engine:
    model: power_curve              # [TUM] car_hybrid.py: cubic through the three points below
    max_power: 575 kW               # [TUM] pow_max
    power_drop: 41 kW               # [TUM] pow_diff
    speed_begin: 10500 rpm          # [TUM] n_begin
    speed_peak: 11400 rpm           # [TUM] n_max
    speed_end: 12200 rpm            # [TUM] n_end
  gearbox:
    ratios: ["1/0.040", "1/0.070", "1/0.095", "1/0.117", "1/0.143", "1/0.172", "1/0.190", "1/0.206"]  # [TUM] 1/i_trans
    final_drive: 1.0                # [TUM] i_trans already includes the final drive
    shift_speed: [10000 rpm, 11800 rpm, 11800 rpm, 11800 rpm, 11800 rpm, 11800 rpm, 11800 rpm, 13000 rpm]  # [TUM] n_shift
    efficiency: 0.96                # [TUM] eta_g
    mass_factors: [1.16, 1.11, 1.09, 1.08, 1.08, 1.08, 1.07, 1.07]  # [TUM] e_i
  electric:                         # MGU-K boost; used only when the lts config sets boost: true
    power: 120 kW                   # [TUM] pow_e_motor (after efficiency losses)
    max_torque: 200 N*m             # [TUM] torque_e_motor_max (at the engine shaft)
    min_speed: 27.777 m/s           # [TUM] vel_min_e_motor
    energy: 4 MJ                    # [TUM] main_laptimesim.py driver_opts initial_energy
    efficiency: 0.9                 # [TUM] eta_e_motor (store energy -> shaft energy when driving)

brakes:
  bias: ideal                       # [TUM] braking uses the potential of all four wheels
  weak_side_limit: front            # [TUM] solver_opts limit_braking_weak_side = 'FA'

rolling_resistance:
  model: constant
  coefficient: 0.03                 # [TUM] f_roll
