"""The paper's LR (or constant velocity) with its eq. 7 axis hold used only where the map says a turn is coming.

Eq. 7 holds the history's dominant axis from the 5th predicted point on: right at a
corner it carries the prediction round it, but on a straight walk it bends the
prediction off the walk (on real pedestrian tracks the hold makes the LR two to four
times worse than constant velocity; see docs/prediction.md). Here the hold is applied
only when walking straight on at the current velocity for the horizon's distance
would leave the map's free space: a wall ahead means the walk must turn. Otherwise the
plain polynomial of eq. 6 is returned. ``lr`` itself stays the paper's.

``cv_map`` does the same with the constant-velocity line in place of the quadratic: on
real tracks (no wall ahead) it is plain constant velocity; before a wall its hold keeps
the prediction on the corridor it is in, as the paper's eq. 7 does for the LR.
"""
import numpy as np

from person_follower.prediction.goals import FreeSpace
from person_follower.prediction.result import PredictionResult
from person_follower.prediction.trajectory import TrajectoryPredictor, validate_history

TURN_CHECK_STEP_M = 0.1


class TurnHoldPredictor:
    """``lr_map``: eq. 6 everywhere, eq. 7's hold only before a wall; same interface as TrajectoryPredictor."""

    model_name = 'lr_map'
    base_model = 'lr'

    def __init__(self, num_predicted=100, hold_index=5, min_points=10, goal_clearance_m=0.0, check_whole_path=False,
                 confidence_residual_scale_m=0.1, constant_velocity_window_s=1.0):
        common = dict(model=self.base_model, constant_velocity_window_s=constant_velocity_window_s,
                      num_predicted=num_predicted, hold_index=hold_index, min_points=min_points,
                      goal_clearance_m=goal_clearance_m, check_whole_path=check_whole_path,
                      confidence_residual_scale_m=confidence_residual_scale_m)
        self.held = TrajectoryPredictor(axis_constraint=True, **common)
        self.free = TrajectoryPredictor(axis_constraint=False, **common)
        self.velocity_window_s = float(constant_velocity_window_s)
        self.min_points = self.held.min_points
        self._map = None
        self._walkable = None
        self.goal_clearance_m = float(goal_clearance_m)

    def turn_ahead(self, times_s, positions_m, horizon_s, occupancy_map):
        """True when walking straight on at the track's current velocity for horizon_s leaves free space."""
        if occupancy_map is None:
            return False
        if occupancy_map is not self._map:
            self._map = occupancy_map
            self._walkable = FreeSpace(occupancy_map, max(self.goal_clearance_m, 0.0))
        recent = times_s >= times_s[-1] - self.velocity_window_s
        if np.count_nonzero(recent) < 2:
            recent = np.arange(times_s.size) >= times_s.size - 2
        tau = times_s[recent] - times_s[-1]
        design = np.column_stack([np.ones_like(tau), tau])
        (position, velocity), *_ = np.linalg.lstsq(design, positions_m[recent], rcond=None)
        distance_m = float(np.hypot(*velocity)) * horizon_s
        if distance_m <= 0:
            return False
        steps = np.arange(TURN_CHECK_STEP_M, distance_m + 1e-9, TURN_CHECK_STEP_M)
        direction = velocity / np.hypot(*velocity)
        ahead = position + steps[:, None] * direction
        return not bool(np.all(self._walkable.is_admissible(ahead)))

    def _choose(self, times_s, positions_m, occupancy_map):
        times_s, positions_m, reason = validate_history(times_s, positions_m, self.min_points)
        if reason:
            return None, reason
        interval_s = float(np.median(np.diff(times_s)))
        horizon_s = interval_s * self.held.num_predicted
        return (self.held if self.turn_ahead(times_s, positions_m, horizon_s, occupancy_map) else self.free), ''

    def extrapolate(self, times_s, positions_m, occupancy_map=None):
        predictor, reason = self._choose(times_s, positions_m, occupancy_map)
        if predictor is None:
            return PredictionResult.failure(reason, self.model_name)
        result = predictor.extrapolate(times_s, positions_m)
        result.model = self.model_name
        return result

    def predict(self, times_s, positions_m, occupancy_map):
        if occupancy_map is None:
            return PredictionResult.failure('no map received yet', self.model_name)
        predictor, reason = self._choose(times_s, positions_m, occupancy_map)
        if predictor is None:
            return PredictionResult.failure(reason, self.model_name)
        result = predictor.predict(times_s, positions_m, occupancy_map)
        result.model = self.model_name
        if result.success:
            result.reason = '%s (%s)' % (result.reason, 'wall ahead: eq. 7 hold' if predictor is self.held
                                         else 'no wall ahead: no hold')
        return result


class ConstantVelocityTurnHoldPredictor(TurnHoldPredictor):
    """``cv_map``: a constant-velocity line everywhere, eq. 7's hold of it only before a wall."""

    model_name = 'cv_map'
    base_model = 'constant_velocity'
