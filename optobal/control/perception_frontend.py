"""The perception front end of a run: camera frames -> (delayed) ball estimates.

Any robot with an RGB-D camera body uses it: `PerceptionFrontEnd` takes the camera's
name, the settings (`settings`: any object with the attributes of `FrontEndSettings`; the
humanoid's `Scenario` has them) and a `source` with the MuJoCo ``model``, ``data`` and
``time_s`` (the humanoid's `World`, or `MjSource` for a bare model and data); the oracle
also reads the source's ``ball()`` and ``pendulum.pivot_world``.

Vision renders the head camera and runs `perception.PerceptionPipeline`; the oracle
delivers the true ball state at the same frame times, as a pendulum estimate with the true
pivot (so the scheme predicts its impact along the true swing, as vision's pendulum filter
does along the estimated one). Either way an estimate made from
the frame captured at t reaches the controller at t + latency (`Scenario.latency_s`).

Rendering on a second thread
----------------------------
A frame takes ~10-17 ms to render in software GL and ~2-5 ms to add noise and process,
while the physics and control of its 40 ms frame period take ~4-5 ms of the main
thread. Because the estimate of the frame captured at t_k is not due before
t_k + latency, the frame can be rendered and processed on a worker thread (MuJoCo's
renderer, NumPy's array operations and OpenCV release the GIL) while the main thread
simulates t_k -> t_k + latency. The worker renders from a copy of the MjData taken at
t_k, so the physics moving on does not change the picture.

Determinism is kept exactly, not statistically: at most one frame is in flight; the main
thread blocks for it when its estimate is due (or when the next frame is captured,
whichever comes first), before it draws the next frame-drop decision from the shared
generator, so every random draw (frame drops in the main thread, camera noise in the
worker) happens in the same order as when each frame is rendered at once. With
latency 0 the main thread waits at once and nothing overlaps. `overlap=False` renders
synchronously (the benchmark compares both; a test checks they give the same run).
"""

from __future__ import annotations

import time
from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass

import mujoco
import numpy as np

from optobal.robots import coman
from optobal.sim.camera import CameraNoise, RGBDCamera
from perception.detector_types import DetectorConfig
from perception.geometry import MeasurementConfig
from perception.pendulum import PendulumBallEstimate, PendulumTrackerConfig, pendulum_acceleration
from perception.pipeline import PerceptionPipeline, PipelineConfig
from perception.tracker import TrackerConfig

#: Slack when comparing a delivery time with the tick's time [s] (float sums of 1 ms).
_TIME_EPS_S = 1e-9

#: Hits that confirm a new track in vision runs with the pendulum filter (the perception
#: package's default is 3, for constant acceleration). A ball released above the head
#: camera's view (drops above ~0.2 m) cannot start from its release point; two positions
#: already make the pendulum's state observable (p, v; the rod places the pivot), and the
#: scheme needs the first estimate more than a refined one: near the survivable limit
#: every lean is the full one and the trigger fires at the first estimate
#: (t_res > gamma_M t_B). Measured, 5 seeds each (docs/results_paper003.md): at 0.344 m
#: 1/5 -> 5/5 survive, at 0.36 m 0/5 -> 3/5. The price is rougher early estimates: on a
#: synthetic swing without a release point (4 seeds) the first estimate comes 40 ms
#: earlier and the velocity RMSE over all estimates is 8.6 % of the impact speed against
#: 2.7 % with three hits. The false-track tests run with this setting (tests/perception).
VISION_CONFIRM_HITS = 2


@dataclass(frozen=True)
class FrontEndSettings:
    """What the front end reads of a scenario (the humanoid's `Scenario` has the same
    fields): the pendulum filter's rod and the ball's radius (known, like its mass), the
    estimator, the camera's noise, the share of frames lost, and the latency from a
    frame's capture to its estimate's delivery."""

    rod_length_m: float
    ball_radius_m: float
    estimator: str = "pendulum"
    camera_noise: bool = True
    frame_drop: float = 0.0
    #: One frame period: the paper's ~35 ms of processing per frame (the humanoid's
    #: `Scenario.latency_s` default, `tests/scheme/test_scheme_parts.py`).
    latency_s: float = coman.CAMERA_FRAME_PERIOD_S
    #: The camera rides a walking or trotting trunk: tracks may start from colour alone
    #: (`perception.detector_types.DetectorConfig.colour_only_search`). The humanoid
    #: stands: False, as its scenario (which has no such field) always is.
    moving_camera: bool = False


def pipeline_config(settings) -> PipelineConfig:
    """The perception chain of a run with `settings` (a `FrontEndSettings` or a scenario
    with its fields): the ball's radius and the rod known, `VISION_CONFIRM_HITS`."""
    return PipelineConfig(
        detector=DetectorConfig(colour_only_search=getattr(settings, "moving_camera", False)),
        measurement=MeasurementConfig(ball_radius_m=settings.ball_radius_m),
        estimator=settings.estimator,
        pendulum=PendulumTrackerConfig(
            rod_length_m=settings.rod_length_m,
            start=TrackerConfig(confirm_hits=VISION_CONFIRM_HITS),
        ),
    )


@dataclass
class MjSource:
    """A bare MuJoCo model and data as the front end's source (no oracle)."""

    model: mujoco.MjModel
    data: mujoco.MjData

    @property
    def time_s(self) -> float:
        return float(self.data.time)


