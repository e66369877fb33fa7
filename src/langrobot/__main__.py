"""``python -m langrobot``: the same as the ``langrobot`` command."""

import sys

from langrobot.cli.main import main

sys.exit(main())
