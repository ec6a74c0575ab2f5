"""QSS with ride-dynamics grip ("qss-ride"): a quasi-steady lap that sees dampers and inerters.

On a rough road the tyre loads and ride heights fluctuate about their quasi-static values.  With
the car's linear half-car ride model (:func:`inerter.objectives.model.ride_frfs`: axle contact-
patch loads and ride heights per unit front / rear road input) and the road's displacement PSD,
the standard deviations at speed V follow from the wheelbase-correlated spectral integral
(:func:`inerter.objectives.road.correlated_rms`, the spectral form of the thesis's RMS objectives,
eq. 7.4-7.13)::

    sigma^2(V) = integral |H_F(f) + H_R(f) exp(-j 2 pi f l / V)|^2 G_t(f, V) df,
    G_t(f, V) = G_d(f / V) / V                                         (eq. 4.10-4.11)

The expected tyre potential of a wheel with quasi-static load Fz is then (Gauss-Hermite
quadrature over a Gaussian load fluctuation of the axle, shared equally by its two wheels)::

    E[F_max] = 1/sqrt(pi) sum_i w_i F_max(max(Fz + sqrt(2) sigma_wheel x_i, 0))

(a wheel that would carry a negative load has lifted off and gives no force), and the expected
aero forces are the 2-D Gauss-Hermite expectation of ``aero.forces(v, h_f + dh_f, h_r + dh_r)``
over the correlated ride-height fluctuations.  These replace the tyre potentials and aero forces
of the g-g-V envelope (:func:`inerter.model.vehicle.envelope.compute_ggv`'s ``grip`` hook) and
the normal QSS passes run on it (:func:`inerter.solver.ocp.qss.speed_profile`).

The road PSD is measured on the lap's road profile (:class:`inerter.track.road.RoadProfile`, from
the lts config's ``road:`` section): the periodogram of its main line, averaged in logarithmic
bins (a synthesised profile's periodogram is exactly its PSD; a measured one is smoothed).
"""

from __future__ import annotations

import dataclasses
import functools
import time

import numpy as np

from inerter.errors import AnalysisError, InputError

#: sigma histories written into the lap result
SIGMA_KEYS = ("cpl_front", "cpl_rear", "rh_front", "rh_rear")


# -- kernels -----------------------------------------------------------------------------------
@functools.cache
def _hermgauss(n: int):
    """Gauss-Hermite nodes and weights normalised to the standard normal: E[g(Z)] = sum w g(x)."""
    x, w = np.polynomial.hermite.hermgauss(n)
    return np.sqrt(2.0) * x, w / np.sqrt(np.pi)


def road_spatial_psd(profile, bins_per_decade: int = 12):
    """Spatial displacement PSD of a road profile's main line, log-bin averaged.

    Parameters
    ----------
    profile : RoadProfile
        Periodic elevation samples (uniform grid over its length) [m].
    bins_per_decade : int
        Logarithmic bins per decade of spatial frequency.

    Returns
    -------
    omega : ndarray (nb,)
        Bin centres (geometric) [cycle/m].
    g : ndarray (nb,)
        Mean one-sided PSD in each bin [m^3] (eq. 4.8's G(Omega) for a power-law road).
    """
    z = np.asarray(profile.z[profile.main_line], float)
    m = z.size
    d_omega = 1.0 / float(profile.length)
    spec = np.fft.rfft(z - z.mean())
    g = 2.0 * np.abs(spec[1:]) ** 2 / (m * m * d_omega)  # inverse of the ISO 8608 Annex F synthesis
    if m % 2 == 0:
        g[-1] *= 0.5  # the Nyquist bin is one-sided already
    omega = np.arange(1, g.size + 1) * d_omega
    keep = g > 0
    if not keep.any():
        return np.array([omega[0], omega[-1]]), np.zeros(2)
    om = omega[keep]
    k0 = np.floor(np.log10(om[0]) * bins_per_decade)
    k1 = np.ceil(np.log10(om[-1]) * bins_per_decade) + 1
    edges = 10.0 ** (np.arange(k0, k1 + 1) / bins_per_decade)
    band = (omega >= om[0]) & (omega <= om[-1])  # zeros inside the band count, outside they do not
    idx = np.searchsorted(edges, omega[band], side="right") - 1
    ob, gb = omega[band], g[band]
    centres, means = [], []
    for b in np.unique(idx):
        sel = idx == b
        centres.append(float(np.exp(np.mean(np.log(ob[sel])))))
        means.append(float(np.mean(gb[sel])))
    return np.array(centres), np.array(means)


