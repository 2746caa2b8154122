import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def case():
    from hoistcable.symbolic.config import paper_case

    return paper_case()
