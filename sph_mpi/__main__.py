"""``python -m sph_mpi`` is the ``sph-mpi`` command."""

import sys

from .cli import main

sys.exit(main())
