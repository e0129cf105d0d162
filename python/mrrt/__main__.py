"""``python -m mrrt``: the same as the ``mrrt`` command."""

import sys

from .cli import main

sys.exit(main())
