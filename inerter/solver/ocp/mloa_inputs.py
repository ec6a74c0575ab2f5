"""Distance-sampled inputs of the MLOA lap: track, road, target lines, driver preview, controls.

:func:`build_inputs` samples everything the RK4 steps need at the start,
middle and end of each step (numeric part), and holds the linear maps from the
decision vector (control points, section weights) to the per-step decision
inputs (symbolic part).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy import sparse
from scipy.sparse import linalg as sparse_linalg

from inerter.errors import InputError
from inerter.model.vehicle.driver import curvature_speed, preview_geometry
from inerter.model.vehicle.dynamics import IDX, stability_step
from inerter.solver.ocp import mloa_grid as grid
from inerter.solver.ocp.mloa_sim import N_BASE, N_PER_PREVIEW


def _to_casadi(M) -> ca.DM:
    """A scipy sparse matrix as a sparse casadi DM."""
    C = sparse.csc_matrix(M)
    C.sort_indices()
    sp = ca.Sparsity(C.shape[0], C.shape[1], C.indptr.tolist(), C.indices.tolist())
    return ca.DM(sp, C.data.tolist())


def _periodic(s_data: np.ndarray, values: np.ndarray, length: float):
    s_ext = np.concatenate([s_data, [length]])
    v_ext = np.concatenate([values, values[:1]])

    def f(q):
        return np.interp(np.mod(q, length), s_ext, v_ext)
    return f


def periodic_spline(s_data: np.ndarray, values: np.ndarray, length: float):
    """A periodic C2 cubic spline through a closed line's offsets.

    Level 1 gives the lines' offsets on a planning grid (5 m); a linear interpolation
    has slope jumps at every grid point, i.e. curvature spikes of the driven path (on the
    Bahrain-like track the path built from it had |kappa| up to 0.28 1/m against 0.036 1/m
    of the planned line, and its QSS lap was 35 % slower).
    """
    from scipy.interpolate import CubicSpline
    s_ext = np.concatenate([s_data, [length]])
    v_ext = np.concatenate([values, values[:1]])
    cs = CubicSpline(s_ext, v_ext, bc_type="periodic")

    def f(q):
        return cs(np.mod(q, length))
    return f


def _road_function(road):
    if road is None:
        return lambda s: np.zeros_like(np.asarray(s, float))
    if hasattr(road, "elevation") and hasattr(road, "z"):   # RoadProfile: the axle's mean (no roll)
        lines = list(road.z)
        return lambda s: np.mean([road.elevation(ln, s) for ln in lines], axis=0)
    if hasattr(road, "height"):
        return road.height
    if callable(road):
        return road
    raise InputError(f"road of type {type(road).__name__}", field="road",
                     expected="None, a RoadProfile, a callable height(s) or an object with height(s)")


def _enveloped(road_f, length: float, contact: float, spacing: float = 0.01):
    """The road as the tyre feels it: a moving average over the contact length (periodic).

    A tyre envelops unevenness shorter than its contact patch; the average also removes the
    wavelengths the RK4 steps could not resolve (they would alias into the ride band).
    """
    s = np.arange(0.0, length, spacing)
    z = np.asarray(road_f(s), float)
    k = max(int(round(contact / spacing)), 1)
    if k > 1:
        ext = np.concatenate([z[-k:], z, z[:k]])
        c = np.cumsum(np.concatenate([[0.0], ext]))
        z = ((c[k:] - c[:-k]) / k)[k // 2:k // 2 + len(z)]
    return _periodic(s, z, length)


def line_curvature(track, n_of_s, ds: float = 1.0, smooth: float = 10.0) -> tuple[np.ndarray, np.ndarray]:
    """Curvature [1/m] of the path at lateral offset ``n(s)``, on a ``ds`` grid (smoothed)."""
    s = np.arange(0.0, track.length, ds)
    x, y = track.offset_point(s, n_of_s(s))
    k = max(int(round(smooth / ds)), 1)
    xe, ye = np.concatenate([x[-k:], x, x[:k]]), np.concatenate([y[-k:], y, y[:k]])
    dx, dy = np.gradient(xe), np.gradient(ye)
    ddx, ddy = np.gradient(dx), np.gradient(dy)
    kap = (dx * ddy - dy * ddx) / np.maximum((dx * dx + dy * dy) ** 1.5, 1e-12)
    ker = np.ones(2 * k + 1) / (2 * k + 1)
    kap = np.convolve(kap, ker, mode="same")[k:-k]
    return s, kap


def limited_speed(s: np.ndarray, v: np.ndarray, acc: float, length: float) -> np.ndarray:
    """Forward/backward pass bounding dV/ds by ``acc / V`` on a closed lap (two laps for periodicity)."""
    v2 = np.concatenate([v, v])
    ds = np.diff(np.concatenate([s, s + length]))
    out = v2.copy()
    for i in range(1, len(out)):          # acceleration
        out[i] = min(out[i], np.sqrt(out[i - 1] ** 2 + 2 * acc * ds[i - 1]))
    for i in range(len(out) - 2, -1, -1):  # braking
        out[i] = min(out[i], np.sqrt(out[i + 1] ** 2 + 2 * acc * ds[i]))
    n = len(v)
    return np.minimum(out[:n], out[n:])


def path_stretch(track, s: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """Largest ratio of the car's path to the centreline distance within the track limits.

    The RK4 steps are centreline distances ``h``; a car at lateral offset ``n`` covers
    ``(1 - n kappa) h`` of its own path in that step (eq. 6.23), i.e. a time step of
    ``(1 - n kappa) h / V``.  On the outside of a tight corner this is far from 1 (a 10 m
    radius hairpin with the CoG 6.8 m outside the centreline: 1.65, which took the RK4
    step of the pitch/heave mode past its stability limit on Norisring).  The worst case
    inside the limits is ``1 + max(kappa w_right, -kappa w_left, 0)``.

    Parameters
    ----------
    track : Track
        Centreline curvature ``kappa(s)`` [1/m] and widths ``w_left(s), w_right(s)`` [m].
    s : array
        Centreline distances [m].
    margin : float
        Distance the CoG keeps from each boundary [m] (``track_margin``).

    Returns
    -------
    stretch : array, like ``s``
        ``>= 1`` [-].
    """
    s = np.asarray(s, float)
    kap = np.asarray(track.curvature(s), float)
    wl, wr = (np.maximum(np.asarray(w, float) - margin, 0.0) for w in track.widths(s))
    return 1.0 + np.maximum(np.maximum(kap * wr, -kap * wl), 0.0)


@dataclass
class LapInputs:
    """Everything the RK4 map needs along the lap (see module docstring)."""

    nodes: np.ndarray            # (K+1,) step nodes [m]
    h: np.ndarray                # (K,) steps [m]
    pn: np.ndarray               # (3 n_num, K) numeric inputs
    dec_maps: list               # per sub-point j and decision feature f: (K, p+m) matrices
    n_controls: int
    n_sections: int
    control_s: np.ndarray
    section_bounds: np.ndarray
    eps_initial: np.ndarray
    v_ref_nodes: np.ndarray
    w_left_lim_all: np.ndarray   # (K+1,)
    w_right_lim_all: np.ndarray
    target_map: tuple            # (n_mcp, dn, W) at nodes 1..K
    phi_nodes: np.ndarray        # (K+1, p) control interpolation at the nodes
    track: object

    @property
    def n_steps(self) -> int:
        return len(self.h)

    @property
    def w_left_lim(self) -> np.ndarray:
        return self.w_left_lim_all[1:]

    @property
    def w_right_lim(self) -> np.ndarray:
        return self.w_right_lim_all[1:]

    def pd_numeric(self, u: np.ndarray, eps: np.ndarray) -> np.ndarray:
        """Decision inputs (3 n_dec, K) for control points ``u`` and section weights ``eps``."""
        y = np.concatenate([u, eps])
        return np.vstack([M @ y for M in self.dec_maps])

    def pd_symbolic(self, yu, yeps):
        """Decision inputs as a casadi MX expression of the decision vector."""
        y = ca.vertcat(yu, yeps)
        return ca.vertcat(*[ca.mtimes(_to_casadi(M), y).T for M in self.dec_maps])

    def target_nodes(self, yeps):
        """Target-line offset at nodes 1..K as an expression of the section weights."""
        n_mcp, dn, W = self.target_map
        return ca.DM(n_mcp) + ca.DM(dn) * ca.mtimes(_to_casadi(W), yeps)

    def pn_scaled_reference(self, factor) -> np.ndarray:
        """Numeric inputs with the PID's reference speed times ``factor`` (scalar or per node;
        preview levers unchanged)."""
        pn = self.pn.copy()
        n_num = pn.shape[0] // 3
        f = np.broadcast_to(np.asarray(factor, float), self.nodes.shape)
        sub = (f[:-1], 0.5 * (f[:-1] + f[1:]), f[1:])
        for j in range(3):
            pn[j * n_num + 5] *= sub[j]
            pn[j * n_num + 10] *= sub[j] ** 2      # the reference's rate scales with its square
        return pn

    def controls_from_history(self, loop, X: np.ndarray, speed_driver, factor=1.0) -> np.ndarray:
        """Least-squares control points reproducing the PID run's pedal (the initial guess)."""
        nx = loop.nx
        f = np.broadcast_to(np.asarray(factor, float), self.nodes.shape)
        err = f[1:] * self.v_ref_nodes[1:] - X[IDX["u"]]
        rate = self.pn[10] * f[:-1] ** 2
        u = np.array([float(speed_driver.pedal(e, i, r))
                      for e, i, r in zip(err, X[nx], rate, strict=True)])
        Phi = self.phi_nodes[1:]
        sol = sparse_linalg.lsqr(Phi, u, atol=1e-10, btol=1e-10)[0]
        return np.clip(sol, -1.0, 1.0)

    def extra_histories(self, model, X: np.ndarray, Y: np.ndarray) -> dict:
        """Global pose, aero coefficients and gear along the lap (numpy)."""
        from inerter.solver.ocp.mloa_sim import OUTPUT_NAMES
        n = X[IDX["n"]]
        xg, yg = self.track.offset_point(self.nodes, n)
        out = {"x": xg, "y": yg, "psi": self.track.heading(self.nodes) + X[IDX["xi"]]}
        h_f = Y[OUTPUT_NAMES.index("h_f")]
        h_r = Y[OUTPUT_NAMES.index("h_r")]
        speed = Y[OUTPUT_NAMES.index("speed")]
        parts = model.parts
        if hasattr(parts, "aero_coefficients"):
            cl, bal, cd = parts.aero_coefficients(h_f, h_r)
            out.update(cl_a=np.asarray(cl, float) * np.ones_like(h_f),
                       aero_balance=np.asarray(bal, float) * np.ones_like(h_f),
                       cd_a=np.asarray(cd, float) * np.ones_like(h_f))
        if hasattr(parts, "gear"):
            out["gear"] = np.asarray(parts.gear(speed), float) * np.ones_like(speed)
        out["pitch"] = X[IDX["phi"]]
        return out


