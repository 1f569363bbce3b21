"""`python -m planner.cli`: the same as the `skillplan` command."""

import sys

from planner.cli import main

sys.exit(main())
