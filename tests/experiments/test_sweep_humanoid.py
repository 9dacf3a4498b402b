"""Real humanoid runs through the sweep: 1 vs 2 workers and Ray vs the local pool give
the same rows (short 1.3 s runs at the low level)."""

from __future__ import annotations

import io
import math

import pytest

from optobal.experiments.store import ResultStore
from optobal.experiments.sweep import expand_grid, run_sweep
from optobal.runs.row import is_volatile

AXES = {"controller": ["fixed-high", "fixed-low"], "level": ["low"], "duration_s": [1.3]}


def _comparable(store_dir) -> list[dict]:
    """Rows without their volatile columns, NaN made comparable."""
    rows = ResultStore(store_dir).rows()
    return [
        {
            k: ("NaN" if isinstance(v, float) and math.isnan(v) else v)
            for k, v in r.items()
            if not is_volatile(k)
        }
        for r in rows
    ]


def _sweep(out, **kwargs):
    scenarios = expand_grid("coman", AXES, repeats=2)
    return run_sweep(scenarios, out, progress=False, stream=io.StringIO(), **kwargs)


def test_two_local_workers_give_the_same_rows_as_one_worker(tmp_path):
    one = _sweep(tmp_path / "one", workers=1)
    two = _sweep(tmp_path / "two", workers=2)
    assert one.counts == two.counts and one.finished == 4
    rows = _comparable(tmp_path / "one")
    assert rows == _comparable(tmp_path / "two")
    assert all(r["outcome"] in ("survived", "fell") for r in rows)
    assert all(r["metric.impact_speed_mps"] > 0.9 for r in rows)  # the ball did hit


def test_ray_gives_the_same_rows_as_the_local_pool_and_listens_on_loopback_only(tmp_path):
    pytest.importorskip("ray", reason="Ray is not installed: pip install 'optobal[ray]'")
    import psutil
    import ray

    from optobal.experiments import jobs
    from optobal.experiments.sweep import run_ray

    _sweep(tmp_path / "local", workers=2)
    scenarios = expand_grid("coman", AXES, repeats=2)
    listening: set[str] = set()
    rows = []
    for i, (_, row) in enumerate(run_ray(jobs.get_job("coman").run, scenarios, workers=2)):
        rows.append(row)
        if i == 0:  # Ray is up: every socket it listens on
            for proc in psutil.Process().children(recursive=True) + [psutil.Process()]:
                try:
                    conns = proc.net_connections(kind="inet")
                except (psutil.NoSuchProcess, psutil.AccessDenied):
                    continue
                listening |= {c.laddr.ip for c in conns if c.status == psutil.CONN_LISTEN}
    assert not ray.is_initialized()  # the private Ray was shut down
    assert listening, "found no Ray listening sockets to check"
    assert listening <= {"127.0.0.1", "::1", "::ffff:127.0.0.1"}, listening
    store = ResultStore.create(tmp_path / "ray")
    with store.writing():
        for row in rows:
            store.append(row)
    assert _comparable(tmp_path / "ray") == _comparable(tmp_path / "local")
