"""Where the project's files are: the scenes folder sits at the repository root."""

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
SCENES_DIR = REPO_ROOT / "scenes"
