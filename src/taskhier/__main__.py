"""`python -m taskhier` runs the command-line tool."""

from taskhier.cli import main

raise SystemExit(main())
