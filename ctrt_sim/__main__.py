"""``python -m ctrt_sim ...`` is ``ctrt-sim ...``."""

import sys

from .cli import main

sys.exit(main())
