"""What ``replay`` needs to know about a recording's sensor and scene, from the command line
or camera.json: intrinsics, the ball's radius and colour, the camera pose, the impact
plane and the rod length. Each value is checked here, before any frame is read; an error
names the flag (or camera.json and its key) and what is allowed.

Precedence: a command-line flag, else camera.json, else the default (orange ball, radius
0.1 m, no pose: the camera frame is the world, so no gravity). ``write_template`` writes a
camera.json for a user to fill in.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from optobal.errors import ConfigError
from perception.camera_pose import pose_from_tum, tripod_pose
from perception.colour import ColourBand, parse_ball_colour
from perception.detector import DetectorConfig
from perception.recording import RecordingError, first_image_size

__all__ = [
    "BALL_RADIUS_RANGE_M",
    "ImpactPlane",
    "ReplayRequest",
    "ReplaySettings",
    "parse_ball_radius",
    "parse_camera_pose",
    "parse_impact_plane",
    "resolve_settings",
    "write_template",
]

#: Allowed ball radius [m] (a table-tennis ball to a large exercise ball).
BALL_RADIUS_RANGE_M = (0.01, 0.5)
DEFAULT_BALL_RADIUS_M = 0.1
AUTO = "auto"
PLANE_FRAMES = ("world", "camera")


@dataclass(frozen=True)
class ImpactPlane:
    """A plane through point with normal toward the approaching ball, in frame."""

    point: tuple[float, float, float]
    normal: tuple[float, float, float]
    frame: str = "world"

    def in_world(self, camera_to_world: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
        """(point, unit normal) in the world frame."""
        p, n = np.array(self.point), np.array(self.normal)
        n = n / np.linalg.norm(n)
        if self.frame == "camera":
            p = camera_to_world[:3, :3] @ p + camera_to_world[:3, 3]
            n = camera_to_world[:3, :3] @ n
        return p, n


@dataclass(frozen=True)
class ReplayRequest:
    """The flag values as given (None: not given), before checking."""

    fx: float | None = None
    fy: float | None = None
    cx: float | None = None
    cy: float | None = None
    ball_radius: object = None
    ball_colour: object = None
    camera_pose: object = None
    camera_height: float | None = None
    camera_pitch: float | None = None
    impact_plane: object = None
    impact_plane_frame: str = "world"
    rod_length: float | None = None


@dataclass(frozen=True)
class ReplaySettings:
    """Resolved settings; camera_pose: (4, 4), "auto" (floor fit) or None (none known:
    the camera frame is the world, no gravity). colour: a band or "auto"."""

    intrinsics: tuple[float, float, float, float] | None
    ball_radius_m: float
    colour: ColourBand | str
    colour_source: str
    camera_pose: NDArray[np.float64] | str | None
    pose_source: str
    impact_plane: ImpactPlane | None
    rod_length_m: float | None


def _floats(text: str, n: int, flag: str, what: str) -> list[float]:
    parts = [p for p in str(text).replace(",", " ").split() if p]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise ConfigError(f"{flag} {text!r}: expected {what}") from None
    if len(values) != n or not all(math.isfinite(v) for v in values):
        raise ConfigError(f"{flag} {text!r}: expected {what}")
    return values


def parse_ball_radius(value: object, flag: str = "--ball-radius") -> float:
    """The radius [m], finite and within BALL_RADIUS_RANGE_M; ConfigError naming flag."""
    lo, hi = BALL_RADIUS_RANGE_M
    try:
        radius = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ConfigError(f"{flag} {value!r}: expected a number of metres in [{lo}, {hi}]") \
            from None
    if not (math.isfinite(radius) and lo <= radius <= hi):
        raise ConfigError(f"{flag} {value!r}: the ball radius must be finite and in "
                          f"[{lo}, {hi}] m")
    return radius


def parse_colour(value: object, flag: str = "--ball-colour") -> ColourBand | str:
    if isinstance(value, str) and value.strip().lower() == AUTO:
        return AUTO
    if isinstance(value, list | tuple):  # camera.json's ball_rgb
        value = ",".join(str(v) for v in value)
    try:
        return parse_ball_colour(str(value), flag)
    except ValueError as err:
        raise ConfigError(str(err)) from None


def parse_camera_pose(value: object, flag: str = "--camera-pose") -> NDArray[np.float64] | str:
    """"auto" or camera_to_world from "TX,TY,TZ,QX,QY,QZ,QW" (TUM order, [m], unit q)."""
    if isinstance(value, str) and value.strip().lower() == AUTO:
        return AUTO
    text = value if isinstance(value, str) else " ".join(str(v) for v in value)  # type: ignore
    values = _floats(text, 7, flag, "auto or TX,TY,TZ,QX,QY,QZ,QW (metres, unit quaternion)")
    try:
        return pose_from_tum(values)
    except ValueError as err:
        raise ConfigError(f"{flag} {text!r}: {err}") from None


def _tripod(height: object, pitch: object, where: str) -> NDArray[np.float64]:
    try:
        h = float(height)  # type: ignore[arg-type]
        p = float(pitch) if pitch is not None else 0.0  # type: ignore[arg-type]
        return tripod_pose(h, p)
    except (TypeError, ValueError) as err:
        raise ConfigError(f"{where}: {err}") from None


def parse_impact_plane(value: object, frame: str = "world",
                       flag: str = "--impact-plane") -> ImpactPlane:
    """An ImpactPlane from "PX,PY,PZ,NX,NY,NZ" (point [m], normal toward the ball)."""
    if frame not in PLANE_FRAMES:
        raise ConfigError(f"{flag}-frame {frame!r}: allowed values are {', '.join(PLANE_FRAMES)}")
    if isinstance(value, dict):
        value = [*value.get("point", []), *value.get("normal", [])]
    text = value if isinstance(value, str) else " ".join(str(v) for v in value)  # type: ignore
    v = _floats(text, 6, flag, "PX,PY,PZ,NX,NY,NZ (a point [m] and a normal)")
    if math.hypot(*v[3:]) < 1e-9:
        raise ConfigError(f"{flag} {text!r}: the normal must not be zero")
    return ImpactPlane((v[0], v[1], v[2]), (v[3], v[4], v[5]), frame)


def read_camera_json(path: Path) -> dict:
    file = path / "camera.json"
    if not file.is_file():
        return {}
    try:
        meta = json.loads(file.read_text())
    except json.JSONDecodeError as err:
        raise ConfigError(f"{file}:{err.lineno}: invalid JSON ({err.msg})") from None
    if not isinstance(meta, dict):
        raise ConfigError(f"{file}: must hold a JSON object")
    return meta


def _pose(args: ReplayRequest, meta: dict, where: str) -> tuple[NDArray | str | None, str]:
    if args.camera_pose is not None and args.camera_height is not None:
        raise ConfigError("--camera-pose and --camera-height: give one of them, not both")
    if args.camera_pitch is not None and args.camera_height is None:
        raise ConfigError("--camera-pitch: needs --camera-height M (the tripod's height)")
    if args.camera_pose is not None:
        return parse_camera_pose(args.camera_pose), "--camera-pose"
    if args.camera_height is not None:
        return _tripod(args.camera_height, args.camera_pitch, "--camera-height/--camera-pitch"), \
            "--camera-height"
    if meta.get("camera_pose") is not None:
        return parse_camera_pose(meta["camera_pose"], f"{where} camera_pose"), \
            f"{where} camera_pose"
    if meta.get("camera_height_m") is not None:
        return _tripod(meta["camera_height_m"], meta.get("camera_pitch_deg"),
                       f"{where} camera_height_m/camera_pitch_deg"), f"{where} camera_height_m"
    if "camera_to_world" in meta or "camera_to_world_per_frame" in meta:
        return None, f"{where} camera_to_world"  # RecordingSource reads it
    return None, "none"


def _colour(args: ReplayRequest, meta: dict, where: str) -> tuple[ColourBand | str, str]:
    if args.ball_colour is not None:
        return parse_colour(args.ball_colour), "--ball-colour"
    if meta.get("ball_colour") is not None:
        return parse_colour(meta["ball_colour"], f"{where} ball_colour"), f"{where} ball_colour"
    if meta.get("ball_rgb") is not None:
        return parse_colour(meta["ball_rgb"], f"{where} ball_rgb"), f"{where} ball_rgb"
    d = DetectorConfig()
    return ColourBand(d.hsv_lower, d.hsv_upper), "default (orange)"


def resolve_settings(path: Path, args: ReplayRequest) -> ReplaySettings:
    """Settings from the parsed flags (``args``) over camera.json's (module docstring)."""
    meta = read_camera_json(path)
    where = str(path / "camera.json")
    given = [args.fx, args.fy, args.cx, args.cy]
    if any(v is not None for v in given) and not all(v is not None for v in given):
        raise ConfigError("--fx --fy --cx --cy: give all four intrinsics (pixels) or none")
    intrinsics = tuple(float(v) for v in given) if given[0] is not None else None
    if args.ball_radius is not None:
        radius = parse_ball_radius(args.ball_radius)
    elif meta.get("ball_radius_m") is not None:
        radius = parse_ball_radius(meta["ball_radius_m"], f"{where} ball_radius_m")
    else:
        radius = DEFAULT_BALL_RADIUS_M
    colour, colour_source = _colour(args, meta, where)
    pose, pose_source = _pose(args, meta, where)
    plane = None
    if args.impact_plane is not None:
        plane = parse_impact_plane(args.impact_plane, args.impact_plane_frame)
    elif meta.get("impact_plane") is not None:
        entry = meta["impact_plane"]
        plane = parse_impact_plane(entry, entry.get("frame", "world") if isinstance(entry, dict)
                                   else "world", f"{where} impact_plane")
    rod = args.rod_length
    if rod is None:
        rod = (meta.get("pendulum") or {}).get("rod_length_m")
    if rod is not None and not (math.isfinite(float(rod)) and float(rod) > 0.0):
        raise ConfigError(f"--rod-length {rod!r}: must be finite and > 0 m")
    return ReplaySettings(intrinsics, radius, colour, colour_source, pose, pose_source, plane,
                          None if rod is None else float(rod))


