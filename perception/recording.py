"""Recordings in the TUM RGB-D layout, written and read back as a FrameSource.

Layout (https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats)::

    rgb/<stamp>.png        8-bit colour
    depth/<stamp>.png      16-bit, depth [m] * 5000, 0 = invalid
    rgb.txt, depth.txt     "# ..." header lines, then "timestamp filename"
    groundtruth.txt        "timestamp tx ty tz qx qy qz qw" of the ball centre (identity
                           quaternion), when known
    camera.json            intrinsics, camera pose (fixed or per frame), ball radius and
                           colour, depth scale (this project's addition)

The reader also takes a real sensor's recording without camera.json when intrinsics are
given. RGB and depth are associated by nearest stamp within a tolerance, as TUM's
associate.py does.
"""

from __future__ import annotations

import bisect
import json
import math
import os
import tempfile
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from numpy.typing import NDArray

from perception.frame import Frame, FrameSource, Intrinsics

__all__ = [
    "DEPTH_SCALE",
    "RecordingError",
    "RecordingSource",
    "RecordingWarning",
    "RecordingWriter",
    "check_recording_dir",
    "first_image_size",
    "read_image",
    "read_groundtruth",
]

DEPTH_SCALE = 5000.0
"""TUM RGB-D depth scale: PNG value = depth [m] * 5000."""
CAMERA_JSON = "camera.json"
FORMAT = "optobal-tum-rgbd/1"
#: camera.json entries the reader interprets; RecordingWriter(metadata=) may not set them.
RESERVED_KEYS = frozenset({
    "format", "depth_scale", "camera_frame", "intrinsics", "camera_to_world",
    "camera_to_world_per_frame", "ball_radius_m", "ball_rgb", "ball_colour",
})


class RecordingError(ValueError):
    """A recording is malformed; the message names the file (and line)."""


class RecordingWarning(UserWarning):
    """A bad frame was skipped (skip_bad_frames=True)."""


def _fmt_stamp(t: float) -> str:
    return f"{t:.6f}"


