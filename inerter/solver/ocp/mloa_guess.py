"""The MLOA's initial guess: a PID lap along the reference speed (eq. 6.39, fig. 6-19).

:func:`initial_guess` first searches, corner by corner, the highest factor on the
reference speed at which the closed-loop PID car still stays within the track
limits through that corner (:func:`corner_search`: a bisection per corner over
short stretches of the lap, so the lap starts near the car's limit everywhere
instead of where a global back-off left it), then checks the whole flying lap
and, where it still leaves the track, lowers the reference locally and repeats
(:func:`backoff_guess`).
"""

from __future__ import annotations

import numpy as np
from scipy.signal import find_peaks

from inerter.errors import AnalysisError
from inerter.model.vehicle.dynamics import IDX, static_state
from inerter.model.vehicle.network_state import rest_networks, suspension_key
from inerter.solver.ocp.mloa_inputs import LapInputs
from inerter.solver.ocp.mloa_sim import StepMaps


def backoff_guess(loop, inp: LapInputs, step_pid, step, st, factor=None, *, f_floor: float = 0.7):
    """Initial controls from the PID run along the reference speed (eq. 6.39, fig. 6-19).

    A first pass from the static state gives the flying start; the flying PID lap is
    then checked against the track limits.  At the trouble spot (where the lap spins: the
    start of the excursion that ended in the spin; else its first point off the track)
    the reference is lowered by ``1 - guess_backoff`` over the 200 m before and 30 m after
    it, never below ``f_floor`` of the reference (further down the distance step, sized
    for the reference speed, leaves the RK4 stability margin: ``dt = h / V``), and the lap
    is re-simulated *from the start of that window* (the states before it do not change),
    up to ``guess_attempts`` times; a window that reaches the lap's end re-runs the lap
    from the start.  An excursion that is still there with its window at the floor is one
    the speed does not cure (a tracking error of the driver): its window gets back the
    factors it had before the back-off and the excursion is tolerated (the NLP's track
    limits deal with it); a spin at the floor ends the search.  The best attempt (within
    the limits, else only tolerated excursions, else the one that stays on the track
    longest) is returned.  With ``speed_feedback`` the NLP starts at this very lap (zero
    pedal offsets); otherwise the PID pedal is fitted on the control grid and replayed
    open loop.

    Returns
    -------
    u0 : array (p,)
        Control points.
    x0 : array (nx,) or (nx + 1,)
        State at s = 0 (with the PID integral when ``speed_feedback``).
    t_pid : float
        Lap time of the PID run [s].
    factor : array (K + 1,)
        Factor applied to the reference speed at the nodes.
    """
    model = loop.model
    K = inp.n_steps
    maps = StepMaps(step_pid)

    def simulate(x, pn, pd, k0):
        """States after steps k0..K-1 from state ``x`` at node k0."""
        return maps(x, pn[:, k0:], pd[:, k0:], inp.h[k0:])

    pd_line = inp.pd_numeric(np.zeros(inp.n_controls), inp.eps_initial)
    s_nodes = inp.nodes
    L = float(s_nodes[-1])
    factor = np.ones_like(s_nodes) if factor is None else np.array(factor, float)
    floor = np.minimum(factor, f_floor)        # a factor already below the floor stays where it is
    tolerated = np.zeros(K, bool)              # X columns of excursions the speed does not cure
    spots: list[tuple[np.ndarray, np.ndarray]] = []   # (window, factor before its back-off)
    best = None

    def off_track(X):
        n = X[IDX["n"]]
        with np.errstate(invalid="ignore"):
            return ~(np.maximum(n - inp.w_left_lim, -n - inp.w_right_lim) <= 0.0)

    def first_trouble(X):
        """(X column of the trouble spot or None, spun, any excursion at all)."""
        bad = off_track(X)
        finite = np.isfinite(X).all(axis=0)
        k_nan = np.flatnonzero(~finite)
        if len(k_nan):                          # back to where the excursion that spun began
            k = int(k_nan[0])
            while k > 0 and bad[k - 1]:
                k -= 1
            return k, True, True
        k = np.flatnonzero(bad & ~tolerated)
        return (int(k[0]) if len(k) else None), False, bool(bad.any())

    def score_of(k, spun, any_off):
        if spun:
            return None
        return (0, 0.0) if not any_off else (1, 0.0) if k is None else (2, -float(s_nodes[k + 1]))

    def flying_start(X):
        x = X[:, -1].copy()
        x[IDX["t"]] = 0.0
        x[-1] = 0.0
        return x

    X, x_fly, k0 = None, None, 0
    same = False      # the factors did not change: the last attempt's lap stands
    trouble = None    # (s [m], factor there, spun) of the last attempt's trouble spot
    for _ in range(max(st.guess_attempts, 1)):
        pn = inp.pn_scaled_reference(factor)
        if same:
            same = False
        elif x_fly is None or X is None or k0 == 0:
            if x_fly is None:    # a first pass from the static state gives the flying start
                x1 = start_on_line(model, inp, float(factor[0]), loop.n_driver)
                X1 = simulate(x1, pn, pd_line, 0)
                x_fly = flying_start(X1) if np.all(np.isfinite(X1[:, -1])) else x1
            X = simulate(x_fly, pn, pd_line, 0)
        else:                    # only the part from the changed window on changes
            x_k0 = X[:, k0 - 1]
            X = np.column_stack([X[:, :k0], simulate(x_k0, pn, pd_line, k0)])
        k_off, spun, any_off = first_trouble(X)
        if k_off is not None:
            trouble = (float(s_nodes[k_off + 1]), float(factor[k_off + 1]), spun)
        if st.speed_feedback:
            score = score_of(k_off, spun, any_off)
            if score is not None and (best is None or score < best[0]):
                best = (score, np.zeros(inp.n_controls), x_fly.copy(), float(X[IDX["t"], -1]), factor.copy())
            if k_off is None:
                break
        elif k_off is None:     # the PID lap is clean: replay its fitted pedal open loop
            x0 = x_fly[:loop.nx].copy()
            u0 = inp.controls_from_history(loop, X, loop.speed_driver, factor)
            X_ol = StepMaps(step)(x0, inp.pn, inp.pd_numeric(u0, inp.eps_initial), inp.h)
            k_off, spun, any_off = first_trouble(X_ol)
            score = score_of(k_off, spun, any_off) or (3, 0.0)
            if best is None or score < best[0]:
                best = (score, u0, x0, float(X[IDX["t"], -1]), factor.copy())
            if k_off is None:
                break
        off = float(s_nodes[k_off + 1])
        d = np.mod(off - s_nodes, L)           # distance back from the trouble spot
        window = (d <= 200.0) | (np.mod(s_nodes - off, L) <= 30.0)
        lowered = np.where(window, np.maximum(factor * st.guess_backoff, floor), factor)
        lowered = np.maximum(brake_not_lift(inp.v_ref_nodes, factor, lowered, d, 200.0), floor)
        if np.all(lowered >= factor):          # the window is at the floor already
            if spun:
                break
            # an excursion the speed does not cure: tolerate it, undo its back-off
            k_end = k_off
            bad = off_track(X)
            while k_end < K and bad[k_end]:
                k_end += 1
            tolerated[k_off:k_end] = True
            for w, f_before in spots:
                if w[k_off + 1]:
                    lowered = np.where(w, np.maximum(f_before, factor), factor)
                    window = w
                    break
            if np.array_equal(lowered, factor):
                same = True                    # nothing to undo: re-check the rest of the lap
                continue
        else:
            if not any(w[k_off + 1] for w, _ in spots):
                spots.append((window, factor.copy()))
        factor = lowered
        idx = np.flatnonzero(window)
        wraps = bool(np.any(s_nodes[idx] > L - 300.0) and np.any(s_nodes[idx] < 300.0)) or idx.min() == 0
        if wraps:
            # the changed window spans the start line: the flying start changes too
            X, x_fly, k0 = None, None, 0
        else:
            # re-simulate from one node before the window: the step into its first node
            # already sees the new factor there (RK4 samples the step's end)
            k0 = int(idx.min()) - 1
            if k0 < 1 or not np.all(np.isfinite(X[:, :k0])):
                X, x_fly, k0 = None, None, 0
    if best is None:
        where = ""
        if trouble is not None:
            s_off, f_off, spun = trouble
            where = (f" (last try: {'spun' if spun else 'off the track'} at s = {s_off:.0f} m with the "
                     f"reference speed at {f_off:.2f} of the QSS there)")
        raise AnalysisError("no initial guess: the PID run left the track at every reference speed "
                            f"tried{where}",
                            expected=f"more guess_attempts than {st.guess_attempts} or a lower reference "
                                     "(a reference far below the QSS also leaves the RK4 step's "
                                     "stability margin, see docs/lts.md)")
    return best[1], best[2], best[3], best[4]


