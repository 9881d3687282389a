"""The AUV depth plant, its actuator and its disturbances."""

from fuzzysmc.plants.actuator import Actuator
from fuzzysmc.plants.depth import DepthPlant
from fuzzysmc.plants.disturbance import Disturbance

__all__ = ["Actuator", "DepthPlant", "Disturbance"]
