"""Rerun recording of one pendulum-impact run (optional dependency, imported lazily).

Entity tree (docs/rerun.md):

    world                               ViewCoordinates RIGHT_HAND_Z_UP (static)
    world/camera/...                    camera pose, Pinhole, rgb (JPEG), depth (PNG), mask,
                                        centroid, roi (perception.rerun_log; images every
                                        Nth frame, depth every `depth_every`th)
    world/ball/truth                    Points3D: simulator ground truth
    world/ball/estimate[/velocity|/covariance]   perception's estimate (vision, oracle)
    world/ball/truth_path               LineStrips3D: the true path so far
    world/robot/com                     Points3D: centre of mass
    world/robot/cop                     Points3D: centre of pressure (ankle F/T sensors)
    world/robot/support_polygon         LineStrips3D: convex hull of the loaded soles
    plots/cop_along_m                   Scalars: CoP along the approach, polygon centre = 0
    plots/k_p_mean                      Scalars: mean motor stiffness of the legs [N m/rad]
    plots/v_t_j                         Scalars: Lyapunov energy V_T (scheme controllers) [J]
    supervisor                          TextLog: every supervisor transition with its cause

Timeline "sim_time" (simulation seconds). The blueprint shows the camera view (image with
mask and detections), a 3D view of the world, the time series and the supervisor log.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from perception import rerun_log

#: Depth images go into a recording every Nth camera frame (5 fps at 25 fps): a noisy
#: 16-bit depth PNG is ~260 kB, 20x the JPEG colour frame (docs/rerun.md, measured).
DEPTH_EVERY = 5


class RunRecorder:
    """Logs a run while it happens; `images_every` decimates the camera images (sweeps),
    `depth_every` the depth images."""

    def __init__(
        self,
        path: Path,
        images_every: int = 1,
        application_id: str = "optobal",
        depth_every: int = DEPTH_EVERY,
    ) -> None:
        import rerun as rr
        import rerun.blueprint as rrb

        for name, value in (("images_every", images_every), ("depth_every", depth_every)):
            if not isinstance(value, int) or value < 1:
                raise ValueError(f"{name}={value!r}: must be an integer >= 1")
        self.rr = rr
        self.path = Path(path)
        self.images_every = images_every
        self.depth_every = depth_every
        self.rec = rr.RecordingStream(application_id)
        self.rec.save(str(self.path))
        blueprint = rrb.Blueprint(
            rrb.Horizontal(
                rrb.Vertical(
                    rrb.Spatial2DView(name="head camera", origin="world/camera/image"),
                    rrb.TextLogView(name="supervisor", origin="supervisor"),
                ),
                rrb.Spatial3DView(name="world", origin="world"),
                rrb.TimeSeriesView(name="CoP, gains, energy", origin="plots"),
            ),
        )
        self.rec.send_blueprint(blueprint)
        rerun_log.log_world_axes(recording=self.rec)
        self._frames = 0
        self._path: list[np.ndarray] = []
        self._logged_transitions = 0

    def on_frame(self, frame: Any, result: Any) -> None:
        """A rendered frame and its perception result (PerceptionResult or None)."""
        rerun_log.set_time(frame.stamp_s, recording=self.rec)
        images = self._frames % self.images_every == 0
        depth = self._frames % self.depth_every == 0
        self._frames += 1
        rerun_log.log_frame(frame, images=images, depth=depth, recording=self.rec)
        if result is not None:
            rerun_log.log_detection(result.detection, mask=images, recording=self.rec)
            rerun_log.log_measurement(result.measurement, recording=self.rec)
            rerun_log.log_estimate(result.estimate, recording=self.rec)

    def on_estimate(self, stamp_s: float, estimate: Any) -> None:
        """An estimate without a frame (the oracle)."""
        rerun_log.set_time(stamp_s, recording=self.rec)
        rerun_log.log_estimate(estimate, recording=self.rec)

    def on_tick(
        self,
        state: Any,
        ball: Any,
        polygon_center: np.ndarray,
        direction: np.ndarray,
        controller: Any,
    ) -> None:
        rr, rec = self.rr, self.rec
        rerun_log.set_time(state.time_s, recording=rec)
        rerun_log.log_truth(ball.position, recording=rec)
        self._path.append(np.array(ball.position))
        if len(self._path) % 10 == 0:
            rec.log("world/ball/truth_path", rr.LineStrips3D([np.array(self._path)]))
        rec.log("world/robot/com", rr.Points3D([state.com], radii=0.02, colors=[[255, 0, 255]]))
        if np.all(np.isfinite(state.cop)):
            rec.log("world/robot/cop", rr.Points3D([state.cop], radii=0.01, colors=[[255, 0, 0]]))
            along = float((state.cop[:2] - polygon_center) @ direction[:2])
            rec.log("plots/cop_along_m", rr.Scalars(along))
        poly = np.asarray(state.support_polygon)
        if len(poly):
            ring = np.vstack([poly, poly[:1]])
            rec.log(
                "world/robot/support_polygon",
                rr.LineStrips3D([np.column_stack([ring, np.zeros(len(ring))])]),
            )
        telemetry = controller.telemetry()
        if "k_p_mean" in telemetry:
            rec.log("plots/k_p_mean", rr.Scalars(telemetry["k_p_mean"]))
        if "v_t_j" in telemetry:
            rec.log("plots/v_t_j", rr.Scalars(telemetry["v_t_j"]))
        supervisor = getattr(controller, "supervisor", None)
        if supervisor is not None and len(supervisor.transitions) > self._logged_transitions:
            for t in supervisor.transitions[self._logged_transitions :]:
                rec.log("supervisor", rr.TextLog(f"{t.source} -> {t.target}: {t.cause}"))
            self._logged_transitions = len(supervisor.transitions)

    def close(self) -> None:
        self.rec.flush()
        self.rec.disconnect()