def build_inputs(loop, track, st, *, lines=None, v_ref=None, road=None) -> LapInputs:
    """Sample the lap's inputs (see :class:`LapInputs`)."""
    if not getattr(track, "closed", True):
        raise InputError("MLOA needs a closed circuit", field="track", expected="a closed track")
    L = float(track.length)
    model = loop.model
    c = model.chassis
    # racing lines of level 1 (offsets from the centreline)
    if lines is None:
        lines = default_lines(track, st)
    s_l = np.asarray(lines["s"], float)
    n_mcp_f = periodic_spline(s_l, np.asarray(lines["min_curvature"], float), L)
    n_sp_f = periodic_spline(s_l, np.asarray(lines["shortest"], float), L)
    # reference speed: QSS profile, else curvature-limited, eq. (6.39)
    if v_ref is not None:
        s_v, v_v = (np.asarray(a, float) for a in v_ref)
        span = float(s_v[-1])
        if span > 0 and abs(span - L) > 1e-3 * L:
            # a profile over another path's distance (e.g. a QSS along the racing line):
            # mapped proportionally onto the centreline distance
            s_v = s_v * (L / span)
    else:
        s_v, kap = line_curvature(track, n_mcp_f)
        v_v = curvature_speed(kap, st.lateral_acc, st.v_max)
        v_v = limited_speed(s_v, v_v, st.lateral_acc, L)
    v_f = _periodic(s_v, v_v, L)
    v_grid = np.linspace(max(float(v_v.min()), 5.0), max(float(v_v.max()), 6.0), 6)
    ds_stab = np.interp(v_v, v_grid, stability_step(model, v_grid, safety=st.stability_safety))
    # the steps are centreline distances; the car's own path (and time) per step is longer
    # by up to path_stretch where it may run on the outside of a corner
    stretch = path_stretch(track, s_v, st.track_margin)
    nodes = grid.integration_grid(s_v, v_v / stretch, L, st.dt, st.ds_min, st.ds_max,
                                  ds_cap=ds_stab / stretch)
    h = np.diff(nodes)
    K = len(h)
    sub = np.stack([nodes[:-1], nodes[:-1] + 0.5 * h, nodes[1:]])     # (3, K)

    # control grid and sections
    s_fine = np.linspace(0.0, L, max(int(L), 2), endpoint=False)
    ctrl = grid.control_grid(s_fine, v_f(s_fine), track.curvature(s_fine), L,
                             st.spacing_min, st.spacing_max)
    weights, bounds = _section_weights(lines, n_sp_f, n_mcp_f, s_fine, L, st)
    p = len(ctrl)
    m = weights(np.zeros(1)).shape[1]

    steering = loop.steering
    P = len(steering.preview_times)
    road_f = _road_function(road)
    if road is not None:
        road_f = _enveloped(road_f, L, st.contact_length)
    dz = 0.05

    s_kap, k_mcp = line_curvature(track, n_mcp_f)      # the target lines' curvatures [1/m]
    _, k_sp = line_curvature(track, n_sp_f)
    pn_blocks, dec_maps = [], []
    for j in range(3):
        s = sub[j]
        vr = v_f(s)
        lev = steering.levers(vr)
        geo = preview_geometry(track, s, lev)
        gains = steering.gains(lev, c.wheelbase)
        sf, sr = s + c.a, s - c.b
        zf, zr = road_f(sf), road_f(sr)
        dzf = (road_f(sf + dz) - road_f(sf - dz)) / (2 * dz)
        dzr = (road_f(sr + dz) - road_f(sr - dz)) / (2 * dz)
        nm, dn = n_mcp_f(s), n_sp_f(s) - n_mcp_f(s)
        sm = (n_mcp_f(s + 0.5) - n_mcp_f(s - 0.5))
        sd = (n_sp_f(s + 0.5) - n_sp_f(s - 0.5)) - sm
        vrate = vr * (v_f(s + 0.5) - v_f(s - 0.5))        # dV_ref/dt = V dV_ref/ds [m/s^2]
        cols = [track.curvature(s), zf, dzf, zr, dzr, vr, nm, dn, sm, sd, vrate,
                np.interp(np.mod(s, L), s_kap, k_mcp, period=L),
                np.interp(np.mod(s, L), s_kap, k_sp - k_mcp, period=L)]
        for i in range(P):
            si = s + lev[:, i]
            cols += [lev[:, i], geo[:, i, 0], geo[:, i, 1], geo[:, i, 2], geo[:, i, 3], gains[:, i],
                     n_mcp_f(si), n_sp_f(si) - n_mcp_f(si)]
        blk = np.vstack([np.broadcast_to(np.asarray(col, float), (K,)) for col in cols])
        assert blk.shape[0] == N_BASE + N_PER_PREVIEW * P
        pn_blocks.append(blk)
        # decision maps: u(s), eps(s), eps(s + L_i)
        Phi = grid.interpolation_matrix(ctrl, s, L)
        zu, ze = sparse.csr_matrix((K, p)), sparse.csr_matrix((K, m))
        dec_maps.append(sparse.hstack([Phi, ze], format="csr"))
        dec_maps.append(sparse.hstack([zu, sparse.csr_matrix(weights(s))],
                                      format="csr"))
        for i in range(P):
            Wi = sparse.csr_matrix(weights(s + lev[:, i]))
            dec_maps.append(sparse.hstack([zu, Wi], format="csr"))
    pn = np.vstack(pn_blocks)

    wl, wr = track.widths(nodes)
    Wn = sparse.csr_matrix(weights(nodes[1:]))
    target = (n_mcp_f(nodes[1:]), n_sp_f(nodes[1:]) - n_mcp_f(nodes[1:]), Wn)
    return LapInputs(nodes=nodes, h=h, pn=pn, dec_maps=dec_maps, n_controls=p, n_sections=m,
                     control_s=ctrl, section_bounds=np.asarray(bounds),
                     eps_initial=np.full(m, st.eps_initial),
                     v_ref_nodes=v_f(nodes), w_left_lim_all=wl - st.track_margin,
                     w_right_lim_all=wr - st.track_margin, target_map=target,
                     phi_nodes=grid.interpolation_matrix(ctrl, nodes, L), track=track)


