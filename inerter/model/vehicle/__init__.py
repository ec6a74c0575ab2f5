"""Lap-time vehicle: submodels (tyre, aero, engine, gearbox, brakes, rolling resistance), the car
config loader, quasi-static loads and the g-g-V envelope (thesis chapter 6, sec. 6.2).

Submodels are small classes chosen by name from registries (:data:`TYRES`, :data:`AEROS`,
:data:`ENGINES`, :data:`ROLLING`); their force/torque methods accept floats, numpy arrays and
casadi symbols.  The 9-DOF dynamics and the driver live in :mod:`.dynamics` and :mod:`.driver`.
"""

from inerter.model.vehicle.aero import AEROS, Aero, ConstantAero, RideHeightMapAero
from inerter.model.vehicle.car import ElectricBoost, LapCar, RideHeight, car_from_node, load_car
from inerter.model.vehicle.envelope import GGV, compute_ggv, drive_force
from inerter.model.vehicle.loads import aero_state, car_wheel_loads, wheel_loads
from inerter.model.vehicle.powertrain import (
    ENGINES,
    ROLLING,
    Brakes,
    Engine,
    Gearbox,
    PowerCurveEngine,
    RollingResistance,
    TorqueMapEngine,
)
from inerter.model.vehicle.tyre import TYRES, FrictionEllipseTyre, LapTyre, PacejkaTyre, transient_slip_rate

__all__ = [
    "AEROS",
    "Aero",
    "ConstantAero",
    "RideHeightMapAero",
    "ElectricBoost",
    "LapCar",
    "RideHeight",
    "car_from_node",
    "load_car",
    "GGV",
    "compute_ggv",
    "drive_force",
    "aero_state",
    "car_wheel_loads",
    "wheel_loads",
    "ENGINES",
    "ROLLING",
    "Brakes",
    "Engine",
    "Gearbox",
    "PowerCurveEngine",
    "RollingResistance",
    "TorqueMapEngine",
    "TYRES",
    "FrictionEllipseTyre",
    "LapTyre",
    "PacejkaTyre",
    "transient_slip_rate",
]
