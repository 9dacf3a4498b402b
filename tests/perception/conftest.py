"""Fixtures of the perception tests; makes the uninstalled checkout importable."""

import sys
from pathlib import Path

_ROOT = str(Path(__file__).resolve().parents[2])
if _ROOT not in sys.path:
    sys.path.insert(0, _ROOT)

import pytest  # noqa: E402
from perception_scenes import SMALL  # noqa: E402

from perception.synthetic import SceneConfig  # noqa: E402


@pytest.fixture
def quiet_scene() -> SceneConfig:
    return SceneConfig(intrinsics=SMALL, depth_noise=False, rgb_noise_sigma=0.0, seed=1)


@pytest.fixture
def noisy_scene() -> SceneConfig:
    return SceneConfig(intrinsics=SMALL, depth_noise=True, rgb_noise_sigma=2.0, seed=2)
