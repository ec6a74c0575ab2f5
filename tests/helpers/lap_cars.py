"""Lap cars with closed-form envelopes: the F1 config with friction-ellipse tyres and constant aero."""

from pathlib import Path

from inerter.model.vehicle.aero import ConstantAero
from inerter.model.vehicle.car import load_car
from inerter.model.vehicle.powertrain import Brakes, ConstantRolling
from inerter.model.vehicle.tyre import FrictionEllipseTyre

CARS = Path(__file__).resolve().parents[2] / "configs" / "cars"


def simple_car(cl_a=0.0, cd_a=0.0, mu=1.5, dmu=0.0, froll=0.0, weak="none", fz0=3000.0, balance=None):
    """The F1 car with ellipse tyres (mu = mu0 + dmu (Fz - fz0), both axles), aero ``cl_a``
    [m^2] split ``balance`` (front share; default like the weight, so both axles saturate
    together at a_x = 0), drag ``cd_a`` [m^2], rolling force ``froll`` [N], ideal brake split."""
    car, _ = load_car(CARS / "f1_shanghai.yaml")
    tyre = FrictionEllipseTyre(fz0=fz0, mu_x=mu, mu_y=mu, dmu_x_dfz=dmu, dmu_y_dfz=dmu, radius=0.33)
    bal = car.lr / car.wheelbase if balance is None else balance
    return car.replace(
        tyre_front=tyre,
        tyre_rear=tyre,
        aero=ConstantAero(cd_a, bal * cl_a, (1 - bal) * cl_a, 1.2),
        rolling=ConstantRolling(froll),
        brakes=Brakes(weak_side=weak),
    )
