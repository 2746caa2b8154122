"""The CLI commands of the foundation: design and reproduce."""

import json

from analysis.cli import main


def test_design_json(capsys):
    assert main(["design", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["unmatched"] == ["Pi7", "Pi8", "Pi9"]
    # Eq. (14) with Table 2's v_maxm: 144 N (printed to 3 digits).
    assert abs(data["practical_design"]["nominal_tension_N"] - 144) < 0.5


def test_design_text(capsys):
    assert main(["design"]) == 0
    out = capsys.readouterr().out
    assert "Pi7" in out and "fully scaled" in out


def test_reproduce_formats(capsys):
    assert main(["reproduce", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert any(r["quantity"].startswith("Π7p") for r in rows)
    assert main(["reproduce", "--markdown"]) == 0
    assert capsys.readouterr().out.startswith("| source |")
    assert main(["reproduce"]) == 0
    assert "printed values reproduced" in capsys.readouterr().out
