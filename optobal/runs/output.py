"""Output folders: checked before any work, never overwritten unless asked, written
atomically with the usual file mode, and not left behind empty when a run fails."""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from optobal.errors import ConfigError

#: Set by the sweep's ``--rerun-dir``: runs that can write a Rerun recording write
#: ``<scenario hash>.rrd`` there, with camera images every `RERUN_IMAGES_EVERY`th frame
#: (~1 MB each, DESIGN.md).
RERUN_DIR_ENV = "OPTOBAL_RERUN_DIR"
RERUN_IMAGES_EVERY = 5
#: Files whose presence makes a folder "a folder with results".
RESULT_FILES = ("result.json",)


def file_mode() -> int:
    """Mode of a new file as `open` would give it: 0o666 less the umask (0644 under the
    usual umask 022). Temporary files (mkstemp) are 0600 until given this mode."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def _existing_ancestor(path: Path) -> Path:
    path = path.absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def _check_creatable(option: str, folder: Path) -> None:
    """`folder` exists as a writable directory, or can be made under one."""
    if folder.exists():
        if not folder.is_dir():
            raise ConfigError(f"{option} {folder}: exists and is not a directory")
        if not os.access(folder, os.W_OK):
            raise ConfigError(f"{option} {folder}: directory is not writable")
        return
    base = _existing_ancestor(folder)
    if not base.is_dir():
        raise ConfigError(f"{option} {folder}: cannot create it ({base} is not a directory)")
    if not os.access(base, os.W_OK):
        raise ConfigError(f"{option} {folder}: cannot create it ({base} is not writable)")


def check_out_dir(out: Path, force: bool, result_files=RESULT_FILES) -> Path:
    """Check, without creating anything, that `out` can take new results."""
    out = Path(out)
    _check_creatable("--out", out)
    if out.is_dir() and not force:
        existing = [f for f in result_files if (out / f).exists()]
        if existing:
            raise ConfigError(
                f"--out {out}: already holds results ({', '.join(existing)}); "
                "pass --force to overwrite them or choose another folder"
            )
    return out


def check_output_file(option: str, path: Path, force: bool) -> Path:
    """Check, without creating anything, that the file `path` can be written: not an
    existing file unless `force`, and its folder exists or can be created."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{option} {path}: is a directory; give a file name")
    if path.exists() and not force:
        raise ConfigError(f"{option} {path}: exists; pass --force to overwrite it")
    _check_creatable(option, path.parent)
    return path


@contextlib.contextmanager
def created_folders(*folders: Path) -> Iterator[None]:
    """Create `folders` (with parents); if the body raises, remove again every folder
    made here that is still empty, so a failed run leaves no empty output folder."""
    made: list[Path] = []
    for folder in folders:
        missing = []
        path = Path(folder).absolute()
        while not path.exists():
            missing.append(path)
            path = path.parent
        try:
            Path(folder).mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise ConfigError(f"{folder}: cannot create the directory ({err.strerror})") from err
        made.extend(missing)
    try:
        yield
    except BaseException:
        for path in sorted(made, key=lambda p: len(p.parts), reverse=True):  # deepest first
            with contextlib.suppress(OSError):
                path.rmdir()  # only when empty
        raise


def prepare_out_dir(out: Path, force: bool, result_files=RESULT_FILES) -> Path:
    """Check (before any work) that `out` can take new results; create it."""
    out = check_out_dir(out, force, result_files)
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


def json_text(data: dict) -> str:
    """`data` as the JSON text result.json holds (NaN and inf as null)."""
    return json.dumps(_clean(data), indent=2, sort_keys=True)


def write_json_atomic(path: Path, data: dict) -> Path:
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            os.fchmod(fh.fileno(), file_mode())
            fh.write(json_text(data) + "\n")
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path
