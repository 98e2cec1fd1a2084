"""OnlinePredictor: the node's and the lockstep runner's loss detection and prediction."""
import numpy as np

from follower_nav.map_io import FREE, OccupancyMap
from person_follower.prediction import make_predictor
from person_follower.prediction.history import TargetHistory
from person_follower.prediction.online import OnlinePredictor, to_control_prediction


def open_map():
    return OccupancyMap(np.full((100, 100), FREE, dtype=np.int8), 0.1)     # 10 m x 10 m, all free


def fed(frames=20, predictor='lr'):
    online = OnlinePredictor(make_predictor(predictor), TargetHistory(), lost_timeout_s=1.0)
    for k in range(frames):
        assert not online.observe(0.1 * k, 0.1 * k, (1.0 + 0.05 * k, 5.0))
    return online


def test_loss_is_reported_once_on_the_first_frame_without_the_target():
    online = fed()
    assert online.tracking
    assert online.observe(2.0, None, None) is True
    assert online.observe(2.1, None, None) is False
    assert not online.tracking


def test_silence_longer_than_the_timeout_is_a_loss_once():
    online = fed()                              # last frame at 1.9 s
    assert not online.check_timeout(2.8)
    assert online.check_timeout(3.0)
    assert not online.check_timeout(4.0)


def test_a_bad_sample_neither_tracks_nor_loses():
    online = OnlinePredictor(make_predictor('lr'), TargetHistory())
    assert not online.observe(0.0, 0.0, (float('nan'), 1.0))
    assert not online.tracking and not online.last_sample.valid
    assert not online.observe(0.1, None, None)   # never tracked: no loss


def test_predicts_only_with_a_map_and_converts_for_the_controller():
    online = fed()
    assert 'no map' in online.predict().reason
    online.set_map(open_map())
    result = online.predict()
    # Walking +x at 0.5 m/s: x held at x_5 = 1.95 + 0.3 = 2.25, y = 5: the LPP is the goal.
    assert result.success and result.constrained_axis == 'x'
    assert np.allclose(result.goal, [2.25, 5.0])
    prediction = to_control_prediction(result, stamp_s=2.0)
    assert prediction.success and np.allclose(prediction.goal_xy, (2.25, 5.0))
    assert prediction.hypotheses_xy == () and len(prediction.path_xy) == 100
    failed = to_control_prediction(fed(frames=3).predict(), stamp_s=2.0)
    assert not failed.success and failed.reason