class PerceptionFrontEnd:
    """Frames -> (delayed) ball estimates for vision; ground truth for the oracle.

    camera: the name of the camera to render and run the perception pipeline on (vision);
    None feeds the true ball state (oracle). drop_rng draws which frames are lost,
    noise_rng the camera's noise: two streams, so changing one fault leaves the other's
    draws alone. overlap: render and process each frame on a worker thread while the
    simulation goes on (vision only; see the module docstring).
    """

    def __init__(
        self,
        scenario,
        world,
        drop_rng: np.random.Generator,
        noise_rng: np.random.Generator,
        camera: str | None,
        recorder=None,
        overlap: bool = True,
    ) -> None:
        self.recorder = recorder
        self.scenario = scenario
        self.world = world
        self.drop_rng = drop_rng
        self.queue: deque[tuple[float, object]] = deque()  # (delivery time, estimate)
        self.background: list = []
        self.learned = False
        self.frames = 0
        self.dropped = 0
        self.perception_s = 0.0
        self.render_s = 0.0
        self.wait_s = 0.0  # main-thread time spent waiting for the worker
        self.estimates: list[tuple[float, object]] = []  # (stamp, estimate) for scoring
        self._gravity = float(-world.model.opt.gravity[2])  # world: the source (docstring)
        self.camera = None
        self.overlap = bool(overlap and camera is not None)
        self._executor: ThreadPoolExecutor | None = None
        self._pending: tuple[float, Future] | None = None  # (capture stamp, job)
        if camera is not None:
            noise = CameraNoise() if scenario.camera_noise else None
            self.pipeline = PerceptionPipeline(pipeline_config(scenario))
            self._snapshot = mujoco.MjData(world.model)
            # The GL context belongs to the thread that creates it: the worker owns it.
            self._executor = ThreadPoolExecutor(1, thread_name_prefix="optobal-render")
            try:
                self.camera = self._executor.submit(
                    RGBDCamera, world.model, camera, noise=noise, rng=noise_rng
                ).result()
            except BaseException:  # no GL: stop the worker before the error goes up
                self._executor.shutdown(wait=True)
                self._executor = None
                raise

    # --- capture -------------------------------------------------------------------
    def on_frame(self, released: bool) -> None:
        """The camera's shutter at the world's current time."""
        self._finish()  # the previous frame first: keeps the noise draws in frame order
        t = self.world.time_s
        if self.scenario.frame_drop > 0 and self.drop_rng.random() < self.scenario.frame_drop:
            self.dropped += 1
            return
        self.frames += 1
        if self.camera is None:
            self._oracle(t, released)
            return
        mujoco.mj_copyData(self._snapshot, self.world.model, self.world.data)
        assert self._executor is not None
        self._pending = (t, self._executor.submit(self._process, released))
        if not self.overlap:
            self._finish()

    def _oracle(self, t: float, released: bool) -> None:
        """The true state: position, velocity, the pivot, and the swing's acceleration."""
        ball = self.world.ball()
        estimate = None
        if released:
            x = np.concatenate([ball.position, ball.velocity, self.world.pendulum.pivot_world])
            estimate = PendulumBallEstimate(
                x[:3].copy(),
                x[3:6].copy(),
                pendulum_acceleration(x[None], self._gravity)[0],
                np.eye(9) * 1e-8,
                t,
                self.frames,
                pivot=x[6:].copy(),
                state_covariance=np.eye(9) * 1e-8,
                gravity_mps2=self._gravity,
            )
            if self.recorder is not None:
                self.recorder.on_estimate(t, estimate)
        self._deliver(t, estimate)

    # --- worker thread -------------------------------------------------------------
    def _process(self, released: bool):
        """Render the snapshot and run perception on it (worker thread).

        Returns (frame, result, tracking): tracking is False for the frames of the hold
        that only teach the background model.
        """
        w0 = time.perf_counter()
        frame = self.camera.render(self._snapshot)
        w1 = time.perf_counter()
        self.render_s += w1 - w0
        if not self.learned:
            self.background.append(frame)
            if released:  # learn on the frames of the hold, then track from the next
                self.pipeline.learn_background(self.background)
                self.learned = True
                self.background = []
            return frame, None, False
        result = self.pipeline.process(frame)
        self.perception_s += time.perf_counter() - w1
        return frame, result, True

    def _finish(self) -> None:
        """Wait for the frame in flight and hand its estimate to the delivery queue."""
        if self._pending is None:
            return
        stamp, job = self._pending
        self._pending = None
        w0 = time.perf_counter()
        frame, result, tracking = job.result()
        self.wait_s += time.perf_counter() - w0
        if self.recorder is not None:
            self.recorder.on_frame(frame, result)
        if tracking:
            self._deliver(stamp, result.estimate)

    # --- delivery --------------------------------------------------------------------
    def _deliver(self, stamp: float, estimate) -> None:
        self.queue.append((stamp + self.scenario.latency_s, estimate))
        if estimate is not None:
            self.estimates.append((stamp, estimate))

    def due(self, now: float):
        """The estimates whose delivery time has come, oldest first."""
        if (
            self._pending is not None
            and self._pending[0] + self.scenario.latency_s <= now + _TIME_EPS_S
        ):
            self._finish()
        while self.queue and self.queue[0][0] <= now + _TIME_EPS_S:
            yield self.queue.popleft()[1]

    def close(self) -> None:
        """Finish the frame in flight, free the GL context on its thread, stop the worker."""
        try:
            self._finish()
        finally:
            if self._executor is not None:
                if self.camera is not None:
                    self._executor.submit(self.camera.close).result()
                self._executor.shutdown(wait=True)
                self._executor = None
