"""The Ray sweep backend: one Ray task per run, rows back to the sweep's process.

A private local Ray (``num_cpus = workers``, every port on 127.0.0.1, no dashboard) or
the cluster at ``--ray-address``; Ray is an optional dependency, imported on use.
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
from collections.abc import Iterable, Iterator
from typing import Any

from optobal.errors import ConfigError
from optobal.experiments import jobs
from optobal.experiments.jobs import execute
from optobal.experiments.local_pool import QUEUE_PER_WORKER, RunFn, SweepError
from optobal.runs.row import Row, error_row, stamp

RAY_INSTALL_HINT = (
    "--backend ray: Ray is not installed. Install the optional extra with "
    "pip install 'optobal[ray]' (or pip install 'ray[default]>=2.9'), or use --backend local"
)


#: Ray >= 2.x resolves 127.0.0.1 as the node address to the machine's reachable IP and
#: binds its servers there, except where clusters are disabled (its macOS/Windows mode,
#: this switch). A private local Ray therefore sets it: every port on loopback only.
RAY_LOCAL_ONLY_ENV = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}


def import_ray(local_only: bool = False):
    """Import Ray (ConfigError with the install command if it is missing); with
    `local_only`, set `RAY_LOCAL_ONLY_ENV` first (for Ray and the processes it starts)."""
    if local_only:
        os.environ.update(RAY_LOCAL_ONLY_ENV)
    try:
        import ray
    except ImportError:
        raise ConfigError(RAY_INSTALL_HINT) from None
    return ray


def _ray_initialized() -> bool:
    ray = sys.modules.get("ray")
    return bool(ray is not None and ray.is_initialized())


def run_ray(
    run: RunFn, scenarios: Iterable[dict], workers: int, address: str | None = None
) -> Iterator[tuple[dict, Row]]:
    """Run `scenarios` as one Ray task each; yields (scenario, row) as runs finish.

    Without `address` a private local Ray with ``num_cpus=workers`` is started with
    every port on 127.0.0.1 and shut down at the end; with one, that cluster is joined.
    A Ray already initialised in this process is used as it is."""
    local_only = not address and not _ray_initialized()
    saved_env = {k: os.environ.get(k) for k in RAY_LOCAL_ONLY_ENV}
    ray = import_ray(local_only=local_only)
    from ray._private import ray_constants

    saved_cluster = ray_constants.ENABLE_RAY_CLUSTER
    started = False
    inflight: dict[Any, dict] = {}
    try:
        if local_only:  # read at call time: covers a Ray imported before the variable was set
            ray_constants.ENABLE_RAY_CLUSTER = False
        if not ray.is_initialized():
            started = True
            env = dict(jobs.THREAD_ENV)
            if not address:  # the same machine: the GL backend chosen here works there
                env.update({k: os.environ[k] for k in jobs.GL_ENV_KEYS if k in os.environ})
            runtime_env = {"env_vars": env}
            try:
                if address:
                    ray.init(address=address, runtime_env=runtime_env, log_to_driver=False)
                else:
                    ray.init(
                        num_cpus=workers,
                        runtime_env=runtime_env,
                        # no dashboard: its processes take CPU from the workers on a
                        # small machine; were it started, it would bind to loopback only
                        include_dashboard=False,
                        dashboard_host="127.0.0.1",
                        log_to_driver=False,
                        configure_logging=False,
                    )
            except Exception as err:
                where = f"--ray-address {address}" if address else "a local Ray"
                raise SweepError(f"{where}: Ray did not start or connect ({err})") from err
        capacity = int(ray.cluster_resources().get("CPU", workers)) if address else workers
        task = ray.remote(num_cpus=1, max_retries=1)(execute)
        todo = list(scenarios)
        todo.reverse()
        while todo or inflight:
            while todo and len(inflight) < max(1, capacity) * (1 + QUEUE_PER_WORKER):
                scenario = todo.pop()
                inflight[task.remote(run, scenario)] = scenario
            ready, _ = ray.wait(list(inflight), num_returns=1)
            for ref in ready:
                scenario = inflight.pop(ref)
                try:
                    row = ray.get(ref)
                except Exception as err:  # noqa: BLE001 - a lost worker or task: data
                    row = stamp(error_row(scenario, err, math.nan))
                yield scenario, row
    except BaseException:
        for ref in list(inflight):
            with contextlib.suppress(Exception):
                ray.cancel(ref, force=True)
        raise
    finally:
        if started:
            ray.shutdown()
        ray_constants.ENABLE_RAY_CLUSTER = saved_cluster
        for key, value in saved_env.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
