"""Suite-wide settings: a private t_res calibration cache per test session."""

from __future__ import annotations

import os

import pytest


@pytest.fixture(scope="session", autouse=True)
def _private_calibration_cache(tmp_path_factory):
    """Calibrations made by tests go to a fresh folder, never to the user's cache."""
    previous = os.environ.get("OPTOBAL_CACHE_DIR")
    os.environ["OPTOBAL_CACHE_DIR"] = str(tmp_path_factory.mktemp("optobal-cache"))
    yield
    if previous is None:
        os.environ.pop("OPTOBAL_CACHE_DIR", None)
    else:
        os.environ["OPTOBAL_CACHE_DIR"] = previous
