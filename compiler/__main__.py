"""``python -m compiler`` runs the ``pomdpc`` command line."""

import sys

from compiler.cli import main

sys.exit(main())
