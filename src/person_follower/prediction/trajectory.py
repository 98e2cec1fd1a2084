"""The paper's online trajectory prediction (Section 3.4, eqs. 4-8).

x(t) and y(t) are each fitted on the last m positions by a model of (t, t^2)
(eq. 6, `lr` in the paper); n = 2m points are predicted ahead at the history's
sampling interval (eq. 8). The axis constraint (eq. 7): when the history moved more
along x than along y (|dx| > |dy|), the walk is taken to be along x and the predicted
x is held at its 5th predicted value from k = 5 on while y follows its polynomial;
and the other way round. Losing the target at a corner means it turned off the
dominant axis, so holding that axis is what carries the prediction round the
corner. The last predicted point (LPP) is checked against the known map
(goals.FreeSpace).
"""
import math

import numpy as np

from person_follower.prediction.goals import FreeSpace
from person_follower.prediction.models import MODELS, make_model
from person_follower.prediction.result import PredictionResult

PAPER_NUM_PREDICTED = 100      # n = 2m
PAPER_HOLD_INDEX = 5           # x = x_5 (or y = y_5) for k >= 5


def validate_history(times_s, positions_m, min_points):
    """(times (k,), positions (k, 2), '') or (None, None, reason) for unusable input."""
    try:
        times_s = np.asarray(times_s, dtype=float).reshape(-1)
        positions_m = np.asarray(positions_m, dtype=float)
    except (TypeError, ValueError) as exc:
        return None, None, 'history is not numeric: %s' % exc
    if positions_m.ndim != 2 or positions_m.shape[1] != 2 or positions_m.shape[0] != times_s.shape[0]:
        return None, None, 'history shapes do not match: times %s, positions %s (want (k,) and (k, 2))' % (
            times_s.shape, positions_m.shape)
    if len(times_s) < min_points:
        return None, None, 'too few history points: %d < %d' % (len(times_s), min_points)
    if not (np.all(np.isfinite(times_s)) and np.all(np.isfinite(positions_m))):
        return None, None, 'history has NaN or infinite values'
    steps = np.diff(times_s)
    if np.any(steps <= 0):
        kind = 'duplicate' if np.any(steps == 0) else 'decreasing'
        return None, None, 'history has %s timestamps (index %d)' % (kind, int(np.argmax(steps <= 0)) + 1)
    return times_s, positions_m, ''


class FreeSpaceCache:
    """FreeSpace of the most recent map, rebuilt only when the map object changes."""

    def __init__(self, clearance_m):
        self.clearance_m = float(clearance_m)
        self._map = None
        self._free_space = None

    def get(self, occupancy_map):
        if occupancy_map is not self._map:
            self._map = occupancy_map
            self._free_space = FreeSpace(occupancy_map, self.clearance_m)
        return self._free_space


