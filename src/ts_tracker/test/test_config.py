"""Parameter table: the YAML defaults equal the code defaults; bad values are named."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ts_tracker.config import (
    CONFIG_DIR,
    default_parameters,
    gaze_config_from_parameters,
    load_parameters,
    node_settings,
    object_parameters,
    pipeline_config_from_parameters,
    reconfigured,
)
from ts_tracker.errors import ConfigError


def test_tracker_yaml_holds_the_code_defaults() -> None:
    from_yaml = pipeline_config_from_parameters(load_parameters(CONFIG_DIR / 'tracker.yaml'))
    assert from_yaml == pipeline_config_from_parameters({})
    assert from_yaml.tracker.names == ('red', 'green', 'blue', 'yellow')


def test_gaze_yaml_holds_the_code_defaults() -> None:
    flat = load_parameters(CONFIG_DIR / 'gaze_controller.yaml', 'gaze_controller')
    assert gaze_config_from_parameters(flat) == gaze_config_from_parameters({})


def test_object_list_and_ranges_come_from_parameters() -> None:
    config = pipeline_config_from_parameters({
        'objects': ['orange'], 'orange.hsv_ranges': [10, 150, 80, 20, 255, 255],
        'orange.min_area_px': 30.0, 'orange.max_area_px': 5000.0, 'orange.min_elongation': 2.5,
    })
    (orange,) = config.tracker.objects
    assert orange.hsv_ranges == (((10, 150, 80), (20, 255, 255)),)
    assert orange.min_elongation == 2.5


@pytest.mark.parametrize(('flat', 'message'), [
    ({'objects': ['red'], 'red.hsv_ranges': [0, 0, 0]}, '6 integers per range'),
    ({'objects': ['pink']}, 'has no pink.hsv_ranges'),
    ({'saliency.window_s': 0.0}, 'bad saliency parameters'),
    ({'stereo.min_depth_m': 5.0}, 'bad stereo parameters'),
    ({'segmentation.chroma_weight': 0.0}, 'chroma_weight'),
    ({'segmentation.matting_window_px': 0}, 'matting_window_px'),
])
def test_bad_parameters_are_named(flat: dict, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        pipeline_config_from_parameters(flat)


def test_missing_section_is_named(tmp_path: Path) -> None:
    path = tmp_path / 'p.yaml'
    path.write_text('other:\n  ros__parameters: {a: 1}\n')
    with pytest.raises(ConfigError, match='no tracker: ros__parameters'):
        load_parameters(path)


def test_parameters_set_while_running_are_validated_by_the_same_builder() -> None:
    flat = {**default_parameters(), **object_parameters()}
    assert reconfigured(flat, {'warn_throttle_s': 1.0}, pipeline_config_from_parameters) is None
    candidate, config = reconfigured(flat, {'saliency.window_s': 0.8},
                                     pipeline_config_from_parameters)
    assert candidate['saliency.window_s'] == 0.8 and config.saliency.window_s == 0.8
    assert flat['saliency.window_s'] == 0.6  # the running values untouched
    with pytest.raises(ConfigError, match='min_area_px'):
        reconfigured(flat, {'red.min_area_px': -1.0}, pipeline_config_from_parameters)


def test_node_settings_are_checked() -> None:
    def settings(pan, tilt, throttle):
        return node_settings({'pan_joint': pan, 'tilt_joint': tilt, 'warn_throttle_s': throttle})

    assert settings('pan', 'tilt', 0) == ('pan', 'tilt', 0.0)
    for args, text in ((('pan', 'pan', 1.0), 'two different joint names'),
                       (('', 'tilt', 1.0), 'two different joint names'),
                       (('pan', 'tilt', -1.0), 'warn_throttle_s must be finite and >= 0'),
                       (('pan', 'tilt', math.nan), 'warn_throttle_s must be finite')):
        with pytest.raises(ConfigError, match=text):
            settings(*args)
    # a live change over the current settings; other parameters ignored
    assert node_settings({'tilt_joint': 'neck_tilt', 'gaze.lead_s': 0.1},
                         ('neck_pan', 'head_tilt', 2.0)) == ('neck_pan', 'neck_tilt', 2.0)
    assert node_settings({}) == ('head_pan', 'head_tilt', 2.0)
