"""hoistcable.analysis: studies, the reproduction table, reports and the CLI."""

__all__: list[str] = []
