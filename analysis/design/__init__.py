"""The scaled model's design: pi groups, the lab's checks and the search over the lab."""

__all__: list[str] = []
