"""The paper's predictor (eqs. 4-8), its axis constraint and the LPP check, on numbers checkable by hand."""
import math

import numpy as np
import pytest

from follower_nav.map_io import FREE, OCCUPIED, UNKNOWN, OccupancyMap
from person_follower.prediction import PREDICTORS, make_predictor
from person_follower.prediction.goals import FreeSpace
from person_follower.prediction.trajectory import TrajectoryPredictor

DT = 0.1
T = np.arange(50) * DT                  # 50 samples at 10 Hz: 4.9 s of history


def box_map(free_x=(0.0, 4.0), free_y=(0.0, 2.0), resolution=0.1, size=(60, 30)):
    """Occupied everywhere but a free box; 0.1 m cells, origin (0, 0)."""
    data = np.full(size[::-1], OCCUPIED, dtype=np.int8)
    ix0, ix1 = int(round(free_x[0] / resolution)), int(round(free_x[1] / resolution))
    iy0, iy1 = int(round(free_y[0] / resolution)), int(round(free_y[1] / resolution))
    data[iy0:iy1, ix0:ix1] = FREE
    return OccupancyMap(data, resolution)


def line(speed_x, speed_y, start=(0.0, 0.0)):
    return np.column_stack([start[0] + speed_x * T, start[1] + speed_y * T])


def test_straight_line_without_constraint_is_extrapolated_exactly():
    # x = 0.5 t from x = 0: newest at 2.45 m; 100 points at 0.1 s reach 10 s further, 7.45 m.
    result = TrajectoryPredictor(axis_constraint=False).extrapolate(T, line(0.5, 0.0))
    assert result.success and result.constrained_axis == ''
    assert len(result.path_m) == 100
    assert result.times_s == pytest.approx(4.9 + DT * np.arange(1, 101))
    assert result.path_m[0] == pytest.approx([2.5, 0.0], abs=1e-9)
    assert result.last_predicted_position == pytest.approx([7.45, 0.0], abs=1e-9)
    assert result.confidence == pytest.approx(1.0)


def test_straight_line_along_x_holds_x_at_its_fifth_predicted_value():
    # |dx| = 2.45 > |dy| = 0: x_k = x_5 = 2.45 + 0.5 * 0.6 = 2.75 for k >= 5; y stays 1.
    result = TrajectoryPredictor().extrapolate(T, line(0.5, 0.0, start=(0.0, 1.0)))
    assert result.constrained_axis == 'x'
    assert result.path_m[:5, 0] == pytest.approx([2.5, 2.55, 2.6, 2.65, 2.7], abs=1e-9)
    assert np.all(np.abs(result.path_m[5:, 0] - 2.75) < 1e-9)
    assert np.all(np.abs(result.path_m[:, 1] - 1.0) < 1e-9)


def test_parabola_is_followed_by_the_unconstrained_axis():
    # x = 0.5 t, y = 0.1 t^2: dx = 2.45 > dy = 2.401, so x is held at x_5 = 0.5 * (4.9 + 0.6) = 2.75
    # while y follows 0.1 t^2 exactly: at the LPP, t = 14.9 s, y = 22.201 m.
    positions = np.column_stack([0.5 * T, 0.1 * T ** 2])
    result = TrajectoryPredictor().extrapolate(T, positions)
    assert result.constrained_axis == 'x'
    assert np.all(np.abs(result.path_m[5:, 0] - 2.75) < 1e-9)
    assert result.path_m[:, 1] == pytest.approx(0.1 * result.times_s ** 2, abs=1e-9)
    assert result.last_predicted_position == pytest.approx([2.75, 22.201], abs=1e-9)


def test_constraint_picks_y_when_the_walk_was_along_y():
    # Walking +y, drifting slowly +x: y held at y_5 = 0.5 * 5.5 = 2.75, x follows 0.05 t.
    result = TrajectoryPredictor().extrapolate(T, line(0.05, 0.5))
    assert result.constrained_axis == 'y'
    assert np.all(np.abs(result.path_m[5:, 1] - 2.75) < 1e-9)
    assert result.last_predicted_position[0] == pytest.approx(0.05 * 14.9, abs=1e-9)


