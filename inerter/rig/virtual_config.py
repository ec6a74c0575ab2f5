"""Configuration of a virtual rig session (configs/rig/*.yaml), read into plain objects.

Top-level keys: ``vehicle``, ``seed``, ``rates`` (internal, export), ``sweep`` (f_start,
f_end, duration), ``car``, ``suspension`` (network + front/rear values), ``effects``
(see :mod:`inerter.rig.virtual_effects`), ``setups``, ``runs``, ``noise`` (sensor noise
standard deviations), ``resolution`` (ADC steps), ``static_tests``.  All quantities accept
unit strings; unknown keys are errors.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from inerter.config.limits import MAX_TRACK, MAX_WHEELBASE
from inerter.config.node import ConfigNode
from inerter.errors import InputError
from inerter.model.networks import LAYOUTS, parse_network
from inerter.model.tyres.vertical import make_vertical_tyre
from inerter.rig.virtual_effects import TruthSpec, load_effects

MODES = ("heave", "pitch", "roll", "warp")
#: default sensor noise (standard deviation per sample at the export rate, SI)
NOISE_DEFAULTS = {
    "actuator_disp": "5 um",
    "pad_acc": "0.02 m/s^2",
    "pad_load": "3 N",
    "body_acc": "0.02 m/s^2",
    "hub_acc": "0.05 m/s^2",
    "strut_disp": "10 um",
}
#: default ADC resolution per channel type (powers of two in SI, well below the noise), 0 = none
RESOLUTION_DEFAULTS = {
    "actuator_disp": 2.0**-20,
    "pad_acc": 2.0**-8,
    "pad_load": 2.0**-2,
    "body_acc": 2.0**-8,
    "hub_acc": 2.0**-7,
    "strut_disp": 2.0**-20,
}
NOISE_UNITS = {
    "actuator_disp": "m",
    "pad_acc": "m/s^2",
    "pad_load": "N",
    "body_acc": "m/s^2",
    "hub_acc": "m/s^2",
    "strut_disp": "m",
}
#: the largest noise standard deviation (and ADC step) a session may ask for, per channel type:
#: about the size of the signals themselves (a 100 mm post stroke, 50 g, 20 kN), so a value
#: above it is a unit slip (noise in parsecs was simulated)
NOISE_MAX = {"actuator_disp": 0.1, "pad_acc": 500.0, "pad_load": 2.0e4, "body_acc": 500.0,
             "hub_acc": 500.0, "strut_disp": 0.1}


@dataclass
class RunSpec:
    """One run of the session."""

    id: str
    setup: str
    mode: str
    amplitude: float  # [m] at f_start
    f_start: float
    f_end: float
    duration: float


@dataclass
class SetupSpec:
    """One physical setup: per-axle value overrides, inerters fitted or not."""

    id: str
    inerter: bool
    values: dict  # axle -> {name: value}
    description: str


@dataclass
class SessionSpec:
    """A whole virtual session."""

    vehicle: str
    seed: int
    fs_internal: float
    fs_export: float
    car: dict
    tyres: dict  # axle -> tyre object
    spec: TruthSpec
    setups: dict
    runs: list
    noise: dict
    static_tests: dict
    resolution: dict = field(default_factory=dict)


def _axle_values(node: ConfigNode, names, file_field: str) -> dict:
    out = {}
    for ax in ("front", "rear"):
        sub = node.sub(ax)
        out[ax] = {}
        for key in sub.keys():
            unit = {"k": "N/m", "c": "N*s/m", "b": "kg"}.get(key[:1])
            if unit is None or (names is not None and key not in names):
                raise sub.error(
                    key, f"unknown network parameter {key!r}", expected="one of " + ", ".join(names or ())
                )
            out[ax][key] = sub.quantity(key, unit, min=0.0)
        sub.done()
    return out


def load_session(node: ConfigNode) -> SessionSpec:
    """Read and validate a session config (see the module docstring)."""
    vehicle = node.string("vehicle", "virtual car")
    seed = node.integer("seed", 1, min=0)
    rates = node.sub("rates", {})
    fs_int = rates.quantity("internal", "Hz", 2000.0, min=100.0)
    fs_exp = rates.quantity("export", "Hz", 200.0, min=10.0)
    rates.done()
    if fs_int < fs_exp or abs(fs_int / fs_exp - round(fs_int / fs_exp)) > 1e-9:
        raise node.error(
            "rates.internal",
            f"{fs_int:g} Hz is not a multiple of the export rate {fs_exp:g} Hz",
            expected="an integer multiple",
        )
    sw = node.sub("sweep", {})
    f0 = sw.quantity("f_start", "Hz", 0.5, min=0.01)
    f1 = sw.quantity("f_end", "Hz", 40.0, min=0.02)
    dur = sw.quantity("duration", "s", 60.0, min=1.0)
    sw.done()
    if f1 <= f0:
        raise node.error("sweep.f_end", f"{f1:g} Hz is not above f_start", expected="f_end > f_start")
    if fs_exp < 2.5 * f1:
        raise node.error(
            "rates.export", f"{fs_exp:g} Hz is below 2.5 x f_end", expected=f">= {2.5 * f1:g} Hz"
        )
    c = node.sub("car")
    car = {
        "sprung_mass": c.quantity("sprung_mass", "kg", min=0, strict_min=True),
        "pitch_inertia": c.quantity("pitch_inertia", "kg*m^2", min=0, strict_min=True),
        "roll_inertia": c.quantity("roll_inertia", "kg*m^2", min=0, strict_min=True),
        "wheelbase": c.quantity("wheelbase", "m", min=0, strict_min=True, max=MAX_WHEELBASE),
        "front_weight_distribution": c.quantity("front_weight_distribution", "1", min=0.05, max=0.95),
        "track_front": c.quantity("track_front", "m", min=0, strict_min=True, max=MAX_TRACK),
        "track_rear": c.quantity("track_rear", "m", min=0, strict_min=True, max=MAX_TRACK),
    }
    # (an installation ratio, wheel travel over damper travel, is ~0.5-2 on a racing car)
    for key, unit, top in (("unsprung_mass", "kg", 1000.0), ("installation_ratio", "1", 10.0)):
        sub = c.sub(key)
        car[key] = {ax: sub.quantity(ax, unit, min=0, strict_min=True, max=top) for ax in ("front", "rear")}
        sub.done()
    tn = c.sub("tyre")
    model = tn.string("model")
    tyres = {}
    for ax in ("front", "rear"):
        tnode = tn.sub(ax)
        tyres[ax] = make_vertical_tyre(model, tnode, file=tn.file, field=tn.key("model"))
        tnode.done()
    tn.done()
    c.done()
    s = node.sub("suspension")
    net_text = s.string("network")
    expr = LAYOUTS.get(net_text, net_text)
    base_vals = _axle_values(s, None, "suspension")
    s.done()
    spec = TruthSpec(expression=expr, values=base_vals)
    if "k_i" in parse_network(expr, file=node.file, field="suspension.network").parameters:
        spec.installation_spring = "k_i"
    for eff in load_effects(node.sub("effects", {})):
        try:
            eff.apply(spec)
        except InputError as err:
            raise InputError(err.message, file=node.file, field=err.field, expected=err.expected) from None
        spec.applied.append(eff.name)
    if spec.tyre is not None:
        tyres = dict(spec.tyre)
    net = parse_network(spec.expression, file=node.file, field="suspension.network")
    names = set(net.parameters)
    for ax in ("front", "rear"):
        extra = set(spec.values[ax]) - names
        if extra:
            raise node.error(
                f"suspension.{ax}.{sorted(extra)[0]}",
                "not a parameter of the network",
                expected="one of " + ", ".join(net.parameters),
            )
    setups = {}
    for sn in node.items("setups"):
        sid = sn.string("id")
        inert = sn.boolean("inerter", True)
        vals = (
            _axle_values(sn.sub("values"), names, "values") if "values" in sn else {"front": {}, "rear": {}}
        )
        if not inert and any(net.kinds.get(k) == "inerter" for ax in vals for k in vals[ax]):
            raise sn.error(
                "values",
                "inertance given for a setup without inerters",
                expected="no b_* values when inerter is false",
            )
        desc = sn.string("description", "")
        sn.done()
        if sid in setups:
            raise sn.error("id", f"duplicate setup id {sid!r}")
        setups[sid] = SetupSpec(sid, inert, vals, desc)
    runs = []
    for i, rn in enumerate(node.items("runs")):
        sid = rn.string("setup", choices=list(setups))
        mode = rn.string("mode", choices=MODES)
        amp = rn.quantity("amplitude", "m", min=0, strict_min=True, max=0.1)
        rid = rn.string("id", f"r{i + 1:02d}_{sid}_{mode}_{amp * 1e3:g}mm".replace(".", "p"))
        runs.append(
            RunSpec(
                rid,
                sid,
                mode,
                amp,
                rn.quantity("f_start", "Hz", f0, min=0.01),
                rn.quantity("f_end", "Hz", f1, min=0.02),
                rn.quantity("duration", "s", dur, min=1.0),
            )
        )
        rn.done()
    if not runs:
        raise node.error("runs", "no runs", expected="at least one run")
    if len({r.id for r in runs}) != len(runs):
        raise node.error("runs", "duplicate run ids")
    nn = node.sub("noise", {})
    noise = {k: nn.quantity(k, NOISE_UNITS[k], NOISE_DEFAULTS[k], min=0.0, max=NOISE_MAX[k])
             for k in NOISE_UNITS}
    noise["corner_weight"] = nn.quantity("corner_weight", "kg", "0.2 kg", min=0.0)
    nn.done()
    rn_ = node.sub("resolution", {})
    resolution = {k: rn_.quantity(k, NOISE_UNITS[k], RESOLUTION_DEFAULTS[k], min=0.0, max=NOISE_MAX[k])
                  for k in NOISE_UNITS}
    rn_.done()
    st = node.sub("static_tests", {})
    static = {
        "frequency": st.quantity("unsprung_frequency", "Hz", 6.0, min=0.1),
        "amplitude": st.quantity("unsprung_amplitude", "m", "2 mm", min=0, strict_min=True),
        "ir_amplitude": st.quantity("ir_amplitude", "m", "20 mm", min=0, strict_min=True),
        "duration": st.quantity("duration", "s", 5.0, min=0.5),
    }
    st.done()
    node.done()
    if spec.unsprung_growth and net.kinds.get(spec.inertance_name) != "inerter":
        raise InputError(
            f"unsprung_mass_from_inertance: {spec.inertance_name!r} is not an inerter of the network",
            file=node.file,
            field="effects.unsprung_mass_from_inertance.inertance",
        )
    return SessionSpec(
        vehicle, seed, fs_int, fs_exp, car, tyres, spec, setups, runs, noise, static, resolution=resolution
    )
