"""``python -m compiler`` runs the ``pomdpc`` command line."""

import sys

from .cli import main

sys.exit(main())
