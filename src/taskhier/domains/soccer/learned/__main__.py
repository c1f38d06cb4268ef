"""``python -m taskhier.domains.soccer.learned train|distil``."""

from taskhier.domains.soccer.learned.cli import main

raise SystemExit(main())
