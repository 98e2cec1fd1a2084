"""The trajectory predictor as it runs online: history, map, loss detection (no rospy).

The ROS node and the simulator's lockstep runner both drive this class: feed it the
target's position (or None when the target is not seen) at every people frame, give
it the map, and ask it to predict; it says when the target has just been lost.
"""
import dataclasses
import math
from dataclasses import dataclass

from follower_nav.ros_params import Bounds, OneOf, ParamError, group, parameter, read_config_strict
from person_follower.prediction import PREDICTORS
from person_follower.prediction.belief import BeliefParams
from person_follower.prediction.history import TargetHistory
from person_follower.prediction.result import PredictionResult

NODE = 'trajectory_predictor'
UNIT = Bounds(0.0, 1.0)
POSITIVE = Bounds(0.0, low_open=True)


@dataclass(frozen=True)
class MapAwareParams:
    """~map_aware/*: the map-aware predictor's arguments (prediction/map_aware.py)."""
    graph_resolution_m: float = parameter(0.1, 'm', Bounds(0.05, 0.5))
    body_clearance_m: float = parameter(0.15, 'm', Bounds(0.0, 1.0))
    comfort_clearance_m: float = parameter(0.6, 'm', Bounds(0.0, 2.0))
    wall_cost_gain: float = parameter(2.0, '-', Bounds(0.0, 10.0))
    velocity_window_s: float = parameter(1.0, 's', POSITIVE)
    min_speed_mps: float = parameter(0.1, 'm/s', UNIT)
    max_curvature_per_m: float = parameter(1.0, '1/m', Bounds(0.0, 5.0))
    max_extra_turn_rad: float = parameter(0.785, 'rad', Bounds(0.0, 3.14))
    heading_lookahead_m: float = parameter(3.0, 'm', POSITIVE)
    heading_concentration: float = parameter(4.0, '-', Bounds(0.0, 50.0))
    max_hypotheses: int = parameter(4, '-', Bounds(1, 20))
    frontier_band_m: float = parameter(0.3, 'm', POSITIVE)
    min_branch_length_m: float = parameter(0.5, 'm', Bounds(0.0, 10.0))
    max_start_offset_m: float = parameter(1.0, 'm', POSITIVE)


@dataclass(frozen=True)
class TrajectoryPredictorParams:
    """Every parameter of nodes/trajectory_predictor, as config/trajectory_predictor.yaml documents
    them: the online layer's, the predictors' (PREDICTOR_FIELDS), ~map_aware/* and ~belief/*."""
    model: str = parameter('cv_map', '-', OneOf(PREDICTORS))
    frame_id: str = parameter('map', '-')
    history_size: int = parameter(50, 'samples', Bounds(3, 1000))
    min_sample_interval_s: float = parameter(0.1, 's', UNIT)
    max_gap_s: float = parameter(3.0, 's', POSITIVE)
    min_points: int = parameter(10, 'samples', Bounds(3, 1000))
    num_predicted: int = parameter(100, 'points', Bounds(1, 10000))
    hold_index: int = parameter(5, '-', Bounds(0), doc_range='[0, num_predicted)')
    axis_constraint: bool = parameter(True, '-')
    goal_clearance_m: float = parameter(0.2, 'm', Bounds(0.0, 2.0))
    check_whole_path: bool = parameter(False, '-')
    confidence_residual_scale_m: float = parameter(0.1, 'm', POSITIVE)
    constant_velocity_window_s: float = parameter(1.0, 's', POSITIVE)
    lost_timeout_s: float = parameter(1.0, 's', POSITIVE)
    predict_on_loss: bool = parameter(True, '-')
    depth_topic: str = parameter('/camera/depth_registered/image_raw', '-')
    camera_info_topic: str = parameter('/camera/depth_registered/camera_info', '-')
    scan_topic: str = parameter('/scan', '-')
    base_frame: str = parameter('base_link', '-')
    view_band_rows: int = parameter(10, 'px', Bounds(0, 240))
    view_column_step: int = parameter(4, 'px', Bounds(1, 64))
    frame_match_tolerance_s: float = parameter(0.005, 's', Bounds(0.0, 0.1))
    tf_timeout_s: float = parameter(0.05, 's', POSITIVE)
    particles_rate_hz: float = parameter(2.0, 'Hz', POSITIVE)
    belief_predict_rate_hz: float = parameter(2.5, 'Hz', POSITIVE)
    map_aware: MapAwareParams = group(MapAwareParams)
    belief: BeliefParams = group(BeliefParams)

    def predictor_kwargs(self):
        """make_predictor's keyword arguments: PREDICTOR_FIELDS, ~map_aware/* and the BeliefParams."""
        kwargs = {name: getattr(self, name) for name in PREDICTOR_FIELDS}
        kwargs.update(dataclasses.asdict(self.map_aware))
        kwargs['belief'] = self.belief
        return kwargs

    def validate(self):
        """What spans fields, and every predictor class's own checks, so that a bad value fails
        whatever the model."""
        from person_follower.prediction import make_predictor
        if not self.hold_index < self.num_predicted:
            raise ValueError('~hold_index = %r must be < ~num_predicted = %r' % (self.hold_index, self.num_predicted))
        make_predictor('lr', **self.predictor_kwargs())
        make_predictor('map_aware', **self.predictor_kwargs())


