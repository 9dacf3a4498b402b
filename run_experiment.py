#!/usr/bin/env python
"""optobal's command line. See `python run_experiment.py --help`."""

import sys

from optobal.cli import main

if __name__ == "__main__":
    sys.exit(main())
