# `inerter refine configs/refine/demo.yaml rig_data/refine_demo.h5 -o results/refined.h5`
# The declared model: type 1 (fig. 5-21 without parasitics) and the linear tyre of section 5.4.1.
network: type1
tyre: linear
refine:
  candidates: [installation_stiffness, damper_top_mount, inerter_compliance, inerter_friction,
               tyre_nonlinear, unsprung_mass_from_inertance, damper_digressive, sprung_submass]
  folds: 3            # held-out runs: other amplitudes and setups
  min_gain: 0.08      # accept only if the held-out error falls by 8 % after the penalty
  penalty: 0.01       # per added parameter
  max_effects: 4
