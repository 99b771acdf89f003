"""``python3 -m ibl``: the libibl command line (see ibl.cli)."""

from .cli import main

raise SystemExit(main())