def temporal_psd(f, speed, omega, g):
    """Temporal PSD G_t(f) [m^2/Hz] at ``speed`` [m/s] from a binned spatial PSD, eq. (4.10)-(4.11).

    ``G_t(f) = G_d(f / V) / V``, log-log interpolated inside the measured band, zero outside.
    ``speed`` may be an array (nv, 1) against ``f`` (n_f,).
    """
    n = np.asarray(f, float) / np.asarray(speed, float)  # spatial frequency [cycle/m]
    pos = g > 0
    if pos.sum() < 2:
        return np.zeros(np.broadcast(n, np.asarray(speed)).shape)
    lg = np.interp(np.log(n), np.log(omega[pos]), np.log(g[pos]))
    inside = (n >= omega[pos][0]) & (n <= omega[pos][-1])
    return np.where(inside, np.exp(lg), 0.0) / np.asarray(speed, float)


def ride_sigmas(frf: dict, f, speeds, omega, g, wheelbase: float) -> dict:
    """Standard deviations of the axle loads [N] and ride heights [m] and the ride-height
    correlation [-] at each speed (eq. 7.4-7.13 generalised to the road spectrum).

    Parameters
    ----------
    frf : dict
        :func:`inerter.objectives.model.ride_frfs` of one car on the grid ``f``.
    f : ndarray (n_f,)
        Frequency grid [Hz].
    speeds : ndarray (nv,)
        Speeds [m/s], > 0.
    omega, g : ndarray
        Binned spatial PSD (:func:`road_spatial_psd`) [cycle/m], [m^3].
    wheelbase : float
        Front-to-rear input delay distance [m].

    Returns
    -------
    dict of ndarray (nv,)
        ``cpl_front, cpl_rear, rh_front, rh_rear`` (sigmas) and ``rho_rh`` (correlation).
    """
    from inerter.objectives.road import correlated_rms

    v = np.asarray(speeds, float)[:, None]
    psd = temporal_psd(f, v, omega, g)
    tau = wheelbase / v
    out = {k: correlated_rms(*frf[k], f, psd, tau) for k in SIGMA_KEYS}
    hf, hr = frf["rh_front"], frf["rh_rear"]
    s_sum = correlated_rms(hf[0] + hr[0], hf[1] + hr[1], f, psd, tau)
    cov = 0.5 * (s_sum**2 - out["rh_front"] ** 2 - out["rh_rear"] ** 2)
    den = out["rh_front"] * out["rh_rear"]
    out["rho_rh"] = np.clip(np.divide(cov, den, out=np.zeros_like(cov), where=den > 0), -1.0, 1.0)
    return out


#: the standard-normal tail beyond this many sigmas is ignored (mass 1e-9)
Z_TAIL = 6.0


@functools.cache
def _leggauss(n: int):
    return np.polynomial.legendre.leggauss(n)


