"""The g-g-V envelope of a lap car: lateral limit and longitudinal limits on a speed grid.

Computed from the car's own tyres, aero and powertrain with four-wheel steady-state load
transfer (:mod:`.loads`).  Axle-wise friction envelopes are used (a limited-slip differential
shares the drive torque and the brake balance is applied per axle):

* ``ay_max(v)``: largest |a_y| at a_x = 0 with both axles' lateral potentials sufficient
  (F_yf = m a_y l_r/l, F_yr = m a_y l_f/l) and enough longitudinal potential left on the driven
  axle(s) to balance drag and rolling resistance;
* ``ax_acc(v, a_y)``: full-throttle acceleration, the smaller of the traction limit
  ``(F_x,traction - R)/m`` and the power limit ``(F_engine - R)/(e_i m)`` (e_i the rotating-mass
  factor of the gear), with the front axle kept able to corner;
* ``ax_brk(v, a_y)``: largest deceleration (positive) from the axles' remaining potentials with
  the brake bias (or an ideal distribution), the brake-torque limit, drag and rolling resistance.

Loads depend on a_x, so the a_x limits are fixed points: the acceleration by plain iteration on
whole arrays (a contraction: the load transfer changes the potentials by about mu h/l < 1 per unit
a_x), the deceleration as the first failure of its force balance from 0 (its iteration need
not converge).
The tables are indexed by the speed and by the lateral fraction ``a_y / ay_max(v)`` in [0, 1].
"""

from __future__ import annotations

import dataclasses
from bisect import bisect_right

import numpy as np

from inerter.model.vehicle.loads import aero_state, car_rollover_lateral, car_wheel_loads

#: the top of the decelerations searched [m/s^2] (15 g), the search's step from 0 [m/s^2], and
#: the last fixed-point step [m/s^2] below which the iteration has settled
B_CEILING, B_STEP, B_SETTLED = 150.0, 2.0, 1e-4
#: how lateral feasibility is checked while accelerating (see :func:`compute_ggv`)
LATERAL_CHECKS = ("loaded", "static")


