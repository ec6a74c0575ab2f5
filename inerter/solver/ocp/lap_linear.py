"""The lap model linearised where the lap drives it: road-to-tyre-load FRFs and vertical modes.

A lap's contact-patch-load response (fig. 6-33, :func:`lap_spectrum.load_response`) is that of
the car at the states it passes through, not at the static equilibrium: the nonlinear tyre works
at its own deflection and deflection rate, the tyres carry longitudinal slip (so the load
variation moves the longitudinal force and, through it, the pitch and the wheel spin), and the
rear wheels follow the front ones' road a wheelbase later.  These functions linearise the lap
model's time-domain dynamics (eq. B.12-B.13) at recorded lap states, with the driver's steering
and pedal held, and give the FRFs each of those effects leaves.  Pure numpy/casadi functions of
a :class:`~inerter.model.vehicle.dynamics.SingleTrackModel` and a lap's histories.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from inerter.model.vehicle.dynamics import IDX, INPUT_NAMES, N_MECH, VERTICAL_STATES

#: states left out of the linearisation: the elapsed time and the path states (offset and relative
#: heading), which with the driver held are integrators that feed nothing back
PATH_STATES = ("t", "n", "xi")

_I_ZF, _I_DZF, _I_ZR, _I_DZR = (INPUT_NAMES.index(k) for k in ("zr_f", "dzr_f", "zr_r", "dzr_r"))


def jacobian_function(model) -> ca.Function:
    """``(x, steer, u_tb, inp) -> (A, B, C, D)``: the lap model's time-domain Jacobians.

    ``A = d xdot / d x``, ``B = d xdot / d inp``, ``C = d Fz / d x``, ``D = d Fz / d inp`` with
    ``Fz = (fz_f, fz_r)`` the axle contact-patch loads [N] and ``inp`` the exogenous inputs of
    :data:`~inerter.model.vehicle.dynamics.INPUT_NAMES` (eq. B.12-B.13, exact derivatives by
    casadi).
    """
    x = ca.SX.sym("x", model.n_states)
    steer, u_tb = ca.SX.sym("steer"), ca.SX.sym("u_tb")
    inp = ca.SX.sym("inp", len(INPUT_NAMES))
    xdot, o = model.time_derivative(x, steer, u_tb, inp)
    y = ca.vertcat(o["fz_f"], o["fz_r"])
    return ca.Function("lap_jacobians", [x, steer, u_tb, inp],
                       [ca.jacobian(xdot, x), ca.jacobian(xdot, inp), ca.jacobian(y, x),
                        ca.jacobian(y, inp)])


def kept_states(model, vertical_only: bool = False) -> list[int]:
    """Indices of the states the linearisation keeps.

    All but :data:`PATH_STATES`; with ``vertical_only`` the vertical block alone (body pitch and
    heave, both unsprung masses, the suspension-network states), i.e. without the coupling to
    the planar motion, the wheel spins and the tyre slips.
    """
    if vertical_only:
        return [IDX[k] for k in VERTICAL_STATES] + list(range(N_MECH, model.n_states))
    drop = {IDX[k] for k in PATH_STATES}
    return [i for i in range(model.n_states) if i not in drop]


def load_frf(jac: tuple, speed: float, freqs, wheelbase: float, keep, *,
             both_inputs: bool = True) -> np.ndarray:
    """Contact-patch-load FRF [N/m] of the linearised car per unit road height under its wheel.

    Column 0 is the front axle load per unit front road, column 1 the rear per unit rear road.
    The road enters as height ``z`` and slope ``dz/ds = i omega z / V`` (the tyre's deflection
    rate).  With ``both_inputs`` the other axle's road is the same profile a wheelbase away,
    which an H1 estimate against one wheel's road also sees:
    ``H_f = H_ff + H_fr exp(-i omega L / V)``, ``H_r = H_rr + H_rf exp(+i omega L / V)``.

    Parameters
    ----------
    jac : tuple of arrays
        ``(A, B, C, D)`` of :func:`jacobian_function` at the linearisation point.
    speed : float
        Forward speed ``V`` [m/s] (> 0).
    freqs : array
        Frequencies [Hz].
    wheelbase : float
        ``L`` [m].
    keep : list of int
        States kept (:func:`kept_states`).

    Returns
    -------
    array (n_f, 2), complex [N/m]
    """
    A, B, C, D = (np.asarray(m, float) for m in jac)
    A, B, C = A[np.ix_(keep, keep)], B[keep], C[:, keep]
    w = 2.0 * np.pi * np.atleast_1d(np.asarray(freqs, float))
    slope = 1j * w / speed                                   # (n_f,)
    # inputs per frequency: unit road under the front wheels, under the rear wheels
    b = np.stack([B[:, _I_ZF][None] + slope[:, None] * B[:, _I_DZF][None],
                  B[:, _I_ZR][None] + slope[:, None] * B[:, _I_DZR][None]], axis=-1)   # (n_f, n, 2)
    d = np.stack([D[:, _I_ZF][None] + slope[:, None] * D[:, _I_DZF][None],
                  D[:, _I_ZR][None] + slope[:, None] * D[:, _I_DZR][None]], axis=-1)   # (n_f, 2, 2)
    X = np.linalg.solve(1j * w[:, None, None] * np.eye(len(keep))[None] - A[None], b)
    H = C[None] @ X + d                                      # (n_f, load f/r, input f/r)
    if not both_inputs:
        return np.column_stack([H[:, 0, 0], H[:, 1, 1]])
    delay = np.exp(-1j * w * wheelbase / speed)
    return np.column_stack([H[:, 0, 0] + H[:, 0, 1] * delay, H[:, 1, 1] + H[:, 1, 0] / delay])


def lap_load_frf(model, hist: dict, freqs, *, samples: int = 200, select=None,
                 both_inputs: bool = True, vertical_only: bool = False) -> np.ndarray:
    """Median over a lap's states of the linearised road-to-load FRF magnitude [N/m].

    The car is linearised at up to ``samples`` evenly spaced nodes of the lap's histories (the
    state names of ``model``, ``steer``, ``pedal`` (the closed loop's throttle/brake) and the
    road under the wheels ``zr_f``, ``dzr_f``, ``zr_r``, ``dzr_r``), each at its own speed.  The
    median, not the mean: with the driver held, the car is open-loop unstable at some states (at
    the grip limit in a corner or under braking), where a linearisation's ``|H|`` can be orders
    of magnitude off and would rule a mean.

    Parameters
    ----------
    model : SingleTrackModel
        The lap's model.
    hist : dict
        The lap's histories (``result["histories"]`` of an MLOA lap).
    freqs : array
        Frequencies [Hz].
    samples : int
        Number of linearisation points.
    select : bool array, optional
        Nodes eligible (e.g. a speed band); all by default.
    both_inputs, vertical_only : bool
        As :func:`load_frf` and :func:`kept_states`.

    Returns
    -------
    array (n_f, 2) [N/m]
        Front and rear load; NaN when no node is left to linearise about
        (:func:`node_jacobians`).
    """
    lin = node_jacobians(model, hist, samples=samples, select=select)
    return _median_frf(model, lin, freqs, both_inputs=both_inputs, vertical_only=vertical_only)


def node_jacobians(model, hist: dict, *, samples: int = 200, select=None) -> list[tuple]:
    """``(jac, speed)`` at up to ``samples`` evenly spaced lap nodes (as :func:`lap_load_frf`):
    the Jacobians of :func:`jacobian_function` and the forward speed [m/s] at each.

    Nodes whose states, controls or road are not finite (a lap that spun on its way, or a
    history with gaps) are not linearisation points, nor are points whose Jacobians are not
    finite; the list may then be shorter than ``samples``, or empty."""
    names = model.state_names()
    n = len(np.asarray(hist["t"]))
    X = np.vstack([np.asarray(hist[k], float) for k in names])
    road = np.zeros((len(INPUT_NAMES), n))
    for k in ("zr_f", "dzr_f", "zr_r", "dzr_r"):
        road[INPUT_NAMES.index(k)] = np.asarray(hist[k], float)
    steer, pedal = np.asarray(hist["steer"], float), np.asarray(hist["pedal"], float)
    ok = (np.isfinite(X).all(axis=0) & np.isfinite(road).all(axis=0) & np.isfinite(steer)
          & np.isfinite(pedal))
    if select is not None:
        ok &= np.asarray(select, bool)
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return []
    idx = idx[np.unique(np.linspace(0, idx.size - 1, min(int(samples), idx.size)).round().astype(int))]
    fun = jacobian_function(model)
    out = []
    for i in idx:
        jac = fun(X[:, i], float(steer[i]), float(pedal[i]), road[:, i])
        if all(np.all(np.isfinite(np.asarray(m, float))) for m in jac):
            out.append((jac, max(float(X[IDX["u"], i]), model.min_speed)))
    return out


def _median_frf(model, lin: list[tuple], freqs, *, both_inputs: bool, vertical_only: bool):
    """Median over the linearisations ``lin`` (:func:`node_jacobians`) of ``|load_frf|``."""
    keep = kept_states(model, vertical_only)
    wb = model.chassis.a + model.chassis.b
    frfs = []
    for jac, v in lin:
        try:
            h = np.abs(load_frf(jac, v, freqs, wb, keep, both_inputs=both_inputs))
        except np.linalg.LinAlgError:      # a pole on the frequency axis: no FRF at this point
            continue
        if np.all(np.isfinite(h)):
            frfs.append(h)
    if not frfs:                           # nothing to linearise about: no peaks, not a crash
        return np.full((len(np.atleast_1d(freqs)), 2), np.nan)
    return np.median(frfs, axis=0)


#: frequency bands [Hz] of the body and the hub mode (fig. 6-33: ~3 and ~15 Hz)
BODY_BAND, HUB_BAND = (1.0, 8.0), (8.0, 30.0)


def lap_load_modes(model, hist: dict, *, freqs=None, samples: int = 100) -> dict:
    """Body- and hub-mode peaks of a lap's contact-patch loads, two ways (fig. 6-33).

    * ``linearised``: the median FRF of :func:`lap_load_frf` of the vertical block against its
      own wheel's road (the car's ride modes at the lap's states: tyre deflection, rate, speed);
      and of the full car against both axles' roads, which is what an H1 against one wheel's
      road estimates (the rear road is the front's a wheelbase later, and the slip coupling
      moves the longitudinal force, the pitch and the wheel spin).
    * ``spectrum``: the H1 of the lap's own histories (:func:`.lap_spectrum.load_response`),
      when the road has any unevenness.

    Parameters
    ----------
    model : SingleTrackModel
        The lap's model.
    hist : dict
        The lap's histories (as :func:`lap_load_frf`; ``t``, ``fz_f``, ``fz_r`` for the spectrum).
    freqs : array, optional
        Frequencies of the linearised FRFs [Hz] (default 1-30 Hz, 0.2 Hz apart).
    samples : int
        Linearisation points (:func:`lap_load_frf`).

    Returns
    -------
    dict
        ``freq_hz`` and the FRF magnitudes [N/m] ``vertical`` and ``full`` (arrays (n_f, 2), front
        and rear); ``peaks_hz``: ``{"linearised": {"body", "hub", "hub_full"}, "spectrum": {"body",
        "hub"}}``, each ``[front, rear]`` (the spectrum's are NaN on a smooth road).
    """
    from inerter.solver.ocp.lap_spectrum import load_response, peak_frequency

    f = np.arange(1.0, 30.0 + 1e-9, 0.2) if freqs is None else np.asarray(freqs, float)
    lin = node_jacobians(model, hist, samples=samples)        # once, for both FRFs
    vert = _median_frf(model, lin, f, both_inputs=False, vertical_only=True)
    full = _median_frf(model, lin, f, both_inputs=True, vertical_only=False)

    def peaks(h, band):
        return [peak_frequency(f, h[:, j], band) for j in (0, 1)]

    spec = {"body": [np.nan, np.nan], "hub": [np.nan, np.nan]}
    for j, (road, load) in enumerate((("zr_f", "fz_f"), ("zr_r", "fz_r"))):
        z = np.asarray(hist.get(road, []), float)
        t = np.asarray(hist["t"], float)
        fz = np.asarray(hist.get(load, []), float)
        finite = z.size and fz.size == z.size and np.all(np.isfinite(z)) and np.all(np.isfinite(fz)) \
            and np.all(np.isfinite(t))
        if finite and np.ptp(z) > 0:
            fs, h1, _ = load_response(t, z, fz)
            spec["body"][j] = peak_frequency(fs, h1, BODY_BAND)
            spec["hub"][j] = peak_frequency(fs, h1, HUB_BAND)
    return {"freq_hz": f, "vertical": vert, "full": full,
            "peaks_hz": {"linearised": {"body": peaks(vert, BODY_BAND), "hub": peaks(vert, HUB_BAND),
                                        "hub_full": peaks(full, HUB_BAND)},
                         "spectrum": spec}}
