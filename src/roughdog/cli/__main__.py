"""`python -m roughdog.cli`."""

import sys

from roughdog.cli import main

sys.exit(main())
