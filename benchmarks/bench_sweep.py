"""The sweep engine: 8 optimal-profile points (IPOPT, then the CVODES check) in this
process, on 1 dask worker and on 2, in one run; the speed-up, the engine's overhead per
point, the workers' peak memory and the disk cache the points leave.

    python benchmarks/bench_sweep.py [--modes 8] [--intervals 32] [--points 8]

The cache starts empty (a temporary HOISTCABLE_CACHE): the first pass in this process
compiles what the points need and is reported as "cold"; the timed passes then find it,
as the workers of a long sweep do after their first point of each case and n.
"""

from __future__ import annotations

import argparse
import logging
import os
import platform
import resource
import tempfile
import time
from pathlib import Path


def _peak_rss_MB() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kB on Linux


def _timed(task: dict) -> float:
    """One point; the CPU time it took in its process (pickled by value to the workers)."""
    from hoistcable.analysis.sweeps.run import run_point

    started = time.process_time()
    run_point(task)
    return time.process_time() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", type=int, default=8)
    parser.add_argument("--intervals", type=int, default=32)
    parser.add_argument("--points", type=int, default=8)
    args = parser.parse_args()
    cache = Path(tempfile.mkdtemp(prefix="hoistcable-bench-cache-"))
    os.environ["HOISTCABLE_CACHE"] = str(cache)  # before anything compiles; workers inherit it

    import casadi as ca
    from distributed import Client, LocalCluster

    from hoistcable.analysis.sweeps.fanout import ONE_THREAD, fan_out
    from hoistcable.analysis.sweeps.spec import spec_from_mapping

    durations = [38.0 + 0.5 * k for k in range(args.points)]
    spec = spec_from_mapping(
        {
            "base": "paper",
            "studies": ["residual-energy"],
            "simulation": {"modes": 30, "intervals": 200},
            "profiles": [
                {
                    "kind": "optimal",
                    "duration_s": durations,
                    "modes": args.modes,
                    "intervals": args.intervals,
                }
            ],
        }
    )
    tasks = [p.task for p in spec.points]
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}, "
        f"Python {platform.python_version()}, casadi {ca.__version__}"
    )
    print(
        f"{len(tasks)} points: optimal final-energy, n = {args.modes}, N = {args.intervals}, "
        f"T = {durations[0]:g}..{durations[-1]:g} s, checked by CVODES at n = 30"
    )

    def in_process() -> tuple[float, float]:
        started = time.perf_counter()
        cpu = sum(_timed(task) for task in tasks)
        return time.perf_counter() - started, cpu

    cold, _ = in_process()
    cache_bytes = sum(f.stat().st_size for f in cache.iterdir())
    serial, cpu = in_process()
    print(
        f"in this process: cold cache {cold:.1f} s, warm {serial:.1f} s "
        f"({serial / len(tasks):.2f} s per point, {cpu / serial:.0%} of a core); "
        f"peak memory {_peak_rss_MB():.0f} MB"
    )
    print(
        f"disk cache after the cold pass: {len(list(cache.iterdir()))} files, "
        f"{cache_bytes / 1e6:.2f} MB ({cache_bytes / len(tasks) / 1e3:.0f} kB per point)"
    )
    walls = {}
    for workers in (1, 2):
        started = time.perf_counter()
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
            silence_logs=logging.ERROR,
            env=ONE_THREAD,
        )
        startup = time.perf_counter() - started
        try:
            started = time.perf_counter()
            outcomes = fan_out(_timed, tasks, scheduler=cluster.scheduler_address)
            wall = time.perf_counter() - started
            with Client(cluster) as client:
                peaks = client.run(_peak_rss_MB)
        finally:
            cluster.close()
        assert all(o.ok for o in outcomes), [o.error for o in outcomes if not o.ok]
        inside = sum(o.wall_time_s for o in outcomes)
        share = sum(o.value for o in outcomes) / inside
        walls[workers] = wall
        print(
            f"{workers} worker{'s' if workers > 1 else ' '}: {wall:6.1f} s for the points "
            f"(+ {startup:.1f} s to start the cluster); inside the calls {inside:.1f} s "
            f"({share:.0%} of a core); wall x workers - inside, per point: "
            f"{(wall * workers - inside) / len(tasks):.3f} s; against this process: "
            f"{(wall * workers - serial) / len(tasks):+.3f} s; worker peak memory "
            f"{max(peaks.values()):.0f} MB"
        )
    print(
        f"speed-up 2 workers against 1: {walls[1] / walls[2]:.2f}x; "
        f"1 worker against this process: {serial / walls[1]:.2f}x; load now "
        f"{os.getloadavg()[0]:.2f}"
    )


if __name__ == "__main__":
    main()
