"""Settings of the MLOA (:func:`.mloa.solve_mloa`): one dataclass, its defaults and its config reader.

Defaults are Table 6-1's where the thesis gives them; each attribute's docstring says where the
others come from (docs/lts.md).  :meth:`MloaSettings.from_config` checks units and ranges once,
at the load boundary; :meth:`MloaSettings.from_mapping` takes plain SI values.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, fields

from inerter.errors import InputError
from inerter.model.vehicle.driver import PEDAL_DRIVERS, SPEED_DRIVERS, STEERING_DRIVERS, check_driver_params
from inerter.solver.ocp.mloa_nlp import NLP_SOLVERS
from inerter.solver.ocp.mloa_robust import SPIN_MARGIN


def _jit_option(node, default):
    raw = node.raw("jit", default)
    if raw == "auto" or isinstance(raw, bool):
        return raw
    raise node.error("jit", f"got {raw!r}", expected="true, false or auto")


def _jit_flags(node, default):
    flags = node.string("jit_flags", default)
    bad = [f for f in flags.split() if not f.startswith("-")]
    if bad:
        # a word that is no option reaches the compiler as a file name: the compilation fails
        # and casadi runs the step uncompiled, ~5x slower, without a word (the hairpin lap 69 s
        # instead of 13 s)
        raise node.error("jit_flags", f"{bad[0]!r} is not a compiler option",
                         expected="options such as -O2 -march=native")
    return flags


def _compiler_refuses(flags: str) -> str | None:
    """The C compiler's first error line for ``flags`` (an empty file compiled with them), or
    None when it accepts them or there is no compiler (the jit then interprets)."""
    import subprocess

    from inerter.solver.ocp.jit_cache import compiler

    cc = compiler()
    if cc is None:
        return None
    r = subprocess.run([cc, *flags.split(), "-c", "-x", "c", "-", "-o", os.devnull], input="",
                       capture_output=True, text=True, timeout=60)
    if r.returncode == 0:
        return None
    lines = [ln for ln in r.stderr.splitlines() if "error" in ln] or r.stderr.splitlines() or ["failed"]
    return lines[0].strip()


def _slip_option(node, default):
    raw = node.raw("slip_limit", default)
    if raw == "auto":
        return "auto"
    if isinstance(raw, str) and not any(c.isdigit() for c in raw):
        raise node.error("slip_limit", f"got {raw!r}", expected="auto or an angle such as 0.2 rad or 11 deg")
    return node.quantity("slip_limit", "rad", default, min=0.0, max=1.5)


@dataclass
class MloaSettings:
    """Settings of the MLOA (defaults: Table 6-1 where it gives them).

    Attributes
    ----------
    f_max : float
        Highest ride frequency to resolve [Hz] (thesis: 0.5-40 Hz).
    steps_per_cycle : float
        RK4 steps per period of ``f_max``; the time step is
        ``1 / (f_max * steps_per_cycle)`` and the distance step follows the
        reference speed (see :func:`mloa_grid.integration_grid`), capped by the
        RK4 stability step (``stability_safety``).  Default 4: with the
        thesis suspension the stability cap at safety 0.5 (~4.5 steps per
        40 Hz period) binds at every speed anyway; against a 32-step reference
        the lap time agrees to < 1e-4 % and the road-to-tyre-load |H| to ~3 %
        rms below 30 Hz, ~10 % rms at 30-40 Hz (8 steps: ~1.6 % and ~2.4 %, at
        1.8x the steps and solve time).
    ds_min, ds_max : float
        Bounds of the distance step [m].
    spacing_min, spacing_max : float
        Control-point spacing [m] (Table 6-1: 8-80 m).
    section_min : float
        Shortest racing-line section [m] (when sections come from the lines' crossings).
    section_transition : float
        Length of the weight ramp between sections [m].
    line_clearance : float
        Level-1 lines keep ``track_margin + line_clearance`` from the boundaries [m]:
        room for the driver's tracking error inside the track-limit constraint.  Default
        1.0 m since session 16 (0.5 m before): the preview driver runs 1-2 m wide on long
        arcs at the limit, and with 0.5 m the lap had to back off there (Catalunya,
        YasMarina, Oschersleben 2.4-2.9 % over the QSS on the same lines; 0.0-1.8 % with
        1.0 m, and 1.8-2.3 s faster on the first two); where the driver holds its line the
        narrower line costs 0.2-0.7 s, Austin 1.3 s (docs/lts.md, "Session 16").
    eps_initial : float
        Initial racing-line weight of every section (0 = minimum curvature).
    q1 : float
        Weight of the lap time [1/s], eq. (6.41).
    q2 : float
        Weight of the RMS line deviation [1/m], eq. (6.41).
    track_margin : float
        Distance kept from each boundary by the CoG [m] (half the car's width).
    ks_rho : float
        Sharpness of the smooth max of the track-limit constraint [1/m].
    solver : str
        NLP solver (:data:`mloa_nlp.NLP_SOLVERS`): ``lbfgsb`` (exterior penalty on every
        node's track-limit excess, bound-constrained L-BFGS-B), ``ipopt`` (the
        constrained epigraph form with one smooth-max track constraint) or ``windows``
        (the same NLP corner by corner, a receding horizon: :mod:`.mloa_windows`).
    max_iter, tol : int, float
        Stopping criteria (Table 6-1: 100, 1e-6).  ``lbfgsb``: converged when the
        penalised cost fell by less than ``tol`` (relative) over the last ``stall_iter``
        iterations (1e-5: 1 ms per 5 iterations on a 100 s lap), or at a projected
        gradient below ``gtol``; ``ipopt``: its scaled KKT tolerance.
    gtol : float
        ``lbfgsb``: converged also when the largest projected gradient component is below it [s].
    restarts : int
        ``lbfgsb``: fresh starts (curvature memory cleared) after a failed line search.
    penalty_weight, penalty_margin, penalty_width : float
        ``lbfgsb``: weight of the squared track-limit excess integrated over distance
        [s/m^3] (and of the squared flying-lap speed deficit), the margin inside the limits
        where it starts [m], and the width of its smooth onset (softplus) [m].
    threshold : float
        The driver brakes and accelerates at this fraction of what the tyres can transmit
        (quasi-static loads, friction envelope): no locked wheels, no power-on spins
        (:meth:`mloa_vehicle.CarParts.torque_caps`); 0 turns the caps off (every pedal
        command reaches the wheels, as in eq. 6.4).
    brake_limit : str
        How the threshold limits braking: ``axle`` (each axle's brake torque capped on its
        own: ideal braking, both axles at the threshold together) or ``bias`` (the pedal is
        eased until the first axle reaches its cap: the brake bias is kept, as in the QSS
        envelope, and the other axle keeps a reserve).  ``bias`` is 0.2-0.5 s faster on the
        Bahrain-like lap but its laps of near-identical set-ups scatter by 0.3 s on the
        hairpin track (``axle``: 6 ms), so ``axle`` stays the default (docs/lts.md).
    start_range : float
        Bound on the relative change of the start speed (a decision: the flying lap
        starts as fast as it can end); 0 keeps the initial guess's start.  Whole-lap solvers
        only (no window owns the start speed).
    periodic_start : bool
        ``solver: windows``: the lap starts as it ends (:mod:`.mloa_periodic`): each sweep
        starts where the lap of the sweep before it ended, and the last window's horizon goes
        on over the line through the first window's committed stretch instead of keeping the
        flying-lap condition; a sweep converges only when its lap ends within ``FLYING_TOL`` of
        its start speed.  False: the initial guess's flying start, fixed, with the end at least
        as fast.
    time_limit : float
        Wall-clock limit of the NLP solve [s] (0: none); the best lap so far is
        returned, ``converged=False``.
    lateral_acc, v_max : float
        Eq. (6.39) reference when no QSS profile is given [m/s^2], [m/s].
    steering, pedal, speed_driver : dict
        Driver parameters (name in ``"model"``).
    min_relaxation : float
        Floor of the tyre relaxation lengths [m] (near lift-off they vanish).
    residualise_above : float
        Suspension-network modes faster than this are residualised [1/s]
        (default 10 x 2 pi x 40 Hz; see ``dynamics.residualise``).
    stability_safety : float
        Fraction of the linearised RK4 stability step used (the car's modes stiffen
        away from straight running: 0.5 keeps a margin).
    speed_feedback : bool
        True: the control points are offsets added to the speed-tracking (PID)
        driver's pedal, which stays in the loop during the optimisation (its
        reference is the initial guess's); a closed longitudinal loop, like the
        yaw-rate feedback, keeps the single-shooting lap stable and the NLP
        starts exactly at the clean PID lap.  False: the thesis's open-loop
        pedal points (fitted to the PID run for the initial guess).
    contact_length : float
        The road is averaged over this length [m] (the tyre envelops shorter
        unevenness; a formula slick's contact patch is ~0.15-0.25 m long).
    offset_limit : float
        Bound on the pedal offsets of the speed-feedback transcription (2: an
        offset can override the tracker's full throttle or brake).
    slip_limit : float or "auto"
        Bound on both axles' transient slip angles in the window NLPs (``solver: windows``)
        [rad], beside the track limits (10 m of excess per rad beyond it); 0: none.  The sweeps
        otherwise find laps that scrub speed in slides of 20-50 deg at both axles, which the
        model survives and no driver would choose.  ``auto`` (the default since session 21):
        ``slip_peak_factor`` times the slip angle of the car's latest lateral-force peak at its
        quasi-static wheel loads up to the lap's top reference speed
        (:func:`.mloa_vehicle.auto_slip_limit`), never below ``slip_floor``: 0.2024 rad for the
        generic car (its rear tyres peak at 8.6 deg at 45 m/s); the floor, 0.2 rad, for the
        high-downforce car (1.35 x: 0.179 rad, 7.6 deg at 76 m/s) and for the F1 config's
        ellipse (0.141 rad, 6.0 deg); a car whose tyres peak later gets a larger bound.
        Sessions 7-19: 0.3 rad fixed, at which the rear slid at 17-21 deg out of Norisring's
        last hairpin and those windows' solutions sat on a spin cliff; session 20: 0.2 rad
        fixed (docs/lts.md, sessions 6-7, 20 and 21).  The lap reports the bound it used
        (``slip_limit_rad``).
    slip_floor : float
        ``slip_limit: auto``: the least bound [rad] (0.2: session 20's fixed bound, which the
        25 database circuits, the Bahrain-like lap and the high-downforce car ran at).  At
        1.35 x its own peak the high-downforce car's bound would be 0.179 rad: its bench lap
        (ISO B, Bahrain-like) came out 95.67 s unconverged against 95.13 s converged at 0.2 rad,
        its lts config's lap 95.73 s against 96.16 s, both converged (docs/lts.md session 21):
        the lap time moves within the sweeps' scatter either way, the floor converged both.  A
        car whose tyres peak late gets more.
    slip_peak_factor : float
        ``slip_limit: auto``: the bound over the peak's slip angle [-].  1.35: session 20's
        0.2 rad over the generic car's latest peak at the loads it was measured at (8.5 deg at
        2 kN per wheel); Norisring ran as well at 0.15 rad (1.0 x) and slid into a spin cliff
        at 0.3 rad (2.0 x).
    spin_margin : float
        ``solver: windows``: a window's solution must keep the car from spinning when its start
        speed is this much higher or lower, to the end of the next window's horizon, else it
        gives way to a point between it and its start point (:mod:`.mloa_robust`) [m/s]; 0:
        no test.  Default 0.1 m/s since session 19 (Norisring's first window had left a
        solution that spun the car from a start 0.02 m/s slower).
    guess_attempts, guess_backoff : int, float
        Initial guess: tries, and the factor on the reference speed before the
        first point where a try leaves the track.
    jit : bool or "auto"
        Compile the RK4 step to C (about 4x faster gradients); ``"auto"`` when a C
        compiler is found.
    jit_flags : str
        C compiler flags of the jit (optimised code: a 30-iteration window sweep of the
        Bahrain-like lap took 43 s at -O1 against 74 s at -O0, the same lap; compiling
        costs ~1 s more).
    window_solver, window_iter, max_sweeps : str, int, int
        ``solver: windows`` (:mod:`.mloa_windows`): the NLP solver of each window
        (``lbfgsb`` or ``ipopt``), its iteration budget, and the most sweeps over the
        windows (the sweeps stop when one lowers the lap's cost by less than ``tol`` with every
        window's NLP converged; the Bahrain-like lap: 130.51, 130.32, 130.30, 130.30 s,
        converged after sweep 4; the later sweeps are cheaper: 612, 219, 102, 57 window
        iterations; or by less than ``sweep_tol`` when the whole-lap solve follows).  6 since
        session 12 (4 before): Norisring's fourth sweep still gained 0.12 s, its fifth 0.004 s;
        the laps that stop on their gain sooner do not pay for it.
        ``max_iter`` is the budget of the ``ipopt`` and ``lbfgsb`` whole-lap solvers only.
    polish_iter : int
        ``solver: windows``: after the sweeps, up to this many iterations of the whole-lap
        L-BFGS-B from their lap (:mod:`.mloa_polish`; 0: none).  Its lap replaces theirs when it
        is cheaper, within the track and a flying lap, and then its own stall test says whether
        the lap converged.  The sweeps stop where every window is stationary, not the lap: on the
        Bahrain-like lap the whole lap then gained 85 ms in 76 iterations (52 s), and laps of one
        set-up from different starts came within 5 ms of each other instead of 14 ms.  It keeps
        within what the sweeps left of ``time_limit`` (none once that is spent).  250 since
        session 12 (150 before): Budapest's whole lap was still going down at 150
        (109.889 -> 109.603 s) and, from its third sweep's lap, converged at 195 (109.588 s);
        laps that converge sooner (Bahrain-like: 76) do not pay for it.  400 since session 20:
        with the 0.2-rad slip bound YasMarina's whole lap (ISO B) was still going down at 250
        (144.55 -> 144.13 s) and converged at 309 (144.05 s); the other 24 database circuits
        converge within 226 and do not change.
    polish_stall_eval : int
        The whole-lap solve is converged also when its last ``polish_stall_eval`` evaluations
        lowered the penalised cost by less than ``tol`` (relative;
        :func:`.mloa_nlp.stalled` over evaluations; 0: only the iteration tests).  Where its line searches
        fail at a kink of the lap, one iteration can take dozens of evaluations and the restarts
        more: warm from the Bahrain-like base lap, inertance x 2's whole lap made 5 iterations
        in 181 evaluations (55 s, more than the sweeps) for a 6e-6 lower cost.  A productive
        whole lap takes 1.1-1.3 evaluations per iteration (the base lap: 112 in 131), so 40 is
        some 30 iterations' worth of evaluations (docs/lts.md session 23).
    warm_whole_lap : bool
        True: a warm-started lap (``warm``: decide's laps) is first solved by the whole-lap
        solve alone, from the warm lap (:func:`.mloa_polish.warm_whole_lap`); the sweeps run only
        when that lap is not taken (the warm lap more than 0.25 m off the track or not a flying
        lap, or the solve unconverged, fragile or holding decisions).  Needs ``polish_iter`` > 0.
        Faster, not as deep (docs/lts.md session 24): warm from the Bahrain-like base lap, eight
        damping, inertance and spring variants took 35 s on average instead of 56 s, their laps
        38 ms faster to 17 ms slower than the sweeps' (mean 3 ms faster); on Spielberg, damping
        x 0.7 / 1.0 / 1.4 took 15 s instead of 31-49 s but came out 32-53 ms slower than the
        sweeps', which went on from the warm lap where the whole lap stopped.  False (the
        default): the sweeps from the warm lap.
    sweep_tol : float
        With the whole-lap solve on (``polish_iter`` > 0): the sweeps stop, unconverged, once an
        unsplit sweep lowers the cost by at most this much (relative); the whole-lap solve goes
        on from there (and carries the start while the lap does not end as it starts).  0: the
        sweeps run to ``tol`` (the default).  Session 12 tried 1e-3: afresh it changed little
        (Bahrain-like 130.182 -> 130.185 s; the sweeps it drops are the cheap late ones), but
        warm-started laps (decide's) then left the sweeps after one pass and the whole-lap
        solve settled near the start: damping x 0.7 / x 1.4 warm from the base lap came out
        +57 / +29 ms against -21 / +51 ms with the sweeps to ``tol`` (docs/lts.md session 12).
    load_modes : bool
        After the lap, the body- and hub-mode peaks of its tyre loads, from the lap model
        linearised at 100 of the lap's states and from the lap's own H1 spectrum
        (:func:`.lap_linear.lap_load_modes`; about 1 s).
    split_sweeps : int
        The first ``split_sweeps`` sweeps are split in two halves solved at the same time, the
        second in a forked process (:mod:`.mloa_split`), where a window after a long
        enough straight balances the halves (else the sweep is not split).  The lap does not
        depend on where the halves run (no fork: one after the other, the same numbers);
        ``max_sweeps`` counts the unsplit sweeps (a split one takes about half the time).  The
        Bahrain-like lap: 145 s -> 105 s, 130.30 -> 130.33 s, converged after 3 sweeps instead
        of 4; the high-downforce car is not split; Spielberg and Monza about as fast as
        unsplit (docs/lts.md).  0: every sweep in lap order in one process.
    shift_blend : float
        Each gear shift of the lap car is spread over about +-2 ``shift_blend`` of road
        speed [m/s] (``Gearbox.ratio_at_speed``): with a jump in the drive torque at every
        shift the lap is discontinuous in the pedal offsets at the 1e-5 scale and L-BFGS-B's
        line search fails (Bahrain-like lap, window 4: 10 iterations, 151 evaluations, then
        'ABNORMAL'; with 0.3 m/s it converged in 78).  0 restores the instantaneous shift.
    """

    f_max: float = 40.0
    steps_per_cycle: float = 4.0
    ds_min: float = 0.05
    ds_max: float = 0.5
    spacing_min: float = 8.0
    spacing_max: float = 80.0
    section_min: float = 150.0
    section_transition: float = 30.0
    line_clearance: float = 1.0
    eps_initial: float = 0.2
    q1: float = 1.0
    q2: float = 0.5
    track_margin: float = 1.0
    ks_rho: float = 20.0
    max_iter: int = 100
    time_limit: float = 0.0
    tol: float = 1e-5
    solver: str = "windows"
    gtol: float = 1e-5
    stall_iter: int = 5
    restarts: int = 3
    penalty_weight: float = 100.0
    penalty_margin: float = 0.02
    penalty_width: float = 0.02
    start_range: float = 0.0
    periodic_start: bool = True
    threshold: float = 0.95
    brake_limit: str = "axle"
    lateral_acc: float = 25.0
    v_max: float = 90.0
    steering: dict = field(default_factory=lambda: {"model": "preview"})
    pedal: dict = field(default_factory=lambda: {"model": "yaw-feedback"})
    speed_driver: dict = field(default_factory=lambda: {"model": "pid", "kd": "auto"})
    min_relaxation: float = 0.1
    residualise_above: float = 2513.0
    stability_safety: float = 0.5
    contact_length: float = 0.2
    guess_attempts: int = 40
    speed_feedback: bool = True
    offset_limit: float = 2.0
    slip_limit: float | str = "auto"
    slip_floor: float = 0.2
    slip_peak_factor: float = 1.35
    spin_margin: float = SPIN_MARGIN
    guess_backoff: float = 0.93
    jit: bool | str = "auto"
    jit_flags: str = "-O2"
    window_solver: str = "lbfgsb"
    window_iter: int = 100
    max_sweeps: int = 6
    split_sweeps: int = 1
    shift_blend: float = 0.3
    polish_iter: int = 400
    polish_stall_eval: int = 40
    warm_whole_lap: bool = False
    sweep_tol: float = 0.0
    load_modes: bool = True

    @classmethod
    def from_mapping(cls, data: dict, file: str = "<settings>") -> MloaSettings:
        """Settings from a plain mapping; unknown keys are an InputError."""
        names = {f.name: f for f in fields(cls)}
        kw = {}
        for k, v in (data or {}).items():
            if k not in names:
                raise InputError("unknown key", file=file, field=f"mloa.{k}",
                                 expected="one of " + ", ".join(sorted(names)))
            kw[k] = v
        if kw.get("solver", cls.solver) not in NLP_SOLVERS:
            raise InputError(f"unknown solver {kw['solver']!r}", file=file, field="mloa.solver",
                             expected="one of " + ", ".join(sorted(NLP_SOLVERS)))
        return cls(**kw)

    @classmethod
    def from_config(cls, node) -> MloaSettings:
        """Settings from a ConfigNode (unit strings accepted, ranges checked)."""
        d = cls()
        kw = dict(
            f_max=node.quantity("f_max", "Hz", d.f_max, min=1.0, max=500.0),
            steps_per_cycle=node.quantity("steps_per_cycle", "1", d.steps_per_cycle, min=2.0, max=100.0),
            ds_min=node.quantity("ds_min", "m", d.ds_min, min=1e-3, max=5.0),
            ds_max=node.quantity("ds_max", "m", d.ds_max, min=1e-3, max=5.0),
            spacing_min=node.quantity("spacing_min", "m", d.spacing_min, min=1.0, max=1000.0),
            spacing_max=node.quantity("spacing_max", "m", d.spacing_max, min=1.0, max=1000.0),
            section_min=node.quantity("section_min", "m", d.section_min, min=1.0, max=10000.0),
            section_transition=node.quantity("section_transition", "m", d.section_transition, min=0.1,
                                             max=1000.0),
            line_clearance=node.quantity("line_clearance", "m", d.line_clearance, min=0.0),
            eps_initial=node.quantity("eps_initial", "1", d.eps_initial, min=0.0, max=1.0),
            q1=node.quantity("q1", "1/s", d.q1, min=0.0),
            q2=node.quantity("q2", "1/m", d.q2, min=0.0),
            track_margin=node.quantity("track_margin", "m", d.track_margin, min=0.0),
            ks_rho=node.quantity("ks_rho", "1/m", d.ks_rho, min=0.1),
            max_iter=node.integer("max_iter", d.max_iter, min=0),
            time_limit=node.quantity("time_limit", "s", d.time_limit, min=0.0),
            tol=node.quantity("tol", "1", d.tol, min=1e-12, max=1.0),
            solver=node.string("solver", d.solver, choices=sorted(NLP_SOLVERS)),
            gtol=node.quantity("gtol", "s", d.gtol, min=0.0, max=0.1),
            stall_iter=node.integer("stall_iter", d.stall_iter, min=1, max=100),
            restarts=node.integer("restarts", d.restarts, min=0, max=20),
            penalty_weight=node.quantity("penalty_weight", "s/m^3", d.penalty_weight, min=1e-3),
            penalty_margin=node.quantity("penalty_margin", "m", d.penalty_margin, min=0.0, max=1.0),
            penalty_width=node.quantity("penalty_width", "m", d.penalty_width, min=1e-4, max=1.0),
            start_range=node.quantity("start_range", "1", d.start_range, min=0.0, max=0.9),
            threshold=node.quantity("threshold", "1", d.threshold, min=0.0, max=1.5),
            brake_limit=node.string("brake_limit", d.brake_limit, choices=["axle", "bias"]),
            lateral_acc=node.quantity("lateral_acc", "m/s^2", d.lateral_acc, min=1.0, max=100.0),
            v_max=node.quantity("v_max", "m/s", d.v_max, min=1.0, max=200.0),
            min_relaxation=node.quantity("min_relaxation", "m", d.min_relaxation, min=1e-3, max=5.0),
            residualise_above=node.quantity("residualise_above", "1/s", d.residualise_above, min=1.0),
            stability_safety=node.quantity("stability_safety", "1", d.stability_safety, min=0.05, max=1.0),
            contact_length=node.quantity("contact_length", "m", d.contact_length, min=0.0, max=2.0),
            speed_feedback=node.boolean("speed_feedback", d.speed_feedback),
            periodic_start=node.boolean("periodic_start", d.periodic_start),
            offset_limit=node.quantity("offset_limit", "1", d.offset_limit, min=0.01, max=2.0),
            slip_limit=_slip_option(node, d.slip_limit),
            slip_floor=node.quantity("slip_floor", "rad", d.slip_floor, min=0.0, max=1.5),
            slip_peak_factor=node.quantity("slip_peak_factor", "1", d.slip_peak_factor, min=1.0, max=4.0),
            spin_margin=node.quantity("spin_margin", "m/s", d.spin_margin, min=0.0, max=5.0),
            guess_attempts=node.integer("guess_attempts", d.guess_attempts, min=1, max=50),
            guess_backoff=node.quantity("guess_backoff", "1", d.guess_backoff, min=0.5, max=0.999),
            jit=_jit_option(node, d.jit),
            jit_flags=_jit_flags(node, d.jit_flags),
            window_solver=node.string("window_solver", d.window_solver, choices=["ipopt", "lbfgsb"]),
            window_iter=node.integer("window_iter", d.window_iter, min=1, max=1000),
            max_sweeps=node.integer("max_sweeps", d.max_sweeps, min=1, max=20),
            split_sweeps=node.integer("split_sweeps", d.split_sweeps, min=0, max=20),
            shift_blend=node.quantity("shift_blend", "m/s", d.shift_blend, min=0.0, max=5.0),
            polish_iter=node.integer("polish_iter", d.polish_iter, min=0, max=10000),
            polish_stall_eval=node.integer("polish_stall_eval", d.polish_stall_eval, min=0, max=100000),
            warm_whole_lap=node.boolean("warm_whole_lap", d.warm_whole_lap),
            load_modes=node.boolean("load_modes", d.load_modes),
            sweep_tol=node.quantity("sweep_tol", "1", d.sweep_tol, min=0.0, max=0.1),
        )
        registries = {"steering": STEERING_DRIVERS, "pedal": PEDAL_DRIVERS, "speed_driver": SPEED_DRIVERS}
        for name, registry in registries.items():
            spec = node.raw(name, getattr(d, name))
            if not isinstance(spec, dict) or "model" not in spec:
                raise node.error(name, f"{spec!r}", expected="a mapping with a model: key")
            kw[name] = dict(spec)
            params = {k: v for k, v in spec.items() if k != "model" and not (k == "kd" and v == "auto")}
            try:
                check_driver_params(registry, str(spec["model"]), params)
            except InputError as exc:
                raise node.error(f"{name}.{exc.field}", exc.message, expected=exc.expected) from None
        node.done()
        if kw["jit"] is not False and kw["jit_flags"] != d.jit_flags:
            why = _compiler_refuses(kw["jit_flags"])
            if why is not None:
                raise node.error("jit_flags", f"the C compiler refuses them: {why}",
                                 expected="flags the compiler accepts, such as -O2 -march=native")
        if kw["ds_min"] > kw["ds_max"]:
            raise node.error("ds_min", "larger than ds_max", expected=f"<= {kw['ds_max']:g} m")
        if kw["spacing_min"] > kw["spacing_max"]:
            raise node.error("spacing_min", "larger than spacing_max", expected=f"<= {kw['spacing_max']:g} m")
        return cls(**kw)

    @property
    def dt(self) -> float:
        """Target RK4 time step [s]."""
        return 1.0 / (self.f_max * self.steps_per_cycle)


__all__ = ["MloaSettings"]
