"""The command line: ``hoistcable COMMAND``, its parser and the argument types."""

__all__: list[str] = []