def write_template(path: Path, force: bool = False) -> Path:
    """Write path/camera.json with every field replay reads, example values (a Kinect's
    intrinsics) and a note on each; the image size from the first image when there is one."""
    file = path / "camera.json"
    if not path.is_dir():
        raise ConfigError(f"{path}: not a directory")
    if file.exists() and not force:
        raise ConfigError(f"{file}: exists; pass --force to overwrite it (nothing was written)")
    try:
        width, height = first_image_size(path)
    except RecordingError:  # no readable image yet: the Kinect's size
        width, height = 640, 480
    template = {
        "intrinsics": {"fx": 525.0, "fy": 525.0, "cx": 319.5, "cy": 239.5,
                       "width": width, "height": height},
        "depth_scale": 5000.0,
        "ball_radius_m": DEFAULT_BALL_RADIUS_M,
        "ball_colour": AUTO,
        "camera_pose": AUTO,
        "camera_height_m": None,
        "camera_pitch_deg": None,
        "impact_plane": None,
        "pendulum": {"rod_length_m": None},
        "notes": {
            "intrinsics": "pixels; the values are a Kinect v1's: replace with your sensor's",
            "depth_scale": "depth PNG value per metre (TUM: 5000)",
            "ball_radius_m": "metres, 0.01-0.5",
            "ball_colour": "auto (learned), a name, R,G,B, #RRGGBB or hsv:H,S,V-H,S,V",
            "camera_pose": "auto (floor fit), or [tx, ty, tz, qx, qy, qz, qw]; or null and "
                           "camera_height_m (+ camera_pitch_deg, down) for a tripod",
            "impact_plane": "point [m] and normal toward the incoming ball, e.g. {\"point\": "
                            "[0, 0, 1], \"normal\": [0, 0, 1], \"frame\": \"camera\"} for a "
                            "plane 1 m before the camera and a ball coming toward it",
            "pendulum": "rod_length_m: pivot to ball centre [m], for --estimator pendulum",
        },
    }
    file.write_text(json.dumps(template, indent=1) + "\n")
    return file