def test_corner_prediction_turns_the_corner():
    # 40 samples along +x, then 10 along +y (the paper's corner 1): |dx| = 1.95 > |dy| = 0.5,
    # so x is held and the prediction carries on along +y, as Figure 10c shows.
    positions = np.array([(0.05 * min(i, 39), 0.05 * max(0, i - 39)) for i in range(50)])
    result = TrajectoryPredictor().extrapolate(T, positions)
    assert result.constrained_axis == 'x'
    assert result.last_predicted_position[0] == pytest.approx(result.path_m[5, 0], abs=1e-12)
    assert result.last_predicted_position[1] > positions[-1, 1] + 1.0


def test_equal_motion_on_both_axes_constrains_neither():
    result = TrajectoryPredictor().extrapolate(T, line(0.25, 0.25))
    assert result.constrained_axis == ''
    assert result.last_predicted_position == pytest.approx([0.25 * 14.9] * 2, abs=1e-9)


def test_huge_ros_stamps_give_the_same_prediction():
    # Float64 stamps near 1.7e9 s are rounded to 2.4e-7 s; that, not the fit, bounds the difference.
    positions = np.column_stack([0.5 * T, 0.1 * T ** 2])
    small = TrajectoryPredictor().extrapolate(T, positions)
    large = TrajectoryPredictor().extrapolate(T + 1.7e9, positions)
    assert np.max(np.abs(small.path_m - large.path_m)) < 1e-4      # 0.1 mm, 10 s ahead


def test_lpp_in_free_space_is_the_goal():
    # Walking +x at 0.1 m/s inside the 4 m x 2 m box: LPP at x = 0.5 + 0.49 + 1.0 = 1.99 m.
    positions = line(0.1, 0.0, start=(0.5, 1.0))
    result = TrajectoryPredictor(axis_constraint=False).predict(T, positions, box_map())
    assert result.success and not result.goal_is_secondary
    assert result.goal == pytest.approx(result.last_predicted_position)
    assert result.goal == pytest.approx([1.99, 1.0], abs=1e-9)


def test_lpp_outside_the_map_becomes_the_last_predicted_point_inside():
    # x_k = 1.02 + 0.05 (k + 1): the path leaves the box (x >= 4.0) after 3.97 m; LPP at 6.02 m.
    positions = line(0.5, 0.0, start=(1.02 - 2.45, 1.0))
    result = TrajectoryPredictor(axis_constraint=False).predict(T, positions, box_map())
    assert result.success and result.goal_is_secondary
    assert result.last_predicted_position == pytest.approx([6.02, 1.0], abs=1e-9)
    assert result.goal == pytest.approx([3.97, 1.0], abs=1e-9)
    assert 'secondary' in result.reason


def test_goal_clearance_pulls_the_secondary_goal_back_from_the_wall():
    # Cells at least 0.5 m from the x = 4 wall end with the cell [3.4, 3.5): last point x = 3.47.
    positions = line(0.5, 0.0, start=(1.02 - 2.45, 1.0))
    result = TrajectoryPredictor(axis_constraint=False, goal_clearance_m=0.5).predict(T, positions, box_map())
    assert result.goal_is_secondary and result.goal == pytest.approx([3.47, 1.0], abs=1e-9)


def test_no_free_predicted_point_gives_the_free_cell_nearest_the_lpp():
    # The target walks outside the free box (y = 2.5..) along +x: nearest free cell to the LPP
    # (7.45, 2.5) is the box's corner cell, centre (3.95, 1.95).
    positions = line(0.5, 0.0, start=(0.0, 2.5))
    result = TrajectoryPredictor(axis_constraint=False).predict(T, positions, box_map())
    assert result.success and result.goal_is_secondary
    assert result.goal == pytest.approx([3.95, 1.95], abs=1e-9)


