"""The paper's reproduction table: every printed value beside the project's, with its note."""

__all__: list[str] = []
