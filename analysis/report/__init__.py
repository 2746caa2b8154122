"""The report of ``hoistcable run``: the study's sections, the opening verdicts and the page."""

__all__: list[str] = []
