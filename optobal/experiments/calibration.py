"""t_res calibration (paper 003 section III-C): the closed loop's time to reach a lean.

"The time (t_res) taken for the humanoid to move its joints from rest to a predefined
position ... could be computed beforehand via simulations": for lean displacements of the
CoM (distances along a direction) the scheme's controller, standing at rest with its
nominal gains, is switched to the lean posture and the time until its CoM and its capture
point are within the supervisor's `lean_reached_m` of the target (`lean_error`) is
measured. Results are cached as JSON keyed
by a hash of the robot file, the scene file, the stance and the gains, one entry per
direction, in
``$OPTOBAL_CACHE_DIR`` (default ``~/.cache/optobal``). A missing entry is calibrated on
demand when allowed (it takes a few seconds per direction), otherwise a clear error says
how to make it; a cache written for another robot file, scene or gains is reported stale.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
from dataclasses import asdict
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from optobal.balance.scheme import OpticalImpedanceController, SchemeConfig, lean_error
from optobal.balance.supervisor import SupervisorConfig
from optobal.control.sea import SEAController
from optobal.errors import OptobalError
from optobal.model.shared import robot_model
from optobal.robots import coman
from optobal.runs.output import write_json_atomic
from optobal.sim.scene import PendulumConfig
from optobal.sim.world import World

log = logging.getLogger(__name__)

#: 2: reached = CoM and capture point within the tolerance; 3: 1-8 cm; 4: per stance, 1-11 cm
CALIBRATION_VERSION = 4
#: Lean distances calibrated per direction [m]: up to the largest lean the scheme asks for,
#: the toe less the 0.02 m lean margin: 0.08 m standing centred (toe 0.10 m ahead of the
#: CoM), 0.11 m at the zero stance (toe 0.13 m ahead).
DISTANCES_M = (0.01, 0.02, 0.03, 0.05, 0.08, 0.11)
SETTLE_S = 0.2  # at rest before the lean starts [s]
TIMEOUT_S = 2.0  # a lean not reached by then counts as unreachable (inf) [s]


class CalibrationError(OptobalError):
    """The t_res cache is missing or stale and may not be rebuilt here."""


def cache_dir() -> Path:
    return Path(os.environ.get("OPTOBAL_CACHE_DIR", Path.home() / ".cache" / "optobal"))


def calibration_key(
    scene_xml: Path, config: SchemeConfig, supervisor: SupervisorConfig, stance: str
) -> str:
    h = hashlib.sha256()
    for path in (coman.ROBOT_XML, Path(scene_xml)):
        h.update(Path(path).read_bytes())
    h.update(
        json.dumps(
            [asdict(config), asdict(supervisor), stance, CALIBRATION_VERSION],
            sort_keys=True,
            default=str,
        ).encode()
    )
    return h.hexdigest()[:16]


def measure_t_res(
    displacement_xy: NDArray[np.float64],
    scene_xml: Path,
    config: SchemeConfig,
    supervisor: SupervisorConfig,
    stance: str = coman.DEFAULT_STANCE,
) -> float:
    """Seconds from the reference switch until the CoM is within `lean_reached_m` of home +
    displacement (inf when not within TIMEOUT_S), standing in `stance`."""
    world = World.pendulum_impact(PendulumConfig(0.05), scene_xml, stance)
    controller = OpticalImpedanceController(
        "calibration", vision=False, config=config, supervisor_config=supervisor
    )
    world.reset(spring_preload=controller.reset(world.state(), robot_model()))
    sea = SEAController(
        np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS]),
        np.array([coman.torque_limit(j) for j in coman.SEA_JOINTS]),
    )
    target = controller.ds.home.com[:2] + np.asarray(displacement_xy, dtype=np.float64)
    started = None
    n = int((SETTLE_S + TIMEOUT_S) / world.dt)
    for _i in range(n):
        state = world.state()
        if started is None and state.time_s >= SETTLE_S:
            controller.force_lean(target, state)
            started = state.time_s
        ref = controller.step(state)
        if started is not None and lean_error(state, target) <= supervisor.lean_reached_m:
            return state.time_s - started
        world.step(sea.command(ref, state.theta, state.dtheta))
    return math.inf


class TresTable:
    """t_res lookup by lean displacement; calibrates missing directions when allowed."""

    def __init__(
        self,
        scene_xml: Path = coman.SCENE_PENDULUM_XML,
        config: SchemeConfig | None = None,
        supervisor: SupervisorConfig | None = None,
        auto: bool = True,
        stance: str = coman.DEFAULT_STANCE,
    ) -> None:
        self.scene_xml = Path(scene_xml)
        self.config = config or SchemeConfig()
        self.supervisor = supervisor or SupervisorConfig()
        self.auto = auto
        self.stance = stance
        self.key = calibration_key(self.scene_xml, self.config, self.supervisor, stance)
        self.path = cache_dir() / f"tres-coman-{self.key}.json"
        self.entries: dict[str, dict] = {}
        if self.path.is_file():
            try:
                self.entries = json.loads(self.path.read_text())["directions"]
            except (OSError, ValueError, KeyError) as err:
                log.warning("t_res cache %s is unreadable (%s): recalibrating", self.path, err)

    def _stale_files(self) -> list[Path]:
        return [p for p in cache_dir().glob("tres-coman-*.json") if p != self.path]

    @staticmethod
    def direction_key(direction_deg: float) -> str:
        """Cache key of a lean direction: whole degrees in [0, 360)."""
        return f"{round(direction_deg) % 360:d}"

    def has(self, direction_deg: float) -> bool:
        """Whether the cache already holds t_res toward `direction_deg`."""
        return self.direction_key(direction_deg) in self.entries

    def calibrate(self, direction_deg: float) -> dict:
        key = self.direction_key(direction_deg)
        a = math.radians(float(key))
        unit = np.array([math.cos(a), math.sin(a)])
        t = [
            measure_t_res(dist * unit, self.scene_xml, self.config, self.supervisor, self.stance)
            for dist in DISTANCES_M
        ]
        self.entries[key] = {
            "distances_m": list(DISTANCES_M),
            "t_res_s": [x if math.isfinite(x) else None for x in t],
        }
        self.path.parent.mkdir(parents=True, exist_ok=True)
        write_json_atomic(
            self.path,
            {
                "key": self.key,
                "version": CALIBRATION_VERSION,
                "robot": str(coman.ROBOT_XML),
                "scene": str(self.scene_xml),
                "stance": self.stance,
                "directions": self.entries,
            },
        )
        log.info("t_res calibrated for direction %s deg: %s", key, t)
        return self.entries[key]

    def entry(self, direction_deg: float) -> dict:
        key = self.direction_key(direction_deg)
        if key in self.entries:
            return self.entries[key]
        if not self.auto:
            stale = self._stale_files()
            why = (
                f"stale: {len(stale)} cache file(s) for another robot file, scene or gains "
                f"({', '.join(p.name for p in stale)})"
                if stale
                else "missing"
            )
            raise CalibrationError(
                f"t_res calibration for direction {key} deg is {why}; expected {self.path}. "
                "Run `run_experiment.py calibrate` (or allow automatic calibration)."
            )
        if not self.path.exists() and self._stale_files():
            log.warning("t_res cache files for another robot/scene/gains exist; calibrating anew")
        return self.calibrate(float(key))

    def __call__(self, displacement_xy: NDArray[np.float64]) -> float:
        d = np.asarray(displacement_xy, dtype=np.float64)
        dist = float(np.linalg.norm(d))
        direction = math.degrees(math.atan2(d[1], d[0])) if dist > 0 else 0.0
        e = self.entry(direction)
        xs = np.array(e["distances_m"])
        # not reached within TIMEOUT_S: t_res = TIMEOUT_S, so the lean triggers at once
        ys = np.array([TIMEOUT_S if v is None else v for v in e["t_res_s"]])
        if dist <= xs[0]:
            return float(ys[0] * dist / xs[0])
        return float(np.interp(dist, xs, ys))