class RecordingWriter:
    """Writes frames to a new TUM RGB-D folder. Use as a context manager or call close().

    Refuses a non-empty existing folder unless force=True (then files are overwritten).
    metadata: further JSON-safe entries for camera.json (e.g. the impact plane, the
    scene); keys the reader interprets (``RESERVED_KEYS``) are refused. ball_colour: the
    colour as ``replay --ball-colour`` takes it (a name, R,G,B, #RRGGBB, an HSV range);
    it takes precedence over ball_rgb when replayed.
    """

    def __init__(
        self, path: str | Path, ball_radius_m: float | None = None,
        ball_rgb: tuple[int, int, int] | None = None, force: bool = False,
        depth_scale: float = DEPTH_SCALE, metadata: dict[str, object] | None = None,
        ball_colour: str | None = None,
    ) -> None:
        clash = sorted(set(metadata or {}) & RESERVED_KEYS)
        if clash:
            raise ValueError(f"metadata keys {clash} are reserved for camera.json's own "
                             f"entries ({', '.join(sorted(RESERVED_KEYS))})")
        self.metadata = dict(metadata or {})
        self.path = Path(path)
        if self.path.exists():
            if not self.path.is_dir():
                raise FileExistsError(f"{self.path}: exists and is not a directory")
            if any(self.path.iterdir()) and not force:
                raise FileExistsError(
                    f"{self.path}: directory is not empty (pass force=True to overwrite)"
                )
        (self.path / "rgb").mkdir(parents=True, exist_ok=True)
        (self.path / "depth").mkdir(parents=True, exist_ok=True)
        self.ball_radius_m = ball_radius_m
        self.ball_rgb = ball_rgb
        self.ball_colour = ball_colour
        self.depth_scale = depth_scale
        self._rgb_lines: list[str] = []
        self._depth_lines: list[str] = []
        self._gt: dict[str, tuple[float, str]] = {}
        self._poses: list[tuple[float, NDArray[np.float64]]] = []
        self._intrinsics: Intrinsics | None = None
        self._last_stamp: float | None = None
        self._closed = False

    def __enter__(self) -> RecordingWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def write(self, frame: Frame, ball_centre_world: Sequence[float] | None = None) -> None:
        """Write one frame (and the true ball centre [m], when known)."""
        if self._closed:
            raise RuntimeError(f"{self.path}: writer is closed")
        if self._intrinsics is None:
            self._intrinsics = frame.intrinsics
        elif frame.intrinsics != self._intrinsics:
            raise ValueError(f"{self.path}: frame at {frame.stamp_s} has other intrinsics")
        if self._last_stamp is not None and frame.stamp_s <= self._last_stamp:
            raise ValueError(f"{self.path}: stamp {frame.stamp_s} not after {self._last_stamp}")
        self._last_stamp = frame.stamp_s
        name = _fmt_stamp(frame.stamp_s) + ".png"
        if not cv2.imwrite(str(self.path / "rgb" / name), cv2.cvtColor(frame.rgb,
                                                                       cv2.COLOR_RGB2BGR)):
            raise OSError(f"{self.path / 'rgb' / name}: could not write")
        if not cv2.imwrite(str(self.path / "depth" / name), encode_depth(frame.depth,
                                                                         self.depth_scale)):
            raise OSError(f"{self.path / 'depth' / name}: could not write")
        self._rgb_lines.append(f"{_fmt_stamp(frame.stamp_s)} rgb/{name}")
        self._depth_lines.append(f"{_fmt_stamp(frame.stamp_s)} depth/{name}")
        self._poses.append((frame.stamp_s, frame.camera_to_world.copy()))
        if ball_centre_world is not None:
            self.add_groundtruth(frame.stamp_s, ball_centre_world)

    def add_groundtruth(self, stamp_s: float, ball_centre_world: Sequence[float]) -> None:
        """A ground-truth ball centre [m] at stamp_s, also between frames (TUM's
        groundtruth.txt has its own rate); written sorted by stamp at close()."""
        if self._closed:
            raise RuntimeError(f"{self.path}: writer is closed")
        x, y, z = (float(c) for c in ball_centre_world)
        if not all(math.isfinite(c) for c in (stamp_s, x, y, z)):
            raise ValueError(f"{self.path}: ground truth at {stamp_s} is not finite")
        key = _fmt_stamp(stamp_s)
        self._gt[key] = (float(stamp_s), f"{key} {x:.6f} {y:.6f} {z:.6f} 0 0 0 1")

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        header = "# timestamp filename\n"
        (self.path / "rgb.txt").write_text(
            "# color images\n# file: written by perception.recording\n" + header
            + "".join(line + "\n" for line in self._rgb_lines)
        )
        (self.path / "depth.txt").write_text(
            "# depth maps\n# file: written by perception.recording\n" + header
            + "".join(line + "\n" for line in self._depth_lines)
        )
        if self._gt:
            lines = [line for _, line in sorted(self._gt.values())]
            (self.path / "groundtruth.txt").write_text(
                "# ball centre (world frame)\n# file: written by perception.recording\n"
                "# timestamp tx ty tz qx qy qz qw\n" + "".join(x + "\n" for x in lines)
            )
        meta: dict[str, object] = {"format": FORMAT, "depth_scale": self.depth_scale,
                                   "camera_frame": "opencv optical (x right, y down, z fwd)"}
        if self._intrinsics is not None:
            meta["intrinsics"] = self._intrinsics.to_dict()
        if self._poses:
            first = self._poses[0][1]
            if all(np.array_equal(p, first) for _, p in self._poses):
                meta["camera_to_world"] = first.tolist()
            else:
                meta["camera_to_world_per_frame"] = [
                    {"stamp": t, "camera_to_world": p.tolist()} for t, p in self._poses
                ]
        if self.ball_radius_m is not None:
            meta["ball_radius_m"] = self.ball_radius_m
        if self.ball_rgb is not None:
            meta["ball_rgb"] = list(self.ball_rgb)
        if self.ball_colour is not None:
            meta["ball_colour"] = self.ball_colour
        meta.update(self.metadata)
        (self.path / CAMERA_JSON).write_text(json.dumps(meta, indent=1))


