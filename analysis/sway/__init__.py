"""Building sway: the resonance map and steady state at every floor, trips through resonance, the report's account."""

__all__: list[str] = []
