"""The exported RK4 step of the reduced model in C: its cost a step and its stable step.

    .venv/bin/python benchmarks/bench_reduced_export.py [--modes 22] [--reduced-modes 8,12,16,20]

Exports the prototype's layered model in its lowest m frozen modes (``hoistcable export``),
builds ``examples/rk4_driver.c`` against it with gcc -O2 and runs the driver over 20,000
and 200,000 steps of 5 ms at l = 100 m at rest (the step's cost does not depend on the
motion); the time a step is the difference of the two runs over the 180,000 steps between
them, so the process's start and the input's reading cancel.
"""

from __future__ import annotations

import argparse
import platform
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from hoistcable.symbolic import paper_case
from hoistcable.symbolic.export import write_export

DRIVER = Path(__file__).resolve().parents[1] / "examples" / "rk4_driver.c"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--modes", type=int, default=22)
    parser.add_argument("--reduced-modes", default="8,12,16,20")
    args = parser.parse_args()
    print(
        f"machine: {platform.machine()}, {platform.processor()}, Python {platform.python_version()}"
    )
    system = paper_case().prototype
    h = 5e-3
    for m in (int(v) for v in args.reduced_modes.split(",")):
        with tempfile.TemporaryDirectory() as tmp:
            export = write_export(
                system, args.modes, Path(tmp, "export"), basis="layered", reduced_modes=m
            )
            source = next(export.path.glob("*.c"))
            program = Path(tmp, "driver")
            header = f'-DHEADER="{source.with_suffix(".h")}"'
            subprocess.run(
                ["gcc", "-O2", header, str(DRIVER), str(source), "-o", str(program), "-lm"],
                check=True,
            )
            walls = []
            for steps in (20_000, 200_000):
                motion = np.tile([100.0] * 3 + [0.0] * 6, steps)
                x0 = np.zeros(2 * m)
                x0[0] = 1e-2
                payload = (
                    np.array([steps], dtype=np.int64).tobytes()
                    + np.array([h]).tobytes()
                    + x0.tobytes()
                    + motion.tobytes()
                )
                started = time.perf_counter()
                subprocess.run([str(program)], input=payload, capture_output=True, check=True)
                walls.append(time.perf_counter() - started)
            per_step = (walls[1] - walls[0]) / 180_000
            print(
                f"m = {m:2d}: stable step {export.stable_step_s * 1e3:.2f} ms, "
                f"{per_step * 1e6:.2f} µs a step (n = {args.modes} parent)",
                flush=True,
            )


if __name__ == "__main__":
    main()
