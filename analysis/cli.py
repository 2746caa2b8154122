"""The ``hoistcable`` command line."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence

from symbolic.config import load_case
from symbolic.errors import HoistcableError

__all__ = ["main"]


def _cmd_design(args: argparse.Namespace) -> int:
    from analysis.design import design_summary, format_design

    summary = design_summary(load_case(args.config))
    print(json.dumps(summary, indent=2) if args.json else format_design(summary))
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from analysis.reproduction import build_table, format_markdown, format_text

    results = build_table(load_case(args.config))
    if args.json:
        print(json.dumps([r.as_dict() for r in results], indent=2))
    elif args.markdown:
        print(format_markdown(results))
    else:
        print(format_text(results))
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hoistcable",
        description="Hoist-cable vibration, scaled-model design and movement planning "
        "(Zhu & Teppo, J. Sound Vib. 2003).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(
        name: str, help: str, run: Callable[[argparse.Namespace], int]
    ) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=help, description=help)
        p.add_argument(
            "--config",
            metavar="FILE",
            help="TOML file with the user's case (may start from 'base = \"paper\"'); "
            "default: the paper's prototype and model",
        )
        p.set_defaults(run=run)
        return p

    p = command(
        "design", "pi groups of prototype and model, fully scaled and practical design", _cmd_design
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p = command(
        "reproduce",
        "the reproduction table: the paper's numbers beside the project's",
        _cmd_reproduce,
    )
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="print JSON")
    fmt.add_argument("--markdown", action="store_true", help="print a Markdown table")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; errors in the user's input print one line and return status 2."""
    args = _parser().parse_args(argv)
    try:
        return args.run(args)
    except HoistcableError as error:
        print(f"hoistcable: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
