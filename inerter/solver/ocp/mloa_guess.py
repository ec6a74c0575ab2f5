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
from inerter.solver.ocp.mloa_inputs import LapInputs


def backoff_guess(loop, inp: LapInputs, step_pid, step, st, factor=None):
    """Initial controls from the PID run along the reference speed (eq. 6.39, fig. 6-19).

    A first pass from the static state gives the flying start; the flying PID lap is
    then checked against the track limits.  Where it leaves the track or spins, the
    reference is lowered by ``1 - guess_backoff`` over the 200 m before and 30 m after
    the first point off the track, and the lap is re-simulated *from the start of that
    window* (the states before it do not change), up to ``guess_attempts`` times; a
    window that reaches the lap's end re-runs the lap from the start.  The best attempt
    (within the limits, else the one that stays on the track longest) is returned.
    With ``speed_feedback`` the NLP starts at this very lap (zero pedal offsets);
    otherwise the PID pedal is fitted on the control grid and replayed open loop.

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
    sims: dict[int, object] = {}

    def simulate(x, pn, pd, k0):
        """States after steps k0..K-1 from state ``x`` at node k0."""
        n = K - k0
        if n not in sims:
            sims[n] = step_pid.mapaccum(n)
        return np.asarray(sims[n](x, pn[:, k0:], pd[:, k0:], inp.h[k0:]))

    pd_line = inp.pd_numeric(np.zeros(inp.n_controls), inp.eps_initial)
    s_nodes = inp.nodes
    L = float(s_nodes[-1])
    factor = np.ones_like(s_nodes) if factor is None else np.array(factor, float)
    best = None

    def first_off(X):
        n = X[IDX["n"]]
        bad = ~np.isfinite(X).all(axis=0)
        with np.errstate(invalid="ignore"):
            bad |= np.maximum(n - inp.w_left_lim, -n - inp.w_right_lim) > 0.0
        k = np.flatnonzero(bad)
        return None if len(k) == 0 else int(k[0])

    def flying_start(X):
        x = X[:, -1].copy()
        x[IDX["t"]] = 0.0
        x[-1] = 0.0
        return x

    X, x_fly, k0 = None, None, 0
    trouble = None    # (s [m], factor there, spun) of the last attempt's first point off the track
    for _ in range(max(st.guess_attempts, 1)):
        pn = inp.pn_scaled_reference(factor)
        if x_fly is None or X is None or k0 == 0:
            if x_fly is None:    # a first pass from the static state gives the flying start
                x1 = start_on_line(model, inp, float(factor[0]))
                X1 = simulate(x1, pn, pd_line, 0)
                x_fly = flying_start(X1) if np.all(np.isfinite(X1[:, -1])) else x1
            X = simulate(x_fly, pn, pd_line, 0)
        else:                    # only the part from the lowered window on changes
            x_k0 = X[:, k0 - 1]
            X = np.column_stack([X[:, :k0], simulate(x_k0, pn, pd_line, k0)])
        k_off = first_off(X)
        off = None if k_off is None else float(s_nodes[k_off + 1])
        lap_ok = bool(np.all(np.isfinite(X)))
        if off is not None:
            trouble = (off, float(factor[k_off + 1]), not lap_ok)
        if st.speed_feedback:
            score = (0, 0.0) if off is None else (1, -off)
            if lap_ok and (best is None or score < best[0]):
                best = (score, np.zeros(inp.n_controls), x_fly.copy(), float(X[IDX["t"], -1]), factor.copy())
            if off is None:
                break
        elif off is None:       # the PID lap is clean: replay its fitted pedal open loop
            x0 = x_fly[:model.n_states].copy()
            u0 = inp.controls_from_history(loop, X, loop.speed_driver, factor)
            X_ol = np.asarray(step.mapaccum(K)(x0, inp.pn, inp.pd_numeric(u0, inp.eps_initial), inp.h))
            k_ol = first_off(X_ol)
            score = (0, 0.0) if k_ol is None else (1, -float(s_nodes[k_ol + 1]))
            if best is None or score < best[0]:
                best = (score, u0, x0, float(X[IDX["t"], -1]), factor.copy())
            if k_ol is None:
                break
            off = float(s_nodes[k_ol + 1])
        d = np.mod(off - s_nodes, L)           # distance back from the trouble spot
        window = (d <= 200.0) | (np.mod(s_nodes - off, L) <= 30.0)
        factor = np.where(window, factor * st.guess_backoff, factor)
        idx = np.flatnonzero(window)
        wraps = bool(np.any(s_nodes[idx] > L - 300.0) and np.any(s_nodes[idx] < 300.0)) or idx.min() == 0
        if wraps:
            # the lowered window spans the start line: the flying start changes too
            X, x_fly, k0 = None, None, 0
        else:
            # re-simulate from one node before the window: the step into its first node
            # already sees the lowered factor there (RK4 samples the step's end)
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


def start_on_line(model, inp: LapInputs, factor: float = 1.0) -> np.ndarray:
    """Rolling start at the reference speed, on the initial target line and along it (+ PID state)."""
    x = np.append(static_state(model, float(inp.v_ref_nodes[0] * factor)), 0.0)
    eps0 = float(inp.eps_initial[0]) if len(inp.eps_initial) else 0.0
    x[IDX["n"]] = inp.pn[6, 0] + inp.pn[7, 0] * eps0          # n_mcp + eps dn at s = 0
    x[IDX["xi"]] = np.arctan(inp.pn[8, 0] + inp.pn[9, 0] * eps0)
    return x


def corner_windows(s: np.ndarray, v: np.ndarray, length: float, *, prominence: float = 1.0,
                   before: float = 30.0, after: float = 100.0) -> list[tuple[int, int]]:
    """Node ranges ``[k0, k1)`` of the corners of a reference speed profile.

    A corner is a local minimum of ``v`` with at least ``prominence`` [m/s]; its
    window runs from ``before`` [m] ahead of the preceding local maximum (the braking
    point) to ``after`` [m] past the minimum (the apex, and the exit where a car on
    the throttle runs wide), and never into the previous
    window.  Windows are in lap order; the lap is not wrapped (a corner across the
    start line is left to :func:`backoff_guess`).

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
        s_brake = s[before_max[-1]] if len(before_max) else max(s[k] - 300.0, 0.0)
        k0 = max(int(np.searchsorted(s, s_brake - before)), prev_end)
        k1 = min(int(np.searchsorted(s, s[k] + after)), len(s) - 1)
        if k1 - k0 < 2:
            continue
        out.append((k0, k1))
        prev_end = k1
    return out


