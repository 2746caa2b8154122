"""hoistcable.planning: movement profiles of the car and servo setpoint tables."""

__all__: list[str] = []
