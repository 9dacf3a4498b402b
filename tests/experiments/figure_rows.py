"""A tiny hand-made results store for the figure smoke tests: four controllers (two of
them with equal results), four drop heights, 6 seeds at each but one (2 seeds)."""

from __future__ import annotations

from optobal.experiments.store import ResultStore
from optobal.runs.identity import scenario_hash

HEIGHTS = {0.05: "low", 0.13: "moderate", 0.21: "high", 0.3: None}


def _outcome(controller: str, height: float, seed: int) -> str:
    limit = {"vision": 0.25, "blind": 0.25, "fixed-high": 0.1, "fixed-low": 0.03}[controller]
    return "survived" if height < limit or (height < limit + 0.05 and seed % 2) else "fell"


def tiny_rows() -> list[dict]:
    rows = []
    for controller in ("vision", "blind", "fixed-high", "fixed-low"):
        for height, level in HEIGHTS.items():
            seeds = 2 if height == 0.21 else 6
            for seed in range(seeds):
                scenario = {"robot": "coman", "controller": controller, "seed": seed,
                            "drop_height_m": height, "level": level, "ball_mass_kg": 6.0}
                rows.append({
                    "robot": "coman", "controller": controller,
                    "scenario_hash": scenario_hash(scenario),
                    "outcome": _outcome(controller, height, seed), "reason": "made up",
                    **{f"scenario.{k}": v for k, v in scenario.items()},
                    "metric.peak_cop_excursion": 0.4 + 3 * height + 0.02 * seed,
                    "metric.peak_com_displacement_m": 0.01 + 0.2 * height,
                })
    return rows


def tiny_store(root) -> ResultStore:
    store = ResultStore.create(root)
    with store.writing():
        for row in tiny_rows():
            store.append(row)
    return store