def mcp_path(track, lines: dict):
    """The level-1 minimum-curvature line as a track of its own (``track.follow`` of its C2 spline)."""
    n_mcp = periodic_spline(np.asarray(lines["s"], float), np.asarray(lines["min_curvature"], float),
                            float(track.length))
    return track.follow(n_mcp(np.asarray(track.s, float)))


def qss_reference(car, track, lines: dict) -> tuple[np.ndarray, np.ndarray]:
    """The QSS speed profile on the minimum-curvature line, over the *centreline* distance.

    The QSS solver drives the line as a track of its own (its distance runs along the
    line); the speeds are mapped back through the line points' cumulative chord length.

    Returns
    -------
    (s, v) : arrays [m], [m/s]
    """
    from inerter.solver.ocp.qss import solve_qss
    L = float(track.length)
    n_mcp = periodic_spline(np.asarray(lines["s"], float), np.asarray(lines["min_curvature"], float), L)
    s_c = np.asarray(track.s, float)
    line = mcp_path(track, lines)
    res = solve_qss(car, line)
    x, y = track.offset_point(s_c, n_mcp(s_c))
    chord = np.hypot(np.diff(np.append(x, x[0])), np.diff(np.append(y, y[0])))
    s_line = np.concatenate([[0.0], np.cumsum(chord)])[:-1] * (float(line.length) / chord.sum())
    v = np.interp(s_line, np.asarray(res["s"], float), np.asarray(res["v"], float))
    return s_c, v


