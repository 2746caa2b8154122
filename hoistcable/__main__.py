"""``python -m hoistcable``: the command line."""

from hoistcable.analysis.cli.commands import main

raise SystemExit(main())
