"""``python -m hoistcable``: the command line."""

from hoistcable.analysis.cli import main

raise SystemExit(main())