def brake_not_lift(v_ref: np.ndarray, factor: np.ndarray, lowered: np.ndarray, back: np.ndarray,
                   reach: float) -> np.ndarray:
    """The back-off's lowered factors with the straight before the braking point given back.

    A back-off lowers the reference over ``reach`` [m] before its trouble spot (``back``: each
    node's distance back from it [m]).  Where that stretch begins on the straight before the
    corner, the reference lowered by a factor there makes the tracker lift for the whole of it
    (F1 car on Sakhir, before turn 4: 59 m/s at part pedal where the reference does 64-70 m/s),
    and the window NLPs, whose pedal offsets would have to raise the straight and move the
    braking point together, kept it (the solved lap: 59 m/s there, 1.4 s lost to the QSS over
    the stretch).  The way to arrive slower is to brake a little earlier: before the braking
    point (the highest reference speed ahead of the corner's slowest point in the stretch) the
    speed is the smaller of the old reference and the braking curve back from the lowered speed
    at that point, at the hardest deceleration of the reference in the stretch.

    Parameters
    ----------
    v_ref : array (K+1,)
        Reference speed at the nodes [m/s].
    factor, lowered : arrays (K+1,)
        Factors on the reference before and after the back-off.
    back : array (K+1,)
        Distance of each node back from the trouble spot [m] (lap-periodic, >= 0).
    reach : float
        Length of the lowered stretch before the trouble spot [m].

    Returns
    -------
    array (K+1,)
        The lowered factors, unchanged from the braking point on.
    """
    idx = np.flatnonzero(back <= reach)
    idx = idx[np.argsort(-back[idx], kind="stable")]       # lap order, ending at the trouble spot
    if len(idx) < 3:
        return lowered
    v_old = v_ref[idx] * factor[idx]
    s = -back[idx]                                          # increasing along the stretch [m]
    k_b = int(np.argmax(v_old[:int(np.argmin(v_old)) + 1]))     # the braking point
    if k_b == 0:
        return lowered
    ds = np.maximum(np.diff(s), 1e-9)
    decel = float(np.max(-np.diff(v_old ** 2) / (2.0 * ds)))   # the reference's hardest braking [m/s^2]
    if decel <= 0.0:
        return lowered
    out = np.array(lowered, float)
    v = v_ref[idx[k_b]] * lowered[idx[k_b]]
    for j in range(k_b - 1, -1, -1):
        v = min(float(v_old[j]), float(np.sqrt(v * v + 2.0 * decel * ds[j])))
        out[idx[j]] = v / v_ref[idx[j]]
    return out


