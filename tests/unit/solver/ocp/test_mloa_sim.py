"""StepMaps: stretches of any length chained from cached power-of-two RK4 maps."""

import casadi as ca
import numpy as np
import pytest

from inerter.solver.ocp.mloa_sim import MAX_CHUNK, StepMaps


def _step():
    """A nonlinear toy step with a state, a numeric and a decision input (not a car)."""
    x, pn, pd, h = ca.SX.sym("x", 2), ca.SX.sym("pn"), ca.SX.sym("pd"), ca.SX.sym("h")
    xn = ca.vertcat(x[0] + h * ca.sin(x[1] + pd), x[1] + h * (pn - 0.3 * x[0] ** 2 + pd * x[1]))
    return ca.Function("step", [x, pn, pd, h], [xn])


@pytest.mark.parametrize("n", [0, 1, 7, MAX_CHUNK - 1, MAX_CHUNK, 3 * MAX_CHUNK + 77])
def test_chunks_tile_the_stretch_with_powers_of_two_up_to_max_chunk(n):
    chunks = StepMaps.chunks(n)
    if n == 0:
        assert chunks == []
        return
    starts = [a for a, _ in chunks]
    ends = [b for _, b in chunks]
    assert starts == [0] + ends[:-1] and ends[-1] == n
    sizes = [b - a for a, b in chunks]
    assert all(s & (s - 1) == 0 and 0 < s <= MAX_CHUNK for s in sizes)
    assert sizes == sorted(sizes, reverse=True)       # full chunks, then the binary decomposition


def test_a_stretch_is_the_same_numbers_as_one_map_of_its_length():
    step = _step()
    rng = np.random.default_rng(3)
    n = 2 * MAX_CHUNK + 300
    pn, pd, h = rng.normal(size=(1, n)), 0.1 * rng.normal(size=(1, n)), rng.uniform(0.01, 0.02, n)
    x0 = np.array([0.2, -0.1])
    maps = StepMaps(step)
    X = maps(x0, pn, pd, h)
    ref = np.asarray(step.mapaccum(n)(x0, pn, pd, h))
    # bit for bit: every step is the same evaluation of ``step`` on the same inputs
    np.testing.assert_array_equal(X, ref)
    np.testing.assert_array_equal(maps(x0, ca.DM(pn), pd, h), ref)      # casadi inputs alike
    assert X.flags.c_contiguous
    # a second stretch of another length reuses the maps built for the first
    built = set(maps._maps)
    maps(x0, pn[:, :MAX_CHUNK + 300], pd[:, :MAX_CHUNK + 300], h[:MAX_CHUNK + 300])
    assert set(maps._maps) == built
    assert maps(x0, pn[:, :0], pd[:, :0], h[:0]).shape == (2, 0)


def test_a_symbolic_stretch_has_the_gradient_of_one_map():
    step = _step()
    rng = np.random.default_rng(4)
    n = MAX_CHUNK + 45
    pn, h = rng.normal(size=(1, n)), rng.uniform(0.01, 0.02, n)
    u = ca.MX.sym("u", n)
    x0 = np.array([0.2, -0.1])
    J = []
    for X in (StepMaps(step)(x0, ca.DM(pn), u.T, h), step.mapaccum(n)(x0, pn, u.T, ca.DM(h).T)):
        cost = ca.sum2(X[0, :] ** 2) + X[1, -1]
        J.append(ca.Function("j", [u], [cost, ca.gradient(cost, u)]))
    u0 = 0.1 * rng.normal(size=n)
    (f1, g1), (f2, g2) = (J[0](u0), J[1](u0))
    # the same operations, chained: equal to rounding (the adjoint's sums may group differently)
    np.testing.assert_allclose(float(f1), float(f2), rtol=1e-14)
    np.testing.assert_allclose(np.asarray(g1), np.asarray(g2), rtol=1e-12, atol=1e-15)


def test_a_symbolic_stretch_inlines_its_steps_so_the_gradient_reads_their_states():
    """The cost's gradient calls each step and its adjoint, and no map: casadi's nested
    ``mapaccum`` (10-step loops) recomputed each level's forward states in its reverse mode,
    ~2x the cost of simulation + gradient on the Bahrain-like lap (docs/lts.md session 17)."""
    step = _step()
    n = MAX_CHUNK + 45
    u = ca.MX.sym("u", n)
    X = StepMaps(step)(np.array([0.2, -0.1]), ca.DM(np.ones((1, n))), u.T, np.full(n, 0.01))
    cost = ca.sum2(X[0, :] ** 2) + X[1, -1]
    J = ca.Function("j", [u], [cost, ca.gradient(cost, u)])
    calls: dict = {}
    for k in range(J.n_instructions()):
        if J.instruction_id(k) == ca.OP_CALL:
            name = J.instruction_MX(k).which_function().name()
            calls[name] = calls.get(name, 0) + 1
    assert set(calls) == {"step", "adj1_step"}
    assert calls["step"] == calls["adj1_step"] >= n - 1       # one adjoint per step, no re-run


