"""Make the repository importable when pytest runs from an uninstalled checkout.

The project is not installed into the venv and pyproject sets no ``pythonpath``, so
``/work/venv/bin/pytest tests/balance`` would not find ``optobal``. A root-level
``pythonpath = ["."]`` under ``[tool.pytest.ini_options]`` would make this file moot.
"""

import sys
from pathlib import Path

_ROOT = str(Path(__file__).resolve().parents[2])
if _ROOT not in sys.path:
    sys.path.insert(0, _ROOT)
