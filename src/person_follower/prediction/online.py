"""The trajectory predictor as it runs online: history, map, loss detection (no rospy).

The ROS node and the simulator's lockstep runner both drive this class: feed it the
target's position (or None when the target is not seen) at every people frame, give
it the map, and ask it to predict; it says when the target has just been lost.
"""
import math

from person_follower.prediction.history import TargetHistory
from person_follower.prediction.result import PredictionResult

# The keys of config/trajectory_predictor.yaml: the online layer's, the predictors' and, under
# map_aware/, the map-aware predictor's; under belief/, the belief's (belief.BeliefParams).
ONLINE_KEYS = ('model', 'frame_id', 'history_size', 'min_sample_interval_s', 'max_gap_s', 'lost_timeout_s',
               'predict_on_loss', 'depth_topic', 'camera_info_topic', 'base_frame', 'view_band_rows',
               'view_column_step', 'tf_timeout_s', 'particles_rate_hz', 'belief_predict_rate_hz',
               'frame_match_tolerance_s')
STRING_KEYS = ('model', 'frame_id', 'depth_topic', 'camera_info_topic', 'base_frame')
PREDICTOR_KEYS = ('num_predicted', 'hold_index', 'axis_constraint', 'min_points', 'goal_clearance_m',
                  'check_whole_path', 'confidence_residual_scale_m', 'constant_velocity_window_s')
MAP_AWARE_KEYS = ('graph_resolution_m', 'body_clearance_m', 'comfort_clearance_m', 'wall_cost_gain',
                  'velocity_window_s', 'min_speed_mps', 'max_curvature_per_m', 'max_extra_turn_rad',
                  'heading_lookahead_m', 'heading_concentration', 'max_hypotheses', 'frontier_band_m',
                  'min_branch_length_m', 'max_start_offset_m')
BOOLEAN_KEYS = ('axis_constraint', 'check_whole_path', 'predict_on_loss')


def online_predictor_from_config(config, model=None):
    """OnlinePredictor from the mapping of config/trajectory_predictor.yaml (or the node's ~params).

    model overrides config['model']. ValueError naming the parameter when one is missing,
    unknown, of the wrong kind or out of range.
    """
    from person_follower.prediction import make_predictor
    config = dict(config)
    from person_follower.prediction.belief import BeliefParams
    map_aware = dict(config.pop('map_aware', None) or {})
    belief = dict(config.pop('belief', None) or {})
    belief_keys = [f for f in BeliefParams.__dataclass_fields__]
    missing = [k for k in ONLINE_KEYS + PREDICTOR_KEYS if k not in config]
    missing += ['map_aware/' + k for k in MAP_AWARE_KEYS if k not in map_aware]
    missing += ['belief/' + k for k in belief_keys if k not in belief]
    if missing:
        raise ValueError('missing parameter(s): %s' % ', '.join(missing))
    unknown = sorted(set(config) - set(ONLINE_KEYS + PREDICTOR_KEYS))
    unknown += sorted('map_aware/' + k for k in set(map_aware) - set(MAP_AWARE_KEYS))
    unknown += sorted('belief/' + k for k in set(belief) - set(belief_keys))
    if unknown:
        raise ValueError('unknown parameter(s): %s' % ', '.join(unknown))
    for key in BOOLEAN_KEYS:
        if not isinstance(config[key], bool):
            raise ValueError('parameter %s must be true or false, got %r' % (key, config[key]))
    not_numbers = BOOLEAN_KEYS + STRING_KEYS
    for key in STRING_KEYS:
        if not isinstance(config[key], str):
            raise ValueError('parameter %s must be a string, got %r' % (key, config[key]))
    numbers = [(k, config[k]) for k in ONLINE_KEYS + PREDICTOR_KEYS if k not in not_numbers]
    numbers += [('map_aware/' + k, v) for k, v in map_aware.items()]
    for key, value in numbers:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError('parameter %s must be a number, got %r' % (key, value))
    if int(config['history_size']) != config['history_size'] or config['history_size'] < 3:
        raise ValueError('parameter history_size must be an integer >= 3, got %r' % config['history_size'])
    for key in ('view_band_rows', 'view_column_step'):
        if int(config[key]) != config[key] or config[key] < (0 if key == 'view_band_rows' else 1):
            raise ValueError('parameter %s must be an integer >= %d, got %r'
                             % (key, 0 if key == 'view_band_rows' else 1, config[key]))
    for key in ('tf_timeout_s', 'particles_rate_hz', 'belief_predict_rate_hz'):
        if not config[key] > 0:
            raise ValueError('parameter %s must be > 0, got %r' % (key, config[key]))
    if not 0 <= config['frame_match_tolerance_s'] <= 0.1:
        raise ValueError('parameter frame_match_tolerance_s must be in [0, 0.1], got %r'
                         % config['frame_match_tolerance_s'])
    params = {key: config[key] for key in PREDICTOR_KEYS}
    params.update(map_aware)
    params['belief'] = BeliefParams.from_dict(belief)
    # Every predictor class checks its parameters, so that a bad value fails whatever the model.
    make_predictor('lr', **params)
    make_predictor('map_aware', **params)
    predictor = make_predictor(model or config['model'], **params)
    history = TargetHistory(config['history_size'], config['min_sample_interval_s'], config['max_gap_s'])
    return OnlinePredictor(predictor, history, config['lost_timeout_s'])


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
