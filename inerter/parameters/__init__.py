"""Parameter sets: cars (:mod:`inerter.parameters.car`) and the inerter-params/1 file."""

from inerter.parameters.car import AXLES, CORNERS, Axle, CarParameters, Corner, NetworkSpec, TyreSpec

__all__ = ["AXLES", "CORNERS", "Axle", "CarParameters", "Corner", "NetworkSpec", "TyreSpec"]
