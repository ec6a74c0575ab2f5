"""The small oval's lap NLP, shared by the window and periodic-start tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
CAR = REPO / "configs" / "cars" / "generic_formula.yaml"
RIDE = REPO / "configs" / "cars" / "thesis_test_car.yaml"


def generic_car():
    """The generic formula car's lap car (configs/cars/generic_formula.yaml)."""
    from inerter.model.vehicle.car import load_car
    return load_car(CAR)[0]


def oval_nlp(car, oval, line_reset=None):
    """The oval's lap NLP from a flying start at 0.9 x the reference: ``(settings, inputs, x0, nlp)``.

    The step is the speed tracker's (its integral is the state's last entry); ``line_reset`` as
    :func:`inerter.solver.ocp.mloa_nlp.build_lap_nlp` (default: the time only).
    """
    from inerter.solver.ocp.mloa import MloaSettings, _drivers
    from inerter.solver.ocp.mloa_guess import start_on_line
    from inerter.solver.ocp.mloa_inputs import build_inputs, default_lines, qss_reference
    from inerter.solver.ocp.mloa_nlp import build_lap_nlp
    from inerter.solver.ocp.mloa_sim import ClosedLoopCar
    from inerter.solver.ocp.mloa_vehicle import model_from_car

    st = MloaSettings(f_max=20.0)
    loop = ClosedLoopCar(model_from_car(car, RIDE, threshold=st.threshold), *_drivers(st))
    lines = default_lines(oval, st)
    inp = build_inputs(loop, oval, st, lines=lines, v_ref=qss_reference(car, oval, lines))
    x0 = start_on_line(loop.model, inp, 0.9)
    nlp = build_lap_nlp(inp, loop.step_function(pid=True), x0, inp.pn_scaled_reference(0.9),
                        np.zeros(inp.n_controls), 2.0, 0.0, line_reset=line_reset)
    return st, inp, x0, nlp
