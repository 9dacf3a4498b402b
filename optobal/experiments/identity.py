"""One scenario identity for every robot: flat dict, stable hash, construction from a dict.

Every run configuration (the humanoid's `Scenario`, the comparison controllers' configs)
is a frozen dataclass with this mixin, so the results store, sweeps and resuming agree on
what "the same scenario" means.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Mapping
from typing import Any

from optobal.errors import ConfigError


def scenario_hash(scenario: Mapping[str, Any]) -> str:
    """16-hex-digit identity of a full flat scenario: SHA-256 of its sorted-key JSON."""
    text = json.dumps(dict(scenario), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class ScenarioIdentity:
    """Mixin for frozen dataclasses: `to_dict`, `hash` and `from_dict`."""

    def to_dict(self) -> dict[str, Any]:
        """Flat, JSON-able scenario (every field, defaults resolved)."""
        return dataclasses.asdict(self)  # type: ignore[call-overload]

    def hash(self) -> str:
        """`scenario_hash` of `to_dict()`."""
        return scenario_hash(self.to_dict())

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]):
        """A config from a (partial) flat dict; unknown keys are refused by name."""
        names = [f.name for f in dataclasses.fields(cls)]  # type: ignore[arg-type]
        unknown = sorted(set(values) - set(names))
        if unknown:
            raise ConfigError(f"unknown parameter(s) {unknown}: allowed are {', '.join(names)}")
        return cls(**values)


def run_summary(
    robot: str,
    controller: str,
    config: ScenarioIdentity,
    outcome: str,
    reason: str,
    metrics: Mapping[str, float],
    wall_time_s: float,
    sim_time_s: float,
    **extra: Any,
) -> dict[str, Any]:
    """The nested summary every robot's run returns (the row shape of
    `optobal.experiments.jobs`): identity, outcome, float metrics, times, extras."""
    return {
        "robot": robot,
        "controller": controller,
        "scenario": config.to_dict(),
        "scenario_hash": config.hash(),
        "outcome": str(outcome),
        "reason": reason,
        "metrics": {k: float(v) for k, v in metrics.items()},
        "wall_time_s": float(wall_time_s),
        "sim_time_s": float(sim_time_s),
        **extra,
    }