def encode_depth(depth: NDArray[np.float32], depth_scale: float = DEPTH_SCALE) -> NDArray:
    """Depth [m] -> uint16 PNG values; 0, non-finite and out-of-range pixels -> 0."""
    scaled = np.asarray(depth, dtype=np.float64) * depth_scale
    ok = np.isfinite(scaled) & (scaled > 0.0) & (scaled <= 65535.0)
    return np.where(ok, np.rint(np.where(ok, scaled, 0.0)), 0.0).astype(np.uint16)


@dataclass(frozen=True)
class _Entry:
    stamp: float
    file: str
    line: int


PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def check_recording_dir(path: str | Path) -> Path:
    """path, when it is a folder holding rgb.txt and depth.txt; RecordingError otherwise."""
    path = Path(path)
    if not path.is_dir():
        raise RecordingError(f"{path}: recording directory not found")
    if not ((path / "rgb.txt").is_file() and (path / "depth.txt").is_file()):
        raise RecordingError(f"no recording in {path}: expected rgb.txt and depth.txt")
    return path


def read_image(path: Path, flags: int) -> tuple[NDArray | None, str]:
    """cv2.imdecode of the file, with what OpenCV and libpng print on stderr (file
    descriptor 2) captured instead of printed: (image or None, their text, stripped). A
    PNG name whose bytes do not start with the PNG signature is not decoded."""
    data = path.read_bytes()
    if path.suffix.lower() == ".png" and not data.startswith(PNG_SIGNATURE):
        return None, "not a PNG file (no PNG signature)"
    with tempfile.TemporaryFile() as captured:
        saved = os.dup(2)
        try:
            os.dup2(captured.fileno(), 2)
            image = cv2.imdecode(np.frombuffer(data, dtype=np.uint8), flags)
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        captured.seek(0)
        text = captured.read().decode(errors="replace").strip()
    return image, " ".join(text.split())