def clipped_expectation(fn, fz, sigma, nodes: int = 4, tail_nodes: int = 16):
    """E[fn(max(Fz + dFz, 0))] over dFz ~ N(0, sigma^2) for a smooth ``fn(load) -> tuple of arrays``
    with ``fn(0) = 0`` (a wheel in the air carries and transmits nothing).

    The clip puts a kink into the integrand, where Gauss-Hermite converges slowly and erratically
    (measured on a lap: 4 / 8 / 16 / 32 points gave 128.11 / 127.85 / 127.82 / 127.87 s), so the
    expectation is split::

        E = sum_i w_i fn(Fz + sigma z_i)  -  integral_{-6}^{z_0} fn(Fz + sigma z) phi(z) dz,
        z_0 = -Fz / sigma

    the first term Gauss-Hermite on the smooth formula (``nodes`` points, exact for a polynomial
    of degree 2 nodes - 1 in the load), the second the lift-off part, Gauss-Legendre with
    ``tail_nodes`` points on [-6, z_0] (only where z_0 > -6; the normal's mass below -6 is 1e-9).
    ``fn`` must accept negative loads (the registered tyres' potentials are polynomials).
    """
    z, wn = _hermgauss(nodes)
    fz, sigma = np.broadcast_arrays(np.asarray(fz, float), np.asarray(sigma, float))
    out = [np.array(np.asarray(q) @ wn) for q in fn(fz[..., None] + sigma[..., None] * z)]
    with np.errstate(divide="ignore", invalid="ignore"):
        z0 = np.where(sigma > 0, -fz / np.where(sigma > 0, sigma, 1.0), -np.inf)
    lift = z0 > -Z_TAIL
    if lift.any():
        x, w = _leggauss(tail_nodes)
        hi = np.minimum(z0[lift], Z_TAIL)[..., None]
        zt = -Z_TAIL + (hi + Z_TAIL) * 0.5 * (x + 1.0)
        wt = w * 0.5 * (hi + Z_TAIL) * np.exp(-0.5 * zt * zt) / np.sqrt(2.0 * np.pi)
        tail = fn(fz[lift][..., None] + sigma[lift][..., None] * zt)
        for o, q in zip(out, tail, strict=True):
            o[lift] -= (np.asarray(q) * wt).sum(-1)
    return tuple(out)


def expected_potentials(tyre, fz, sigma, nodes: int = 4, tail_nodes: int = 16):
    """Expected pure-slip potentials [N] of a wheel with a Gaussian load fluctuation and lift-off.

    The contact load is ``L+ = max(Fz + dFz, 0)``, dFz ~ N(0, sigma^2): a load that would go
    negative is a wheel in the air (no force).  The time mean of a wheel's contact force is its
    quasi-static load (momentum balance), while E[L+] > Fz once lift-off is possible, so the
    distribution is scaled to that mean::

        E[F_max] = Fz E[F_max(L+)] / E[L+]

    (the plain clip would add about 0.4 sigma of load out of nothing to a wheel near lift-off: on
    a hairpin it raised the lateral limit of a rough road above the smooth one's).  A tyre
    without load sensitivity (F = mu Fz) keeps its potential; mu(Fz) falling with the load loses
    the load variance: E[F] = F(Fz) - |dmu/dFz| sigma^2 without lift-off.

    Parameters
    ----------
    tyre : LapTyre
        Its ``peak_forces(fz) -> (Fx_max, Fy_max)`` [N].
    fz : array_like
        Quasi-static wheel load [N], > 0.
    sigma : array_like
        Standard deviation of the wheel's load fluctuation [N] (broadcast with ``fz``).
    nodes, tail_nodes : int
        Quadrature points (:func:`clipped_expectation`).

    Returns
    -------
    fx, fy : ndarray
        Expected potentials [N], the shape of ``fz`` and ``sigma`` broadcast.
    """
    fx, fy, load = clipped_expectation(
        lambda L: (*tyre.peak_forces(L), L), fz, sigma, nodes, tail_nodes
    )
    scale = np.asarray(fz, float) / load
    return fx * scale, fy * scale


def expected_aero_forces(aero, v, hf, hr, sigma_f, sigma_r, rho, nodes: int = 2):
    """E[aero.forces(v, hf + dhf, hr + dhr)] [N] over correlated Gaussian ride-height fluctuations.

    ``sigma_f``, ``sigma_r`` [m] and the correlation ``rho`` [-] broadcast with ``v``, ``hf``,
    ``hr``; tensor Gauss-Hermite, exact for a map polynomial of degree 2 nodes - 1 in each
    height (C_L x balance of two quadratic fits is quartic: 3 nodes are exact, the default 2
    changed the demo lap by 0.2 ms).  The fluctuating heights are not floored (a floor inside
    the expectation would put a kink under the nodes); the map is evaluated on its smooth
    extension (the mean heights are floored by the caller, as in ``aero_state``).
    """
    z, w = _hermgauss(nodes)
    zi, zj = np.meshgrid(z, z, indexing="ij")
    zi, zj, wn = zi.ravel(), zj.ravel(), np.outer(w, w).ravel()
    v, hf, hr, sf, sr, rho = (np.asarray(a, float)[..., None] for a in (v, hf, hr, sigma_f, sigma_r, rho))
    dhf = sf * zi
    dhr = sr * (rho * zi + np.sqrt(np.maximum(1.0 - rho * rho, 0.0)) * zj)
    df, dr, drag = aero.forces(v, hf + dhf, hr + dhr)
    return tuple(np.broadcast_to(q, dhf.shape) @ wn for q in (df, dr, drag))


