# The ideal parallel layout type 1 (eq. 5.5) with a linear tyre: the simplest model, for
# comparison with type 2 (the thesis shows it misses the dynamic-stiffness peak, fig. 5-9).
network: type1
tyre: linear