# The top-level fields handed to the predictor classes; the others are the online layer's and the node's.
PREDICTOR_FIELDS = ('num_predicted', 'hold_index', 'axis_constraint', 'min_points', 'goal_clearance_m',
                    'check_whole_path', 'confidence_residual_scale_m', 'constant_velocity_window_s')


def trajectory_predictor_params(config, model=None):
    """TrajectoryPredictorParams from the mapping of config/trajectory_predictor.yaml, or the node's
    whole ~ namespace (rospy.get_param('~')): the node and the lockstep runner read it here alike.

    model overrides config['model']. Every key is required and an unknown one refused; a
    ParamError names the node, the parameter and the rule.
    """
    config = dict(config or {})
    if model is not None:
        config['model'] = model
    try:
        return read_config_strict(TrajectoryPredictorParams, config, required=True)
    except ParamError as exc:
        raise ParamError('%s: %s (see config/trajectory_predictor.yaml)' % (NODE, exc))


def online_predictor_from_params(params):
    """OnlinePredictor from TrajectoryPredictorParams (the predictor its model names)."""
    from person_follower.prediction import make_predictor
    predictor = make_predictor(params.model, **params.predictor_kwargs())
    history = TargetHistory(params.history_size, params.min_sample_interval_s, params.max_gap_s)
    return OnlinePredictor(predictor, history, params.lost_timeout_s)


def online_predictor_from_config(config, model=None):
    """OnlinePredictor from a mapping of config/trajectory_predictor.yaml; ParamError as
    trajectory_predictor_params."""
    return online_predictor_from_params(trajectory_predictor_params(config, model))


