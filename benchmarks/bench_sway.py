"""Sway studies over 100 parking floors: the resonance map (goal <= 1 s) and the harmonic
steady state (goal <= 2 s), the prototype with the layered basis at n = 22 (the sway
default). The 100 floors are 1.5 m apart over the paper's travel (rope 171 m to 22.5 m).
Baseline in the same run: 100 bare eigenvalue solves of a 22 x 22 matrix (numpy), the
least any map at this n must do.

    .venv/bin/python benchmarks/bench_sway.py
"""

from __future__ import annotations

import platform
import time

import numpy as np

from hoistcable.analysis.sway.study import resonance_map
from hoistcable.symbolic import paper_case
from hoistcable.symbolic.building import harmonic_sway, load_building
from hoistcable.symbolic.cable import CableModel
from hoistcable.symbolic.sway import RopeSway, floor_response


def _best(function, repeats: int = 3) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    case = paper_case()
    building = load_building().with_options(floor_height_m=1.5, highest_served_floor=100)
    start = time.perf_counter()
    model = CableModel(case.prototype, 22, "layered")
    rope = RopeSway(model)
    _ = rope.projections, rope.grid_functions
    build_s = time.perf_counter() - start
    sway = harmonic_sway(building)
    matrix = rope.stiffness(100.0)

    def baseline() -> None:
        for _ in building.floors:
            np.linalg.eigvalsh(matrix)

    def map_() -> None:
        resonance_map(model, building, building.frequency_Hz, 0.1)

    def steady() -> None:
        for floor in building.floors:
            floor_response(rope, building, int(floor), sway)

    base, fmap, state = _best(baseline), _best(map_), _best(steady)
    print(
        f"machine: {platform.machine()}, Python {platform.python_version()}, numpy {np.__version__}"
    )
    print(
        f"floors: {building.floors.size}, n = 22 layered; model and projections built in {build_s:.3f} s"
    )
    print(f"{'task':28} {'time [s]':>9} {'goal [s]':>9} {'x baseline':>11}")
    print(f"{'baseline: 100 eigvalsh':28} {base:9.4f} {'':>9} {1:11.1f}")
    print(f"{'resonance map':28} {fmap:9.4f} {1:9.0f} {fmap / base:11.1f}")
    print(f"{'steady state':28} {state:9.4f} {2:9.0f} {state / base:11.1f}")


if __name__ == "__main__":
    main()
