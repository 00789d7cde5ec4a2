"""``python -m slung_mj`` is ``slung-mj``."""
import sys

from .cli import main

sys.exit(main())
