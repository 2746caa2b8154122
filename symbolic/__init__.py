"""hoistcable.symbolic: the physics of a translating, tensioned hoist cable of varying length
(Zhu & Teppo 2003): parameters, scaling laws, tensions, Galerkin model, simulation."""

from hoistcable.symbolic.config import load_case, paper_case
from hoistcable.symbolic.errors import HoistcableError, ParameterError
from hoistcable.symbolic.parameters import (
    Band,
    BandLoop,
    Case,
    Disturbance,
    Drive,
    Elevator,
    System,
)

__all__ = [
    "Band",
    "BandLoop",
    "Case",
    "Disturbance",
    "Drive",
    "Elevator",
    "HoistcableError",
    "ParameterError",
    "System",
    "load_case",
    "paper_case",
]