# -- the envelope's grip provider ------------------------------------------------------------
@dataclasses.dataclass
class RideGrip:
    """Grip and aero provider for :func:`compute_ggv` from sigma tables on a speed grid.

    Attributes
    ----------
    v : ndarray (nv,)
        Speeds [m/s] of the tables (increasing).
    sigma : dict
        :func:`ride_sigmas` output on ``v``.
    tyre_nodes, aero_nodes : int
        Gauss-Hermite points (load; per ride height).
    """

    v: np.ndarray
    sigma: dict
    tyre_nodes: int = 4
    aero_nodes: int = 2

    def _at(self, key, v):
        return np.interp(v, self.v, self.sigma[key])

    def peak_forces(self, axle, tyre, fz, v):
        # the axle's load fluctuation is shared by its two wheels (same road both sides)
        return expected_potentials(tyre, fz, 0.5 * self._at(f"cpl_{axle}", v), self.tyre_nodes)

    def aero_state(self, car, v, ax=0.0, iterations: int = 6):
        """:func:`inerter.model.vehicle.loads.aero_state` with the expected aero forces.

        The last few results are kept (the envelope's lateral bisection asks for the same state
        every step)."""
        v_arr, ax_arr = np.asarray(v, float), np.asarray(ax, float)
        key = (id(car), iterations, v_arr.shape, v_arr.tobytes(), ax_arr.shape, ax_arr.tobytes())
        cache = self.__dict__.setdefault("_aero_cache", {})
        if key not in cache:
            if len(cache) > 8:
                cache.clear()
            cache[key] = self._aero_state(car, v, ax, iterations)
        return cache[key]

    def _aero_state(self, car, v, ax, iterations):
        # The roughness correction dF = E[F(h + dh)] - F(h) is second order in the sigmas and
        # varies slowly with the mean heights: it is evaluated at the plain state's heights and
        # added to its forces; the heights take the correction's load change over the heave rates
        # (the map's change over that fraction of a millimetre is third order and left out).
        from inerter.model.vehicle import ops
        from inerter.model.vehicle.loads import aero_state

        plain = aero_state(car, v, ax, iterations)
        rh = car.ride_height
        if rh is None or not car.aero.depends_on_ride_height:
            return plain  # no ride-height dependence: nothing to average
        sf, sr, rho = self._at("rh_front", v), self._at("rh_rear", v), self._at("rho_rh", v)
        hf, hr = plain["h_front"], plain["h_rear"]
        mean = expected_aero_forces(car.aero, v, hf, hr, sf, sr, rho, self.aero_nodes)
        base = car.aero.forces(v, hf, hr)
        corr = [m - b for m, b in zip(mean, base, strict=True)]
        df, dr, drag = (p + c for p, c in zip((plain["down_front"], plain["down_rear"], plain["drag"]), corr,
                                              strict=True))
        hf = ops.fmax(hf - corr[0] / rh.heave_rate_front, 0.0)
        hr = ops.fmax(hr - corr[1] / rh.heave_rate_rear, 0.0)
        return {"down_front": df, "down_rear": dr, "drag": drag, "h_front": hf, "h_rear": hr}