def start_on_line(model, inp: LapInputs, factor: float = 1.0, n_driver: int = 0) -> np.ndarray:
    """Rolling start at the reference speed, on the initial target line and along it (+ the
    driver's ``n_driver`` states and the PID's integral, all 0)."""
    x = np.concatenate([static_state(model, float(inp.v_ref_nodes[0] * factor)),
                        np.zeros(n_driver + 1)])
    eps0 = float(inp.eps_initial[0]) if len(inp.eps_initial) else 0.0
    x[IDX["n"]] = inp.pn[6, 0] + inp.pn[7, 0] * eps0          # n_mcp + eps dn at s = 0
    x[IDX["xi"]] = np.arctan(inp.pn[8, 0] + inp.pn[9, 0] * eps0)
    return x


#: a braking point without a prominent maximum before it: the last node this close to the
#: straight's peak speed [m/s]
PEAK_BAND = 0.1


def corner_windows(s: np.ndarray, v: np.ndarray, length: float, *, prominence: float = 1.0,
                   before: float = 30.0, after: float = 100.0) -> list[tuple[int, int]]:
    """Node ranges ``[k0, k1)`` of the corners of a reference speed profile.

    A corner is a local minimum of ``v`` with at least ``prominence`` [m/s]; its
    window runs from ``before`` [m] ahead of the preceding local maximum (the braking
    point) to ``after`` [m] past the minimum (the apex, and the exit where a car on
    the throttle runs wide), and never into the previous
    window.  Windows are in lap order; the lap is not wrapped (a corner across the
    start line is left to :func:`backoff_guess`).  Where no maximum of that prominence
    precedes the corner (the lap starts on the straight before it, whose speed at the
    line is within ``prominence`` of its peak), the braking point is the last node before
    the apex within :data:`PEAK_BAND` of the highest speed since the previous window (it was
    300 m before the apex: Nuerburgring's first corner then slowed 250 m of the straight
    before its braking point to the corner's factor, 0.71, 31.7 against 45.2 m/s, and no
    sweep brought it back, docs/lts.md session 14).

    Parameters
    ----------
    s, v : arrays (K+1,)
        Node distances [m] and reference speeds [m/s].
    length : float
        Lap length [m].
    """
    mins, _ = find_peaks(-v, prominence=prominence)
    maxs, _ = find_peaks(v, prominence=prominence)
    out: list[tuple[int, int]] = []
    prev_end = 0
    for k in mins:
        before_max = maxs[maxs < k]
        if len(before_max):
            s_brake = s[before_max[-1]]
        else:                  # the straight before it starts at the line
            seg = v[prev_end:k]
            s_brake = s[prev_end + int(np.flatnonzero(seg >= seg.max() - PEAK_BAND)[-1])]
        k0 = max(int(np.searchsorted(s, s_brake - before)), prev_end)
        k1 = min(int(np.searchsorted(s, s[k] + after)), len(s) - 1)
        if k1 - k0 < 2:
            continue
        out.append((k0, k1))
        prev_end = k1
    return out