class TrajectoryPredictor:
    """Fit-and-extrapolate predictor of the paper, with the model chosen by name."""

    def __init__(self, model='lr', num_predicted=PAPER_NUM_PREDICTED, hold_index=PAPER_HOLD_INDEX,
                 axis_constraint=True, min_points=10, goal_clearance_m=0.0, check_whole_path=False,
                 confidence_residual_scale_m=0.1, constant_velocity_window_s=1.0):
        """
        model: one of models.MODELS ('lr' is the paper's).
        num_predicted: n of eq. 8, predicted points at the history's sampling interval.
        hold_index: k from which the dominant axis is held (5 in the paper).
        axis_constraint: apply eq. 7; False gives the plain polynomial (Figure 10f's
            LasCV/HR/VBLR curves).
        min_points: fewest history samples to predict from.
        goal_clearance_m: a goal must be this far from occupied/unknown cells.
        check_whole_path: refuse an LPP reached through a wall (the paper checks the LPP only).
        confidence_residual_scale_m: confidence = exp(-rms fit residual / this).
        constant_velocity_window_s: window of the constant_velocity model.
        """
        if model not in MODELS:
            raise ValueError('unknown trajectory model %r; choose one of %s'
                             % (model, ', '.join(sorted(MODELS))))
        if int(num_predicted) != num_predicted or num_predicted < 1:
            raise ValueError('num_predicted must be an integer >= 1, got %r' % (num_predicted,))
        if int(hold_index) != hold_index or not 0 <= hold_index < num_predicted:
            raise ValueError('hold_index must be an integer in [0, num_predicted), got %r' % (hold_index,))
        if not confidence_residual_scale_m > 0:
            raise ValueError('confidence_residual_scale_m must be > 0, got %r'
                             % (confidence_residual_scale_m,))
        self.model_name = model
        self._model_kwargs = {'window_s': constant_velocity_window_s} if model == 'constant_velocity' else {}
        self.num_predicted = int(num_predicted)
        self.hold_index = int(hold_index)
        self.axis_constraint = bool(axis_constraint)
        self.min_points = max(int(min_points), make_model(model, **self._model_kwargs).min_points)
        self.check_whole_path = bool(check_whole_path)
        self.confidence_residual_scale_m = float(confidence_residual_scale_m)
        self._free_space = FreeSpaceCache(goal_clearance_m)

    def extrapolate(self, times_s, positions_m):
        """The predicted path without the map check (goal None); never raises on bad data."""
        times_s, positions_m, reason = validate_history(times_s, positions_m, self.min_points)
        if reason:
            return PredictionResult.failure(reason, self.model_name)
        # Time relative to the newest sample: well conditioned whatever the clock.
        t_ref = times_s[-1]
        tau = times_s - t_ref
        interval_s = float(np.median(np.diff(times_s)))
        tau_ahead = interval_s * np.arange(1, self.num_predicted + 1)

        try:
            model_x = make_model(self.model_name, **self._model_kwargs).fit(tau, positions_m[:, 0])
            model_y = make_model(self.model_name, **self._model_kwargs).fit(tau, positions_m[:, 1])
            path = np.column_stack([model_x.predict(tau_ahead), model_y.predict(tau_ahead)])
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            return PredictionResult.failure('model %s failed to fit: %s' % (self.model_name, exc),
                                            self.model_name)
        if not np.all(np.isfinite(path)):
            return PredictionResult.failure('model %s produced a non-finite prediction' % self.model_name,
                                            self.model_name)

        # Eq. 7: the coordinate that moved most over the history is held from k = hold_index on.
        dx, dy = positions_m[-1] - positions_m[0]
        axis = ''
        if self.axis_constraint and abs(dx) != abs(dy):
            column = 0 if abs(dx) > abs(dy) else 1
            path[self.hold_index:, column] = path[self.hold_index, column]
            axis = 'xy'[column]

        fitted = np.column_stack([model_x.predict(tau), model_y.predict(tau)])
        rms_m = float(np.sqrt(np.mean(np.sum((fitted - positions_m) ** 2, axis=1))))
        confidence = math.exp(-rms_m / self.confidence_residual_scale_m)
        lpp = path[-1].copy()
        return PredictionResult(
            success=True, reason='predicted %d points (rms fit residual %.3f m)' % (len(path), rms_m),
            model=self.model_name, times_s=t_ref + tau_ahead, path_m=path, last_predicted_position=lpp,
            confidence=confidence, constrained_axis=axis, fitted_m=fitted)

    def predict(self, times_s, positions_m, occupancy_map):
        """Predicted path, LPP and goal checked against occupancy_map (an OccupancyMap)."""
        if occupancy_map is None:
            return PredictionResult.failure('no map received yet', self.model_name)
        result = self.extrapolate(times_s, positions_m)
        if not result.success:
            return result
        free_space = self._free_space.get(occupancy_map)
        goal, secondary, why = free_space.select_goal(result.path_m, self.check_whole_path)
        if goal is None:
            return PredictionResult.failure(why, self.model_name)
        result.goal, result.goal_is_secondary = goal, secondary
        result.reason = '%s; %s' % (result.reason, why)
        return result