@dataclasses.dataclass
class GGV:
    """A g-g-V envelope on a regular speed grid.

    Attributes
    ----------
    v : ndarray (nv,)
        Speed grid [m/s], uniform.
    frac : ndarray (nf,)
        Lateral fractions a_y / ay_max [-] from 0 to 1.
    ay_max : ndarray (nv,)
        Lateral limit [m/s^2].
    ax_acc : ndarray (nv, nf)
        Maximum forward acceleration [m/s^2] (may be negative at top speed).
    ax_brk : ndarray (nv, nf)
        Maximum deceleration [m/s^2] (positive).
    drive_force : ndarray (nv,)
        Full-throttle tractive force of the powertrain at the wheels [N].
    ay_brk : ndarray (nv,) or None
        Lateral limit while braking [m/s^2] (``trail_braking``; >= ``ay_max``), else None.
    brk_min, brk_max : ndarray (nv, ng) or None
        Between ``ay_max`` and ``ay_brk`` (``ay = ay_max + g (ay_brk - ay_max)``, ``g`` uniform in
        [0, 1]): the least and the largest deceleration [m/s^2] at which the car holds ``ay``.
    """

    v: np.ndarray
    frac: np.ndarray
    ay_max: np.ndarray
    ax_acc: np.ndarray
    ax_brk: np.ndarray
    drive_force: np.ndarray
    ay_brk: np.ndarray | None = None
    brk_min: np.ndarray | None = None
    brk_max: np.ndarray | None = None

    def _speed(self, v: float):
        """Grid interval ``i``, fraction ``tv`` and ``ay_max`` at speed ``v`` (clamped to the grid)."""
        v0, dv = self.v[0], self.v[1] - self.v[0]
        x = (min(max(v, v0), self.v[-1]) - v0) / dv
        i = min(int(x), len(self.v) - 2)
        tv = x - i
        return i, tv, self.ay_max[i] * (1 - tv) + self.ay_max[i + 1] * tv

    def _locate(self, ay: float, i: int, tv: float, amax: float):
        f = min(abs(ay) / amax, 1.0) if amax > 0 else 1.0
        j = min(max(bisect_right(self.frac, f) - 1, 0), len(self.frac) - 2)
        tf = (f - self.frac[j]) / (self.frac[j + 1] - self.frac[j])
        return i, tv, j, tf

    @staticmethod
    def _bilin(tab, i, tv, j, tf):
        return (1 - tv) * ((1 - tf) * tab[i, j] + tf * tab[i, j + 1]) + tv * (
            (1 - tf) * tab[i + 1, j] + tf * tab[i + 1, j + 1]
        )

    def _bulge(self, ay: float, i: int, tv: float, amax: float):
        """Table position of ``ay`` between ``ay_max`` and ``ay_brk`` at the speed ``(i, tv)``,
        or None below ``ay_max``."""
        if self.ay_brk is None or abs(ay) <= amax:
            return None
        abrk = self.ay_brk[i] * (1 - tv) + self.ay_brk[i + 1] * tv
        if abrk <= amax * (1 + 1e-9):
            return None
        ng = self.brk_min.shape[1]
        g = min((abs(ay) - amax) / (abrk - amax), 1.0) * (ng - 1)
        j = min(int(g), ng - 2)
        return i, tv, j, g - j

    def accel(self, v: float, ay: float) -> float:
        """Max forward acceleration [m/s^2] at speed ``v`` [m/s] and lateral acceleration ``ay`` (scalar).

        Above ``ay_max(v)`` (``trail_braking``) it is minus the least deceleration that holds ``ay``.
        """
        at = self._speed(v)
        k = self._bulge(ay, *at)
        if k is not None:
            return -self._bilin(self.brk_min, *k)
        return self._bilin(self.ax_acc, *self._locate(ay, *at))

    def decel(self, v: float, ay: float) -> float:
        """Max deceleration [m/s^2] (positive) at speed ``v`` and lateral acceleration ``ay`` (scalar)."""
        at = self._speed(v)
        k = self._bulge(ay, *at)
        if k is not None:
            return self._bilin(self.brk_max, *k)
        return self._bilin(self.ax_brk, *self._locate(ay, *at))

    def tables(self) -> dict:
        """The envelope's arrays by name (an artefact's ``/ggv``): ``v``, ``frac``, ``ay_max``,
        ``ax_acc``, ``ax_brk`` and, with ``trail_braking``, ``ay_brk``, ``brk_min``, ``brk_max``."""
        out = {"v": self.v, "frac": self.frac, "ay_max": self.ay_max, "ax_acc": self.ax_acc,
               "ax_brk": self.ax_brk}
        if self.ay_brk is not None:
            out.update(ay_brk=self.ay_brk, brk_min=self.brk_min, brk_max=self.brk_max)
        return out

    def ay_limit(self, v):
        """Lateral limit [m/s^2] at speeds ``v`` (array, linear interpolation)."""
        return np.interp(v, self.v, self.ay_max)

    def corner_speed(self, kappa: np.ndarray, braking: bool = False) -> np.ndarray:
        """Largest speed [m/s] with |kappa| v^2 <= ay_max(v) for each curvature [1/m] (vectorised).

        ``braking``: against ``ay_brk`` (the limit while braking) where the envelope has it.
        """
        limit = self.ay_brk if (braking and self.ay_brk is not None) else self.ay_max
        k = np.abs(np.asarray(kappa, float))[:, None]
        g = limit[None, :] - k * self.v[None, :] ** 2  # >= 0 where feasible
        bad = g < 0
        first = np.where(bad.any(axis=1), np.argmax(bad, axis=1), len(self.v))
        out = np.empty(len(k))
        top = first >= len(self.v)
        out[top] = self.v[-1]
        low = first == 0
        out[low] = self.v[0]
        mid = ~top & ~low
        i = first[mid]
        g0, g1 = g[mid, i - 1], g[mid, i]
        out[mid] = self.v[i - 1] + (self.v[i] - self.v[i - 1]) * g0 / (g0 - g1)
        return out


def _axle_potentials(car, v, ax, ay, aero, mu_scale, grip=None):
    """Per-wheel loads and pure-slip potentials (arrays broadcast over v, ax, ay).

    ``grip`` (see :func:`compute_ggv`) replaces the tyres' ``peak_forces(fz)`` by
    ``grip.peak_forces(axle, tyre, fz, v)``.
    """
    fl, fr, rl, rr = car_wheel_loads(car, v, ax, ay, aero)
    if grip is None:
        pf = [car.tyre_front.peak_forces(f) for f in (fl, fr)]
        pr = [car.tyre_rear.peak_forces(f) for f in (rl, rr)]
    else:
        pf = [grip.peak_forces("front", car.tyre_front, f, v) for f in (fl, fr)]
        pr = [grip.peak_forces("rear", car.tyre_rear, f, v) for f in (rl, rr)]
    return {
        "fz": (fl, fr, rl, rr),
        "fx": [mu_scale * p[0] for p in pf + pr],
        "fy": [mu_scale * p[1] for p in pf + pr],
    }