def _section_weights(lines: dict, n_sp_f, n_mcp_f, s_fine, L: float, st):
    """``weights(s) -> (len(s), m)`` and section bounds, from level 1 or from the lines' crossings."""
    if "sections" in lines:     # level 1's own sections (may span the start line)
        from inerter.solver.ocp.line import section_weights
        secs = np.asarray(lines["sections"], float).reshape(-1, 2)
        return (lambda s: section_weights(secs, s, L, True, st.section_transition)), secs[:, 0]
    bounds = grid.crossing_sections(n_sp_f(s_fine), n_mcp_f(s_fine), s_fine, L, st.section_min)
    ramp = min(st.section_transition, 0.25 * st.section_min)
    return (lambda s: grid.section_weights(bounds, s, L, ramp)), bounds[:-1]


def default_lines(track, st) -> dict:
    """MLOA level 1 (shortest and minimum-curvature lines, :mod:`.line`), kept
    ``track_margin + line_clearance`` from the boundaries so the closed-loop car has room
    for its tracking error inside the track-limit constraint."""
    try:
        from inerter.solver.ocp import line as _line  # the track developer's module
    except ImportError:  # pragma: no cover - the module ships with the package
        _line = None
    if _line is not None and hasattr(_line, "level1_lines"):
        return _line.level1_lines(track, half_width=st.track_margin + st.line_clearance,
                                  transition=st.section_transition)
    s = np.asarray(track.s, float)
    return {"s": s, "shortest": np.zeros_like(s), "min_curvature": np.zeros_like(s)}
