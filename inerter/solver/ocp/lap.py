"""Lap results: the :class:`LapResult` object, the ``inerter-lap/1`` artefact and the lts stage
(plots in :mod:`inerter.solver.ocp.lap_plots`, re-exported here as :func:`plot_lap`).

``run_lts(config_path, ...)`` is the library side of ``inerter lts``: it reads an lts stage config
(``configs/lts/*.yaml``: car, track, line, method, method settings, road, sectors, seed), solves
the lap with the method chosen from :data:`METHODS` (``qss`` here, ``mloa`` dispatched to
:mod:`inerter.solver.ocp.mloa`), writes the artefact and returns the JSON report.

Artefact layout (``inerter-lap/1``): root attrs ``summary`` (the report JSON) and provenance;
``/lap`` attrs (method, lap_time_s, converged, solve_time_s, info as JSON); ``/sectors``
(``bounds_m``, ``times_s``); ``/histories`` (one dataset per signal on the samples ``s``);
``/line`` (``x``, ``y`` of the driven line); ``/ggv`` (``v``, ``frac``, ``ay_max``, ``ax_acc``,
``ax_brk``, and ``ay_brk``, ``brk_min``, ``brk_max`` with ``trail_braking``; QSS only);
``/load_frf`` (MLOA: ``freq_hz`` and the linearised road-to-load FRF magnitudes ``vertical`` and
``full``, (n_f, 2), of ``lap_linear.lap_load_modes``); ``/car`` (the car summary; tyres, gearbox
and brakes as subgroups).
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from inerter.artefact import read_artefact, read_tree, write_artefact, write_tree
from inerter.config import ConfigNode, load_yaml
from inerter.errors import AnalysisError, InputError
from inerter.solver.ocp.lap_plots import plot_lap

SCHEMA = "inerter-lap/1"


@dataclasses.dataclass
class LapResult:
    """One simulated lap.  Histories are arrays on the samples ``histories["s"]`` [m]."""

    method: str
    lap_time_s: float
    converged: bool
    solve_time_s: float
    sector_bounds_m: np.ndarray
    sector_times_s: np.ndarray
    histories: dict
    line_xy: tuple[np.ndarray, np.ndarray] | None = None
    ggv: dict | None = None
    info: dict = dataclasses.field(default_factory=dict)
    car: dict | None = None  # the car's summary (LapCar.summary())
    #: the lap model's road-to-load FRFs linearised at the lap's states (MLOA:
    #: ``lap_linear.lap_load_modes``: ``freq_hz``, ``vertical`` and ``full``, (n_f, 2) [N/m])
    load_frf: dict | None = None
    #: what a warm start of another lap needs (MLOA: its decision and flying start); not written
    warm: dict | None = None

    def report(self) -> dict:
        """The JSON-serialisable summary (the ``--json`` output)."""
        v = np.asarray(self.histories.get("v", []), float)
        rep = {
            "method": self.method,
            "lap_time_s": float(self.lap_time_s),
            "converged": bool(self.converged),
            "solve_time_s": float(self.solve_time_s),
            "sector_times_s": [float(x) for x in self.sector_times_s],
            "sector_bounds_m": [float(x) for x in self.sector_bounds_m],
        }
        if v.size:
            rep.update(
                v_max_kmh=float(v.max() * 3.6),
                v_min_kmh=float(v.min() * 3.6),
                v_mean_kmh=float(self.sector_bounds_m[-1] / self.lap_time_s * 3.6),
            )
        rep.update(self.info)
        return rep


def sector_times(s: np.ndarray, t: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """Time spent in each sector [s]; ``bounds`` = [0, b1, ..., length] distances [m]."""
    tb = np.interp(bounds, s, t)
    return np.diff(tb)


# -- artefact -------------------------------------------------------------------------------
def write_lap(
    path,
    result: LapResult,
    *,
    report: dict,
    config_text=None,
    config_path=None,
    inputs=(),
    seeds=None,
    force=False,
) -> Path:
    """Write ``result`` as an ``inerter-lap/1`` artefact (atomic; refuses to overwrite unless ``force``)."""
    from inerter.artefact import to_json

    def fill(h5):
        h5.attrs["summary"] = to_json(report)
        g = h5.create_group("lap")
        for k in ("method", "lap_time_s", "converged", "solve_time_s"):
            g.attrs[k] = getattr(result, k)
        g.attrs["info"] = to_json(result.info)
        write_tree(
            h5.create_group("sectors"),
            {
                "bounds_m": np.asarray(result.sector_bounds_m, float),
                "times_s": np.asarray(result.sector_times_s, float),
            },
        )
        hist = {k: np.asarray(v) for k, v in result.histories.items()}
        write_tree(h5.create_group("histories"), hist)
        if result.line_xy is not None:
            write_tree(
                h5.create_group("line"),
                {"x": np.asarray(result.line_xy[0], float), "y": np.asarray(result.line_xy[1], float)},
            )
        if result.ggv is not None:
            write_tree(h5.create_group("ggv"), {k: np.asarray(v, float) for k, v in result.ggv.items()})
        if result.load_frf is not None:
            write_tree(h5.create_group("load_frf"),
                       {k: np.asarray(v, float) for k, v in result.load_frf.items()})
        if result.car is not None:
            write_tree(h5.create_group("car"), {k: ("" if v is None else v) for k, v in result.car.items()})

    return write_artefact(
        path,
        SCHEMA,
        fill,
        config_text=config_text,
        config_path=config_path,
        inputs=inputs,
        seeds=seeds,
        force=force,
    )


def read_lap(path) -> LapResult:
    """Read an ``inerter-lap/1`` artefact back into a :class:`LapResult`."""
    with read_artefact(path, SCHEMA) as h5:
        a = h5["lap"].attrs
        sec = read_tree(h5["sectors"])
        hist = read_tree(h5["histories"])
        line = read_tree(h5["line"]) if "line" in h5 else None
        ggv = read_tree(h5["ggv"]) if "ggv" in h5 else None
        car = read_tree(h5["car"]) if "car" in h5 else None
        load_frf = read_tree(h5["load_frf"]) if "load_frf" in h5 else None
        info = json.loads(a["info"]) if "info" in a else {}
        return LapResult(
            method=str(a["method"]),
            lap_time_s=float(a["lap_time_s"]),
            converged=bool(a["converged"]),
            solve_time_s=float(a["solve_time_s"]),
            sector_bounds_m=sec["bounds_m"],
            sector_times_s=sec["times_s"],
            histories=hist,
            line_xy=None if line is None else (line["x"], line["y"]),
            ggv=ggv,
            info=info,
            car=car,
            load_frf=load_frf,
        )


# -- methods --------------------------------------------------------------------------------
@dataclasses.dataclass
class LapProblem:
    """Everything a method needs: the car, the track (for MLOA), the line, settings and extras."""

    car: object
    line: object  # a Track-like line (s, x, y, kappa, closed, length)
    track: object | None = None  # the circuit with widths (MLOA)
    settings: ConfigNode | None = None
    ride: object | None = None  # ride parameters (path or CarParameters) for the suspension
    road: object | None = None
    progress: bool = True
    warm: dict | None = None  # a warm start (another lap's ``LapResult.warm``; MLOA)
    line_given: bool = False  # the line is a file (``line:``/``--line``), not planned on the track


def _method_qss(p: LapProblem) -> LapResult:
    from inerter.solver.ocp.qss import QSSOptions, qss_histories, solve_qss

    opt = QSSOptions.from_node(p.settings) if p.settings is not None else QSSOptions()
    if p.settings is not None:
        p.settings.done()
    car, info = p.car, {}
    if p.ride is not None:  # the suspension enters the QSS through its quasi-static heave rates
        from inerter.model.vehicle.ride_link import with_ride

        car, heave = with_ride(car, p.ride)
        if heave is not None:
            info["heave_rates_N_per_m"] = [float(heave[0]), float(heave[1])]
    res = solve_qss(car, p.line, opt)
    hist = qss_histories(car, res)
    g = res["ggv"]
    return LapResult(
        "qss",
        res["lap_time_s"],
        True,
        res["solve_time_s"],
        np.array([]),
        np.array([]),
        hist,
        ggv=g.tables(),
        info={"boost_energy_J": res["boost_energy_J"], **info},
    )


def _method_mloa(p: LapProblem) -> LapResult:
    try:
        from inerter.solver.ocp.mloa import MloaSettings, solve_mloa
    except ImportError as exc:  # the MLOA module is another stage's; say so plainly
        raise AnalysisError(f"the mloa method is not available: {exc}") from None
    from inerter.solver.ocp.qss import solve_qss

    st = MloaSettings.from_config(p.settings) if p.settings is not None else MloaSettings()
    if p.settings is not None:
        p.settings.done()
    if p.track is None:
        raise InputError("the mloa method needs a track with widths", field="track", expected="a track file")
    kw = {} if p.warm is None else {"warm": p.warm}
    if p.line_given:
        # a given line: the MLOA's reference is the QSS on it (its speeds by the line's distance)
        ref = solve_qss(p.car, p.line)
        kw["v_ref"] = (ref["s"], ref["v"])
    else:
        # the MLOA plans its own lines within its own limits (track_margin + line_clearance): its
        # reference and the QSS it is compared with are on its minimum-curvature line, mapped to
        # the centreline distance, as solve_mloa's own (a level-1 line planned for the QSS uses
        # more of the track: on the Bahrain-like lap 128.45 s against 128.75 s, and the MLOA
        # started from that faster reference ended 0.18 s slower, in 1.5x the time; session 12)
        from inerter.solver.ocp.mloa_inputs import default_lines, mcp_path

        kw["lines"] = default_lines(p.track, st)
        ref = solve_qss(p.car, mcp_path(p.track, kw["lines"]))
    res = solve_mloa(p.car, p.track, st, ride=p.ride, road=p.road, progress=p.progress, **kw)
    hist = {k: np.asarray(v) for k, v in res.get("histories", {}).items()}
    hist.setdefault("s", np.asarray(res["s"], float))
    if "speed" in hist:  # the lap's speed is "v" here; the MLOA's body-frame lateral velocity is v_lateral
        if "v" in hist:
            hist["v_lateral"] = hist.pop("v")
        hist["v"] = hist["speed"]
    line_xy = (hist["x"], hist["y"]) if "x" in hist and "y" in hist else None  # the driven trajectory
    info = {
        k: res[k]
        for k in ("iterations", "message", "cost", "rms_deviation_m", "max_track_excess_m", "within_track",
                  "polish", "slip_limit_rad", "rev_limit", "jit")
        if res.get(k) is not None
    }
    info["qss_lap_time_s"] = ref["lap_time_s"]
    modes = res.get("load_modes")
    if modes is not None:
        info["tyre_load_peaks_hz"] = modes["peaks_hz"]
    return LapResult(
        "mloa",
        float(res["lap_time_s"]),
        bool(res.get("converged", False)),
        float(res.get("solve_time_s", 0.0)),
        np.array([]),
        np.array([]),
        hist,
        line_xy=line_xy,
        info=info,
        warm=res.get("warm"),
        load_frf=None if modes is None else {k: modes[k] for k in ("freq_hz", "vertical", "full")},
    )


def _method_qss_ride(p: LapProblem) -> LapResult:
    from inerter.solver.ocp.qss_ride import method_qss_ride

    return method_qss_ride(p, LapResult)


def _check_qss(node) -> None:
    from inerter.solver.ocp.qss import QSSOptions

    QSSOptions.from_node(node)


def _check_mloa(node) -> None:
    try:
        from inerter.solver.ocp.mloa import MloaSettings
    except ImportError:         # reported by the method itself when it runs
        return
    MloaSettings.from_config(node)


def _check_qss_ride(node) -> None:
    from inerter.solver.ocp.qss import QSSOptions
    from inerter.solver.ocp.qss_ride import RideOptions

    QSSOptions.from_node(node)
    RideOptions.from_node(node)


#: each method's settings parsed by :func:`load_lts`, before the car, the track and any planned
#: line: a bad key or value is one line (exit 2) before any work; the method parses the same
#: node again when it runs
SETTINGS_CHECKS: dict[str, Callable] = {"qss": _check_qss, "mloa": _check_mloa, "qss-ride": _check_qss_ride}


#: lap-time methods by name: ``f(LapProblem) -> LapResult``
METHODS: dict[str, Callable[[LapProblem], LapResult]] = {
    "qss": _method_qss,
    "mloa": _method_mloa,
    "qss-ride": _method_qss_ride,
}


def solve_lap(method: str, problem: LapProblem, sectors=None) -> LapResult:
    """Solve with ``METHODS[method]`` and fill the sector times (``sectors``: inner bounds [m])."""
    if method not in METHODS:
        raise InputError(
            f"unknown method {method!r}", field="method", expected="one of " + ", ".join(METHODS)
        )
    res = METHODS[method](problem)
    h = res.histories
    if "t" not in h and "v" in h:
        s, v = np.asarray(h["s"], float), np.asarray(h["v"], float)
        h["t"] = np.concatenate([[0.0], np.cumsum(2 * np.diff(s) / (v[1:] + v[:-1]))])
    length = float(getattr(problem.line, "length", h["s"][-1]))
    inner = np.asarray(sectors if sectors is not None else [length / 3, 2 * length / 3], float)
    if np.any(inner <= 0) or np.any(inner >= length) or np.any(np.diff(inner) <= 0):
        raise InputError(
            f"sector bounds {inner.tolist()} m",
            field="sectors",
            expected=f"increasing distances inside (0, {length:.1f}) m",
        )
    res.sector_bounds_m = np.concatenate([[0.0], inner, [length]])
    res.sector_times_s = sector_times(
        np.asarray(h["s"], float), np.asarray(h["t"], float), res.sector_bounds_m
    )
    if res.car is None and hasattr(problem.car, "summary"):
        res.car = problem.car.summary()
    if res.line_xy is None and hasattr(problem.line, "x"):
        res.line_xy = (np.asarray(problem.line.x), np.asarray(problem.line.y))
    return res


# -- the lts stage ------------------------------------------------------------------------------
def _path(node: ConfigNode, key: str, base: Path, override=None, required=True):
    if override is not None:
        node.raw(key, None)  # the config's value is overridden, not unknown
        p = Path(override)
        if not p.exists():
            raise InputError("file not found", file=p, field=f"--{key}")
        return p
    if key not in node:
        node.raw(key, None)
        if required:
            raise node.error(key, "missing required key", expected="a file path")
        return None
    rel = Path(node.string(key))
    p = rel if rel.is_absolute() else base / rel
    if not p.exists():
        raise node.error(key, f"file not found: {p}", expected="an existing file")
    return p


@dataclasses.dataclass
class LtsSetup:
    """An lts stage config resolved into a lap problem (:func:`load_lts`)."""

    problem: LapProblem
    method: str
    sectors: list | None
    seed: int
    config_path: Path
    config_text: str
    inputs: list  # input files (for provenance)
    line_label: str


def _check_lap_car(car, ride, car_path: Path, params_path: Path | None) -> None:
    """The MLOA's car and suspension fit together (masses, inertias), checked before any
    solving; an error names the file it is about (the ride set's fields: --params when given)."""
    from inerter.solver.ocp.mloa_vehicle import lap_masses, lap_ride

    try:
        lap_masses(car, lap_ride(car, ride))
    except InputError as exc:
        about_ride = (exc.field or "").startswith("ride") and params_path is not None
        file = exc.file or (params_path if about_ride else car_path)
        raise InputError(exc.message, file=file, field=exc.field, expected=exc.expected) from None


def load_lts(
    config: str | Path,
    *,
    params=None,
    method=None,
    track=None,
    car=None,
    line=None,
    seed: int | None = None,
    progress: bool = True,
) -> LtsSetup:
    """Read an lts stage config and its inputs into an :class:`LtsSetup` (no solving, no writing).

    Parameters
    ----------
    config : path
        lts stage config (see the module docstring and ``configs/lts/*.yaml``).
    params : path or CarParameters, optional
        Ride parameter set for the suspension (an ``inerter-params/1`` file, a car ride YAML or
        the object); overrides the car config's ``ride:``.
    method, track, car, line : optional
        Overrides of the config's keys (CLI options).
    seed : int, optional
        Overrides the config's ``seed`` (road profile synthesis).
    progress : bool
        Let the method show its progress.
    """
    from inerter.model.vehicle.car import load_car
    from inerter.model.vehicle.ride_link import load_ride
    from inerter.track.io import load_raceline, load_track

    cfg_path = Path(config)
    root, text = load_yaml(cfg_path)
    base = cfg_path.resolve().parent
    cfg_method = root.string("method", "qss", choices=list(METHODS))
    meth = method or cfg_method
    if meth not in METHODS:
        raise InputError(
            f"unknown method {meth!r}", field="--method", expected="one of " + ", ".join(METHODS)
        )
    car_path = _path(root, "car", base, car)
    track_path = _path(root, "track", base, track, required=False)
    planned = None
    if line is None and root.raw("line", None) in PLANNED_LINES:
        planned = root.string("line")  # a level-1 line planned on the track
        line_path = None
    else:
        line_path = _path(root, "line", base, line, required=False)
    step = root.quantity("step", "m", 5.0, min=0.1, max=50.0)
    smooth = root.quantity("smoothing_length", "m", None, min=0.0)
    sectors = root.quantities("sectors", "m", None, min=0.0)
    seed_v = root.integer("seed", 1, min=0) if seed is None else int(seed)
    if seed_v < 0:
        raise InputError(f"got {seed_v}", field="--seed", expected="a seed >= 0")
    settings = root.sub(meth, {})
    if meth in SETTINGS_CHECKS:
        SETTINGS_CHECKS[meth](settings)
        settings.done()
    for other in METHODS:
        if other != meth:
            root.raw(other, None)  # settings of the other method may stay in the file
    road_node = root.sub("road", None)
    root.done()
    if track_path is None and line_path is None and planned is None:
        raise root.error("line", "neither a line nor a track given", expected="line: or track: (a file path)")
    params_path = None
    if isinstance(params, (str, Path)):
        params_path = Path(params)
        if not params_path.exists():
            raise InputError("file not found", file=params_path, field="--params")
    ride = load_ride(params) if params is not None else None  # parsed once: a bad file is exit 2 here

    car_obj, _ = load_car(car_path)
    if ride is None:
        ride = car_obj.ride
    trk = load_track(track_path, smoothing_length=smooth, ds=step) if track_path is not None else None
    if meth == "mloa":
        if trk is None:
            raise InputError("the mloa method needs a track with widths", file=cfg_path, field="track",
                             expected="a track file")
        _check_lap_car(car_obj, ride, car_path, params_path)
    if planned is not None:
        if trk is None:
            raise root.error("line", f"{planned!r} is planned on a track", expected="a track: file as well")
        ln = planned_line(trk, planned, step)
    else:
        ln = load_raceline(line_path, trk, smoothing_length=smooth, ds=step) if line_path is not None else trk
    road = None
    if road_node is not None:
        from inerter.track.road import profile_from_config

        road = profile_from_config(road_node, float((trk or ln).length), seed=seed_v, base_dir=base)
    inputs = [p for p in (car_path, track_path, line_path, params_path) if p is not None]
    return LtsSetup(
        LapProblem(car_obj, ln, trk, settings, ride, road, progress, line_given=line_path is not None),
        meth,
        sectors,
        seed_v,
        cfg_path,
        text,
        inputs,
        str(line_path or planned or track_path),
    )


def run_lts(
    config: str | Path,
    *,
    output: str | Path,
    params=None,
    method=None,
    track=None,
    car=None,
    line=None,
    plots=None,
    force: bool = False,
    seed: int | None = None,
    progress: bool = True,
) -> dict:
    """Run the lts stage: :func:`load_lts`, solve the lap, write ``output``, return the report.

    ``plots`` is a folder for PNG plots; the other arguments are those of :func:`load_lts`.
    """
    st = load_lts(
        config, params=params, method=method, track=track, car=car, line=line, seed=seed, progress=progress
    )
    res = solve_lap(st.method, st.problem, st.sectors)
    report = res.report()
    report.update(
        car=st.problem.car.name,
        line=st.line_label,
        line_length_m=float(st.problem.line.length),
        n_points=int(len(st.problem.line.s)),
        seed=st.seed,
        output=str(output),
    )
    if st.method == "qss" and st.problem.road is not None:
        report["note"] = "qss is quasi-static: the road profile does not affect it"
    report["plots"] = [str(p) for p in plot_lap(res, Path(plots))] if plots is not None else []
    write_lap(
        output,
        res,
        report=report,
        config_text=st.config_text,
        config_path=st.config_path,
        inputs=st.inputs,
        seeds={"road": st.seed},
        force=force,
    )
    return report


#: level-1 lines (MLOA level 1, :mod:`inerter.solver.ocp.line`) that ``line:`` may name instead of a file
PLANNED_LINES = ("min_curvature", "shortest")


def planned_line(track, kind: str, step: float):
    """The minimum-curvature or shortest path within ``track``'s limits as a Track (eq. 6.30-6.35)."""
    from inerter.solver.ocp.line import plan

    lv = plan(track, ds=step)
    eps = np.zeros(lv.n_sections) if kind == "min_curvature" else np.ones(lv.n_sections)
    return lv.line_track(eps)
