"""Run the rope-sway monitor on a long-period shaking of the 330 m tower.

The tower's first mode (7 s) is shaken for 60 s, as a distant earthquake's long-period waves
would, and then sways freely; the car stands at floor 1, where the rope's first mode
(330 m of rope) is in the building's band. Writes the machine room's acceleration and the
car's position as the CSV files a controller would stream, then runs
``hoistcable monitor`` on them and prints the decisions: the rope keeps swinging, and
grows, after the building's motion has passed its peak. Usage:

    python examples/07_rope_sway_monitor.py [OUTPUT_FOLDER]
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

folder = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
folder.mkdir(parents=True, exist_ok=True)
case = Path(__file__).resolve().parent / "tower_330m.toml"

# the machine room's displacement: 10 cm at the 7 s period for 60 s (a 10 s ramp), then
# the free decay at 2 % damping; its acceleration by differences at 1 ms, sampled at 20 Hz
w, zeta = 2 * np.pi / 7.0, 0.02
fine = np.arange(0.0, 300.0, 1e-3)
b = 0.1 * np.sin(w * fine) * np.minimum(fine / 10, 1)
late = fine >= 60
s = fine[late] - 60
b0, v0 = 0.1 * np.sin(w * 60), 0.1 * w * np.cos(w * 60)
wd = w * np.sqrt(1 - zeta**2)
b[late] = np.exp(-zeta * w * s) * (b0 * np.cos(wd * s) + (v0 + zeta * w * b0) / wd * np.sin(wd * s))
acceleration = np.gradient(np.gradient(b, fine), fine)
t = np.arange(0.0, 300.0, 0.05)
rows = "".join(
    f"{ti:.3f},{ai:.6g}\n" for ti, ai in zip(t, np.interp(t, fine, acceleration), strict=True)
)
(folder / "accel.csv").write_text("time_s,acceleration_m_s2\n" + rows)
(folder / "car.csv").write_text("time_s,floor\n0,1\n")

out = subprocess.run(
    [sys.executable, "-m", "hoistcable", "monitor", "--config", str(case),
     "--building", str(folder / "accel.csv"), "--car", str(folder / "car.csv"), "--json"],
    capture_output=True, text=True, check=True,
)  # fmt: skip
summary = json.loads(out.stdout)
print(summary["advisory"])
for d in summary["decisions"]:
    print(f"{d['time_s']:7.2f} s  {d['decision']:13s} {d['reason']}")
print(
    f"largest rope displacement {summary['largest_displacement_m']:.3f} m at "
    f"{summary['largest_at_time_s']:.1f} s, {summary['largest_at_m']:.1f} m below the sheave "
    "(the building's peak was at 60 s)"
)
