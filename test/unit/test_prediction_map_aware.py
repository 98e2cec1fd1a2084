"""Map-aware prediction on the U-turn and T-junction maps, where the paper's predictor cannot know the way."""
import os

import numpy as np
import pytest

from follower_nav.map_io import load_map
from person_follower.prediction.goals import FreeSpace
from person_follower.prediction.map_aware import MapAwarePredictor
from person_follower.prediction.trajectory import TrajectoryPredictor

MAPS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), 'maps')
DT = 0.1


@pytest.fixture(scope='module')
def u_turn():
    return load_map(os.path.join(MAPS, 'u_turn.yaml'))


@pytest.fixture(scope='module')
def t_junction():
    return load_map(os.path.join(MAPS, 't_junction.yaml'))


def walk(waypoints, speed_mps=0.5, samples=50):
    """The last `samples` positions, every DT, of a walk along a polyline at constant speed."""
    points = np.asarray(waypoints, dtype=float)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    walked = arc[-1] - speed_mps * DT * np.arange(samples)[::-1]
    times = walked / speed_mps
    return times, np.column_stack([np.interp(walked, arc, points[:, 0]),
                                   np.interp(walked, arc, points[:, 1])])


def in_box(xy, x_min, y_min, x_max, y_max):
    return x_min <= xy[0] <= x_max and y_min <= xy[1] <= y_max


def test_u_turn_is_predicted_back_along_the_return_corridor(u_turn):
    # Out along corridor_a (+x), into the connector (+y), lost at (13.5, 2.5) heading +y.
    # Walking on 10 s at 0.5 m/s is 5 m: 3.1 m up to corridor_b's middle (y = 5.6), then ~1.9 m
    # west, past the dividing wall's end (x = 12.5).
    times, positions = walk([(3.0, 0.0), (13.5, 0.0), (13.5, 2.5)])
    result = MapAwarePredictor().predict(times, positions, u_turn)
    assert result.success, result.reason
    assert in_box(result.goal, 2.2, 4.6, 12.5, 6.6), result.goal     # corridor_b, west of the connector
    assert not result.goal_is_secondary
    assert result.hypotheses[0].probability > 0.9
    assert any(in_box(p, 12.5, 1.0, 14.5, 4.6) for p in result.path_m)      # through the connector
    assert FreeSpace(u_turn).is_admissible(result.path_m).all()
    # The walked distance along the path is speed * time: 5 m at the LPP.
    assert np.sum(np.linalg.norm(np.diff(np.vstack([positions[-1], result.path_m]), axis=0), axis=1)) \
        == pytest.approx(5.0, abs=0.2)
    # The paper's predictor carries on up the connector into the wall: its goal is not past the turn.
    paper = TrajectoryPredictor().predict(times, positions, u_turn)
    assert paper.success and not in_box(paper.goal, 2.2, 4.6, 12.5, 6.6)


def test_u_turn_ranks_going_back_the_way_it_came_last(u_turn):
    times, positions = walk([(3.0, 0.0), (13.5, 0.0), (13.5, 2.5)])
    result = MapAwarePredictor().predict(times, positions, u_turn)
    back = [h for h in result.hypotheses if in_box(h.goal, 2.2, -1.0, 12.5, 1.0)]   # back along corridor_a
    assert back and back[0].probability < 0.05 and back[0].heading_agreement < 0


def test_t_junction_walked_straight_at_gives_both_branches(t_junction):
    # Heading +x at the bar with no turn yet: left and right are equally likely.
    times, positions = walk([(4.0, 0.0), (10.5, 0.0)])
    result = MapAwarePredictor().predict(times, positions, t_junction)
    assert result.success, result.reason
    left, right = result.hypotheses[:2] if result.hypotheses[0].goal[1] > 0 else result.hypotheses[1::-1]
    assert in_box(left.goal, 10.0, 1.0, 12.0, 11.5) and in_box(right.goal, 10.0, -11.5, 12.0, -1.0)
    assert 0.3 < left.probability < 0.7 and 0.3 < right.probability < 0.7
    assert left.probability + right.probability > 0.95
    free = FreeSpace(t_junction)
    assert all(free.is_admissible(h.goal) for h in result.hypotheses)


@pytest.mark.parametrize('side', [+1, -1])
def test_t_junction_turn_in_progress_picks_that_branch(t_junction, side):
    # Lost 2 s into the turn (1 m into the bar): the branch it turned into, with 5 m walked along it.
    times, positions = walk([(4.0, 0.0), (11.0, 0.0), (11.0, side * 1.0)])
    result = MapAwarePredictor().predict(times, positions, t_junction)
    assert result.success, result.reason
    best = result.hypotheses[0]
    assert best.probability > 0.8
    y_range = (4.0, 7.0) if side > 0 else (-7.0, -4.0)
    assert in_box(result.goal, 10.0, y_range[0], 12.0, y_range[1]), result.goal
    assert np.all(side * result.path_m[:, 1] > 0.5)


def test_a_standing_target_is_predicted_where_it_stands(t_junction):
    times = np.arange(20) * DT
    positions = np.tile([6.0, 0.0], (20, 1)) + np.random.default_rng(0).normal(0, 0.01, (20, 2))
    result = MapAwarePredictor().predict(times, positions, t_junction)
    assert result.success and 'standing' in result.reason
    assert np.max(np.linalg.norm(result.path_m - [6.0, 0.0], axis=1)) < 0.1


def test_bad_input_gives_no_prediction(t_junction):
    times, positions = walk([(4.0, 0.0), (10.5, 0.0)])
    predictor = MapAwarePredictor()
    assert 'no map' in predictor.predict(times, positions, None).reason
    assert 'too few' in predictor.predict(times[:3], positions[:3], t_junction).reason
    assert 'duplicate' in predictor.predict(np.zeros(50), positions, t_junction).reason
    far = predictor.predict(times, positions + [-3.0, 4.0], t_junction)        # 3 m from any corridor
    assert not far.success and 'free space' in far.reason


def test_bad_configuration_raises():
    with pytest.raises(ValueError, match='graph_resolution_m'):
        MapAwarePredictor(graph_resolution_m=0)
    with pytest.raises(ValueError, match='max_hypotheses'):
        MapAwarePredictor(max_hypotheses=0)
