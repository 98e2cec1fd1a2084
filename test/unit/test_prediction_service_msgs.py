"""The prediction reaches the controller by one converter (issue 15, item 1): the lockstep runner
calls online.to_control_prediction on the predictor's result; the nodes send the result through
the PredictTrajectory service (service_msgs.response_from_result) and the controller node calls
the same to_control_prediction on what arrives (service_msgs.result_from_response). Every field of
the controller's Prediction must come out of both paths the same, but for what the message rounds
(float32 confidence and probability, the goal yaw through a quaternion)."""
import dataclasses
import math

import genpy
import numpy as np
import pytest

from person_follower.control.interfaces import Prediction
from person_follower.prediction.online import to_control_prediction
from person_follower.prediction.result import GoalHypothesis, PredictionResult

service_msgs = pytest.importorskip('person_follower.prediction.service_msgs',
                                   reason='needs the generated PredictTrajectory service (the sourced workspace)')

STAMP = genpy.Time(12, 500000000)


def through_the_service(result, stamp_s=2.0):
    response = service_msgs.response_from_result(result, STAMP, 'map')
    wire = type(response)().deserialize(serialized(response))   # as it arrives
    return to_control_prediction(service_msgs.result_from_response(wire), stamp_s)


def serialized(message):
    from io import BytesIO
    buffer = BytesIO()
    message.serialize(buffer)
    return buffer.getvalue()


def belief_like_result():
    """A result with every field the controller reads set (map_aware hypotheses, a belief viewpoint)."""
    path = np.array([[1.0, 5.0], [1.5, 5.0], [2.0, 5.5], [2.0, 5.5]])
    hypotheses = [GoalHypothesis(np.array([2.0, 5.5]), 0.7, path[1:], 1.2, 0.9),
                  GoalHypothesis(np.array([-1.25, 3.0]), 0.3, np.array([[1.0, 5.0], [-1.25, 3.0]]), 3.0, -0.2)]
    return PredictionResult(success=True, reason='belief: 2 viewpoints', model='belief',
                            times_s=np.array([2.0, 2.1, 2.2, 2.3]), path_m=path,
                            last_predicted_position=np.array([2.0, 5.5]), goal=np.array([2.25, 5.75]),
                            goal_is_secondary=True, confidence=0.1234567891, hypotheses=hypotheses,
                            goal_yaw_rad=-2.5, near_last_seen_probability=0.3333333333)


def assert_same(via_service, direct):
    names = [f.name for f in dataclasses.fields(Prediction)]
    for name in names:
        a, b = getattr(via_service, name), getattr(direct, name)
        if name in ('confidence', 'near_last_seen_probability'):
            assert a == pytest.approx(float(np.float32(b)), abs=0), name        # float32 on the wire
        elif name == 'goal_yaw_rad' and b is not None:
            assert a is not None and math.remainder(a - b, 2 * math.pi) == pytest.approx(0.0, abs=1e-9), name
        else:
            assert a == b, (name, a, b)


def test_a_belief_result_reaches_the_controller_the_same_both_ways():
    result = belief_like_result()
    direct = to_control_prediction(result, 2.0)
    via_service = through_the_service(result)
    assert_same(via_service, direct)
    # By hand: the goal, its yaw, the hypotheses' goals in rank order, the path.
    assert via_service.goal_xy == (2.25, 5.75) and via_service.goal_is_secondary
    assert via_service.goal_yaw_rad == pytest.approx(-2.5)
    assert via_service.hypotheses_xy == ((2.0, 5.5), (-1.25, 3.0))
    assert via_service.path_xy == ((1.0, 5.0), (1.5, 5.0), (2.0, 5.5), (2.0, 5.5))
    assert via_service.confidence != result.confidence          # the message's float32 rounding is real


def test_a_goal_without_a_viewpoint_has_no_yaw_either_way():
    result = dataclasses.replace(belief_like_result(), goal_yaw_rad=None, hypotheses=[])
    via_service = through_the_service(result)
    assert via_service.goal_yaw_rad is None and via_service.hypotheses_xy == ()
    assert_same(via_service, to_control_prediction(result, 2.0))


def test_the_paper_predictor_result_reaches_the_controller_the_same_both_ways():
    from test_prediction_online import fed, open_map
    online = fed()
    online.set_map(open_map())
    result = online.predict()
    assert result.success and len(result.path_m) == 100
    assert_same(through_the_service(result), to_control_prediction(result, 2.0))


@pytest.mark.parametrize('reason, expected', [('no map yet', 'no map yet'), ('', 'predictor gave no reason')])
def test_a_failure_keeps_its_reason(reason, expected):
    via_service = through_the_service(PredictionResult.failure(reason))
    assert not via_service.success and via_service.reason == expected and via_service.stamp_s == 2.0
    assert not via_service.unanswered
