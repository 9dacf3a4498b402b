"""Output folders: refuse to overwrite results unless asked, write atomically."""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

from optobal.errors import ConfigError

#: Files whose presence makes a folder "a folder with results".
RESULT_FILES = ("result.json",)


def prepare_out_dir(out: Path, force: bool, result_files=RESULT_FILES) -> Path:
    """Check (before any work) that `out` can take new results; create it."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out}: exists and is not a directory")
    if out.is_dir() and not force:
        existing = [f for f in result_files if (out / f).exists()]
        if existing:
            raise ConfigError(
                f"--out {out}: already holds results ({', '.join(existing)}); "
                "pass --force to overwrite them or choose another folder"
            )
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ConfigError(f"--out {out}: cannot create the directory ({err.strerror})") from err
    if not os.access(out, os.W_OK):
        raise ConfigError(f"--out {out}: directory is not writable")
    return out


def _clean(value: Any) -> Any:
    """JSON-safe copy: NaN and inf become None (JSON has no NaN)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


def write_json_atomic(path: Path, data: dict) -> Path:
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(_clean(data), fh, indent=2, sort_keys=True)
        fh.write("\n")
    os.replace(tmp, path)
    return path
