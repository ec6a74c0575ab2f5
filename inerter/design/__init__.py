"""Chapter 3 and 4 design calculations: the SDOF inerter study, ball-screw inertance,
corner-weight distributions and the ride-frequency -> spring-rate design matrix."""
