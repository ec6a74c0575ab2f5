"""The virtual four-post rig: simulate a session of swept-sine runs and the static tests
on a truth model and return an ``inerter-rig/1`` :class:`~inerter.rig.format.RigSession`.

Pipeline: CPV exponential sweep (eq. 4.12, :func:`~inerter.solver.estimation.frf.cpv_sweep`)
per run with the mode's post phasing -> full-car truth model (:mod:`inerter.rig.virtual_model`,
any network, any registered tyre with lift-off, effects of :mod:`inerter.rig.virtual_effects`)
at the internal rate -> anti-alias decimation to the export rate (zero-phase polyphase FIR) ->
seeded sensor noise per channel type -> float32 channels.  Static tests: corner weights,
installation ratio (springs off, actuator vs strut displacement) and unsprung mass (pad force vs
hub acceleration, eq. 4.7) by regression.

The report carries the truth (network, values per setup, masses, tyre) so tests can score an
estimate; the rig file itself carries only what a real rig would record.
"""

from __future__ import annotations

import numpy as np
import yaml
from scipy.signal import resample_poly

from inerter.errors import InputError
from inerter.model.networks import parse_network, remove_inerters
from inerter.progress import progress
from inerter.rig.format import CORNERS, MODES, RigRun, RigSession, RigSetup, RigStatic
from inerter.rig.virtual_config import SessionSpec
from inerter.rig.virtual_effects import bilinear_excess
from inerter.rig.virtual_model import CornerForces, TruthCar, simulate
from inerter.solver.estimation.frf import cpv_sweep
from inerter.solver.estimation.static import G, installation_ratio_from_test, unsprung_mass_from_test

AXLE = ("front", "front", "rear", "rear")


def truth_car(s: SessionSpec) -> TruthCar:
    """Rigid-body truth data from the config (sprung CoG from the total weight distribution)."""
    c = s.car
    mu = c["unsprung_mass"]
    total = c["sprung_mass"] + 2 * mu["front"] + 2 * mu["rear"]
    sprung_front = c["front_weight_distribution"] * total - 2 * mu["front"]
    b = c["wheelbase"] * sprung_front / c["sprung_mass"]
    tyres = [s.tyres[ax] for ax in AXLE]
    return TruthCar(
        c["sprung_mass"],
        c["pitch_inertia"],
        c["roll_inertia"],
        c["wheelbase"] - b,
        b,
        c["track_front"],
        c["track_rear"],
        tyres,
        s.spec.submass,
    )


def setup_network(s: SessionSpec, setup_id: str):
    """Network and per-axle values of one setup (inerter branch removed when not fitted)."""
    st = s.setups[setup_id]
    net = parse_network(s.spec.expression)
    if not st.inerter:
        net = remove_inerters(net)
    vals = {}
    for ax in ("front", "rear"):
        v = dict(s.spec.values[ax])
        v.update(st.values[ax])
        missing = [p for p in net.parameters if p not in v]
        if missing:
            raise InputError(
                f"setup {setup_id!r}: no value for {missing[0]!r} on the {ax} axle",
                field=f"setups.{setup_id}.values.{ax}",
                expected="a value for every network parameter",
            )
        vals[ax] = {p: v[p] for p in net.parameters}
    return net, vals


def unsprung_masses(s: SessionSpec, setup_id: str) -> np.ndarray:
    """Unsprung mass per corner [kg] (m_u0 + kappa b_s with the growth effect)."""
    net, vals = setup_network(s, setup_id)
    mu = np.array([s.car["unsprung_mass"][ax] for ax in AXLE])
    if s.spec.unsprung_growth and s.spec.inertance_name in net.parameters:
        mu = mu + s.spec.unsprung_growth * np.array([vals[ax][s.spec.inertance_name] for ax in AXLE])
    return mu


def _corner_forces(s: SessionSpec) -> CornerForces | None:
    """The digressive damper's excess force over its linear rate, per corner (or None)."""
    if not s.spec.digressive:
        return None
    c_lo, knee, c_hi = (np.array([s.spec.digressive[ax][i] for ax in AXLE]) for i in range(3))
    return CornerForces(lambda v: bilinear_excess(v, c_lo, knee, c_hi))


