# Virtual rig session for the refine demo: the thesis test car (Tables 5-7, 5-8, 5-11) whose
# truth has the exponential tyre of eq. 5.7-5.8 (Table 5-8).  The demo declares the linear tyre
# (configs/refine/demo.yaml), so `inerter refine` has to find tyre_nonlinear from the data.
# `inerter rig simulate configs/rig/refine_demo.yaml -o rig_data/refine_demo.h5`
vehicle: thesis test car (virtual rig, refine demo)
seed: 4242
rates: {internal: 800 Hz, export: 80 Hz}
sweep: {f_start: 0.6 Hz, f_end: 30 Hz, duration: 30 s}      # eq. (4.12)
car:
  sprung_mass: 250 kg
  pitch_inertia: 30.5 kg*m^2
  roll_inertia: 28 kg*m^2
  wheelbase: 1565 mm
  front_weight_distribution: 0.505
  track_front: 1320 mm
  track_rear: 1210 mm
  unsprung_mass: {front: 14 kg, rear: 15 kg}
  installation_ratio: {front: 1.52, rear: 1.57}
  tyre:                                # Table 5-8 (b in 1/m, n in s/m: see docs/thesis-notes.md)
    model: exponential
    front: {a: 171000 N/m, b: 1250, k_t0: 195000 N/m, d: 3850 N*s/m, n: 45, c_t0: 200 N*s/m}
    rear: {a: 178000 N/m, b: 1200, k_t0: 185000 N/m, d: 4100 N*s/m, n: 50, c_t0: 350 N*s/m}
suspension:                            # type 1 at the wheel (Table 5-11 rates)
  network: type1
  front: {k_s: 38000 N/m, c_s: 1200 N*s/m, b_s: 8.6 kg}
  rear: {k_s: 35500 N/m, c_s: 1180 N*s/m, b_s: 11.5 kg}
setups:
  - {id: conventional, inerter: false, description: inerters disconnected}
  - {id: setup1, description: "Table 5-11 inertances", values: {front: {b_s: 8.6 kg}, rear: {b_s: 11.5 kg}}}
  - {id: setup3, description: "Table 5-13 inertances", values: {front: {b_s: 16.5 kg}, rear: {b_s: 31.5 kg}}}
runs:
  - {setup: conventional, mode: heave, amplitude: 5 mm}
  - {setup: conventional, mode: heave, amplitude: 15 mm}
  - {setup: conventional, mode: pitch, amplitude: 10 mm}
  - {setup: conventional, mode: roll, amplitude: 10 mm}
  - {setup: setup1, mode: heave, amplitude: 5 mm}
  - {setup: setup1, mode: heave, amplitude: 15 mm}
  - {setup: setup3, mode: heave, amplitude: 10 mm}
  - {setup: setup3, mode: pitch, amplitude: 10 mm}
