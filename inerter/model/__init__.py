"""Physical models: mechanical networks, tyres, ride and lap-time vehicles.

Sub-packages
------------
networks
    Springs, dampers and inerters composed in series and parallel: admittance
    Y(s) = F/v, dynamic stiffness K(jw) (eq. 5.4) and state-space realisations.
tyres
    Vertical tyre models (linear, exponential eq. 5.7-5.8) behind a registry.
ride, vehicle
    Quarter/half/full-car ride models and the lap-time vehicle (other owners).
"""