def _remaining(fx_pot, fy_pot, fy_req, n):
    """Longitudinal potential left on an axle after its lateral requirement (friction ellipse)."""
    u = np.minimum(np.abs(fy_req) / np.maximum(fy_pot, 1e-300), 1.0)   # (no potential: none left)
    return fx_pot * np.maximum(1.0 - u**n, 0.0) ** (1.0 / n)


def drive_left(pot, fyf_pot, fyr_pot, fyf, fyr, drive_axles, n_f, n_r):
    """Longitudinal potential left on the driven axle(s) [N] after their lateral requirements."""
    left = 0.0
    if drive_axles[0]:
        left = left + _remaining(pot["fx"][0] + pot["fx"][1], fyf_pot, fyf, n_f)
    if drive_axles[1]:
        left = left + _remaining(pot["fx"][2] + pot["fx"][3], fyr_pot, fyr, n_r)
    return left


def brake_capacity(car, pot, fyf_pot, fyr_pot, fyf, fyr, r_mean, n_f, n_r):
    """Largest brake force [N] the axles' remaining potentials give with the brake bias (or an
    ideal distribution) and the brake-torque limit."""
    br = car.brakes
    fxp = pot["fx"]
    fx_f = 2 * np.minimum(fxp[0], fxp[1]) if br.weak_side in ("front", "both") else fxp[0] + fxp[1]
    fx_r = 2 * np.minimum(fxp[2], fxp[3]) if br.weak_side in ("rear", "both") else fxp[2] + fxp[3]
    cap_f = _remaining(fx_f, fyf_pot, fyf, n_f)
    cap_r = _remaining(fx_r, fyr_pot, fyr, n_r)
    if br.bias is None:
        fb = cap_f + cap_r
    else:
        with np.errstate(divide="ignore"):
            fb = np.minimum(
                cap_f / br.bias if br.bias > 0 else np.inf,
                cap_r / (1 - br.bias) if br.bias < 1 else np.inf,
            )
    return np.minimum(fb, br.max_torque / r_mean)


def first_failure(excess, idx: np.ndarray, step: float, ceiling: float, refinements: int) -> np.ndarray:
    """For each flat index in ``idx``, the first root from 0 of ``excess`` (where it turns < 0).

    ``excess(idx, x) -> array`` is evaluated at flat indices and values ``x``; it must be >= 0 at
    0.  Steps of ``step`` from 0 up to ``ceiling`` bracket the first sign change (only the elements
    still >= 0 are evaluated), then up to ``refinements`` Illinois (modified regula falsi) steps
    narrow it, until the excess left is under 1e-6; the last point where ``excess`` >= 0 is
    returned.
    """
    idx = np.asarray(idx)
    lo, g_lo = np.zeros(idx.size), excess(idx, np.zeros(idx.size))
    hi, g_hi = np.full(idx.size, ceiling), np.full(idx.size, -1.0)
    active = np.arange(idx.size)
    x = step
    while active.size and x <= ceiling:
        g = excess(idx[active], np.full(active.size, x))
        ok = g >= 0.0
        lo[active[ok]], g_lo[active[ok]] = x, g[ok]
        hi[active[~ok]], g_hi[active[~ok]] = x, g[~ok]
        active = active[ok]
        x += step
    side = np.zeros(idx.size, int)          # which end moved last (Illinois: halve the other)
    for _ in range(refinements):
        open_ = (g_hi < 0.0) & (g_lo > 1e-6) & (hi - lo > 1e-12 * np.maximum(hi, 1.0))
        if not open_.any():
            break
        k = np.flatnonzero(open_)
        x = lo[k] - g_lo[k] * (hi[k] - lo[k]) / (g_hi[k] - g_lo[k])
        x = np.clip(x, lo[k] + 1e-3 * (hi[k] - lo[k]), hi[k] - 1e-3 * (hi[k] - lo[k]))
        g = excess(idx[k], x)
        up = g >= 0.0
        # the end that stays keeps half its excess when it stayed last time too (Illinois)
        g_hi[k[up & (side[k] == 1)]] *= 0.5
        g_lo[k[~up & (side[k] == -1)]] *= 0.5
        lo[k[up]], g_lo[k[up]] = x[up], g[up]
        hi[k[~up]], g_hi[k[~up]] = x[~up], g[~up]
        side[k] = np.where(up, 1, -1)
    return lo


