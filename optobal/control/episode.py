"""One episode loop for every robot, and the controller protocol it drives.

Each robot's runner is a short set-up: it builds its world and controller, then hands
`run_episode` one object with the hooks it needs (`Episode`). Per physics step ``i``
(time ``i * dt``), in this order:

0. ``sense(i)``: sensors with their own rate take their sample (a camera frame), before
   anything acts in this step;
1. ``disturbance(i)``: the disturbance acts (a ball released or placed, a push force
   set or cleared);
2. every ``tick_steps`` steps: ``tick(i)`` (read the state, update the controller),
   then ``record(i)`` (append to the trace, feed a recorder), then ``verdict(i)``
   (`optobal.runs.outcome`: a fall or a divergence, or None);
3. ``actuate(i)``: the actuator commands for this step (a joint-level law may run at
   every step on fresh readings while the controller ticks slower);
4. ``physics()``: one physics step.

The first verdict decides the run; the loop then runs on for ``after_fall_s`` (figures
show how the fall went on) unless the run diverged, where it stops after that step. It
also stops at ``duration_s``. The hooks never see each other: a runner shares state between them
through its own objects.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from optobal.runs.outcome import AFTER_FALL_S, Outcome, Verdict


class Controller(Protocol):
    """What every robot's balance controller offers: `reset` once on the standing state,
    then `step` once per control tick on a typed, read-only state of its robot, returning
    that robot's actuator command. Quantities its paper plots come from `telemetry`."""

    name: str

    def reset(self, state, model):  # noqa: ANN001, ANN201 - robot-specific types
        """Prepare for a run from `state`; return what the world must start with."""

    def step(self, state):  # noqa: ANN001, ANN201 - robot-specific types
        """The actuator command (or joint reference) for this tick."""

    def telemetry(self) -> dict[str, float]:
        """Scalars worth logging each tick."""


@dataclass(frozen=True)
class EpisodeEnd:
    """How an episode ended: the steps simulated and the first verdict (None: none)."""

    steps: int
    verdict: Verdict | None


class Episode(Protocol):
    """One run's hooks (module docstring). Only `physics` is required; a runner leaves
    out the hooks it has no use for (`HOOKS` lists the optional ones)."""

    def physics(self) -> None: ...


#: The optional hooks, in the order `run_episode` calls them within a step.
HOOKS = ("sense", "disturbance", "tick", "record", "verdict", "actuate")


def run_episode(
    episode: Episode,
    *,
    dt: float,
    duration_s: float,
    tick_steps: int = 1,
    after_fall_s: float = AFTER_FALL_S,
) -> EpisodeEnd:
    """Run `episode`'s hooks (module docstring) for ``round(duration_s / dt)`` steps or
    until ``after_fall_s`` after the first fall (at once after a divergence)."""
    sense, disturbance, tick, record, verdict, actuate = (
        getattr(episode, name, None) for name in HOOKS
    )
    n_steps = int(round(duration_s / dt))
    after_fall_steps = int(after_fall_s / dt)
    stop_at = n_steps
    first: Verdict | None = None
    i = -1
    for i in range(n_steps):
        if sense is not None:
            sense(i)
        if disturbance is not None:
            disturbance(i)
        if i % tick_steps == 0:
            if tick is not None:
                tick(i)
            if record is not None:
                record(i)
            if verdict is not None and first is None:
                first = verdict(i)
                if first is not None:
                    later = 0 if first.outcome is Outcome.DIVERGED else after_fall_steps
                    stop_at = min(n_steps, i + later)
        if actuate is not None:
            actuate(i)
        episode.physics()
        if i + 1 >= stop_at:
            break
    return EpisodeEnd(steps=i + 1, verdict=first)
