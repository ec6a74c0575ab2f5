# The thesis test car with every truth-model effect switched on (inerter/rig/virtual_effects.py):
# layout type 1 plus the four parasitic elements is type 2 with the Table 5-11 values; on top the
# exponential tyre (Table 5-8), unsprung mass growing with inertance, a sprung submass and a
# digressive damper -- the effects section 5.5.3 names as sources of model error.  For the refine
# stage: `inerter rig simulate configs/rig/thesis_effects_session.yaml -o effects.h5`.
vehicle: thesis test car with parasitic effects (virtual rig)
seed: 2026
rates: {internal: 2000 Hz, export: 125 Hz}   # 125 Hz >= 2.5 x 40 Hz keeps the file small
sweep: {f_start: 0.5 Hz, f_end: 40 Hz, duration: 60 s}     # eq. (4.12), section 4.5.3
car:                                   # Table 5-7
  sprung_mass: 250 kg
  pitch_inertia: 30.5 kg*m^2
  roll_inertia: 28 kg*m^2
  wheelbase: 1565 mm
  front_weight_distribution: 0.505     # of the total weight
  track_front: 1320 mm
  track_rear: 1210 mm
  unsprung_mass: {front: 14 kg, rear: 15 kg}
  # wheel / damper-line travel: 500 lb/in springs (Table 5-9) giving the wheel rates of
  # Table 5-11 (38 and 35.5 N/mm) need IR = sqrt(87.6/38) = 1.52 and sqrt(87.6/35.5) = 1.57
  installation_ratio: {front: 1.52, rear: 1.57}
  tyre:                                # Table 5-8 (b in 1/m, n in s/m: see docs/thesis-notes.md)
    model: exponential
    front: {a: 171000 N/m, b: 1250, k_t0: 195000 N/m, d: 3850 N*s/m, n: 45, c_t0: 200 N*s/m}
    rear: {a: 178000 N/m, b: 1200, k_t0: 185000 N/m, d: 4100 N*s/m, n: 50, c_t0: 350 N*s/m}
suspension:                            # type 1 (eq. 5.5); the parasitics come from the effects below
  network: type1
  front: {k_s: 38000 N/m, c_s: 1200 N*s/m, b_s: 8.6 kg}
  rear: {k_s: 35500 N/m, c_s: 1180 N*s/m, b_s: 11.5 kg}
effects:
  installation_stiffness: {k_i: {front: 1225 kN/m, rear: 1950 kN/m}}        # Table 5-11
  damper_top_mount: {k_m: {front: 225000 N/m, rear: 185000 N/m}}
  inerter_compliance: {k_m2: {front: 187000 N/m, rear: 322000 N/m}, c_m2: {front: 380 N*s/m, rear: 520 N*s/m}}
  inerter_friction: {c_m3: {front: 300 N*s/m, rear: 280 N*s/m}}
  tyre_nonlinear: {}                   # Table 5-8 defaults
  # inerters weigh 0.85 kg without and 2.25 kg with the full flywheel (section 5.5.3): ~1.4 kg over
  # ~50 kg of inertance -> kappa ~ 0.03 kg per kg (illustrative)
  unsprung_mass_from_inertance: {kappa: 0.03}
  # driver ballast on a compliant seat: resonance near the 18 Hz apparent-mass peak of fig. 5-4
  sprung_submass: {mass: 30 kg, stiffness: 380 kN/m, damping: 680 N*s/m, x: -0.2 m}
  damper_digressive: {knee_velocity: {front: 0.1 m/s, rear: 0.1 m/s},
                      high_speed_rate: {front: 600 N*s/m, rear: 590 N*s/m}}
setups:
  - {id: conventional, inerter: false, description: inerters disconnected (Table 5-9 settings)}
  - {id: setup1, description: "2 mm FWM + 1x2 mm disk / 2 mm FWM (Table 5-11)",
     values: {front: {b_s: 8.6 kg}, rear: {b_s: 11.5 kg}}}
  - {id: setup2, description: "6 mm FWM / 6 mm FWM + 1x4 mm disk (Table 5-12)",
     values: {front: {b_s: 10.5 kg}, rear: {b_s: 22.5 kg}}}
  - {id: setup3, description: "6 mm FWM + 1x4 mm / + 2x4 mm disk (Table 5-13)",
     values: {front: {b_s: 16.5 kg}, rear: {b_s: 31.5 kg}}}
  - {id: setup4, description: "6 mm FWM + 2x4 mm / + 4x4 mm disk (Table 5-14)",
     values: {front: {b_s: 20.8 kg}, rear: {b_s: 40.5 kg}}}
  - {id: setup5, description: "6 mm FWM + 4x4 mm disk, very high inertance (Table 5-15)",
     values: {front: {b_s: 30 kg}, rear: {b_s: 56.5 kg}}}
runs:                                  # amplitudes from Table 4-7
  - {setup: conventional, mode: heave, amplitude: 20 mm}
  - {setup: conventional, mode: heave, amplitude: 30 mm}
  - {setup: conventional, mode: pitch, amplitude: 25 mm}
  - {setup: conventional, mode: roll, amplitude: 20 mm}
  - {setup: conventional, mode: warp, amplitude: 8 mm}
  - {setup: setup1, mode: heave, amplitude: 25 mm}
  - {setup: setup2, mode: heave, amplitude: 25 mm}
  - {setup: setup3, mode: heave, amplitude: 25 mm}
  - {setup: setup4, mode: heave, amplitude: 25 mm}
  - {setup: setup5, mode: heave, amplitude: 20 mm}
  - {setup: setup5, mode: heave, amplitude: 35 mm}   # heavy inertance: the tyre leaves the pad here
noise: {actuator_disp: 5 um, pad_acc: 0.02 m/s^2, pad_load: 3 N, body_acc: 0.02 m/s^2,
        hub_acc: 0.05 m/s^2, strut_disp: 10 um, corner_weight: 0.2 kg}
