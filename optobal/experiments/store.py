"""The results store: one Parquet row per finished run, appended atomically.

Layout of a store folder ``DIR``::

    DIR/store.json            format name and schema version (written once)
    DIR/rows/<hash>.parquet   one file per finished run since the last compaction
    DIR/segments/*.parquet    compacted rows (all earlier row files merged)
    DIR/quarantine/           unreadable files moved aside, never deleted
    DIR/.lock                 held by the one process writing (a sweep)

Appending writes the row to a hidden temporary file in ``rows/``, flushes it to disk
and renames it onto ``rows/<hash>.parquet`` (`os.replace`, atomic on POSIX): a reader
sees a whole row or none, and Ctrl-C or SIGKILL at any moment leaves every finished row
readable. Should a row file still be cut off (a file system that reorders writes, a
copy interrupted half-way), opening the store detects it (Parquet cannot read it),
moves it to ``quarantine/`` with a warning and keeps every other row; its run counts as
not finished and a resumed sweep runs it again.

Compaction merges every row and segment file into one new segment, flushed and renamed
into place before the merged files are deleted; a crash in between leaves duplicates,
which reading removes (one row per scenario hash: a finished run beats an ``error``
row, then the later one wins).

Every file carries the schema version in its Parquet metadata (`SCHEMA_VERSION`, key
`META_SCHEMA_KEY`); a store or file of another version is refused, never mixed.
Only plain column types are written or accepted (strings, floats, integers, booleans,
nulls): no pickles, no extension types, so opening a store never runs code.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import errno
import fcntl
import json
import logging
import os
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any, BinaryIO

import pyarrow as pa
import pyarrow.parquet as pq

from optobal.errors import OptobalError
from optobal.runs.output import file_mode

log = logging.getLogger(__name__)

#: Version of the row schema (optobal/experiments/jobs.py); bump on incompatible change.
SCHEMA_VERSION = 1
FORMAT_NAME = "optobal-results"
META_SCHEMA_KEY = b"optobal.results.schema_version"
META_FORMAT_KEY = b"optobal.results.format"
MANIFEST = "store.json"
ROWS_DIR = "rows"
SEGMENTS_DIR = "segments"
QUARANTINE_DIR = "quarantine"
LOCK_FILE = ".lock"


class StoreError(OptobalError):
    """A results store cannot be opened, read or written; the message names the file."""


def _is_plain(dtype: pa.DataType) -> bool:
    return (
        pa.types.is_string(dtype)
        or pa.types.is_large_string(dtype)
        or pa.types.is_floating(dtype)
        or pa.types.is_integer(dtype)
        or pa.types.is_boolean(dtype)
        or pa.types.is_null(dtype)
    )


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:  # pragma: no cover - some file systems cannot open directories
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


def _column_order(name: str) -> tuple[int, str]:
    head = ("robot", "controller", "scenario_hash", "outcome", "reason")
    if name in head:
        return (head.index(name), "")
    for rank, prefix in enumerate(("scenario.", "metric.", "info."), start=len(head)):
        if name.startswith(prefix):
            return (rank, name)
    tail = ("wall_time_s", "sim_time_s", "finished_at_utc", "host")
    if name in tail:
        return (20 + tail.index(name), "")
    if name.startswith("version."):
        return (30, name)
    return (40, name)  # scenario_json, traceback and anything new


class ResultStore:
    """A results store folder (see the module docstring).

    `ResultStore.create(dir)` makes (or reopens) one for writing; `ResultStore(dir)`
    opens an existing one; reading never changes the rows."""

    def __init__(self, root: Path | str) -> None:
        self.root = Path(root)
        manifest = self.root / MANIFEST
        if not self.root.is_dir():
            raise StoreError(f"{self.root}: no such results store (not a directory)")
        if not manifest.is_file():
            raise StoreError(
                f"{self.root}: not a results store ({MANIFEST} is missing); "
                "give the --out folder of a sweep"
            )
        try:
            meta = json.loads(manifest.read_text())
        except (OSError, ValueError) as err:
            raise StoreError(f"{manifest}: unreadable ({err})") from err
        if not isinstance(meta, dict) or meta.get("format") != FORMAT_NAME:
            raise StoreError(f"{manifest}: format is not {FORMAT_NAME!r}")
        version = meta.get("schema_version")
        if version != SCHEMA_VERSION:
            raise StoreError(
                f"{manifest}: results-store schema version {version!r}, this optobal "
                f"reads and writes version {SCHEMA_VERSION}; write to a new --out folder "
                "or read this store with the optobal version that wrote it"
            )
        self._lock_fd: int | None = None

    # ------------------------------------------------------------ creating

    @classmethod
    def create(cls, root: Path | str) -> ResultStore:
        """Open the store at `root` for writing, creating it if needed.

        Checks, before any run, that the folder can be created and written; a folder
        that exists, is not a store and is not empty is refused (nothing is overwritten).
        """
        root = Path(root)
        if root.exists() and not root.is_dir():
            raise StoreError(f"--out {root}: exists and is not a directory")
        if root.is_dir() and not (root / MANIFEST).exists() and any(root.iterdir()):
            raise StoreError(
                f"--out {root}: holds files but is not a results store ({MANIFEST} is "
                "missing); choose an empty or new folder"
            )
        try:
            for sub in (ROWS_DIR, SEGMENTS_DIR):
                (root / sub).mkdir(parents=True, exist_ok=True)
            _probe_writable(root / ROWS_DIR)
            if not (root / MANIFEST).exists():
                _write_atomic(
                    root / MANIFEST,
                    json.dumps(
                        {
                            "format": FORMAT_NAME,
                            "schema_version": SCHEMA_VERSION,
                            "created_utc": _dt.datetime.now(_dt.UTC).isoformat(),
                            "rows": "one Parquet row per run; see optobal/experiments/jobs.py",
                        },
                        indent=2,
                    ).encode()
                    + b"\n",
                )
        except OSError as err:
            raise StoreError(
                f"--out {root}: cannot create or write the results store "
                f"({err.strerror or err}: {err.filename or root})"
            ) from err
        return cls(root)

    # ------------------------------------------------------------ writing

    @contextlib.contextmanager
    def writing(self) -> Iterator[ResultStore]:
        """Hold the store's write lock (one writer at a time); removes temporary files
        that a killed writer left behind."""
        path = self.root / LOCK_FILE
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as err:
            raise StoreError(f"{path}: cannot open the lock file ({err.strerror})") from err
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as err:
            os.close(fd)
            if err.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise StoreError(
                    f"{self.root}: another process is writing to this results store "
                    f"({LOCK_FILE} is locked); wait for it or use another --out"
                ) from err
            raise StoreError(f"{path}: cannot lock ({err.strerror})") from err
        self._lock_fd = fd
        try:
            for sub in (ROWS_DIR, SEGMENTS_DIR):
                for tmp in (self.root / sub).glob(".*.tmp"):
                    with contextlib.suppress(OSError):
                        tmp.unlink()
            yield self
        finally:
            self._lock_fd = None
            fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)

    def append(self, row: Mapping[str, Any]) -> Path:
        """Write one row atomically as ``rows/<scenario_hash>.parquet``; returns the path.

        Replaces an earlier row file of the same hash (used to retry ``error`` runs)."""
        key = str(row.get("scenario_hash", ""))
        if len(key) != 16 or any(c not in "0123456789abcdef" for c in key):
            raise StoreError(f"row scenario_hash={key!r}: expected 16 lowercase hex digits")
        table = pa.Table.from_pylist([dict(row)])
        path = self.root / ROWS_DIR / f"{key}.parquet"
        try:
            _write_table_atomic(table, path)
        except OSError as err:
            raise StoreError(
                f"{path}: cannot write the row ({err.strerror or err}); the rows already "
                "in the store are kept, rerun the same command to resume"
            ) from err
        return path

    def compact(self) -> int:
        """Merge all row and segment files into one segment; returns the row count."""
        files = self._files()
        if len(files) <= 1 and not list((self.root / ROWS_DIR).glob("*.parquet")):
            return self.count()
        table = self._merge(self._read_files(files, columns=None))
        stamp = _dt.datetime.now(_dt.UTC).strftime("%Y%m%dT%H%M%S%fZ")
        path = self.root / SEGMENTS_DIR / f"part-{stamp}.parquet"
        try:
            _write_table_atomic(table, path)
        except OSError as err:
            raise StoreError(f"{path}: cannot write the compacted segment ({err})") from err
        for old in files:
            if old != path:
                with contextlib.suppress(FileNotFoundError):
                    old.unlink()
        _fsync_dir(self.root / ROWS_DIR)
        return table.num_rows

    def discard_if_empty(self) -> bool:
        """Remove the store folder when it holds no row and no file but its own (a
        sweep refused before its first run); returns whether it did. Never called
        while the lock is held."""
        own = {MANIFEST, LOCK_FILE, ROWS_DIR, SEGMENTS_DIR}
        if any(entry.name not in own for entry in self.root.iterdir()):
            return False
        if any(any((self.root / sub).iterdir()) for sub in (ROWS_DIR, SEGMENTS_DIR)):
            return False
        for sub in (ROWS_DIR, SEGMENTS_DIR):
            (self.root / sub).rmdir()
        for name in (MANIFEST, LOCK_FILE):
            (self.root / name).unlink(missing_ok=True)
        self.root.rmdir()
        return True

    # ------------------------------------------------------------ reading

    def _files(self) -> list[Path]:
        segments = sorted((self.root / SEGMENTS_DIR).glob("*.parquet"))
        rows = sorted((self.root / ROWS_DIR).glob("*.parquet"))
        return segments + rows

    def _quarantine(self, path: Path, err: Exception) -> None:
        target_dir = self.root / QUARANTINE_DIR
        stamp = _dt.datetime.now(_dt.UTC).strftime("%Y%m%dT%H%M%S%fZ")
        target = target_dir / f"{path.parent.name}-{path.name}.{stamp}"
        try:
            target_dir.mkdir(exist_ok=True)
            os.replace(path, target)
            where = f"moved to {target}"
        except OSError:
            where = "left in place (store not writable)"
        log.warning(
            "%s: unreadable Parquet file (cut off by a kill?): %s; %s. Its run counts as "
            "not finished; the other rows are kept.",
            path,
            err,
            where,
        )

    def _read_files(self, files: list[Path], columns: list[str] | None) -> list[pa.Table]:
        tables = []
        for path in files:
            try:
                meta = pq.read_schema(path).metadata or {}
                table = pq.read_table(path, columns=columns)
            except FileNotFoundError:
                continue  # compacted away by a writer meanwhile
            except (pa.ArrowException, OSError) as err:
                self._quarantine(path, err)
                continue
            version = meta.get(META_SCHEMA_KEY)
            if version != str(SCHEMA_VERSION).encode():
                shown = version.decode(errors="replace") if version else "none"
                raise StoreError(
                    f"{path}: written with results-store schema version {shown}, this "
                    f"optobal reads version {SCHEMA_VERSION}; refusing to mix versions "
                    "(write to a new --out folder)"
                )
            for field in table.schema:
                if not _is_plain(field.type):
                    raise StoreError(
                        f"{path}: column {field.name!r} has type {field.type}; a results "
                        "store holds only strings, numbers, booleans and nulls"
                    )
            tables.append(table)
        return tables

    @staticmethod
    def _merge(tables: list[pa.Table]) -> pa.Table:
        if not tables:
            return pa.table({})
        table = pa.concat_tables(tables, promote_options="permissive")
        table = table.select(sorted(table.column_names, key=_column_order))
        if "scenario_hash" not in table.column_names or table.num_rows == 0:
            return table
        # One row per hash: a finished run beats an error row, then the later one wins.
        keys = table.column("scenario_hash").to_pylist()
        outcome = (
            table.column("outcome").to_pylist()
            if "outcome" in table.column_names
            else [""] * len(keys)
        )
        stamps = (
            table.column("finished_at_utc").to_pylist()
            if "finished_at_utc" in table.column_names
            else [""] * len(keys)
        )
        best: dict[str, int] = {}
        for i, key in enumerate(keys):
            rank = (outcome[i] != "error", stamps[i] or "")
            j = best.get(key)
            if j is None or rank >= (outcome[j] != "error", stamps[j] or ""):
                best[key] = i
        order = sorted(best.values(), key=lambda i: keys[i])
        return table.take(pa.array(order, type=pa.int64()))

    def read(self) -> pa.Table:
        """Every row (one per scenario hash), columns in schema order, sorted by hash."""
        table = self._merge(self._read_files(self._files(), columns=None))
        return table.replace_schema_metadata(_metadata())

    def rows(self) -> list[dict[str, Any]]:
        """`read` as a list of dicts."""
        return self.read().to_pylist()

    def finished(self) -> dict[str, str]:
        """scenario_hash -> outcome of every run in the store."""
        tables = []
        for table in self._read_files(self._files(), columns=None):
            keep = [
                c
                for c in ("scenario_hash", "outcome", "finished_at_utc")
                if c in table.column_names
            ]
            tables.append(table.select(keep))
        table = self._merge(tables)
        if table.num_rows == 0:
            return {}
        return dict(
            zip(
                table.column("scenario_hash").to_pylist(),
                table.column("outcome").to_pylist(),
                strict=True,
            )
        )

    def count(self) -> int:
        return len(self.finished())


# ---------------------------------------------------------------- helpers


def _metadata() -> dict[bytes, bytes]:
    return {
        META_SCHEMA_KEY: str(SCHEMA_VERSION).encode(),
        META_FORMAT_KEY: FORMAT_NAME.encode(),
    }


def _probe_writable(folder: Path) -> None:
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".probe.", suffix=".tmp")
    os.close(fd)
    os.unlink(tmp)


def _write_atomic(path: Path, data: bytes) -> None:
    _replace_atomically(path, lambda fh: fh.write(data))


def _replace_atomically(path: Path, write: Callable[[BinaryIO], object]) -> None:
    """Write `path` through a hidden temporary file in its folder (fsynced, then renamed
    over it): a reader sees the old file or the whole new one, never a part."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            os.fchmod(fh.fileno(), file_mode())
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    _fsync_dir(path.parent)


def _write_table_atomic(table: pa.Table, path: Path) -> None:
    table = table.replace_schema_metadata(_metadata())
    for field in table.schema:
        if not _is_plain(field.type):
            raise StoreError(
                f"column {field.name!r} has type {field.type}; rows hold only strings, "
                "numbers, booleans and nulls"
            )
    _replace_atomically(path, lambda fh: pq.write_table(table, fh))