def ramped_factor(s: np.ndarray, s0: float, f_in: float, f: float, ramp: float) -> np.ndarray:
    """A window's factor at distances ``s`` [m]: from ``f_in`` at ``s0`` [m] to ``f`` over ``ramp`` [m]."""
    w = np.clip((np.asarray(s, float) - s0) / max(ramp, 1e-9), 0.0, 1.0)
    return f_in + (f - f_in) * w


def corner_search(loop, inp: LapInputs, step_pid, st, x_fly: np.ndarray, *, f_low: float = 0.7,
                  f_high: float = 1.0, bisections: int = 5, settle: float = 150.0,
                  ramp: float = 30.0, clearance: float = 0.05) -> np.ndarray:
    """Per-corner factors on the reference speed: the highest at which the PID car stays on track.

    Corners (:func:`corner_windows`) are taken in lap order.  For each, the stretch
    from its window start to ``settle`` [m] past its window (or to the next window's
    start, whichever is nearer) is simulated from the state the previous corners left;
    the factor is ``f_high`` if that stretch is clean (``clearance`` [m] inside the
    limits), else the largest clean one found by ``bisections`` halvings down to
    ``f_low``.  When no factor tried is clean, it is the highest that does not spin and
    leaves the track by no more than ``clearance`` beyond the least excess of those tried
    (an excursion the speed does not cure, e.g. the driver's tracking error in a chicane,
    is no reason to drive slower), else ``f_low``.

    The factor passes from the one before the window to the window's over ``ramp`` [m]
    from the window start (the window's lead-in ahead of the braking point, see
    :func:`corner_windows`): a step there asks for full brake at once, and where a window
    starts inside the previous corner (adjacent corners) that spun the car at every
    factor below 1 (Melbourne, turn 3).

    Returns
    -------
    factor : array (K+1,)
        Factor on the reference speed at the nodes (1 outside the windows).
    """
    K = inp.n_steps
    s = inp.nodes
    windows = corner_windows(s, inp.v_ref_nodes, float(s[-1]), before=ramp)
    factor = np.ones_like(s)
    pd_line = inp.pd_numeric(np.zeros(inp.n_controls), inp.eps_initial)
    maps = StepMaps(step_pid)

    def run(x, k0, k1, fac):
        """States over steps k0..k1-1, the largest track-limit excess [m], whether it spun."""
        pn = inp.pn_scaled_reference(fac)
        X = maps(x, pn[:, k0:k1], pd_line[:, k0:k1], inp.h[k0:k1])
        spun = not bool(np.all(np.isfinite(X)))
        nn = X[IDX["n"]]
        with np.errstate(invalid="ignore"):
            off = np.maximum(nn - inp.w_left_lim[k0:k1], -nn - inp.w_right_lim[k0:k1])
        return X, (np.inf if spun else float(np.max(off))), spun

    x, k_at = np.array(x_fly, float), 0
    for i, (k0, k1) in enumerate(windows):
        k0 = max(k0, k_at)                     # adjacent windows: start where the last one ended
        if k1 - k0 < 2:
            continue
        nxt = windows[i + 1][0] if i + 1 < len(windows) else K
        # check to `settle` past the window, but not into the next corner's window (still at
        # factor 1 there: its own search decides it)
        k_end = min(int(np.searchsorted(s, s[k1] + settle)), max(nxt, k1 + 2), K)
        k1 = min(k1, k_end - 1)                # the state after the window must exist
        if k1 - k0 < 2:
            continue
        if k0 > k_at:                          # the straight before the window, at factor 1
            Xs, _, spun = run(x, k_at, k0, factor)
            if spun:
                break
            x, k_at = Xs[:, -1], k0
        f_in = float(factor[k0])

        def profile(f, f_in=f_in, k0=k0, k1=k1):
            return ramped_factor(s[k0 + 1:k1 + 2], float(s[k0]), f_in, f, ramp)

        def trial(f, x=x, k0=k0, k1=k1, k_end=k_end):
            fac = factor.copy()
            # node k0 keeps its factor (the steps before are done); node k1 + 1 (the state
            # handed to the next window) still has the window's
            fac[k0 + 1:k1 + 2] = profile(f)
            return run(x, k0, k_end, fac)

        tried = {}
        Xh, exc, spun = tried[f_high] = trial(f_high)
        if exc <= -clearance:
            best_f = f_high
        else:
            lo, hi, best_f = f_low, f_high, None
            for _ in range(bisections):
                mid = 0.5 * (lo + hi)
                Xm, exc, spun = tried[mid] = trial(mid)
                if exc <= -clearance:
                    lo, best_f = mid, mid
                else:
                    hi = mid
            if best_f is None:
                if f_low not in tried:
                    tried[f_low] = trial(f_low)
                finite = {f: r[1] for f, r in tried.items() if not r[2]}
                if finite:       # least excess, or a faster try no more than `clearance` worse
                    least = min(finite.values())
                    best_f = max(f for f, e in finite.items() if e <= least + clearance)
                else:            # it spins at every factor: leave it to the back-off check
                    best_f = f_low
        best_X = tried[best_f][0]
        factor[k0 + 1:k1 + 2] = profile(best_f)
        x, k_at = best_X[:, k1 - k0], k1 + 1
        if not np.all(np.isfinite(x)):
            break
    return factor