def corner_search(loop, inp: LapInputs, step_pid, st, x_fly: np.ndarray, *, f_low: float = 0.7,
                  f_high: float = 1.0, bisections: int = 5, settle: float = 150.0) -> np.ndarray:
    """Per-corner factors on the reference speed: the highest at which the PID car stays on track.

    Corners (:func:`corner_windows`) are taken in lap order.  For each, the stretch
    from its window start to ``settle`` [m] past its window (or to the next window's
    start, whichever is nearer) is simulated from the state the previous corners left;
    the factor is ``f_high`` if that stretch is clean, else the largest clean one
    found by ``bisections`` halvings down to ``f_low``.

    Returns
    -------
    factor : array (K+1,)
        Factor on the reference speed at the nodes (1 outside the windows).
    """
    K = inp.n_steps
    s = inp.nodes
    windows = corner_windows(s, inp.v_ref_nodes, float(s[-1]))
    factor = np.ones_like(s)
    pd_line = inp.pd_numeric(np.zeros(inp.n_controls), inp.eps_initial)
    sims: dict[int, object] = {}

    def run(x, k0, k1, fac):
        n = k1 - k0
        if n not in sims:
            sims[n] = step_pid.mapaccum(n)
        pn = inp.pn_scaled_reference(fac)
        X = np.asarray(sims[n](x, pn[:, k0:k1], pd_line[:, k0:k1], inp.h[k0:k1]))
        nn = X[IDX["n"]]
        with np.errstate(invalid="ignore"):
            off = np.maximum(nn - inp.w_left_lim[k0:k1], -nn - inp.w_right_lim[k0:k1])
        clean = bool(np.all(np.isfinite(X)) and np.all(off <= -0.05))
        return X, clean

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
            Xs, _ = run(x, k_at, k0, factor)
            if not np.all(np.isfinite(Xs)):
                break
            x, k_at = Xs[:, -1], k0

        def trial(f, x=x, k0=k0, k1=k1, k_end=k_end):
            fac = factor.copy()
            fac[k0 + 1:k1 + 1] = f      # node k0 keeps its factor: the steps before are done
            return run(x, k0, k_end, fac)

        Xh, ok = trial(f_high)
        if ok:
            best_f, best_X = f_high, Xh
        else:
            lo, hi, best_f, best_X = f_low, f_high, None, None
            for _ in range(bisections):
                mid = 0.5 * (lo + hi)
                Xm, ok = trial(mid)
                if ok:
                    lo, best_f, best_X = mid, mid, Xm
                else:
                    hi = mid
            if best_f is None:            # not even f_low: leave it to the back-off check
                best_f, best_X = f_low, trial(f_low)[0]
        factor[k0 + 1:k1 + 1] = best_f
        x, k_at = best_X[:, k1 - k0], k1 + 1
        if not np.all(np.isfinite(x)):
            break
    return factor


def initial_guess(loop, inp: LapInputs, step_pid, step, st):
    """The MLOA's initial guess (module docstring): corner search, then the back-off check.

    Returns ``(u0, x0, t_pid, factor)`` as :func:`backoff_guess`.
    """
    factor = corner_search(loop, inp, step_pid, st, start_on_line(loop.model, inp))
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
    sim = step_pid.mapaccum(inp.n_steps)
    x_base = warm.get("x0")
    x_line = start_on_line(loop.model, inp, float(factor[0]))
    if x_base is not None and np.shape(x_base) == np.shape(x_line):
        # the base lap's own flying start (the same state layout: a set-up of the same car);
        # its controls were optimised from it
        x0 = np.array(x_base, float)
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
