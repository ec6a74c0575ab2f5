# `inerter estimate configs/estimate/thesis.yaml rig_data/thesis_session.h5 -o params.h5`
# The thesis's model (chapter 5): suspension layout type 2 (fig. 5-21) and the exponential
# tyre (eq. 5.7-5.8), fitted with the two-stage procedure of section 4.5.5.
network: type2
tyre: exponential
installation_spring: k_i           # in series at the top; the strut potentiometer does not span it
bands:
  frf: [0.75 Hz, 34 Hz]            # inside the 0.5-40 Hz sweep
  suspension: [1 Hz, 30 Hz]
  tyre_stiffness: [3 Hz, 12 Hz]    # around the body mode: large deflections (Figure 5-31)
  tyre_damping: [15 Hz, 28 Hz]     # around the hub mode: large deflection rates (Figure 5-32)
  inertia: [1 Hz, 6 Hz]            # below any sprung-submass resonance
fit: {n_starts: 12, seed: 0, rel_se_flag: 0.05}
liftoff_fraction: 0.10             # runs whose pad load falls below 10 % of static are not fitted
bounds:                            # [initial, lower, upper]; others use the per-kind defaults
  b_s: [10 kg, 0.5 kg, 500 kg]