def ride_grip(ride, road, v_max: float, *, f_min=0.2, f_max=60.0, n_f=400, dv=2.0, **kw) -> RideGrip:
    """The :class:`RideGrip` of a ride parameter set on a road profile (FRFs computed once).

    ``f_min``, ``f_max`` [Hz], ``n_f``: log frequency grid of the FRFs; ``dv`` [m/s]: step of
    the sigma tables from 1 m/s to ``v_max``.
    """
    from inerter.objectives.model import ride_frfs

    f = np.geomspace(f_min, f_max, n_f)
    frf = ride_frfs(ride, 2 * np.pi * f)
    v = np.arange(1.0, v_max + dv, dv)
    omega, g = road_spatial_psd(road)
    wb = float(np.mean(ride.a) + np.mean(ride.b))
    return RideGrip(v, ride_sigmas(frf, f, v, omega, g, wb), **kw)


# -- the lap ---------------------------------------------------------------------------------
def solve_qss_ride(car, line, grip: RideGrip | None, options=None) -> dict:
    """QSS lap (:func:`inerter.solver.ocp.qss.solve_qss`'s passes) on the envelope with ``grip``.

    ``grip=None`` is the plain QSS envelope.  Returns the dict of ``solve_qss`` plus
    ``sigma`` (the tables interpolated at the lap's speeds) and the grip factors.
    """
    from inerter.model.vehicle.envelope import compute_ggv
    from inerter.solver.ocp import qss

    t0 = time.perf_counter()
    opt = options or qss.QSSOptions()
    s, kappa, ds, is_closed, length = qss._line_arrays(line, None)
    if opt.curvature_filter > 0:
        kappa = qss.filter_curvature(kappa, float(np.median(ds)), opt.curvature_filter, is_closed)
    env = qss.envelope_options(opt)
    ggv = compute_ggv(car, grip=grip, **env)
    kw = dict(
        closed=is_closed, corner_margin=opt.corner_margin, v_start=opt.v_start,
        backward_iterations=opt.backward_iterations,
    )
    prof = qss.speed_profile(ggv, kappa, ds, **kw)
    boost_used = 0.0
    if opt.boost:
        if car.electric is None:
            raise InputError("boost requested but the car has no powertrain.electric section", field="boost")
        ggv_b = compute_ggv(car, extra_drive=qss._boost_force(car), grip=grip, **env)
        prof, boost_used = qss._boost_iterations(car, ggv, ggv_b, kappa, ds, prof, kw)
    v = prof["v"]
    if not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise AnalysisError("qss-ride speed profile is not positive and finite")
    t = qss.lap_time_of(v, ds if is_closed else ds[: len(v) - 1])
    return {
        "method": "qss-ride",
        "converged": True,
        "lap_time_s": float(t[-1]),
        "solve_time_s": time.perf_counter() - t0,
        "s": np.append(s, length) if is_closed else s,
        "t": t,
        "v": v,
        "kappa": np.append(kappa, kappa[0]) if is_closed else kappa,
        "v_corner": np.append(prof["v_corner"], prof["v_corner"][0]) if is_closed else prof["v_corner"],
        "limit": prof["limit"],
        "ds": ds,
        "closed": is_closed,
        "ggv": ggv,
        "boost_energy_J": boost_used,
    }


def ride_histories(car, grip: RideGrip | None, v, fz) -> dict:
    """Sigma histories [N, m] and per-axle grip factors E[F_y,max]/F_y,max(Fz) [-] at speeds ``v``.

    ``fz`` are the four quasi-static wheel loads (FL, FR, RL, RR) along the lap [N].
    """
    out = {}
    for key in (*SIGMA_KEYS, "rho_rh"):
        out[f"sigma_{key}" if key != "rho_rh" else key] = (
            np.zeros_like(v) if grip is None else grip._at(key, v)
        )
    for axle, tyre, pair in (("front", car.tyre_front, fz[:2]), ("rear", car.tyre_rear, fz[2:])):
        plain = sum(tyre.peak_forces(f)[1] for f in pair)
        mean = plain if grip is None else sum(grip.peak_forces(axle, tyre, f, v)[1] for f in pair)
        out[f"grip_factor_{axle}"] = mean / plain
    return out


