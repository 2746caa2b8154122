"""The example scripts run and print what they promise."""

import os
import re
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(name: str, *args: str) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args],
        capture_output=True,
        text=True,
        check=True,
        env={"MPLBACKEND": "Agg", "PATH": os.environ.get("PATH", "")},
    )
    return done.stdout


def number_after(text: str, label: str) -> float:
    return float(re.search(re.escape(label) + r"\s*([-+0-9.e]+)", text).group(1))


def test_01_design_scaled_model_paper_band():
    out = run("01_design_scaled_model.py")
    # The paper's band reproduces Sec. 4: l0m = 103.4 m, T0m = 175 N, practical T0m = 144 N.
    # The band's EI from its section is 0.012021 N m^2, not the rounded 1.20e-2 of Eq. (10);
    # l0m ∝ EI^(1/3) moves by 0.06 %, so 0.1 m (one printed digit) is the tolerance.
    fully, practical = out.split("practical model")
    assert abs(number_after(fully, "l0 =") - 103.4) < 0.1
    assert abs(number_after(fully, "T0 =") - 175) < 0.5
    assert abs(number_after(practical, "T0 =") - 144) < 0.5
    assert "Pi7" in out


def test_01_design_scaled_model_other_band():
    out = run("01_design_scaled_model.py", "--thickness-mm", "0.2", "--density", "8900")
    assert "band: ρ = 0.0226" in out  # 8900 x 12.7e-3 x 0.2e-3 kg/m


def test_02_servo_table_for_model(tmp_path):
    out = run("02_servo_table_for_model.py", str(tmp_path))
    assert "peak motor speed 1036.7 rpm" in out  # 3.528 m/s on a 65 mm pulley
    lines = (tmp_path / "model_servo_1ms.csv").read_text().splitlines()
    assert len(lines) == 1 + 792  # 0.7904 s at 1 ms, both ends included
    assert (tmp_path / "model_pvt_10ms.csv").exists()


def test_03_fig6(tmp_path):
    plot = tmp_path / "fig6.png"
    out = run("03_fig6_model_vs_prototype.py", "--modes", "10", "--plot", str(plot))
    eps = number_after(out, "ε =")
    assert 9 < eps < 13  # n = 10 gives 11.3 %; converges to about 9.2 % (reproduction table)
    assert plot.exists()


def test_05_export_jacobian(tmp_path):
    import shutil

    import pytest

    if shutil.which("gcc") is None:
        pytest.skip("gcc is not installed")
    out = run("05_export_jacobian.py", str(tmp_path / "exp"))
    assert "shape (60, 4)" in out
    assert number_after(out, "|d q̈/d m_e| max") > 0  # m_e acts through m_e a (Eq. 19)


def test_04_optimal_profile(tmp_path):
    out = run(
        "04_optimal_profile.py",
        "--modes",
        "6",
        "--intervals",
        "40",
        "--check-modes",
        "12",
        str(tmp_path),
    )
    assert "Solve_Succeeded" in out and "gain over the quintic" in out
    assert (tmp_path / "optimal_model_servo_1ms.csv").exists()


def test_06_drive_tables(tmp_path):
    out = run("06_drive_tables.py", str(tmp_path))
    assert "Solve_Succeeded" in out
    for profile in ("quintic", "optimal"):
        for suffix in ("galil.dmc", "galil.pvt.csv", "csp_linear.csv", "cam_poly5.csv"):
            assert (tmp_path / f"model_{profile}_{suffix}").exists()
    errors = [float(e) for e in re.findall(r"error ([-+0-9.e]+) counts", out)]
    assert len(errors) == 12 and max(errors) <= 1.0  # every cycle auto: within 1 count
    # a POLYNOM5 segment is the region's own polynomial: only rounding of ~1e7 counts remains
    assert number_after(out.split("model_quintic_cam_poly5.csv:")[1], "error") < 1e-6
    # the quintic's 0.7904 s as seven POLYNOM segments, one a region: eight points join them
    assert "model_quintic_cam_poly5.csv: 8 rows" in out


def test_07_rope_sway_monitor(tmp_path):
    """The rope at resonance keeps swinging, and grows, after the building's shaking has
    passed its peak (60 s): its largest estimated displacement comes later, and the
    monitor has parked the car."""
    out = run("07_rope_sway_monitor.py", str(tmp_path))
    assert "advisory only" in out and " park " in out
    assert number_after(out, "m at") > 60.0