def _oval_pid_lap(car, oval, steering):
    """The speed tracker's lap of the oval at 0.9 x its reference with ``steering``: states, outputs."""
    from lap_nlps import RIDE

    from inerter.solver.ocp.mloa import MloaSettings, _drivers
    from inerter.solver.ocp.mloa_guess import start_on_line
    from inerter.solver.ocp.mloa_inputs import build_inputs, default_lines, qss_reference
    from inerter.solver.ocp.mloa_sim import ClosedLoopCar
    from inerter.solver.ocp.mloa_vehicle import model_from_car

    st = MloaSettings(f_max=20.0, steering={"model": "preview", **steering})
    loop = ClosedLoopCar(model_from_car(car, RIDE, threshold=st.threshold), *_drivers(st))
    lines = default_lines(oval, st)
    inp = build_inputs(loop, oval, st, lines=lines, v_ref=qss_reference(car, oval, lines))
    x0 = start_on_line(loop.model, inp, 0.9, loop.n_driver)
    pn = inp.pn_scaled_reference(0.9)
    pd = inp.pd_numeric(np.zeros(inp.n_controls), inp.eps_initial)
    X = np.column_stack([x0, StepMaps(loop.step_function(pid=True))(x0, pn, pd, inp.h)])
    n_num, n_dec = loop.layout.n_num, loop.layout.n_dec
    pn_nodes = np.column_stack([pn[:n_num, :], pn[-n_num:, -1]])
    pd_nodes = np.column_stack([pd[:n_dec, :], pd[-n_dec:, -1]])
    Y = np.asarray(loop.output_function(pid=True).map(inp.n_steps + 1)(X, pn_nodes, pd_nodes))
    return loop, X, Y


def test_the_line_holding_integral_is_one_more_state_and_takes_out_the_path_bias(car, oval):
    from inerter.model.vehicle.dynamics import IDX
    from inerter.solver.ocp.mloa_sim import OUTPUT_NAMES

    loop0, X0, Y0 = _oval_pid_lap(car, oval, {})
    loop1, X1, Y1 = _oval_pid_lap(car, oval, {"k_integral": 0.02, "integral_time": 2.0})
    assert loop0.n_driver == 0 and loop1.n_driver == 1 and loop1.nx == loop0.nx + 1
    assert X1.shape[0] == X0.shape[0] + 1          # car, the integral, the tracker's integral
    it = OUTPUT_NAMES.index("n_target")
    e0 = X0[IDX["n"]] - Y0[it]
    e1 = X1[IDX["n"]] - Y1[it]
    assert np.all(np.isfinite(X1))
    # the slip compensation leaves the car ~0.45 m outside its line in the oval's arcs at 0.9 x
    # the QSS speed (a bias over the lap of -0.15 m); with the integral (T = 2 s, about an arc's
    # duration here) measured -0.08 m and 0.27 m RMS against 0.32 m.  The bounds leave room for
    # other set-ups but fail if the term is missing or of the wrong sign (which adds error).
    rms0, rms1 = np.sqrt(np.mean(e0 ** 2)), np.sqrt(np.mean(e1 ** 2))
    assert abs(np.mean(e0)) > 0.1
    assert abs(np.mean(e1)) < 0.7 * abs(np.mean(e0))
    assert rms1 < 0.9 * rms0
    # the state is the leaky integral of the path error in time, z' = e - z / T: the
    # trapezoid rule on the nodes (RK4 inside the steps) agrees to a few % of its range
    z, t = X1[loop1.n_model], X1[IDX["t"]]
    zt = np.zeros_like(z)
    for k in range(len(t) - 1):
        dt = t[k + 1] - t[k]
        zt[k + 1] = (zt[k] * (1 - dt / 4.0) + 0.5 * dt * (e1[k] + e1[k + 1])) / (1 + dt / 4.0)
    assert np.max(np.abs(zt - z)) < 0.03 * np.max(np.abs(z))


def test_the_car_step_differentiates_only_its_state_and_decisions(car):
    """The numeric inputs along the lap (road, line, reference: ``pn``) and the steps ``h`` are
    never differentiated: the step's reverse mode leaves their adjoints out (fewer
    instructions), and its state and decision adjoints are the ones of a step that computes all."""
    from lap_nlps import RIDE

    from inerter.model.vehicle.dynamics import static_state
    from inerter.solver.ocp.mloa import MloaSettings, _drivers
    from inerter.solver.ocp.mloa_sim import ClosedLoopCar
    from inerter.solver.ocp.mloa_vehicle import model_from_car

    st = MloaSettings()
    loop = ClosedLoopCar(model_from_car(car, RIDE, threshold=st.threshold), *_drivers(st))
    step = loop.step_function(pid=True)
    assert [step.is_diff_in(i) for i in range(4)] == [True, False, True, False]
    ins = step.sx_in()
    full = ca.Function("full", ins, step.call(ins))            # the same step, every adjoint
    assert step.reverse(1).n_instructions() < full.reverse(1).n_instructions()
    rng = np.random.default_rng(5)
    x = np.zeros(step.size1_in(0))
    x[:loop.model.n_states] = static_state(loop.model, 30.0)    # rolling straight at 30 m/s
    args = [x, 0.01 * rng.normal(size=step.size1_in(1)), 0.01 * rng.normal(size=step.size1_in(2)), 0.2]
    seed = rng.normal(size=step.size1_out(0))
    out = step(*args)
    adj = [np.asarray(v) for v in step.reverse(1)(*args, out, seed)]
    ref = [np.asarray(v) for v in full.reverse(1)(*args, out, seed)]
    assert np.all(np.isfinite(ref[0])) and np.any(ref[2] != 0)
    for i in (0, 2):                     # the state's and the decisions' adjoints, bit for bit
        np.testing.assert_array_equal(adj[i], ref[i])
