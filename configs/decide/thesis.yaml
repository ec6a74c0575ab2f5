# inerter decide: the thesis settings (section 7.6.1): 10 setups spread over each Pareto front,
# each driven round the circuit by the MLOA (transient lap with suspension dynamics) over the
# ISO 8608 class B road of the lts config, so that dampers and inerters change the lap.
#   inerter decide configs/decide/thesis.yaml results/pareto.h5 -o results/decision.h5 --workers 2
# Each layout's chain runs in two lanes (forward and backward along the front), and every lane's
# lap of a round runs side by side: with two layouts --workers 4 fills four cores, --workers 2
# two.  When the laps fill the cores, an lts config should set mloa: {split_sweeps: 0} (each
# MLOA lap's split first sweep only adds work then; docs/lts.md).
seed: 1
candidates: 10
cluster: kmeans
lts:
  config: ../lts/demo_bahrain_mloa.yaml       # an lts stage config: car, track (Bahrain in the thesis), road, settings
  method: mloa                    # the fast alternative: qss-ride (QSS on the rough road's expected
                                  # grip and aero, seconds per lap; configs/decide/demo.yaml, docs/lts.md)
  warm_start: chain               # the candidates' laps along a path through their set-ups, forward
                                  # and back (or: base, none; docs/optimise.md)
  corner_window: 300 m            # width of the speed-trace window at the most telling corner