def _simulate_group(s: SessionSpec, car: TruthCar, runs: list, task) -> dict:
    """Simulate runs sharing network structure and sweep; returns run id -> channels at fs_export."""
    r0 = runs[0]
    net, _ = setup_network(s, r0.setup)
    per_run = [setup_network(s, r.setup)[1] for r in runs]
    values = [{p: np.array([pr[AXLE[i]][p] for pr in per_run]) for p in net.parameters} for i in range(4)]
    m_u = np.array([unsprung_masses(s, r.setup) for r in runs])
    fs = s.fs_internal
    sw = cpv_sweep(r0.f_start, r0.f_end, r0.duration, 1.0, 2 * fs)  # eq. (4.12), half-step grid
    amp = np.array([r.amplitude for r in runs])
    sign = np.array([MODES[r.mode] for r in runs], float)  # (B, 4)
    n2 = sw.t.size

    def road(t):
        idx = np.clip(np.rint(np.asarray(t) * 2 * fs).astype(int), 0, n2 - 1)
        scale = (amp[:, None] * sign)[:, None, :]
        return (
            scale * sw.displacement[idx][None, :, None],
            scale * sw.velocity[idx][None, :, None],
            scale * sw.acceleration[idx][None, :, None],
        )

    dur = (n2 // 2) / fs - 1.0 / fs
    out = simulate(car, [net] * 4, values, m_u, road, dur, fs, corner_forces=_corner_forces(s), progress=task)
    q = int(round(s.fs_internal / s.fs_export))
    ir = np.array([s.car["installation_ratio"][ax] for ax in AXLE])
    k_name = s.spec.installation_spring if s.spec.installation_spring in net.parameters else None
    res = {}
    for b, r in enumerate(runs):
        unit_travel = out["wheel_travel"][b].astype(float)
        if k_name is not None:  # the potentiometer spans the unit, not the linkage compliance
            k_i = np.array([values[i][k_name][b] for i in range(4)])
            unit_travel = unit_travel - out["net_force"][b] / k_i
        ch = {
            "actuator_disp": out["post_disp"][b],
            "pad_acc": out["post_acc"][b],
            "pad_load": out["pad_load"][b],
            "body_acc": out["body_acc"][b],
            "hub_acc": out["hub_acc"][b],
            "strut_disp": unit_travel / ir,
        }
        dec = {k: resample_poly(np.asarray(v, float), 1, q, axis=0).T for k, v in ch.items()}  # (4, n)
        n = int(round(r.duration * s.fs_export))
        res[r.id] = {k: v[:, :n] for k, v in dec.items()}
        res[r.id]["_min_pad_ratio"] = (out["pad_load"][b] / car.static_loads(m_u[b])).min(axis=0)
    return res


def _static_tests(s: SessionSpec, car: TruthCar, rng: np.random.Generator) -> tuple[RigStatic, dict]:
    first = next(iter(s.setups))
    mu = unsprung_masses(s, first)
    W = car.static_loads(mu)
    weights = W / G + rng.normal(0.0, s.noise["corner_weight"], 4)
    fs, dur = s.fs_export, s.static_tests["duration"]
    t = np.arange(int(dur * fs)) / fs
    ir_true = np.array([s.car["installation_ratio"][ax] for ax in AXLE])
    ir_est, ir_se, mu_est, mu_se = [], [], [], []
    w = 2 * np.pi * s.static_tests["frequency"]
    for i in range(4):
        act = s.static_tests["ir_amplitude"] * np.sin(2 * np.pi * 0.5 * t)  # slow wave, springs off
        strut = act / ir_true[i] + rng.normal(0, s.noise["strut_disp"], t.size)
        v, e = installation_ratio_from_test(act + rng.normal(0, s.noise["actuator_disp"], t.size), strut)
        ir_est.append(v)
        ir_se.append(e)
        k, c = car.tyres[i].linearised(s.static_tests["amplitude"], w * s.static_tests["amplitude"])
        zt = k + 1j * w * c
        xu = s.static_tests["amplitude"] * zt / (zt - mu[i] * w**2)  # corner on its tyre only
        hub = np.imag(-(w**2) * xu * np.exp(1j * w * t))
        pad = mu[i] * G + mu[i] * hub  # eq. (4.7)
        v, e = unsprung_mass_from_test(
            pad + rng.normal(0, s.noise["pad_load"], t.size), hub + rng.normal(0, s.noise["hub_acc"], t.size)
        )
        mu_est.append(v)
        mu_se.append(e)
    static = RigStatic(
        corner_weight_kg=weights,
        installation_ratio=np.array(ir_est),
        wheelbase_m=car.wheelbase,
        track_front_m=car.track_front,
        track_rear_m=car.track_rear,
        unsprung_mass_kg=np.array(mu_est),
    )
    rep = {
        "corner_weight_kg": weights,
        "installation_ratio": ir_est,
        "installation_ratio_stderr": ir_se,
        "unsprung_mass_kg": mu_est,
        "unsprung_mass_stderr_kg": mu_se,
        "unsprung_test_setup": first,
    }
    return static, rep


def simulate_session(s: SessionSpec) -> tuple[RigSession, dict]:
    """Run the whole virtual session.

    Parameters
    ----------
    s : SessionSpec
        From :func:`inerter.rig.virtual_config.load_session`.

    Returns
    -------
    session : RigSession
        The inerter-rig/1 data (float32-representable channels, SI).
    report : dict
        Static test results, lift-off per run (truth), the truth parameters, settings.
    """
    rng = np.random.default_rng(s.seed)
    car = truth_car(s)
    static, static_rep = _static_tests(s, car, rng)
    groups: dict = {}
    for r in s.runs:
        key = (s.setups[r.setup].inerter, r.f_start, r.f_end, r.duration)
        groups.setdefault(key, []).append(r)
    total = sum(int(round(r.duration * s.fs_internal)) for g in groups.values() for r in g[:1])
    chans: dict = {}
    with progress("virtual rig", total=total) as task:
        for runs in groups.values():
            chans.update(_simulate_group(s, car, runs, task))
    run_objs, liftoff = {}, {}
    for r in s.runs:  # noise in config order: reproducible
        ch = chans[r.id]
        liftoff[r.id] = {"min_pad_ratio": np.round(ch.pop("_min_pad_ratio"), 4).tolist()}
        sig = {}
        for q in ("actuator_disp", "pad_acc", "pad_load", "body_acc", "hub_acc", "strut_disp"):
            x = ch[q] + rng.normal(0.0, s.noise[q], ch[q].shape)
            step = s.resolution.get(q, 0.0)
            if step > 0:
                x = np.round(x / step) * step  # ADC quantisation
            sig[q] = x.astype(np.float32).astype(float)
        run_objs[r.id] = RigRun(
            mode=r.mode,
            amplitude_m=r.amplitude,
            f_start_hz=r.f_start,
            f_end_hz=r.f_end,
            duration_s=r.duration,
            setup=r.setup,
            signals=sig,
        )
    setups = {
        sid: RigSetup(
            description=yaml.safe_dump(
                {"description": st.description, "inerter_fitted": st.inerter}, sort_keys=False
            ),
            inerter_fitted=st.inerter,
        )
        for sid, st in s.setups.items()
    }
    session = RigSession(
        sample_rate_hz=s.fs_export, vehicle=s.vehicle, static=static, setups=setups, runs=run_objs
    )
    truth = {
        "network": s.spec.expression,
        "effects": list(s.spec.applied),
        "sprung_mass": car.sprung_mass,
        "pitch_inertia": car.pitch_inertia,
        "roll_inertia": car.roll_inertia,
        "a": car.a,
        "b": car.b,
        "tyre": {ax: {"model": s.tyres[ax].name, **s.tyres[ax].as_dict()} for ax in ("front", "rear")},
        "setups": {},
    }
    for sid in s.setups:
        net, vals = setup_network(s, sid)
        truth["setups"][sid] = {
            "network": net.expression,
            "values": vals,
            "unsprung_mass": dict(zip(CORNERS, unsprung_masses(s, sid).tolist(), strict=True)),
        }
    report = {
        "vehicle": s.vehicle,
        "seed": s.seed,
        "sample_rate_hz": s.fs_export,
        "internal_rate_hz": s.fs_internal,
        "n_runs": len(s.runs),
        "static": static_rep,
        "liftoff": liftoff,
        "truth": truth,
    }
    return session, report
