"""``python -m qiskit_astar.cli``: the same as the ``qiskit-astar`` command."""

import sys

from . import main

sys.exit(main())
