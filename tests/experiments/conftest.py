"""Fixtures of the experiment-tooling tests: the fake robot job, registered per test."""

from __future__ import annotations

import pytest
from experiments_fake_jobs import FAKE_JOB

from optobal.experiments import jobs


@pytest.fixture
def fake_job():
    """The fake robot "fake" registered for this test only."""
    jobs.register_job(FAKE_JOB)
    yield FAKE_JOB
    jobs.JOBS.pop(FAKE_JOB.robot, None)