def initial_guess(loop, inp: LapInputs, step_pid, step, st):
    """The MLOA's initial guess (module docstring): corner search, then the back-off check.

    Returns ``(u0, x0, t_pid, factor)`` as :func:`backoff_guess`.
    """
    factor = corner_search(loop, inp, step_pid, st, start_on_line(loop.model, inp, n_driver=loop.n_driver))
    return backoff_guess(loop, inp, step_pid, step, st, factor=factor)


def warm_guess(loop, inp: LapInputs, step_pid, warm: dict, allow_spin: bool = False):
    """Start from an earlier lap's decision (``solve_mloa(..., warm=...)``).

    The factor on the reference speed and the control points are interpolated onto this
    lap's nodes and control grid (periodic in distance); the line weights are reused when
    the sections agree.  One PID lap from the line gives the flying start.

    ``allow_spin``: a lap that spins on the base lap's controls is still returned (its time
    NaN) for a solver that repairs it (``solver: windows`` restarts a window where the car
    spins from the speed tracker's pedal); otherwise it is an AnalysisError.

    Returns ``(u0, x0, t_pid, factor, eps)``.
    """
    L = float(inp.nodes[-1])

    def periodic_interp(q, s_src, v_src):
        s_src, v_src = np.asarray(s_src, float), np.asarray(v_src, float)
        return np.interp(np.mod(q, L), np.append(s_src, s_src[0] + L), np.append(v_src, v_src[0]))

    factor = periodic_interp(inp.nodes, warm["v_ref_s"], warm["factor"])
    u0 = periodic_interp(inp.control_s, warm["control_s"], warm["u"])
    eps = np.asarray(warm["eps"], float)
    if eps.shape != np.shape(inp.eps_initial):
        eps = np.array(inp.eps_initial, float)
    pn = inp.pn_scaled_reference(factor)
    pd = inp.pd_numeric(u0, eps)
    sim = StepMaps(step_pid)
    x_base = warm.get("x0")
    x_line = start_on_line(loop.model, inp, float(factor[0]), loop.n_driver)
    if x_base is not None and np.shape(x_base) == np.shape(x_line):
        # the base lap's own flying start (the same state layout: a set-up of the same car);
        # its controls were optimised from it.  Another set-up's network states are not this
        # car's (its springs would keep the base's free lengths all lap: network_state), so
        # they are this car's networks at the base's compressions
        x0 = np.array(x_base, float)
        if not np.array_equal(np.asarray(warm.get("suspension", ()), float), suspension_key(loop.model)):
            x0 = rest_networks(loop.model, x0)
    else:
        X1 = np.asarray(sim(x_line, pn, pd, inp.h))
        if not np.all(np.isfinite(X1[:, -1])):
            raise AnalysisError("the warm start's lap spins",
                                expected="a warm start from a lap of a similar car")
        x0 = X1[:, -1].copy()
        x0[IDX["t"]] = 0.0
        x0[-1] = 0.0
    X = np.asarray(sim(x0, pn, pd, inp.h))
    if not np.all(np.isfinite(X[:, -1])):
        if allow_spin:
            return u0, x0, float("nan"), factor, eps
        raise AnalysisError("the warm start's lap spins",
                            expected="a warm start from a lap of a similar car")
    return u0, x0, float(X[IDX["t"], -1]), factor, eps
