"""Shared helpers for the world tests: a standing run with the fixed-high controller.

The implementation lives in ``optobal.experiments.standing`` (the recording job uses it
too); re-exported here under the names the tests use.
"""

from __future__ import annotations

from optobal.experiments.standing import control_step, standing_world

__all__ = ["control_step", "standing_world"]
