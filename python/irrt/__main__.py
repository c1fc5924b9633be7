"""``python -m irrt`` runs the CLI."""

import sys

from irrt.cli import main

sys.exit(main())
