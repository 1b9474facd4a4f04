"""``python -m marsis_sim.cli``: the ``marsis`` command."""
from . import exit_with, main

exit_with(main())
