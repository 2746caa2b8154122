"""Design sweeps on dask workers, their specification, and the fan-out every study uses."""

__all__: list[str] = []
