"""The results store: atomic rows, cut-off files, schema versions, locks, bad folders."""

from __future__ import annotations

import json
import math
import os
import shutil

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from experiments_fake_jobs import fake_run, fake_scenario

from optobal.experiments import store as store_mod
from optobal.experiments.jobs import execute
from optobal.experiments.store import ResultStore, StoreError
from optobal.runs.identity import scenario_hash


def _rows(n: int, controller: str = "a") -> list[dict]:
    return [execute(fake_run, fake_scenario({"controller": controller, "x": i})) for i in range(n)]


def _store_with(tmp_path, rows) -> ResultStore:
    store = ResultStore.create(tmp_path / "store")
    with store.writing():
        for row in rows:
            store.append(row)
    return store


def test_appended_rows_read_back_equal_with_the_schema_version_and_only_plain_types(tmp_path):
    rows = _rows(3)
    store = _store_with(tmp_path, rows)
    table = ResultStore(store.root).read()
    assert table.num_rows == 3
    for path in (store.root / "rows").glob("*.parquet"):
        meta = pq.read_schema(path).metadata
        assert meta[store_mod.META_SCHEMA_KEY] == str(store_mod.SCHEMA_VERSION).encode()
    for field in table.schema:
        assert store_mod._is_plain(field.type), field
    back = {r["scenario_hash"]: r for r in table.to_pylist()}
    for row in rows:
        got = back[row["scenario_hash"]]
        for key, value in row.items():
            if isinstance(value, float) and math.isnan(value):
                assert math.isnan(got[key]), key
            else:
                assert got[key] == value, key
    assert json.loads(back[rows[0]["scenario_hash"]]["scenario_json"])["x"] == 0.0


def test_a_cut_off_last_row_file_is_quarantined_and_every_earlier_row_is_kept(tmp_path, caplog):
    rows = _rows(4)
    store = _store_with(tmp_path, rows)
    store.compact()  # two earlier rows compacted, then two more row files
    with store.writing():
        for row in _rows(6)[4:]:
            store.append(row)
    last = sorted((store.root / "rows").glob("*.parquet"))[-1]
    data = last.read_bytes()
    last.write_bytes(data[: len(data) // 2])  # a write cut off by a kill
    with caplog.at_level("WARNING"):
        finished = ResultStore(store.root).finished()
    assert len(finished) == 5
    assert last.stem not in finished
    assert "unreadable Parquet file" in caplog.text and last.name in caplog.text
    assert not last.exists()
    assert len(list((store.root / "quarantine").iterdir())) == 1
    assert ResultStore(store.root).read().num_rows == 5  # and it stays readable


def test_temporary_files_of_a_killed_writer_are_ignored_and_then_removed(tmp_path):
    store = _store_with(tmp_path, _rows(2))
    junk = store.root / "rows" / ".0123456789abcdef.junk.tmp"
    junk.write_bytes(b"PAR1 half a file")
    assert ResultStore(store.root).count() == 2
    with store.writing():
        pass
    assert not junk.exists()


def test_a_store_of_another_schema_version_is_refused_naming_the_file_and_versions(tmp_path):
    store = _store_with(tmp_path, _rows(2))
    manifest = store.root / "store.json"
    meta = json.loads(manifest.read_text())
    manifest.write_text(json.dumps({**meta, "schema_version": 99}))
    with pytest.raises(StoreError, match=r"store\.json.*version 99.*version 1"):
        ResultStore(store.root)
    with pytest.raises(StoreError, match="version 99"):
        ResultStore.create(store.root)
    # a row file of another version inside a current store is refused too, not mixed in
    manifest.write_text(json.dumps(meta))
    path = next((store.root / "rows").glob("*.parquet"))
    table = pq.read_table(path).replace_schema_metadata({store_mod.META_SCHEMA_KEY: b"0"})
    pq.write_table(table, path)
    with pytest.raises(StoreError, match=rf"{path.name}.*schema version 0.*refusing"):
        ResultStore(store.root).read()


def test_a_column_of_a_non_plain_type_is_refused_so_reading_never_unpickles(tmp_path):
    store = _store_with(tmp_path, _rows(1))
    path = next((store.root / "rows").glob("*.parquet"))
    table = pq.read_table(path).append_column("blob", pa.array([b"\x80\x04."], pa.binary()))
    pq.write_table(table.replace_schema_metadata(store_mod._metadata()), path)
    with pytest.raises(StoreError, match="column 'blob' has type binary"):
        ResultStore(store.root).read()


def test_compaction_and_a_crash_in_the_middle_of_it_leave_each_run_exactly_once(tmp_path):
    store = _store_with(tmp_path, _rows(5))
    saved = tmp_path / "saved"
    shutil.copytree(store.root / "rows", saved)
    assert store.compact() == 5
    assert not list((store.root / "rows").glob("*.parquet"))
    for path in saved.glob("*.parquet"):  # as if the row files had not been deleted yet
        shutil.copy(path, store.root / "rows" / path.name)
    table = ResultStore(store.root).read()
    assert table.num_rows == 5
    assert len(set(table.column("scenario_hash").to_pylist())) == 5


def test_a_finished_row_replaces_an_error_row_of_the_same_scenario_but_not_vice_versa(tmp_path):
    ok = execute(fake_run, fake_scenario({"controller": "a", "x": 1.0}))
    err = dict(ok, outcome="error", reason="RuntimeError: old", finished_at_utc="9999")
    store = _store_with(tmp_path, [ok])
    store.compact()
    with store.writing():
        store.append(err)
    assert ResultStore(store.root).finished() == {ok["scenario_hash"]: "survived"}


def test_a_second_writer_is_refused_while_a_sweep_holds_the_store(tmp_path):
    store = _store_with(tmp_path, [])
    with store.writing():
        with pytest.raises(StoreError, match="another process is writing"):
            with ResultStore(store.root).writing():
                pass


def test_an_out_path_that_cannot_be_a_store_is_refused_before_anything_is_written(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    with pytest.raises(StoreError, match=r"--out .*a-file.*not a directory"):
        ResultStore.create(blocker)
    with pytest.raises(StoreError, match=r"--out .*cannot create or write"):
        ResultStore.create(blocker / "below")
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    with pytest.raises(StoreError, match="not a results store"):
        ResultStore.create(foreign)
    assert (foreign / "notes.txt").read_text() == "mine"
    assert sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]
    with pytest.raises(StoreError, match="store.json is missing"):
        ResultStore(foreign)


def test_a_read_only_out_folder_is_refused_naming_it(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir()
    os.chmod(locked, 0o500)
    try:
        if os.access(locked, os.W_OK):
            pytest.skip("running as root: a read-only mode does not stop writes here")
        with pytest.raises(StoreError, match=r"--out .*locked.*cannot create or write"):
            ResultStore.create(locked)
    finally:
        os.chmod(locked, 0o700)


def test_a_row_without_a_valid_hash_is_refused(tmp_path):
    store = _store_with(tmp_path, [])
    with store.writing(), pytest.raises(StoreError, match="scenario_hash='../x'"):
        store.append({"scenario_hash": "../x"})


def test_the_store_key_is_the_hash_of_the_full_scenario(tmp_path):
    row = _rows(1)[0]
    assert row["scenario_hash"] == scenario_hash(json.loads(row["scenario_json"]))
