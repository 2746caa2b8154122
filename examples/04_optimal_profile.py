"""Plan a vibration-optimal movement for the prototype and write the model's servo table.

Minimises the cable's vibration energy at arrival (the ``final-energy`` objective) over the quintic's 38 s under the quintic's limits, with n cable modes and N jerk
intervals; re-simulates the result with CVODES at more modes; scales it to the model by
Eq. (51) and writes the model drive's servo table. Usage:

    python examples/04_optimal_profile.py [--modes 30] [--intervals 40] [OUTPUT_FOLDER]
"""

import argparse
from pathlib import Path

from hoistcable.planning.optimal import optimize_profile, verify_optimal
from hoistcable.planning.scaled import scale_profile, table6_similarity
from hoistcable.planning.servo import servo_table, write_servo_table
from hoistcable.symbolic import paper_case

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--modes", type=int, default=30)
parser.add_argument("--intervals", type=int, default=40)
parser.add_argument("--check-modes", type=int, default=60)
parser.add_argument("folder", nargs="?", default=".")
args = parser.parse_args()

case = paper_case()
result = optimize_profile(case.prototype, modes=args.modes, intervals=args.intervals)
check = verify_optimal(result, case.prototype, modes=args.check_modes)
print(f"{result.status}: {result.iterations} iterations, {result.solve_time_s:.1f} s")
print(
    f"gain over the quintic: {check['gain_nlp_percent']:.2f} % in the NLP (n = {args.modes}), {check['gain_percent']:.2f} % re-simulated (n = {check['check_modes']})"
)

model = scale_profile(result.profile, table6_similarity(case))
folder = Path(args.folder)
result.profile.save(folder / "optimal_prototype.json", force=True)
table = write_servo_table(
    servo_table(model, case.model.drive), folder / "optimal_model_servo_1ms.csv", force=True
)
print(f"wrote {table}")