def test_check_whole_path_refuses_an_lpp_behind_a_wall():
    occupancy = box_map(free_x=(0.0, 7.0), size=(80, 30))
    occupancy.data[:, 40:42] = OCCUPIED            # a wall at x in [4.0, 4.2), free again behind it
    positions = line(0.5, 0.0, start=(1.02 - 2.45, 1.0))
    paper = TrajectoryPredictor(axis_constraint=False).predict(T, positions, occupancy)
    strict = TrajectoryPredictor(axis_constraint=False, check_whole_path=True).predict(T, positions,
                                                                                       occupancy)
    assert not paper.goal_is_secondary and paper.goal == pytest.approx([6.02, 1.0])
    assert strict.goal_is_secondary and strict.goal == pytest.approx([3.97, 1.0], abs=1e-9)


def test_unknown_cells_are_not_free():
    occupancy = box_map()
    occupancy.data[:, 30:] = UNKNOWN              # nothing known beyond x = 3
    space = FreeSpace(occupancy)
    points = np.array([[2.95, 1.0], [3.05, 1.0], [-1.0, 1.0]])
    assert space.is_admissible(points).tolist() == [True, False, False]


@pytest.mark.parametrize('times, positions, word', [
    (T[:5], line(0.5, 0)[:5], 'too few'),
    (np.r_[T[:10], T[9:49]], line(0.5, 0), 'duplicate'),
    (T[::-1], line(0.5, 0), 'decreasing'),
    (T, np.where(np.arange(50)[:, None] == 7, np.nan, line(0.5, 0)), 'NaN'),
    (T, line(0.5, 0)[:, :1], 'shapes'),
    (T, 'a string', 'not numeric'),
])
def test_bad_input_gives_no_prediction_and_a_reason(times, positions, word):
    for name in PREDICTORS:
        result = make_predictor(name).predict(times, positions, box_map())
        assert not result.success, name
        assert word in result.reason, (name, result.reason)


def test_no_map_gives_no_prediction():
    for name in PREDICTORS:
        result = make_predictor(name).predict(T, line(0.5, 0.0), None)
        assert not result.success and 'no map' in result.reason


def test_every_predictor_predicts_a_walk_in_the_box():
    for name in PREDICTORS:
        predictor = make_predictor(name, goal_clearance_m=0.2)
        result = predictor.predict(T, line(0.1, 0.0, start=(0.5, 1.0)), box_map())
        assert result.success, (name, result.reason)
        assert result.path_m.shape == (100, 2) and math.isfinite(result.confidence)
        assert FreeSpace(box_map(), 0.2).is_admissible(result.goal)


def test_make_predictor_refuses_unknown_names_and_parameters():
    with pytest.raises(ValueError, match='choose one of'):
        make_predictor('kalman')
    with pytest.raises(ValueError, match='num_predicted'):
        TrajectoryPredictor(num_predicted=0)
    with pytest.raises(ValueError, match='unknown predictor parameter'):
        make_predictor('lr', horizon_s=3)


def test_the_node_config_builds_every_predictor():
    import os
    import yaml
    from person_follower.prediction.online import online_predictor_from_config
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with open(os.path.join(root, 'config', 'trajectory_predictor.yaml')) as f:
        config = yaml.safe_load(f)
    for name in PREDICTORS:
        online = online_predictor_from_config(config, model=name)
        assert online.history.capacity == 50
        assert getattr(online.predictor, 'model_name') == name
    for broken, word in ((dict(config, history_size=2), 'history_size'),
                         (dict(config, model='kalman'), 'kalman'),
                         (dict(config, axis_constraint='yes'), 'axis_constraint'),
                         ({k: v for k, v in config.items() if k != 'max_gap_s'}, 'max_gap_s'),
                         (dict(config, horizon_s=3.0), 'horizon_s'),
                         (dict(config, lost_timeout_s='fast'), 'lost_timeout_s'),
                         (dict(config, map_aware=dict(config['map_aware'], wall_cost_gain=-1)),
                          'wall_cost_gain')):
        with pytest.raises(ValueError, match=word):
            online_predictor_from_config(broken)
