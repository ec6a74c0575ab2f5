"""The whole lap-time car: mass, geometry, aero, tyres, powertrain, brakes; and its YAML loader.

``load_car(path)`` reads a car config (``configs/cars/*.yaml``) into a :class:`LapCar`.  Numbers
are SI or unit strings ("733 kg", "11400 rpm"); unknown keys are errors.  Layout::

    name: ...
    mass: {total, yaw_inertia, pitch_inertia, unsprung_front, unsprung_rear}
    geometry: {wheelbase, cog_to_front_axle, cog_height, track_front, track_rear, lltd_front}
    aero: {model: constant | ride_height_map, ...}
    tyres: {front: {model: pacejka | friction_ellipse, ...}, rear: {...}}
    powertrain: {drive: rear | front | all, engine: {model: ...}, gearbox: {...}, electric: {...}}
    brakes: {max_torque, bias: <front share> | ideal, weak_side_limit}
    rolling_resistance: {model: constant, coefficient}
    ride_height: {front, rear, heave_rate_front, heave_rate_rear}   # needed by ride-height aero maps
    ride: <path to an inerter-params/1 file or a car ride YAML>       # optional, the suspension
    gravity: 9.81 m/s^2
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from inerter.config import ConfigNode, load_yaml
from inerter.config.limits import MAX_RIDE_HEIGHT, MAX_TRACK, MAX_WHEELBASE
from inerter.errors import InputError
from inerter.model.vehicle.aero import AEROS, Aero, check_ride_height_map
from inerter.model.vehicle.powertrain import ENGINES, ROLLING, Brakes, Engine, Gearbox, RollingResistance
from inerter.model.vehicle.tyre import TYRES, LapTyre

DRIVES = ("rear", "front", "all")


@dataclasses.dataclass
class ElectricBoost:
    """An electric motor adding torque at the engine shaft (hybrid), limited by power, torque and energy."""

    power: float  # [W] deliverable shaft power (after the motor's losses)
    max_torque: float  # [N m] at the engine shaft
    min_speed: float = 0.0  # [m/s] road speed below which it is not used
    energy: float = math.inf  # [J] store energy usable per lap
    efficiency: float = 1.0  # [-] shaft energy = efficiency * energy drawn from the store

    def torque(self, omega):
        """Boost torque [N m] available at engine speed ``omega`` [rad/s] (numpy)."""
        return np.minimum(self.max_torque, self.power / np.maximum(omega, 1e-3))


@dataclasses.dataclass
class RideHeight:
    """Static ride heights and axle heave rates for quasi-static ride heights (QSS, aero maps)."""

    front: float  # [m] static front ride height
    rear: float  # [m] static rear ride height
    heave_rate_front: float  # [N/m] front axle (both wheels, suspension in series with tyre)
    heave_rate_rear: float  # [N/m] rear axle

    def heights(self, dfz_front, dfz_rear):
        """Ride heights [m] for axle load changes [N] above static (downforce, load transfer)."""
        return self.front - dfz_front / self.heave_rate_front, self.rear - dfz_rear / self.heave_rate_rear


@dataclasses.dataclass
class LapCar:
    """A lap-time car.  All fields SI."""

    name: str
    mass: float  # [kg] total, with driver
    lf: float  # [m] CoG to front axle
    lr: float  # [m] CoG to rear axle
    h_cog: float  # [m] CoG height
    track_front: float  # [m]
    track_rear: float  # [m]
    lltd_front: float  # [-] share of the lateral load-transfer moment on the front axle
    aero: Aero
    tyre_front: LapTyre
    tyre_rear: LapTyre
    engine: Engine
    gearbox: Gearbox
    brakes: Brakes
    rolling: RollingResistance
    drive: str = "rear"
    yaw_inertia: float = 0.0  # [kg m^2]
    pitch_inertia: float = 0.0  # [kg m^2]
    unsprung_front: float = 0.0  # [kg] per axle
    unsprung_rear: float = 0.0  # [kg] per axle
    electric: ElectricBoost | None = None
    ride_height: RideHeight | None = None
    ride: Path | None = None
    gravity: float = 9.81
    source: str = ""

    @property
    def wheelbase(self) -> float:
        return self.lf + self.lr

    @property
    def driven_tyre(self) -> LapTyre:
        return self.tyre_front if self.drive == "front" else self.tyre_rear

    def replace(self, **changes) -> LapCar:
        """A copy with some fields changed (sensitivity studies)."""
        return dataclasses.replace(self, **changes)

    def summary(self) -> dict:
        """Plain-data description for reports and artefacts."""
        return {
            "name": self.name,
            "mass_kg": self.mass,
            "lf_m": self.lf,
            "lr_m": self.lr,
            "h_cog_m": self.h_cog,
            "track_front_m": self.track_front,
            "track_rear_m": self.track_rear,
            "lltd_front": self.lltd_front,
            "aero": self.aero.name,
            "tyre_front": self.tyre_front.name,
            "tyre_rear": self.tyre_rear.name,
            "engine": self.engine.name,
            "drive": self.drive,
            "gears": len(self.gearbox.ratios),
            "electric": self.electric is not None,
            "ride": None if self.ride is None else str(self.ride),
            "tyres": {"front": self.tyre_front.to_dict(), "rear": self.tyre_rear.to_dict()},
            "gearbox": self.gearbox.to_dict(),
            "brakes": self.brakes.to_dict(),
        }


def _load_ride_height(node: ConfigNode | None) -> RideHeight | None:
    if node is None:
        return None
    rh = RideHeight(
        node.quantity("front", "m", min=0.0, max=MAX_RIDE_HEIGHT),
        node.quantity("rear", "m", min=0.0, max=MAX_RIDE_HEIGHT),
        node.quantity("heave_rate_front", "N/m", min=0.0, strict_min=True),
        node.quantity("heave_rate_rear", "N/m", min=0.0, strict_min=True),
    )
    node.done()
    return rh


def _load_electric(node: ConfigNode | None) -> ElectricBoost | None:
    if node is None:
        return None
    e = ElectricBoost(
        node.quantity("power", "W", min=0.0, strict_min=True),
        node.quantity("max_torque", "N*m", min=0.0, strict_min=True),
        node.quantity("min_speed", "m/s", 0.0, min=0.0),
        node.quantity("energy", "J", None, min=0.0) or math.inf,
        node.quantity("efficiency", "1", 1.0, min=0.0, max=1.0, strict_min=True),
    )
    node.done()
    return e


def car_from_node(root: ConfigNode, base_dir: Path) -> LapCar:
    """Build a :class:`LapCar` from a parsed config mapping (see the module docstring)."""
    name = root.string("name", "car")
    source = root.string("source", "")
    gravity = root.quantity("gravity", "m/s^2", 9.81, min=0.0, strict_min=True)

    m = root.sub("mass")
    mass = m.quantity("total", "kg", min=0.0, strict_min=True)
    izz = m.quantity("yaw_inertia", "kg*m^2", 0.0, min=0.0)
    iyy = m.quantity("pitch_inertia", "kg*m^2", 0.0, min=0.0)
    muf = m.quantity("unsprung_front", "kg", 0.0, min=0.0)
    mur = m.quantity("unsprung_rear", "kg", 0.0, min=0.0)
    m.done()

    g = root.sub("geometry")
    wb = g.quantity("wheelbase", "m", min=0.0, strict_min=True, max=MAX_WHEELBASE)
    lf = g.quantity("cog_to_front_axle", "m", min=0.0, max=wb)
    lr = wb - lf
    h = g.quantity("cog_height", "m", min=0.0, max=wb)   # (no car's CoG sits above its wheelbase)
    tf = g.quantity("track_front", "m", min=0.0, strict_min=True, max=MAX_TRACK)
    tr = g.quantity("track_rear", "m", min=0.0, strict_min=True, max=MAX_TRACK)
    lltd = g.quantity("lltd_front", "1", lr / wb, min=0.0, max=1.0)
    g.done()

    aero_node = root.sub("aero")
    aero = AEROS.build(aero_node, base_dir=base_dir)

    t = root.sub("tyres")
    tyre_f = TYRES.build(t.sub("front"), base_dir=base_dir)
    tyre_r = TYRES.build(t.sub("rear"), base_dir=base_dir)
    t.done()

    p = root.sub("powertrain")
    drive = p.string("drive", "rear", choices=DRIVES)
    engine = ENGINES.build(p.sub("engine"), base_dir=base_dir)
    gearbox = Gearbox.from_config(p.sub("gearbox"))
    electric = _load_electric(p.sub("electric", None))
    p.done()
    if engine.omega_max < math.inf and gearbox.shift_speed.max() > 1.5 * engine.omega_max:
        raise InputError(
            "gearbox shift speeds far above the engine's speed range",
            file=root.file,
            field="powertrain.gearbox.shift_speed",
            expected=f"<= {engine.omega_max:g} rad/s",
        )

    brakes = Brakes.from_config(root.sub("brakes", {}))
    rolling = ROLLING.build(root.sub("rolling_resistance", {"coefficient": 0.0}))
    ride_h = _load_ride_height(root.sub("ride_height", None))
    if aero.depends_on_ride_height and ride_h is None:
        raise root.error(
            "ride_height",
            "the ride-height aero map needs static ride heights and heave rates",
            expected="a ride_height: {front, rear, heave_rate_front, heave_rate_rear} mapping",
        )
    if aero.depends_on_ride_height:
        check_ride_height_map(aero, ride_h.front, ride_h.rear, aero_node)
    ride = None
    if "ride" in root:
        rel = root.string("ride")
        ride = Path(rel) if Path(rel).is_absolute() else base_dir / rel
        if not ride.exists():
            raise root.error("ride", f"file not found: {ride}", expected="a params .h5 or a car ride YAML")
    root.done()
    return LapCar(
        name=name,
        mass=mass,
        lf=lf,
        lr=lr,
        h_cog=h,
        track_front=tf,
        track_rear=tr,
        lltd_front=lltd,
        aero=aero,
        tyre_front=tyre_f,
        tyre_rear=tyre_r,
        engine=engine,
        gearbox=gearbox,
        brakes=brakes,
        rolling=rolling,
        drive=drive,
        yaw_inertia=izz,
        pitch_inertia=iyy,
        unsprung_front=muf,
        unsprung_rear=mur,
        electric=electric,
        ride_height=ride_h,
        ride=ride,
        gravity=gravity,
        source=source,
    )


def load_car(path: str | Path) -> tuple[LapCar, str]:
    """Load a lap-time car config.

    Returns
    -------
    car : LapCar
    text : str
        The YAML text (for artefact provenance).
    """
    node, text = load_yaml(path)
    return car_from_node(node, Path(path).resolve().parent), text
