"""Sweeps on the fake robot: products, resume, errors, crashes, kills, threads, CLI."""

from __future__ import annotations

import contextlib
import io
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from experiments_fake_jobs import write_sweep_script

from optobal.cli import main
from optobal.errors import ConfigError
from optobal.experiments import sweep as sweep_mod
from optobal.experiments.store import ResultStore, StoreError
from optobal.experiments.sweep import Progress, expand_grid, run_sweep
from optobal.runs.identity import scenario_hash
from optobal.runs.row import is_volatile


def _quiet():
    return {"progress": False, "stream": io.StringIO()}


def test_the_product_has_one_scenario_per_combination_and_seed_each_once(fake_job):
    scenarios = expand_grid("fake", {"controller": ["a", "b"], "x": [0, 1, 2]}, repeats=2)
    assert len(scenarios) == 2 * 3 * 2
    assert len({scenario_hash(s) for s in scenarios}) == 12
    assert [s["seed"] for s in scenarios[:6]] == [0] * 6  # seed outermost
    assert {type(s["x"]) for s in scenarios} == {float}


def test_unknown_parameter_unknown_controller_and_empty_product_are_refused_naming_them(
    fake_job,
):
    with pytest.raises(ConfigError, match=r"unknown parameter 'speed'.*allowed parameters.*x"):
        expand_grid("fake", {"controller": ["a"], "speed": [1]})
    with pytest.raises(ConfigError, match=r"controller='vision'.*allowed values.*a, b"):
        expand_grid("fake", {"controller": ["a", "vision"]})
    with pytest.raises(ConfigError, match=r"x: empty list of values.*no runs"):
        expand_grid("fake", {"controller": ["a"], "x": []})
    with pytest.raises(ConfigError, match=r"controller: empty list"):
        expand_grid("fake", {"controller": []})
    with pytest.raises(ConfigError, match=r"repeats=0"):
        expand_grid("fake", {"controller": ["a"]}, repeats=0)
    with pytest.raises(ConfigError, match=r"robot='nao'.*allowed values.*coman"):
        expand_grid("nao", {"controller": ["a"]})


def test_the_humanoid_product_is_validated_before_anything_runs():
    with pytest.raises(ConfigError, match=r"unknown parameter 'mass'.*ball_mass_kg"):
        expand_grid("coman", {"controller": ["fixed-high"], "mass": [1.0]})
    with pytest.raises(ConfigError, match=r"controller='telepathy'.*allowed values.*fixed-high"):
        expand_grid("coman", {"controller": ["telepathy"], "level": ["low"]})
    with pytest.raises(ConfigError, match=r"ball_mass_kg='heavy'.*float"):
        expand_grid(
            "coman", {"controller": ["fixed-high"], "level": ["low"], "ball_mass_kg": ["heavy"]}
        )
    with pytest.raises(ConfigError, match=r"level='extreme'"):
        expand_grid("coman", {"controller": ["fixed-high"], "level": ["extreme"]})
    scenarios = expand_grid(
        "coman", {"controller": ["fixed-high"], "level": ["low", "high"], "ball_mass_kg": [3]}
    )
    from optobal.experiments.scenario import Scenario

    for s in scenarios:  # the store key is Scenario.hash() of the same run
        assert scenario_hash(s) == Scenario(**s).hash()
        assert s["ball_mass_kg"] == 3.0 and isinstance(s["ball_mass_kg"], float)


def test_rerunning_a_sweep_skips_finished_runs_and_never_duplicates_a_row(fake_job, tmp_path):
    out = tmp_path / "store"
    full = expand_grid("fake", {"controller": ["a", "b"], "x": [0, 1, 2]}, repeats=2)
    first = run_sweep(full[:5], out, workers=1, **_quiet())
    assert (first.finished, first.skipped) == (5, 0)
    second = run_sweep(full, out, workers=2, **_quiet())
    assert (second.finished, second.skipped) == (7, 5)
    third = run_sweep(full, out, workers=2, **_quiet())
    assert (third.finished, third.skipped) == (0, 12)
    table = ResultStore(out).read()
    hashes = table.column("scenario_hash").to_pylist()
    assert len(hashes) == 12 and set(hashes) == {scenario_hash(s) for s in full}


