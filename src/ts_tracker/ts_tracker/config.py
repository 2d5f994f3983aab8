"""Tracker, saliency and gaze parameters: one flat ``name -> value`` table used by the nodes (as
ROS parameters) and by the offline tools (read from the same ``config/*.yaml`` files). No ROS.

Parameter names are dotted (``saliency.window_s``, ``red.hsv_ranges``); in the YAML files they
are nested under ``<node>: ros__parameters:`` as ROS expects.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import fields
from pathlib import Path
from typing import Any

import yaml

from ts_tracker.errors import ConfigError
from ts_tracker.gaze import GazeConfig
from ts_tracker.head_kinematics import HeadGeometry, HeadLimits
from ts_tracker.pipeline import PipelineConfig
from ts_tracker.saliency import SaliencyConfig
from ts_tracker.segmentation import ObjectColour, SegmentationConfig
from ts_tracker.stereo import StereoConfig
from ts_tracker.tracker import DEFAULT_OBJECTS, TrackerConfig

CONFIG_DIR = Path(__file__).resolve().parents[1] / 'config'

_DESCRIPTIONS = {
    'segmentation.downscale': 'factor of the coarse segmentation (1, 2 or 4)',
    'segmentation.morphology_kernel': 'opening/closing kernel of the coarse mask (pixels)',
    'segmentation.roi_margin_px': 'margin around a coarse blob for the fine mask (pixels)',
    'segmentation.max_candidates': 'blobs kept per object and view',
    'segmentation.edge_ramp': 'half width of the soft S/V edge ramp (0 = binary mask)',
    'segmentation.hue_ramp': 'soft edges only: hue fall-off outside the ranges (0 = none)',
    'segmentation.border_margin_px': 'drop blobs this close to the image border (-1 = keep)',
    'segmentation.fill_holes': 'fill holes of each fine mask (solid silhouettes)',
    'segmentation.linear_edges': 'edge pixels weigh their matted coverage (linear in it)',
    'segmentation.matting_window_px': 'linear edges: object/background colours averaged within '
                                      'this many pixels',
    'segmentation.chroma_weight': 'linear edges: weight of chroma against luma differences '
                                  '(JPEG chroma is subsampled; 1 = both alike)',
    'segmentation.shade_min': 'linear edges: darkest shade of the object colour an edge pixel '
                              'is matted against (a face turned from the light)',
    'segmentation.shade_max': 'linear edges: brightest shade of the object colour (equal to '
                              'shade_min: one colour, no shading)',
    'segmentation.shade_residual': 'linear edges: distance of an edge colour from the '
                                   'background-object line (colours / 255) above which the '
                                   'shaded colour is tried',
    'segmentation.matting_background_samples': 'linear edges: where the background varies, '
                                               'an edge colour off the line from the mean '
                                               'background is matted against the single '
                                               'nearby background pixel that explains it '
                                               'best (a thin stroke behind an edge)',
    'stereo.epipolar_tolerance_px': 'largest row difference of matched rectified centroids (px)',
    'stereo.epipolar_fraction': 'extra row tolerance as a fraction of the blob minor extent',
    'stereo.min_depth_m': 'nearest accepted depth (m)',
    'stereo.max_depth_m': 'farthest accepted depth (m)',
    'stereo.max_area_ratio': 'largest left/right blob area ratio',
    'stereo.max_width_ratio': ('largest left/right ratio of the blob boxes\' widths along the '
                               'rows of a pair touching another object\'s blob (one hidden in '
                               'part in one view is narrower there)'),
    'stereo.axis_line_px': 'assumed error of an image axis line across it at the blob ends (px)',
    'stereo.axis_end_px': 'assumed error of the blob (moment) ends along the axis (px)',
    'stereo.axis_elevation_std_deg': 'assumed error of an axis tilt towards the camera (deg); a '
                                     'bottle prior averages its centroid offsets over it',
    'stereo.end_ellipse_max_deg': 'a bottle axis within this angle of the epipolar plane gets '
                                   'its elevation from both views\' bottom-end ellipses (deg; '
                                   '0: never)',
    'stereo.end_ellipse_elevation_std_deg': 'assumed error of an elevation from the end '
                                             'ellipses (deg); the bottle prior averages over it',
    'stereo.end_cap_face': 'with the end ellipses, also use the bottom cap face a view sees '
                           'darker than the body (which views face it, and how wide it is)',
    'stereo.end_cap_min_contrast': 'before any cap face has been seen, a face in view is assumed '
                                   'at least this many luma levels darker than the body, so '
                                   'where no view shows one the candidates that would are '
                                   'unlikely (0: no assumption; flat-lit objects)',
    'stereo.end_tip_px': 'with the end ellipses, also fit the silhouette tips (where its centre '
                         'line leaves each end) of both ends in both views; their assumed error '
                         '(px; 0: not used)',
    'stereo.end_tip_scale_std': 'prior of the tips\' common scale (relative std; the centre\'s '
                                'depth error scales them all alike)',
    'stereo.end_tip_bias_px': 'how far the matted silhouette edge lies outside the true one at '
                              'the tips (px), taken off before their scale gives the depth',
    'stereo.centroid_depth_std': 'assumed relative error of a bottle\'s depth from its '
                                 'centroids\' disparity, weighed against the tips\' depth',
    'stereo.end_tip_axis_std_deg': 'a bottle axis farther from the epipolar plane gets its '
                                   'elevation refined by the silhouette tips, weighed against '
                                   'the two back-projected planes\' elevation, for which each '
                                   'view\'s image axis angle errs by this much (deg; 0: not '
                                   'refined there)',
    'stereo.right_search_window': 'search the right view only where a blob can match a left one '
                                   '(rows, disparities; faster; false: the whole view)',
    'saliency.window_s': 'sliding window of the saliency variances (s)',
    'saliency.time_constant_s': 'recency weighting time constant inside the window (s)',
    'saliency.detrend': 'variances about the straight-line fit (shaking counts, transport less)',
    'saliency.position_weight': 'weight of the position variance (1/m^2)',
    'saliency.orientation_weight': 'weight of the axis variance',
    'saliency.min_saliency': 'saliency an object needs to become salient',
    'saliency.hysteresis_margin': 'a challenger needs (1 + margin) x the held saliency',
    'saliency.hold_time_constant_s': 'decay of the held saliency of the salient object (s)',
    'saliency.lost_timeout_s': 'unseen this long, the salient object is released (s)',
    'saliency.min_samples': 'samples in the window before an object has a saliency',
    'saliency.max_speed_mps': 'a faster position jump restarts the window (re-placed object)',
    'saliency.rest_jump_m': 'a larger jump straight out of rest restarts the window',
    'saliency.rest_speed_mps': 'speed below which an object counts as at rest',
    'saliency.jump_ratio': 'a jump larger than rest_jump_m and this many times as fast as the '
                           'fastest step of the last 0.25 s (at rest: this many times the '
                           'farthest the object got then) restarts the window (re-placed)',
    'head.base_position': 'head_base origin in world [x, y, z] (m)',
    'head.base_yaw': 'head_base yaw in world (rad)',
    'head.neck_height': 'tilt axis above the pan joint (m)',
    'head.camera_forward': 'cameras in front of the tilt axis (m)',
    'head.camera_up': 'cameras above the tilt axis (m)',
    'head.baseline': 'distance between the optical centres (m)',
    'head.pan_min': 'pan lower limit (rad)',
    'head.pan_max': 'pan upper limit (rad)',
    'head.tilt_min': 'tilt lower limit (rad)',
    'head.tilt_max': 'tilt upper limit (rad)',
    'head.pan_velocity': 'pan velocity limit of the neck (rad/s)',
    'head.tilt_velocity': 'tilt velocity limit of the neck (rad/s)',
    'pipeline.max_head_extrapolation_s': 'use the nearest head state at most this far away (s), '
                                         'and only while the head stands still there',
    'pipeline.max_head_error_rad': 'largest head pose error (rad) accepted from holding or '
                                   'interpolating head states; a pair whose head pose is less '
                                   'certain (head states lost while the head moved) is dropped',
    'pipeline.max_pending_pairs': 'stereo pairs waiting for a newer head state',
    'pipeline.max_pair_skew_s': 'pair a left and a right image whose stamps differ by up to '
                                'this (s; 0: only equal stamps, cameras triggered together); '
                                'the pair takes the left stamp',
    'gaze.max_pan_velocity': 'commanded pan velocity bound (rad/s)',
    'gaze.max_tilt_velocity': 'commanded tilt velocity bound (rad/s)',
    'gaze.gain': 'proportional gain towards the target pan/tilt (1/s)',
    'gaze.deadband_rad': 'no motion for errors below this (rad)',
    'gaze.target_timeout_s': 'hold the head when the target was not seen this long (s)',
    'gaze.resync_rad': 're-start from the measured head when it is this far off (rad)',
    'gaze.lead_s': 'aim where the target will be this much later at its velocity (s)',
    'gaze.velocity_smoothing': 'exponential smoothing factor of the target velocity (0..1]',
}

_OBJECT_DESCRIPTIONS = {
    'hsv_ranges': 'HSV ranges, 6 integers each: h_lo, s_lo, v_lo, h_hi, s_hi, v_hi (H 0..179)',
    'min_area_px': 'smallest blob area (full-resolution pixels)',
    'max_area_px': 'largest blob area (full-resolution pixels)',
    'min_elongation': 'ratio of principal standard deviations above which the axis is measured',
    'rgba': 'marker colour [r, g, b, a] in 0..1',
    'shape': 'shape prior of the centre: none, box or cylinder (standing along world z), or '
             'bottle (a surface of revolution in any pose, see profile)',
    'size_m': 'extent [x, y, z] (m) of the shape prior (a cylinder or bottle: [diameter, '
              'diameter, height])',
    'profile': 'bottle prior: (radius / half diameter, height / height) pairs from the bottom '
               '(height 0) up to the top (height 1)',
}


def _dataclass_defaults(prefix: str, instance: Any, skip: tuple[str, ...] = ()) -> dict[str, Any]:
    out = {}
    for f in fields(instance):
        if f.name in skip:
            continue
        value = getattr(instance, f.name)
        out[f'{prefix}.{f.name}'] = list(value) if isinstance(value, tuple) else value
    return out


def default_parameters() -> dict[str, Any]:
    """Every non-object parameter with its default value."""
    geometry = HeadGeometry()
    params: dict[str, Any] = {}
    params.update(_dataclass_defaults('segmentation', SegmentationConfig()))
    params.update(_dataclass_defaults('stereo', StereoConfig()))
    params.update(_dataclass_defaults('saliency', SaliencyConfig()))
    params.update(_dataclass_defaults('head', geometry, skip=('limits',)))
    params.update(_dataclass_defaults('head', geometry.limits))
    params['pipeline.max_head_extrapolation_s'] = PipelineConfig().max_head_extrapolation_s
    params['pipeline.max_head_error_rad'] = PipelineConfig().max_head_error_rad
    params['pipeline.max_pending_pairs'] = PipelineConfig().max_pending_pairs
    params['pipeline.max_pair_skew_s'] = PipelineConfig().max_pair_skew_s
    params.update(_dataclass_defaults('gaze', GazeConfig()))
    return params


def describe(name: str) -> str:
    """Human description of a parameter (for ParameterDescriptor)."""
    if name in _DESCRIPTIONS:
        return _DESCRIPTIONS[name]
    key = name.rsplit('.', 1)[-1]
    return f'object {name.split(".")[0]}: {_OBJECT_DESCRIPTIONS.get(key, key)}'


def object_parameters(objects: tuple[ObjectColour, ...] = DEFAULT_OBJECTS) -> dict[str, Any]:
    """``objects`` list and ``<name>.<field>`` entries of object colours."""
    params: dict[str, Any] = {'objects': [o.name for o in objects]}
    for o in objects:
        params[f'{o.name}.hsv_ranges'] = [int(v) for lo, hi in o.hsv_ranges for v in (*lo, *hi)]
        params[f'{o.name}.min_area_px'] = float(o.min_area_px)
        params[f'{o.name}.max_area_px'] = float(o.max_area_px)
        params[f'{o.name}.min_elongation'] = float(o.min_elongation)
        params[f'{o.name}.rgba'] = [float(v) for v in o.rgba]
        params[f'{o.name}.shape'] = o.shape
        params[f'{o.name}.size_m'] = [float(v) for v in o.size_m]
        params[f'{o.name}.profile'] = [float(v) for v in o.profile]
    return params


def _section(flat: Mapping[str, Any], prefix: str, cls: type, **extra: Any) -> Any:
    names = {f.name for f in fields(cls)}
    kwargs = {}
    for key, value in flat.items():
        head, _, name = key.partition('.')
        if head == prefix and name in names:
            kwargs[name] = tuple(value) if isinstance(value, list) else value
    kwargs.update(extra)
    try:
        return cls(**kwargs)
    except (TypeError, ValueError) as err:
        raise ConfigError(f'bad {prefix} parameters: {err}') from err


def _size(value: Any, name: str) -> tuple[float, float, float]:
    values = [float(v) for v in value]
    if len(values) != 3:
        raise ConfigError(f'{name}.size_m needs 3 numbers [x, y, z] (m), got {values}')
    return (values[0], values[1], values[2])


def objects_from_parameters(flat: Mapping[str, Any]) -> tuple[ObjectColour, ...]:
    """Object colours from ``objects`` and ``<name>.*`` parameters (defaults for known names)."""
    names = list(flat.get('objects', [o.name for o in DEFAULT_OBJECTS]))
    defaults = object_parameters()
    objects = []
    for name in names:
        def get(key: str, name: str = name) -> Any:
            full = f'{name}.{key}'
            if full in flat:
                return flat[full]
            if full in defaults:
                return defaults[full]
            hint = (' (6 integers per range: H, S, V low, then high; H 0-179)'
                    if key == 'hsv_ranges' else '')
            raise ConfigError(f'object {name!r} has no {full} parameter{hint}')

        values = [int(v) for v in get('hsv_ranges')]
        if not values or len(values) % 6:
            raise ConfigError(f'{name}.hsv_ranges must hold 6 integers per range, got {values}')
        ranges = tuple((tuple(values[i:i + 3]), tuple(values[i + 3:i + 6]))
                       for i in range(0, len(values), 6))
        objects.append(ObjectColour(
            name, ranges, float(get('min_area_px')), float(get('max_area_px')),
            float(get('min_elongation')),
            tuple(float(v) for v in (flat.get(f'{name}.rgba') or defaults.get(
                f'{name}.rgba', [0.5, 0.5, 0.5, 1.0]))),
            str(flat.get(f'{name}.shape', defaults.get(f'{name}.shape', 'none'))),
            _size(flat.get(f'{name}.size_m', defaults.get(f'{name}.size_m', [0.0, 0.0, 0.0])),
                  name),
            tuple(float(v) for v in flat.get(f'{name}.profile', defaults.get(
                f'{name}.profile', [1.0, 0.0, 1.0, 1.0]))),
        ))
    if not objects:
        raise ConfigError('the objects parameter lists no object')
    return tuple(objects)


def geometry_from_parameters(flat: Mapping[str, Any]) -> HeadGeometry:
    limits = _section(flat, 'head', HeadLimits)
    geometry = _section(flat, 'head', HeadGeometry, limits=limits)
    if len(geometry.base_position) != 3:
        raise ConfigError(f'head.base_position needs 3 numbers, got {geometry.base_position}')
    return geometry


def pipeline_config_from_parameters(flat: Mapping[str, Any]) -> PipelineConfig:
    """The tracker pipeline configuration from a flat parameter table (missing = default)."""
    merged = {**default_parameters(), **flat}
    tracker = TrackerConfig(
        objects=objects_from_parameters(merged),
        segmentation=_section(merged, 'segmentation', SegmentationConfig),
        stereo=_section(merged, 'stereo', StereoConfig),
        geometry=geometry_from_parameters(merged),
    )
    return PipelineConfig(
        tracker=tracker,
        saliency=_section(merged, 'saliency', SaliencyConfig),
        max_head_extrapolation_s=float(merged['pipeline.max_head_extrapolation_s']),
        max_head_error_rad=float(merged['pipeline.max_head_error_rad']),
        max_pending_pairs=int(merged['pipeline.max_pending_pairs']),
        max_pair_skew_s=float(merged['pipeline.max_pair_skew_s']),
    )


def gaze_config_from_parameters(flat: Mapping[str, Any]) -> tuple[GazeConfig, HeadGeometry]:
    merged = {**default_parameters(), **flat}
    return _section(merged, 'gaze', GazeConfig), geometry_from_parameters(merged)


def flatten(tree: Mapping[str, Any], prefix: str = '') -> dict[str, Any]:
    """Nested YAML mapping -> dotted names."""
    out: dict[str, Any] = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, Mapping):
            out.update(flatten(value, f'{name}.'))
        else:
            out[name] = value
    return out


def plain_value(value: Any) -> Any:
    """A ROS parameter value as the configuration takes it (rclpy gives an array parameter set
    through the parameter service as an array.array)."""
    return value if isinstance(value, (str, bytes, bool, int, float)) else list(value)


# the settings of the tracker and gaze controller nodes that are not the pipeline's: the head
# joint names and the warning throttle
NODE_SETTINGS = {
    'pan_joint': ('head_pan', 'name of the pan joint in /head/joint_states'),
    'tilt_joint': ('head_tilt', 'name of the tilt joint in /head/joint_states'),
    'warn_throttle_s': (2.0, 'at most one warning per problem in this many seconds'),
}


def node_settings(values: Mapping[str, Any], current: tuple[str, str, float] | None = None
                  ) -> tuple[str, str, float]:
    """The tracker's and the gaze controller's own settings (:data:`NODE_SETTINGS`) as (pan
    joint, tilt joint, warning throttle): ``values`` (parameter name -> value; other names are
    ignored) over ``current`` (default: the defaults), checked: two different, non-empty joint
    names (a name no joint state has drops every head state) and a throttle period >= 0 s."""
    merged = dict(zip(NODE_SETTINGS, current, strict=True)) if current is not None else {
        name: default for name, (default, _) in NODE_SETTINGS.items()}
    merged.update((name, value) for name, value in values.items() if name in NODE_SETTINGS)
    pan, tilt = str(merged['pan_joint']), str(merged['tilt_joint'])
    throttle = float(merged['warn_throttle_s'])
    if not pan or not tilt or pan == tilt:
        raise ConfigError(f'pan_joint and tilt_joint must be two different joint names, got '
                          f'{pan!r} and {tilt!r}')
    if not (math.isfinite(throttle) and throttle >= 0.0):
        raise ConfigError(f'warn_throttle_s must be finite and >= 0, got {throttle}')
    return pan, tilt, throttle


def reconfigured(flat: Mapping[str, Any], changes: Mapping[str, Any],
                 build: Callable[[dict[str, Any]], Any]) -> tuple[dict[str, Any], Any] | None:
    """Parameters set on a running node: ``flat`` with the entries of ``changes`` (values as
    :func:`plain_value` gives them) it holds replaced, and what ``build`` (e.g.
    :func:`pipeline_config_from_parameters`) makes of them; None when ``changes`` holds none
    of them. ConfigError, its message the reason, when ``build`` refuses the values."""
    held = {k: v for k, v in changes.items() if k in flat}
    if not held:
        return None
    candidate = {**flat, **held}
    try:
        return candidate, build(candidate)
    except ConfigError:
        raise
    except (ValueError, TypeError) as err:
        raise ConfigError(str(err)) from err


def load_parameters(path: Path | str, node: str = 'tracker') -> dict[str, Any]:
    """The flat parameters of ``node`` in a ROS parameter YAML file."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise ConfigError(f'cannot read parameter file {path}: {err}') from err
    if not isinstance(data, Mapping):
        raise ConfigError(f'{path} is not a YAML mapping')
    for key in (node, f'/{node}', '/**'):
        section = data.get(key)
        if isinstance(section, Mapping) and isinstance(section.get('ros__parameters'), Mapping):
            return flatten(section['ros__parameters'])
    raise ConfigError(f'{path} has no {node}: ros__parameters: section')
