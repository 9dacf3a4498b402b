"""Simulated head-camera frames of a pendulum swing: a `perception.frame.FrameSource`.

The source owns the loop of one swing: the ball is held at its release angle for
``hold_frames`` frames (the background-learning period: the robot stands, the ball is
still), is released at a seeded instant inside the next frame period (a hand release is not
synchronised with the camera), and swings; every ``steps_per_frame`` physics steps (40 at
1 kHz: 25 fps) the camera renders one RGB-D frame. The robot is kept standing by a step
callback (``optobal.experiments.standing.StandingRobot.step``): this module stays on the
simulator side of the dependency rule and knows no controller.

Ground truth: ``samples()`` yields each frame with the true ball centre at the frame's
stamp (``mj_forward`` is run before rendering, so image, stamp and truth agree exactly).
Perception never reads it; recordings store it in groundtruth.txt for scoring.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from optobal.errors import ConfigError
from optobal.robots import coman
from optobal.sim.camera import RGBDCamera
from optobal.sim.world import World
from perception.frame import Frame, FrameSource, Intrinsics

__all__ = ["SimulatedFrame", "SimulatedFrameSource"]


@dataclass(frozen=True, eq=False)
class SimulatedFrame:
    """One rendered frame and what the simulator knows about it.

    ball_centre_world: (3,) true ball centre [m] at frame.stamp_s; ball_held: whether the
    ball was still held (background-learning period); ball_touches_robot: contact at
    the stamp; truth_stamps_s (n,) and truth_positions (n, 3): the true ball centre
    between the previous frame and this one (every ``truth_every_steps`` physics steps;
    empty when that is 0).
    """

    frame: Frame
    ball_centre_world: NDArray[np.float64]
    ball_held: bool
    ball_touches_robot: bool
    truth_stamps_s: NDArray[np.float64]
    truth_positions: NDArray[np.float64]


class SimulatedFrameSource(FrameSource):
    """Frames of the robot's head camera while a pendulum ball swings toward it.

    world: a pendulum World (reset, ball held); camera: an RGBDCamera on world.model (its
    noise and Generator decide the image noise); step_robot: called once per physics step
    with the world, it must advance the world by one step (e.g. ``StandingRobot.step``);
    frames: total frames to yield (hold included), >= 1; hold_frames: frames with the ball
    held before the release, >= 0; release_rng: draws the release instant, uniformly in
    (0, 1] frame periods after the last held frame (None: exactly one period after it);
    steps_per_frame: physics steps per frame (40 = 25 fps at 1 kHz); truth_every_steps:
    also sample the true ball centre every this many steps between frames (0: only at
    the frames).

    Frames are produced lazily and only once: a second ``frames()`` call raises.
    """

    def __init__(
        self,
        world: World,
        camera: RGBDCamera,
        step_robot: Callable[[World], object],
        *,
        frames: int,
        hold_frames: int = 8,
        release_rng: np.random.Generator | None = None,
        steps_per_frame: int = coman.CAMERA_FRAME_STEPS,
        truth_every_steps: int = 0,
    ) -> None:
        if world.pendulum is None:
            raise ConfigError(
                "SimulatedFrameSource: world has no pendulum (use World.pendulum_impact)"
            )
        if not (isinstance(frames, int) and frames >= 1):
            raise ConfigError(f"frames={frames!r}: must be an integer >= 1")
        if not (isinstance(hold_frames, int) and hold_frames >= 0):
            raise ConfigError(f"hold_frames={hold_frames!r}: must be an integer >= 0")
        if not (isinstance(steps_per_frame, int) and steps_per_frame >= 1):
            raise ConfigError(f"steps_per_frame={steps_per_frame!r}: must be an integer >= 1")
        if not (isinstance(truth_every_steps, int) and truth_every_steps >= 0):
            raise ConfigError(f"truth_every_steps={truth_every_steps!r}: must be an integer >= 0")
        self.truth_every_steps = truth_every_steps
        self.world = world
        self.camera = camera
        self._step_robot = step_robot
        self.n_frames = frames
        self.hold_frames = hold_frames
        self.steps_per_frame = steps_per_frame
        # release after this many physics steps past the last held frame (1..period)
        self.release_delay_steps = (
            int(release_rng.integers(1, steps_per_frame + 1))
            if release_rng is not None
            else steps_per_frame
        )
        self.release_time_s: float | None = None
        self._used = False

    @property
    def intrinsics(self) -> Intrinsics:
        return self.camera.intrinsics

    @property
    def frame_period_s(self) -> float:
        """Time between frames [s]."""
        return self.steps_per_frame * self.world.dt

    def _render(self, truth: list[tuple[float, NDArray[np.float64]]]) -> SimulatedFrame:
        world = self.world
        mujoco.mj_forward(world.model, world.data)  # kinematics at data.time for image+truth
        frame = self.camera.render(world.data)
        ball = world.ball()
        stamps = np.array([t for t, _ in truth], dtype=np.float64)
        positions = np.array([p for _, p in truth], dtype=np.float64).reshape(-1, 3)
        return SimulatedFrame(
            frame,
            np.array(ball.position),
            world.ball_held,
            bool(ball.in_contact_with_robot),
            stamps,
            positions,
        )

    def samples(self) -> Iterator[SimulatedFrame]:
        """Frames with their ground truth, in stamp order (runs the simulation)."""
        if self._used:
            raise RuntimeError(
                "SimulatedFrameSource: frames already produced; make a new source for another swing"
            )
        self._used = True
        world = self.world
        if self.hold_frames == 0:
            world.release_ball()
            self.release_time_s = world.time_s
        every = self.truth_every_steps
        for k in range(self.n_frames):
            truth: list[tuple[float, NDArray[np.float64]]] = []
            if k > 0:
                for step in range(1, self.steps_per_frame + 1):
                    if (
                        world.ball_held
                        and k == self.hold_frames
                        and step == self.release_delay_steps
                    ):
                        world.release_ball()
                        self.release_time_s = world.time_s
                    if every and step % every == 0 and step < self.steps_per_frame:
                        # before the step: kinematics of the last mj_step's start are stale,
                        # so refresh them (cheap) and sample at data.time
                        mujoco.mj_kinematics(world.model, world.data)
                        truth.append((world.time_s, np.array(world.ball().position)))
                    self._step_robot(world)
            yield self._render(truth)

    def frames(self) -> Iterator[Frame]:
        for sample in self.samples():
            yield sample.frame
