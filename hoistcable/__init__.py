"""hoistcable: lateral vibration of elevator hoist cables of varying length.

The physics is in :mod:`hoistcable.symbolic` (parameters, scaling, tensions, the cable
model, simulation, frequencies, export), movement planning in :mod:`hoistcable.planning`
(profiles, ruckig, the optimal-profile NLP, servo tables) and the studies, reports and
command line in :mod:`hoistcable.analysis`.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("hoistcable")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"

__all__ = ["__version__"]
