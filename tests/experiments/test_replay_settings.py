"""camera.json's fields are read, each flag overrides its field, bad values name their key."""

import json

import numpy as np
import pytest

from optobal.errors import ConfigError
from optobal.experiments.replay_settings import ReplayRequest, resolve_settings
from perception.camera_pose import tripod_pose
from perception.colour import parse_ball_colour
from perception.detector import DetectorConfig


def _folder(tmp_path, **meta):
    (tmp_path / "camera.json").write_text(json.dumps(meta))
    return tmp_path


def test_camera_json_fields_are_used_when_no_flag_is_given(tmp_path):
    path = _folder(tmp_path, ball_rgb=[30, 70, 200], ball_radius_m=0.09, camera_height_m=1.3,
                   camera_pitch_deg=20.0, impact_plane={"point": [1, 0, 1], "normal": [1, 0, 0]},
                   pendulum={"rod_length_m": 1.5})
    s = resolve_settings(path, ReplayRequest())
    assert s.colour == parse_ball_colour("30,70,200") and s.ball_radius_m == 0.09
    assert np.allclose(s.camera_pose, tripod_pose(1.3, 20.0))
    assert s.impact_plane.point == (1.0, 0.0, 1.0) and s.rod_length_m == 1.5


def test_a_flag_overrides_its_camera_json_field(tmp_path):
    path = _folder(tmp_path, ball_colour="blue", ball_radius_m=0.09, camera_pose="auto",
                   pendulum={"rod_length_m": 1.5})
    s = resolve_settings(path, ReplayRequest(ball_colour="green", ball_radius="0.2",
                                             camera_height=1.0, rod_length=0.8))
    assert s.colour == parse_ball_colour("green") and s.ball_radius_m == 0.2
    assert np.allclose(s.camera_pose, tripod_pose(1.0, 0.0)) and s.rod_length_m == 0.8


def test_without_camera_json_the_defaults_are_the_orange_ball_and_no_pose(tmp_path):
    s = resolve_settings(tmp_path, ReplayRequest())
    d = DetectorConfig()
    assert (s.colour.hsv_lower, s.colour.hsv_upper) == (d.hsv_lower, d.hsv_upper)
    assert s.camera_pose is None and s.pose_source == "none" and s.ball_radius_m == 0.1


@pytest.mark.parametrize("meta, key", [({"ball_radius_m": 0}, "ball_radius_m"),
                                       ({"ball_colour": "beige"}, "ball_colour"),
                                       ({"camera_pose": [0, 0, 1]}, "camera_pose")])
def test_a_bad_camera_json_value_names_the_file_and_key(tmp_path, meta, key):
    with pytest.raises(ConfigError, match=f"camera.json {key}"):
        resolve_settings(_folder(tmp_path, **meta), ReplayRequest())