def _read_list(path: Path) -> list[_Entry]:
    if not path.is_file():
        raise RecordingError(f"{path}: file not found")
    entries: list[_Entry] = []
    for number, raw in enumerate(path.read_text().splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        parts = line.split()
        if len(parts) < 2:
            raise RecordingError(f"{path}:{number}: expected 'timestamp filename', got {raw!r}")
        try:
            stamp = float(parts[0])
        except ValueError:
            raise RecordingError(f"{path}:{number}: bad timestamp {parts[0]!r}") from None
        if not math.isfinite(stamp):
            raise RecordingError(f"{path}:{number}: bad timestamp {parts[0]!r}")
        if entries and stamp <= entries[-1].stamp:
            raise RecordingError(
                f"{path}:{number}: timestamp {parts[0]} is not after the previous one "
                f"({entries[-1].stamp}, line {entries[-1].line}); stamps must increase"
            )
        entries.append(_Entry(stamp, parts[1], number))
    return entries


def read_groundtruth(path: str | Path) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Stamps (N,) [s] and positions (N, 3) [m] from a TUM groundtruth.txt."""
    path = Path(path)
    stamps: list[float] = []
    positions: list[list[float]] = []
    for number, raw in enumerate(path.read_text().splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        parts = line.split()
        try:
            values = [float(x) for x in parts]
        except ValueError:
            raise RecordingError(f"{path}:{number}: non-numeric value in {raw!r}") from None
        if len(values) != 8:
            raise RecordingError(f"{path}:{number}: expected 8 values "
                                 f"'timestamp tx ty tz qx qy qz qw', got {len(values)}")
        if stamps and values[0] <= stamps[-1]:
            raise RecordingError(f"{path}:{number}: timestamp {parts[0]} is not after the "
                                 "previous one; stamps must increase")
        stamps.append(values[0])
        positions.append(values[1:4])
    return np.array(stamps), np.array(positions).reshape(-1, 3)


def associate(
    rgb: Sequence[_Entry], depth: Sequence[_Entry], max_dt_s: float
) -> list[tuple[_Entry, _Entry]]:
    """Pairs of (rgb, depth) entries, nearest stamps within max_dt_s, each used once
    (greedy by time difference, as TUM associate.py)."""
    depth_stamps = [d.stamp for d in depth]
    candidates: list[tuple[float, int, int]] = []
    for i, r in enumerate(rgb):
        k = bisect.bisect_left(depth_stamps, r.stamp)
        for j in (k - 1, k):
            if 0 <= j < len(depth) and abs(depth_stamps[j] - r.stamp) <= max_dt_s:
                candidates.append((abs(depth_stamps[j] - r.stamp), i, j))
    candidates.sort()
    used_r: set[int] = set()
    used_d: set[int] = set()
    pairs: list[tuple[int, int]] = []
    for _, i, j in candidates:
        if i not in used_r and j not in used_d:
            used_r.add(i)
            used_d.add(j)
            pairs.append((i, j))
    pairs.sort()
    return [(rgb[i], depth[j]) for i, j in pairs]


class RecordingSource(FrameSource):
    """Frames from a TUM RGB-D folder.

    intrinsics / camera_to_world: used when camera.json is absent or lacks them (a real
    sensor's recording); camera_to_world defaults to identity then. max_association_dt_s:
    RGB-depth stamp tolerance [s]. skip_bad_frames: warn (RecordingWarning) and skip a frame
    whose image is missing, corrupt or of the wrong size/dtype, instead of raising.
    """

    def __init__(
        self, path: str | Path, intrinsics: Intrinsics | None = None,
        camera_to_world: NDArray[np.float64] | None = None, skip_bad_frames: bool = False,
        max_association_dt_s: float = 0.02, depth_scale: float | None = None,
    ) -> None:
        self.path = check_recording_dir(path)
        self.skip_bad_frames = skip_bad_frames
        meta: dict = {}
        meta_path = self.path / CAMERA_JSON
        if meta_path.is_file():
            try:
                meta = json.loads(meta_path.read_text())
            except json.JSONDecodeError as err:
                raise RecordingError(
                    f"{meta_path}:{err.lineno}: invalid JSON ({err.msg})"
                ) from None
        if intrinsics is None:
            if "intrinsics" not in meta:
                raise RecordingError(
                    f"{meta_path}: no intrinsics (file missing or without 'intrinsics'); "
                    "pass intrinsics= for a recording without camera.json"
                )
            try:
                intrinsics = Intrinsics.from_dict(meta["intrinsics"])
            except (KeyError, TypeError, ValueError) as err:
                raise RecordingError(f"{meta_path}: bad 'intrinsics': {err}") from None
        self._intrinsics = intrinsics
        self.metadata: dict = meta
        """camera.json as read ({} when absent), including the writer's metadata entries."""
        self.depth_scale = float(depth_scale or meta.get("depth_scale", DEPTH_SCALE))
        self.ball_radius_m: float | None = meta.get("ball_radius_m")
        self.ball_rgb: tuple[int, int, int] | None = (
            tuple(meta["ball_rgb"]) if "ball_rgb" in meta else None  # type: ignore[assignment]
        )
        self._fixed_pose = np.eye(4) if camera_to_world is None else np.asarray(camera_to_world,
                                                                                 dtype=np.float64)
        self._pose_by_stamp: dict[str, NDArray[np.float64]] = {}
        if camera_to_world is None:
            if "camera_to_world" in meta:
                self._fixed_pose = np.asarray(meta["camera_to_world"], dtype=np.float64)
            for item in meta.get("camera_to_world_per_frame", []):
                self._pose_by_stamp[_fmt_stamp(float(item["stamp"]))] = np.asarray(
                    item["camera_to_world"], dtype=np.float64)
        rgb = _read_list(self.path / "rgb.txt")
        depth = _read_list(self.path / "depth.txt")
        self._pairs = associate(rgb, depth, max_association_dt_s)
        gt_path = self.path / "groundtruth.txt"
        self.groundtruth = read_groundtruth(gt_path) if gt_path.is_file() else None

    @property
    def intrinsics(self) -> Intrinsics:
        return self._intrinsics

    def __len__(self) -> int:
        return len(self._pairs)

    def first_pose(self) -> NDArray[np.float64]:
        """camera_to_world (4, 4) of the first frame (the fixed pose without frames)."""
        if not self._pairs:
            return self._fixed_pose.copy()
        return self._pose_by_stamp.get(_fmt_stamp(self._pairs[0][0].stamp),
                                       self._fixed_pose).copy()

    def _bad(self, message: str) -> None:
        if not self.skip_bad_frames:
            raise RecordingError(message)
        warnings.warn(message + " (frame skipped)", RecordingWarning, stacklevel=3)

    def _load(self, r: _Entry, d: _Entry) -> Frame | None:
        intr = self._intrinsics
        rgb_list, depth_list = self.path / "rgb.txt", self.path / "depth.txt"
        rgb_file, depth_file = self.path / r.file, self.path / d.file
        if not rgb_file.is_file():
            self._bad(f"{rgb_list}:{r.line}: image {rgb_file} not found")
            return None
        bgr, said = read_image(rgb_file, cv2.IMREAD_COLOR)
        if bgr is None:
            self._bad(f"{rgb_list}:{r.line}: cannot read image {rgb_file} (corrupt or not an "
                      f"image{': ' + said if said else ''})")
            return None
        if bgr.shape[:2] != (intr.height, intr.width):
            self._bad(f"{rgb_list}:{r.line}: image {rgb_file} is {bgr.shape[1]}x{bgr.shape[0]}, "
                      f"intrinsics say {intr.width}x{intr.height}")
            return None
        if not depth_file.is_file():
            self._bad(f"{depth_list}:{d.line}: depth image {depth_file} not found")
            return None
        raw, said = read_image(depth_file, cv2.IMREAD_UNCHANGED)
        if raw is None:
            self._bad(f"{depth_list}:{d.line}: cannot read depth image {depth_file} (corrupt "
                      f"or not an image{': ' + said if said else ''})")
            return None
        if raw.dtype != np.uint16 or raw.ndim != 2:
            self._bad(f"{depth_list}:{d.line}: depth image {depth_file} is {raw.dtype} with "
                      f"shape {raw.shape}: must be single-channel 16-bit")
            return None
        if raw.shape != (intr.height, intr.width):
            self._bad(f"{depth_list}:{d.line}: depth image {depth_file} is {raw.shape[1]}x"
                      f"{raw.shape[0]}, intrinsics say {intr.width}x{intr.height}")
            return None
        pose = self._pose_by_stamp.get(_fmt_stamp(r.stamp), self._fixed_pose)
        return Frame(
            rgb=cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB),
            depth=(raw.astype(np.float32) / np.float32(self.depth_scale)),
            stamp_s=r.stamp, intrinsics=intr, camera_to_world=pose,
        )

    def frames(self) -> Iterator[Frame]:
        for r, d in self._pairs:
            frame = self._load(r, d)
            if frame is not None:
                yield frame


def first_image_size(path: str | Path) -> tuple[int, int]:
    """(width, height) of the first RGB image listed in a recording's rgb.txt, to complete
    intrinsics given as fx, fy, cx, cy for a recording without camera.json."""
    path = check_recording_dir(path)
    entries = _read_list(path / "rgb.txt")
    if not entries:
        raise RecordingError(f"{path / 'rgb.txt'}: lists no images")
    first = entries[0]
    file = path / first.file
    image = read_image(file, cv2.IMREAD_UNCHANGED)[0] if file.is_file() else None
    if image is None:
        raise RecordingError(f"{path / 'rgb.txt'}:{first.line}: cannot read image "
                             f"{path / first.file} (missing, corrupt or not an image)")
    return int(image.shape[1]), int(image.shape[0])
