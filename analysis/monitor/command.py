"""``hoistcable monitor``: the rope-sway monitor on CSV files or on standard input."""

from __future__ import annotations

import argparse
import sys

from hoistcable.analysis.cli import arguments as types
from hoistcable.analysis.monitor.run import ADVISORY, COLUMNS, Monitor
from hoistcable.analysis.monitor.streams import Stream, merged, open_stream
from hoistcable.symbolic import strict_json as json
from hoistcable.symbolic.config import load_case
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.estimator import Sensor
from hoistcable.symbolic.files import write_text_atomic
from hoistcable.symbolic.operation import MONITOR_PARENT_MODES
from hoistcable.symbolic.parameters import Case

__all__ = ["add_arguments", "run"]

HELP = (
    "the rope-sway monitor: the rope's sway estimated from the building's measured motion "
    "and the car's position, and the advised mode (normal, reduced-speed, park); advisory"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    height = types.number("--building-height", 0.0, 1e4, "m", open_low=False)
    p.add_argument(
        "--building",
        action="append",
        required=True,
        metavar="FILE.csv",
        help="a building sensor: columns time_s and acceleration_m_s2 or displacement_m; "
        "'-' reads standard input line by line; repeat for more sensors",
    )
    p.add_argument(
        "--building-height",
        action="append",
        type=height,
        default=None,
        metavar="M",
        help="the height of each --building sensor above floor 1's level, in their order "
        "(default: the machine room)",
    )
    p.add_argument(
        "--car",
        required=True,
        metavar="FILE.csv",
        help="the car: columns time_s and height_m (above the lowest served landing) or "
        "floor; optionally the commanded velocity_m_s and acceleration_m_s2 (upwards) and "
        "the trip's destination_floor",
    )
    p.add_argument(
        "--rope-sensor",
        action="append",
        default=None,
        metavar="FILE.csv",
        help="a rope sensor on the shaft wall: columns time_s and displacement_m (the rope "
        "relative to the wall); repeat for more",
    )
    p.add_argument(
        "--rope-sensor-height",
        action="append",
        type=types.number("--rope-sensor-height", 0.0, 1e4, "m", open_low=False),
        default=None,
        metavar="M",
        help="the height of each --rope-sensor above floor 1's level, in their order",
    )
    p.add_argument(
        "--load",
        default="0",
        metavar="KG|FILE.csv",
        help="the car's load, a constant or a stream (columns time_s, load_kg): it sets the "
        "rope's tension and so its frequencies (default 0)",
    )
    p.add_argument(
        "--reduced-modes",
        type=types.count(
            "--reduced-modes", 1, MONITOR_PARENT_MODES, "the modes of the monitor's rope model"
        ),
        default=None,
        metavar="M",
        help="rope modes the monitor keeps (default [operation] monitor_modes, 6)",
    )
    p.add_argument("-o", "--output", metavar="OUT.csv", help="write the rows here (whole)")
    p.add_argument("--state", action="store_true", help="add the modal state and variances")
    p.add_argument("--json", action="store_true", help="print a summary as JSON")
    p.add_argument(
        "--export",
        metavar="DIR",
        help="write the monitor's step as C (hoistcable_monitor_step, no allocation) for these "
        "sensors into DIR, in place of running it (the streams' headers give the sensors)",
    )
    p.add_argument("--force", action="store_true", help="replace an existing -o or --export")


def _streams(
    args: argparse.Namespace, case: Case, load_stream: str | None
) -> tuple[list[Stream], list[Sensor]]:
    sources = [*args.building, args.car, *(args.rope_sensor or [])]
    if load_stream is not None:
        sources.append(load_stream)
    if sources.count("-") > 1:
        raise ParameterError("-", "standard input", "can carry only one stream")
    heights = args.building_height or []
    if len(heights) > len(args.building):
        raise ParameterError(
            "--building-height", heights[-1], "must not outnumber the --building sensors"
        )
    rope_heights = args.rope_sensor_height or []
    if len(rope_heights) != len(args.rope_sensor or []):
        raise ParameterError(
            "--rope-sensor-height",
            len(rope_heights),
            f"must be given once for each --rope-sensor ({len(args.rope_sensor or [])})",
        )
    op, building = case.operation, case.building
    streams, sensors = [], []
    for i, source in enumerate(args.building):
        name = f"building sensor {i + 1}"
        s = open_stream(source, "building", "--building", name)
        kind = "acceleration" if s.measured == "acceleration_m_s2" else "displacement"
        noise = op.acceleration_noise_m_s2 if kind == "acceleration" else op.displacement_noise_m
        h = heights[i] if i < len(heights) else building.machine_room_height_m
        streams.append(s)
        sensors.append(Sensor(kind, float(h), noise))
    streams.append(open_stream(args.car, "car", "--car", "car"))
    if load_stream is not None:
        streams.append(open_stream(load_stream, "load", "--load", "load"))
    for i, source in enumerate(args.rope_sensor or []):
        streams.append(open_stream(source, "rope", "--rope-sensor", f"rope sensor {i + 1}"))
        sensors.append(Sensor("rope", float(rope_heights[i]), op.rope_sensor_noise_m))
    return streams, sensors


def run(args: argparse.Namespace) -> int:
    case = load_case(args.config)
    try:
        load_kg, load_stream = float(args.load), None
    except ValueError:
        load_kg, load_stream = 0.0, args.load
    if load_stream is None and not (0 <= load_kg < 1e6):
        raise ParameterError("--load", args.load, "must be a mass in [0, 1e6) kg or a CSV file")
    streams, sensors = _streams(args, case, load_stream)
    monitor = Monitor(case, sensors, load_kg=load_kg, modes=args.reduced_modes)
    if args.export:
        from hoistcable.symbolic.export import write_monitor_export

        step = monitor.estimator
        write_monitor_export(step.step, args.export, max_step_s=step.max_step_s, force=args.force)
        print(
            f"wrote {args.export}: hoistcable_monitor_step for {len(sensors)} sensors",
            file=sys.stderr,
        )
        return 0
    start = monitor.observability()
    described = ", ".join(f"{s.kind} at {s.height_m:g} m" for s in sensors)
    if not args.json:
        print(f"hoistcable monitor: {ADVISORY}", file=sys.stderr)
        print(start.text(described), file=sys.stderr, flush=True)
    header = list(COLUMNS) + (monitor.state_columns() if args.state else [])
    lines = [",".join(header)]
    live = not args.output and not args.json
    if live:
        print(lines[0], flush=True)
    for row in monitor.run(merged(streams), streams):
        line = ",".join(row.fields(args.state))
        if live:
            print(line, flush=True)
        else:
            lines.append(line)
    if args.output:
        write_text_atomic(args.output, "\n".join(lines) + "\n", force=args.force)
    if args.json:
        print(json.dumps(monitor.summary(streams, start), indent=2))
    return 0