@dataclasses.dataclass
class RideOptions:
    """Settings of the ride expectation (the ``qss-ride:`` section, beside the QSS options).

    Attributes
    ----------
    f_min, f_max : float
        FRF frequency band [Hz] (log grid of ``n_f`` points).
    n_f : int
        FRF frequencies.
    dv : float
        Speed step of the sigma tables [m/s].
    tyre_nodes, aero_nodes : int
        Gauss-Hermite points of the load and of each ride-height expectation.
    """

    f_min: float = 0.2
    f_max: float = 60.0
    n_f: int = 400
    dv: float = 2.0
    tyre_nodes: int = 4
    aero_nodes: int = 2

    @classmethod
    def from_node(cls, node) -> RideOptions:
        d = cls()
        o = cls(
            f_min=node.quantity("f_min", "Hz", d.f_min, min=0.0, strict_min=True),
            f_max=node.quantity("f_max", "Hz", d.f_max, min=0.0, strict_min=True, max=1000.0),
            n_f=node.integer("n_f", d.n_f, min=20, max=5000),
            dv=node.quantity("sigma_dv", "m/s", d.dv, min=0.1, max=20.0),
            tyre_nodes=node.integer("tyre_nodes", d.tyre_nodes, min=1, max=80),
            aero_nodes=node.integer("aero_nodes", d.aero_nodes, min=1, max=20),
        )
        if not o.f_min < o.f_max:
            raise node.error("f_max", f"{o.f_max} Hz <= f_min {o.f_min} Hz", expected="f_max > f_min")
        return o


def method_qss_ride(p, result_cls):
    """The ``qss-ride`` lap method: ``LapProblem -> LapResult`` (see :mod:`inerter.solver.ocp.lap`)."""
    from inerter.model.vehicle.ride_link import load_ride, with_ride
    from inerter.solver.ocp.qss import QSSOptions, qss_histories

    node = p.settings
    opt = QSSOptions.from_node(node) if node is not None else QSSOptions()
    ropt = RideOptions.from_node(node) if node is not None else RideOptions()
    if node is not None:
        node.done()
    ride = load_ride(p.ride)
    if ride is None:
        raise InputError(
            "the qss-ride method needs the suspension", field="ride",
            expected="--params FILE or a ride: section in the car config",
        )
    car, info = p.car, {}
    car, heave = with_ride(car, ride)
    if heave is not None:
        info["heave_rates_N_per_m"] = [float(heave[0]), float(heave[1])]
    t0 = time.perf_counter()
    grip = None
    if p.road is not None:
        grip = ride_grip(
            ride, p.road, opt.v_max, f_min=ropt.f_min, f_max=ropt.f_max, n_f=ropt.n_f, dv=ropt.dv,
            tyre_nodes=ropt.tyre_nodes, aero_nodes=ropt.aero_nodes,
        )
    else:
        info["note"] = "no road: section, so no roughness: the plain QSS lap"
    t_frf = time.perf_counter() - t0
    res = solve_qss_ride(car, p.line, grip, opt)
    hist = qss_histories(car, res)
    fz = tuple(hist[k] for k in ("fz_fl", "fz_fr", "fz_rl", "fz_rr"))
    hist.update(ride_histories(car, grip, hist["v"], fz))
    info.update(
        boost_energy_J=res["boost_energy_J"],
        frf_time_s=t_frf,
        sigma_cpl_front_mean_N=float(np.mean(hist["sigma_cpl_front"])),
        sigma_cpl_rear_mean_N=float(np.mean(hist["sigma_cpl_rear"])),
        sigma_rh_front_mean_m=float(np.mean(hist["sigma_rh_front"])),
        sigma_rh_rear_mean_m=float(np.mean(hist["sigma_rh_rear"])),
        grip_factor_front_min=float(np.min(hist["grip_factor_front"])),
        grip_factor_rear_min=float(np.min(hist["grip_factor_rear"])),
    )
    g = res["ggv"]
    return result_cls(
        "qss-ride",
        res["lap_time_s"],
        True,
        res["solve_time_s"] + t_frf,
        np.array([]),
        np.array([]),
        hist,
        ggv=g.tables(),
        info=info,
    )