class OnlinePredictor:
    """Keeps the target's history and predicts from it with any predictor of make_predictor."""

    def __init__(self, predictor, history, lost_timeout_s=1.0):
        if not lost_timeout_s > 0:
            raise ValueError('lost_timeout_s must be > 0, got %r' % (lost_timeout_s,))
        self.predictor = predictor
        self.history = history
        self.lost_timeout_s = float(lost_timeout_s)
        self.occupancy_map = None
        self.tracking = False            # the target was seen since the last loss
        self.last_frame_s = -math.inf    # receipt time of the last people frame
        self.last_result = None
        self.last_sample = None

    def set_map(self, occupancy_map):
        self.occupancy_map = occupancy_map
        if self.keeps_belief and occupancy_map is not None:
            self.predictor.prepare(occupancy_map)

    @property
    def keeps_belief(self):
        """The predictor tracks a belief over the lost target (it wants every frame's view)."""
        return hasattr(self.predictor, 'observe_unseen')

    def observe(self, now_s, stamp_s=None, target_xy=None, view=None):
        """One people frame received at now_s: the target at target_xy (stamped stamp_s) or unseen.

        Returns True exactly once, on the frame where a tracked target is first
        missing. The history's verdict on the sample is left in last_sample (a
        history.SampleResult, None for an unseen target); a rejected sample (NaN,
        stamp not moving forward) changes neither the history nor the tracking state.
        view (a belief.CameraView, optional) is what the camera saw in this frame: for a
        belief predictor, a frame without the target thins the belief where it looked.
        """
        self.last_frame_s = now_s
        self.last_sample = None
        if target_xy is None:
            lost, self.tracking = self.tracking, False
            if self.keeps_belief:
                if lost:
                    self.predictor.start(*self.history.arrays(), self.occupancy_map)
                if view is not None:
                    self.predictor.observe_unseen(view)
            return lost
        self.last_sample = self.history.add(now_s if stamp_s is None else stamp_s, target_xy[0], target_xy[1])
        if self.last_sample.valid:   # a frame skipped by the decimation still shows the target
            self.tracking = True
            if self.keeps_belief:
                self.predictor.stop()
        return False

    def observe_view(self, view):
        """A camera frame (belief.CameraView) while the target is not being seen: thins the belief.

        Returns the probability mass the frame saw (0 without an active belief, or while the
        target is tracked).
        """
        if not self.keeps_belief or self.tracking or not self.predictor.active:
            return 0.0
        return self.predictor.observe_unseen(view)

    def observe_scan(self, scan):
        """A laser scan (belief.ScanView) while the target is not being seen: a belief predictor thins its
        belief where the beams went on past (nobody stood there)."""
        if self.keeps_belief and not self.tracking and self.predictor.active:
            self.predictor.observe_scan(scan)

    def check_timeout(self, now_s):
        """True once when no people frame came for lost_timeout_s while tracking."""
        if self.tracking and now_s - self.last_frame_s > self.lost_timeout_s:
            self.tracking = False
            if self.keeps_belief:
                self.predictor.start(*self.history.arrays(), self.occupancy_map)
            return True
        return False

    def set_robot_pose(self, x_m, y_m, yaw_rad):
        """The robot's pose in the map, for a belief predictor's viewpoints when no view gives it."""
        if self.keeps_belief:
            self.predictor.set_robot_pose(x_m, y_m, yaw_rad)

    def predict(self, now_s=None):
        """PredictionResult from the stored history and the map; never raises on bad data.

        A belief predictor with a belief answers from it, at now_s (the last frame's time
        by default).
        """
        if self.occupancy_map is None:
            result = PredictionResult.failure('no map received yet',
                                              getattr(self.predictor, 'model_name', ''))
        elif self.keeps_belief and self.predictor.active:
            now_s = self.last_frame_s if now_s is None else max(now_s, self.last_frame_s)
            result = self.predictor.online_result(now_s)
        else:
            times_s, positions_m = self.history.arrays()
            result = self.predictor.predict(times_s, positions_m, self.occupancy_map)
        self.last_result = result
        return result


def to_control_prediction(result, stamp_s):
    """The controller's person_follower.control.interfaces.Prediction from a PredictionResult."""
    from person_follower.control.interfaces import Prediction
    if not result.success:
        return Prediction.failure(stamp_s, result.reason)

    def point(xy):
        return (float(xy[0]), float(xy[1]))
    return Prediction(stamp_s=stamp_s, success=True, reason=result.reason, goal_xy=point(result.goal),
                      lpp_xy=point(result.last_predicted_position),
                      goal_is_secondary=result.goal_is_secondary,
                      confidence=float(result.confidence), path_xy=tuple(point(p) for p in result.path_m),
                      hypotheses_xy=tuple(point(h.goal) for h in result.hypotheses),
                      goal_yaw_rad=None if result.goal_yaw_rad is None else float(result.goal_yaw_rad),
                      near_last_seen_probability=float(result.near_last_seen_probability))