def test_a_run_that_raises_is_an_error_row_with_its_message_and_the_sweep_goes_on(
    fake_job, tmp_path
):
    out = tmp_path / "store"
    scenarios = expand_grid("fake", {"controller": ["a"], "x": [0, 1, 2], "fail": [False]})
    bad = expand_grid("fake", {"controller": ["a"], "x": [5], "fail": [True]})
    result = run_sweep(scenarios[:2] + bad + scenarios[2:], out, workers=1, **_quiet())
    assert result.counts == {"survived": 2, "fell": 1, "error": 1}
    rows = {r["scenario.x"]: r for r in ResultStore(out).rows()}
    assert rows[5.0]["outcome"] == "error"
    assert rows[5.0]["reason"] == "RuntimeError: boom at x=5.0"
    assert "fake_run" in rows[5.0]["traceback"]
    assert rows[5.0]["metric.score"] is None  # no metrics: null, the column still reads
    assert rows[2.0]["metric.score"] == 4.0
    again = run_sweep(scenarios + bad, out, workers=1, **_quiet())
    assert again.finished == 0  # an error row counts as finished ...
    retry = run_sweep(scenarios + bad, out, workers=1, retry_errors=True, **_quiet())
    assert retry.counts == {"error": 1}  # ... until asked to retry only those


def test_a_run_that_kills_its_worker_is_found_alone_recorded_and_the_rest_finish(
    fake_job, tmp_path
):
    out = tmp_path / "store"
    good = expand_grid("fake", {"controller": ["a", "b"], "x": [0, 1]})
    crash = expand_grid("fake", {"controller": ["a"], "x": [9], "crash": [True]})
    result = run_sweep(good[:2] + crash + good[2:], out, workers=2, **_quiet())
    rows = ResultStore(out).rows()
    assert len(rows) == 5
    dead = [r for r in rows if r["scenario.crash"]]
    assert dead[0]["outcome"] == "error"
    assert "died (pid " in dead[0]["reason"] and "exit code 3) while running this scenario alone"
    assert sorted(r["outcome"] for r in rows if not r["scenario.crash"]) == ["survived"] * 4
    assert result.counts["error"] == 1
    # named in the summary line: once in the pool of two, once more when retried alone
    assert [d.exitcode for d in result.worker_deaths] == [3, 3]
    assert "2 worker processes died (pid " in result.summary_line
    assert "exit code 3" in result.summary_line and "retried once" in result.summary_line
    assert not result.ok


def test_a_worker_killed_with_sigkill_is_named_its_run_retried_once_then_an_error(
    fake_job, tmp_path
):
    out = tmp_path / "store"
    good = expand_grid("fake", {"controller": ["a"], "x": [0, 0.5, 1]})
    kill = expand_grid("fake", {"controller": ["b"], "x": [0], "kill": [True]})
    stream = io.StringIO()
    result = run_sweep(good + kill, out, workers=1, progress=False, stream=stream)
    rows = {r["scenario.kill"]: r for r in ResultStore(out).rows()}
    assert rows[True]["outcome"] == "error" and "killed by SIGKILL" in rows[True]["reason"]
    assert result.counts == {"survived": 3, "error": 1}
    assert [d.describe().split(", ")[1] for d in result.worker_deaths] == ["killed by SIGKILL"] * 2
    assert "killed by SIGKILL" in stream.getvalue()  # the printed summary line names it


def test_a_sweep_with_an_error_row_exits_nonzero(fake_job, tmp_path, capsys):
    base = ["sweep", "--robot", "fake", "--workers", "1", "--out", str(tmp_path / "s")]
    assert main([*base, "--controllers", "a", "--param", "x=0,1"]) == 0
    assert main([*base, "--controllers", "a", "--param", "x=2", "--param", "fail=true"]) == 1


