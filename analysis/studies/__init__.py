"""The studies of a case: the one study the report reads, Fig. 6 comparisons, convergence, frequencies, profiles, shaping, tensions, the front."""

__all__: list[str] = []
