"""``python -m slung_mj.cli`` is ``slung-mj``."""
import sys

from . import main

sys.exit(main())