def _children(pid: int) -> list[int]:
    """Every live descendant of `pid` (zombies count as dead), from /proc."""
    parents: dict[int, int] = {}
    for stat_path in Path("/proc").glob("[0-9]*/stat"):
        with contextlib.suppress(OSError):
            fields = stat_path.read_text().rsplit(")", 1)[1].split()
            if fields[0] != "Z":
                parents[int(stat_path.parent.name)] = int(fields[1])
    found, frontier = [], [pid]
    while frontier:
        parent = frontier.pop()
        kids = [p for p, pp in parents.items() if pp == parent]
        found += kids
        frontier += kids
    return found


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_the_workers_die_when_the_sweep_is_killed_with_sigkill(fake_job, tmp_path):
    out = tmp_path / "store"
    path = write_sweep_script(tmp_path / "orphans.py", out, list(range(200)), 0.2, workers=2)
    proc = subprocess.Popen([sys.executable, str(path)], start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(list((out / "rows").glob("*.parquet"))) < 2:
            time.sleep(0.05)
        children = _children(proc.pid)
        assert len(children) >= 2, "the pool's workers did not start"
        proc.send_signal(signal.SIGKILL)  # the parent alone, not its process group
        proc.wait()
        time.sleep(2.0)
        alive = [pid for pid in children if _alive(pid)]
        assert not alive, f"processes left alive 2 s after the sweep was killed: {alive}"
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def test_workers_run_with_one_opencv_and_one_blas_thread(fake_job, tmp_path):
    from experiments_fake_jobs import probe_threads

    scenarios = expand_grid("fake", {"controller": ["a"], "x": [0, 1]})
    before = os.environ.get("OMP_NUM_THREADS")
    run_sweep(scenarios, tmp_path / "s", workers=2, run=probe_threads, **_quiet())
    for row in ResultStore(tmp_path / "s").rows():
        assert row["info.omp_num_threads"] == "1"
        assert row["info.openblas_num_threads"] == "1"
        assert row["info.cv2_threads"] == 1
    assert os.environ.get("OMP_NUM_THREADS") == before  # the parent's environment is restored


def test_an_interrupted_sweep_keeps_the_rows_written_before_and_resumes(
    fake_job, tmp_path, monkeypatch
):
    out = tmp_path / "store"
    scenarios = expand_grid("fake", {"controller": ["a"], "x": [0, 1, 2, 3, 4, 5]})
    real_append = ResultStore.append
    calls = []

    def append_then_ctrl_c(self, row):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append(row)
        return real_append(self, row)

    monkeypatch.setattr(ResultStore, "append", append_then_ctrl_c)
    stream = io.StringIO()
    with pytest.raises(KeyboardInterrupt):
        run_sweep(scenarios, out, workers=2, progress=False, stream=stream)
    assert "interrupted" in stream.getvalue() and "rerun the same command" in stream.getvalue()
    monkeypatch.setattr(ResultStore, "append", real_append)
    assert ResultStore(out).count() == 2
    resumed = run_sweep(scenarios, out, workers=2, **_quiet())
    assert (resumed.finished, resumed.skipped) == (4, 2)


def test_a_store_that_cannot_be_written_mid_sweep_stops_it_and_loses_no_earlier_row(
    fake_job, tmp_path, monkeypatch
):
    out = tmp_path / "store"
    scenarios = expand_grid("fake", {"controller": ["a"], "x": [0, 1, 2, 3]})
    from optobal.experiments import store as store_mod

    real_write = store_mod._write_table_atomic
    calls = []

    def disk_full_on_third(table, path):
        calls.append(path)
        if len(calls) == 3:
            raise OSError(28, "No space left on device")
        return real_write(table, path)

    monkeypatch.setattr(store_mod, "_write_table_atomic", disk_full_on_third)
    with pytest.raises(StoreError, match=r"rows/[0-9a-f]{16}\.parquet: cannot write.*No space"):
        run_sweep(scenarios, out, workers=1, **_quiet())
    monkeypatch.setattr(store_mod, "_write_table_atomic", real_write)
    assert ResultStore(out).count() == 2


def test_a_sweep_killed_with_sigkill_leaves_a_readable_store_that_resumes(fake_job, tmp_path):
    out = tmp_path / "store"
    path = write_sweep_script(tmp_path / "kill_me.py", out, list(range(40)), 0.05, workers=2)
    proc = subprocess.Popen([sys.executable, str(path)], start_new_session=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if len(list((out / "rows").glob("*.parquet"))) >= 3:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its workers, mid-write or not
    proc.wait()
    done = ResultStore(out).count()
    assert 3 <= done < 40
    same = expand_grid("fake", {"controller": ["a"], "x": list(range(40)), "sleep_s": [0.05]})
    resumed = run_sweep(same, out, workers=2, **_quiet())
    assert resumed.skipped == done and resumed.finished == 40 - done
    assert ResultStore(out).count() == 40


def test_the_progress_bar_is_silent_off_a_tty_but_always_prints_one_summary_line():
    stream = io.StringIO()
    bar = Progress(total=3, skipped=2, stream=stream)
    for outcome in ("survived", "error", "fell"):
        bar.update({"outcome": outcome})
    assert stream.getvalue() == ""
    line = bar.close(Path("DIR"))
    assert stream.getvalue().strip() == line
    assert "3 of 3 new runs finished (error 1, fell 1, survived 1), 2 already" in line
    tty = io.StringIO()
    bar = Progress(total=4, skipped=0, stream=tty, enabled=True)
    bar.update({"outcome": "survived"})
    bar.update({"outcome": "error"})
    assert "1/4 | 0 error | survived 1" in tty.getvalue() and "ETA" in tty.getvalue()
    assert "2/4 | 1 error | survived 1" in bar.line()


def test_volatile_columns_are_the_only_ones_that_change_between_two_sweeps(fake_job, tmp_path):
    scenarios = expand_grid("fake", {"controller": ["a", "b"], "x": [0, 1]})
    run_sweep(scenarios, tmp_path / "one", workers=1, **_quiet())
    run_sweep(scenarios, tmp_path / "two", workers=2, **_quiet())
    one, two = (ResultStore(tmp_path / n).rows() for n in ("one", "two"))

    def strip(rows):
        return [{k: v for k, v in r.items() if not is_volatile(k) and not _nan(v)} for r in rows]

    assert strip(one) == strip(two)


def _nan(value) -> bool:
    return isinstance(value, float) and math.isnan(value)


def test_the_sweep_command_line_reports_bad_input_naming_the_option(tmp_path, capsys):
    out = tmp_path / "s"
    base = ["sweep", "--levels", "low", "--out", str(out)]
    assert main([*base, "--controllers", "fixed-high,telepathy"]) == 2
    assert "controller='telepathy': allowed values" in capsys.readouterr().err
    assert main([*base, "--controllers", "fixed-high", "--param", "mass=1"]) == 2
    assert "unknown parameter 'mass'" in capsys.readouterr().err
    assert main([*base, "--controllers", "fixed-high", "--ball-mass", "2,x"]) == 2
    assert "--ball-mass: 'x' is not a number" in capsys.readouterr().err
    assert main([*base, "--controllers", "fixed-high,", "--ball-mass", "2"]) == 2
    assert "--controllers" in capsys.readouterr().err
    assert main(["sweep", "--controllers", "fixed-high", "--levels", "huge", "--out", "x"]) == 2
    assert "--levels: 'huge' is not a level" in capsys.readouterr().err
    assert not out.exists()  # nothing was created for a refused sweep


def test_the_sweep_command_line_dry_run_counts_the_product(tmp_path, capsys):
    args = ["sweep", "--controllers", "fixed-high,fixed-low", "--levels", "all", "--repeats"]
    assert main([*args, "3", "--ball-mass", "3.5,6", "--dry-run", "--out", str(tmp_path)]) == 0
    assert "sweep: 60 runs, 60 not yet in" in capsys.readouterr().out  # 2 x 5 x 3 x 2
    assert not (tmp_path / "store.json").exists()


def test_backend_ray_without_ray_installed_says_how_to_install_it(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    scenarios = expand_grid("coman", {"controller": ["fixed-high"], "level": ["low"]})
    with pytest.raises(ConfigError, match=r"pip install 'optobal\[ray\]'"):
        run_sweep(scenarios, tmp_path / "s", backend="ray", **_quiet())
    assert not (tmp_path / "s").exists()


def test_an_unknown_backend_and_a_bad_worker_count_are_refused(tmp_path):
    scenarios = expand_grid("coman", {"controller": ["fixed-high"], "level": ["low"]})
    with pytest.raises(ConfigError, match=r"backend='dask'.*local, ray"):
        run_sweep(scenarios, tmp_path, backend="dask")
    with pytest.raises(ConfigError, match=r"workers=0"):
        run_sweep(scenarios, tmp_path, workers=0)
    with pytest.raises(ConfigError, match=r"product is empty"):
        run_sweep([], tmp_path)
    assert sweep_mod.BACKENDS == ("local", "ray")


def test_the_jobs_prepare_hook_runs_once_before_the_workers_and_can_refuse_early(
    fake_job, tmp_path
):
    import dataclasses

    from optobal.experiments import jobs

    seen = []
    jobs.register_job(dataclasses.replace(fake_job, prepare=lambda todo: seen.append(len(todo))))
    scenarios = expand_grid("fake", {"controller": ["a"], "x": [0, 1, 2]})
    run_sweep(scenarios[:1], tmp_path / "s", **_quiet())
    run_sweep(scenarios, tmp_path / "s", **_quiet())
    run_sweep(scenarios, tmp_path / "s", **_quiet())
    assert seen == [1, 2]  # only the runs still to do; not at all when none is left

    def no_gl(todo):
        raise ConfigError("no headless OpenGL backend works (test)")

    jobs.register_job(dataclasses.replace(fake_job, prepare=no_gl))
    more = expand_grid("fake", {"controller": ["b"], "x": [0]})
    with pytest.raises(ConfigError, match="no headless OpenGL"):
        run_sweep(more, tmp_path / "s", **_quiet())
    assert ResultStore(tmp_path / "s").count() == 3
