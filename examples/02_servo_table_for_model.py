"""Write the model drive's servo table for the paper's profile (Table 6, Fig. 5).

The prototype's quintic (Table 5) is scaled to the model by Eq. (51) and sampled every
millisecond for the model's 65 mm drive pulley; a PVT table with 10 ms segments is written
beside it. Usage:

    python examples/02_servo_table_for_model.py [OUTPUT_FOLDER] [--force]
"""

import sys
from pathlib import Path

from hoistcable.planning.scaled import model_profile
from hoistcable.planning.servo import pvt_table, servo_table, write_servo_table
from hoistcable.symbolic import paper_case

args = [a for a in sys.argv[1:] if a != "--force"]
force = "--force" in sys.argv[1:]
folder = Path(args[0]) if args else Path(".")

case = paper_case()
profile = model_profile(case, "eq51")  # Eq. (51) with Tables 1-2
drive = case.model.drive
table = servo_table(profile, drive, cycle_s=1e-3)
pvt = pvt_table(profile, drive, segment_s=10e-3)
cyclic_path = write_servo_table(table, folder / "model_servo_1ms.csv", force=force)
pvt_path = write_servo_table(pvt, folder / "model_pvt_10ms.csv", force=force)

print(f"profile: {profile.travel_m:.4f} m in {profile.duration_s:.4f} s")
print(
    f"{cyclic_path}: {table.rows} rows, peak motor speed {table.peak_motor_speed_rpm:.1f} rpm "
    f"(limit {drive.motor_speed_limit_rpm:g} rpm)"
)
error = pvt.max_interpolation_error_m
print(f"{pvt_path}: {pvt.rows} segments, largest interpolation error {error:.2e} m")