def drive_force(car, v, torque=None):
    """Tractive force at the wheels [N] and mass factor e_i [-] at speeds ``v`` (numpy).

    ``torque(omega_engine) -> [N m]`` is the shaft torque; default the engine at full throttle.
    """
    v = np.asarray(v, float)
    r = car.driven_tyre.rolling_radius(v)
    gear = car.gearbox.gear_index(v, r)
    G = car.gearbox.overall[gear]
    omega = v / r * G  # eq. (6.2)
    tq = car.engine.torque(1.0, omega) if torque is None else torque(omega)
    return car.gearbox.efficiency * tq * G / r, car.gearbox.mass_factors[gear]  # eq. (6.3)


def _resistance(car, v, fz, drag):
    return drag + car.rolling.force(sum(fz), v)


def compute_ggv(
    car,
    v_max: float = 120.0,
    dv: float = 0.5,
    v_min: float = 1.0,
    n_frac: int = 33,
    mu_scale: float = 1.0,
    iterations: int = 12,
    extra_drive=None,
    lateral_check: str = "loaded",
    grip=None,
    trail_braking: bool = False,
) -> GGV:
    """Compute the g-g-V envelope of ``car``.

    Parameters
    ----------
    car : LapCar
    v_max, dv, v_min : float
        Speed grid [m/s].
    n_frac : int
        Number of lateral fractions (clustered towards 1, where the ellipse is steep).
    mu_scale : float
        Track grip factor multiplying every tyre potential [-].
    iterations : int
        Fixed-point iterations on a_x (load transfer) and bisection steps / 3.
    extra_drive : callable, optional
        ``f(v) -> force [N]`` added to the powertrain force (electric boost).
    lateral_check : {"loaded", "static"}
        While accelerating, check the axles' lateral potentials with the load transfer of the
        actual a_x (``loaded``: the rearward transfer can leave the front unable to hold the line,
        which caps a_x) or only at a_x = 0 (``static``: the TUM laptime-simulation's assumption).
    grip : object, optional
        A per-speed grip and aero provider (e.g. the road-roughness expectation of
        :mod:`inerter.solver.ocp.qss_ride`) with ``aero_state(car, v, ax) -> dict`` (the keys of
        :func:`inerter.model.vehicle.loads.aero_state`) and ``peak_forces(axle, tyre, fz, v) ->
        (Fx_max, Fy_max)`` [N] (``axle`` "front" or "rear").  Default: the car's own
        ``aero_state`` and ``tyre.peak_forces(fz)`` (the plain envelope).
    trail_braking : bool
        Also the lateral limit while braking (``ay_brk``, ``brk_min``, ``brk_max``;
        :mod:`.envelope_braking`): the forward load transfer of a deceleration lifts the axle
        that limits cornering at a_x = 0, so a car limited by its front axle corners harder while
        it brakes.  Default off: the envelope of ``ay_max`` at a_x = 0 alone.

    Returns
    -------
    GGV
    """
    v = np.arange(v_min, v_max + 0.5 * dv, dv)
    frac = np.sin(np.linspace(0.0, 0.5 * np.pi, n_frac))
    frac[0], frac[-1] = 0.0, 1.0
    m, l = car.mass, car.wheelbase
    n_f, n_r = car.tyre_front.ellipse_exponent, car.tyre_rear.ellipse_exponent
    drive_axles = {"rear": (False, True), "front": (True, False), "all": (True, True)}[car.drive]
    f_drive, e_i = drive_force(car, v)
    if extra_drive is not None:
        f_drive = f_drive + extra_drive(v)

    aero_of = aero_state if grip is None else grip.aero_state

    def state(vv, ax, ay):
        aero = aero_of(car, vv, ax)
        pot = _axle_potentials(car, vv, ax, ay, aero, mu_scale, grip)
        fyf_pot, fyr_pot = pot["fy"][0] + pot["fy"][1], pot["fy"][2] + pot["fy"][3]
        # past its rollover limit (both inner wheels off the ground) the car holds no a_y: every
        # lateral and braking check fails there (a car with a high CoG on a narrow track)
        rolls = ~(np.abs(ay) <= car_rollover_lateral(car, ax, aero))
        if np.any(rolls):
            fyf_pot, fyr_pot = np.where(rolls, 0.0, fyf_pot), np.where(rolls, 0.0, fyr_pot)
        res = _resistance(car, vv, pot["fz"], aero["drag"])
        return pot, fyf_pot, fyr_pot, res

    # -- lateral limit at a_x = 0 (bisection on every speed at once) ---------------------------
    lo, hi = np.zeros_like(v), np.full_like(v, 100.0)
    for _ in range(3 * iterations + 14):
        ay = 0.5 * (lo + hi)
        pot, fyf_pot, fyr_pot, res = state(v, 0.0, ay)
        fyf, fyr = m * ay * car.lr / l, m * ay * car.lf / l
        fx_left = drive_left(pot, fyf_pot, fyr_pot, fyf, fyr, drive_axles, n_f, n_r)
        ok = (fyf <= fyf_pot) & (fyr <= fyr_pot) & (fx_left >= res)
        lo, hi = np.where(ok, ay, lo), np.where(ok, hi, ay)
    ay_max = lo

    V, F = np.meshgrid(v, frac, indexing="ij")
    AY = F * ay_max[:, None]
    FYF, FYR = m * AY * car.lr / l, m * AY * car.lf / l
    FD, EI = f_drive[:, None] + 0 * F, e_i[:, None] + 0 * F

    # -- acceleration: fixed point on a_x, then keep the front axle able to corner ---------------
    ax = np.zeros_like(V)
    for _ in range(iterations):
        pot, fyf_pot, fyr_pot, res = state(V, ax, AY)
        trac = drive_left(pot, fyf_pot, fyr_pot, FYF, FYR, drive_axles, n_f, n_r)
        ax_new = np.minimum((trac - res) / m, (FD - res) / (EI * m))
        ax = ax_new
    pot, fyf_pot, _, _ = state(V, np.maximum(ax, 0.0), AY)
    if lateral_check not in LATERAL_CHECKS:
        raise ValueError(f"lateral_check must be one of {LATERAL_CHECKS}")
    bad = (FYF > fyf_pot * (1 + 1e-9)) & (ax > 0) & (lateral_check == "loaded")
    if bad.any():
        lo_a, hi_a = np.zeros(bad.sum()), ax[bad]
        for _ in range(3 * iterations):
            mid = 0.5 * (lo_a + hi_a)
            _, fyf_b, _, _ = state(V[bad], mid, AY[bad])
            ok = FYF[bad] <= fyf_b
            lo_a, hi_a = np.where(ok, mid, lo_a), np.where(ok, hi_a, mid)
        ax[bad] = lo_a
    ax_acc = ax

    # -- braking: the largest deceleration b (a_x = -b) the axles' remaining potentials give ----
    # the first b from 0 where m b - R(b) exceeds F_b(b).  The fixed point b = (F_b(b) + R) / m
    # from 0 ends there where it settles (from below, or damped); where it does not (a fixed
    # brake bias can leave the capacity falling faster with b than m b grows: a 2-cycle, at half
    # the generic car's table, residuals of 5 kN) the crossing is searched in steps of B_STEP,
    # then by regula falsi.  (Past a gap the balance can hold again, the nose diving into more
    # downforce; braking harder from 0 reaches the first crossing.)
    r_mean = 0.5 * (car.tyre_front.rolling_radius(V) + car.tyre_rear.rolling_radius(V))

    def balance(idx, bb):
        """Brake capacity and resistance [N] at flat indices ``idx``, deceleration ``bb``."""
        pot, fyf_pot, fyr_pot, res = state(V.flat[idx], -bb, AY.flat[idx])
        return brake_capacity(car, pot, fyf_pot, fyr_pot, FYF.flat[idx], FYR.flat[idx],
                              r_mean.flat[idx], n_f, n_r), res

    every = np.arange(V.size)
    b = np.zeros(V.size)
    for _ in range(iterations):
        cap, res = balance(every, b)
        b_prev, b = b, (cap + res) / m
    # not settled: a last step above B_SETTLED or not finite (an iteration that ran away, e.g. a
    # high CoG pitching a ride-height aero map into overflow, is searched from 0 as well)
    unsettled = np.flatnonzero(~(np.abs(b - b_prev) <= B_SETTLED))
    if unsettled.size:
        def excess(idx, bb):
            cap, res = balance(idx, bb)
            return cap - (m * bb - res)

        b[unsettled] = first_failure(excess, unsettled, B_STEP, B_CEILING, iterations)
    b = b.reshape(V.shape)
    out = GGV(v=v, frac=frac, ay_max=ay_max, ax_acc=ax_acc, ax_brk=b, drive_force=f_drive)
    if trail_braking:
        from inerter.model.vehicle.envelope_braking import braking_lateral

        ay_brk, b_min, b_max, b_hold = braking_lateral(
            state, car, v, ay_max, b[:, 0], drive_axles, AY, iterations)
        # the braking table keeps both axles able to corner (the rear unloads as the car brakes);
        # the band's largest deceleration falls with a_y from its value at ay_max
        out.ax_brk = np.minimum(b, b_hold)
        out.ay_brk, out.brk_min = ay_brk, np.minimum(b_min, out.ax_brk[:, -1:])
        out.brk_max = np.minimum(b_max, out.ax_brk[:, -1:])
    return out
