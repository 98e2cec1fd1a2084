"""FrameVerdictMatcher: a depth frame thins the belief only once the identifier said "no target" on it."""
import math

import numpy as np
import pytest

from person_follower.prediction.belief import BeliefParams, CameraView
from person_follower.prediction.frame_verdicts import FrameVerdict, FrameVerdictMatcher


def view(stamp_s):
    return CameraView(stamp_s, (0.0, 0.0), 0.0, np.linspace(-0.5, 0.5, 11), np.full(11, np.inf))


def test_a_view_waits_for_its_verdict_and_carries_the_unidentified_people():
    matcher = FrameVerdictMatcher()
    assert matcher.add_view(view(1.0)) == []
    assert matcher.add_verdict(FrameVerdict(0.9, False)) == []         # an older frame's verdict
    ready = matcher.add_verdict(FrameVerdict(1.0, False, ((3.0, 0.5),)))
    assert [v.stamp_s for v in ready] == [1.0]
    np.testing.assert_allclose(ready[0].people_xy, [[3.0, 0.5]])
    assert matcher.add_verdict(FrameVerdict(1.1, False)) == []         # released once only


def test_a_frame_that_showed_the_target_never_thins_although_its_verdict_comes_late():
    # The node's old rule thinned on arrival by "target seen now": frames 2.00-2.20 came while the
    # last verdict (1.9) said no target, and they showed the target, identified 0.25 s later.
    matcher = FrameVerdictMatcher()
    released = matcher.add_verdict(FrameVerdict(1.9, False))
    for k in range(5):
        released += matcher.add_view(view(2.0 + 0.05 * k))
    for k in range(5):
        released += matcher.add_verdict(FrameVerdict(2.0 + 0.05 * k, True))
    assert released == []
    assert matcher.dropped_with_target == 5


def test_a_verdict_before_its_view_still_pairs():
    matcher = FrameVerdictMatcher()
    assert matcher.add_verdict(FrameVerdict(5.0, False)) == []
    assert [v.stamp_s for v in matcher.add_view(view(5.002))] == [5.002]     # within the 5 ms tolerance
    assert matcher.add_view(view(5.01)) == []                                  # 10 ms off: waits


def test_frames_the_identifier_never_examined_are_dropped():
    matcher = FrameVerdictMatcher(max_wait_s=1.0)
    matcher.add_view(view(1.0))
    matcher.add_view(view(1.033))       # the detector kept only the newest of these two
    assert [v.stamp_s for v in matcher.add_verdict(FrameVerdict(1.033, False))] == [1.033]
    assert matcher.dropped_unexamined == 1 and not matcher.views
    # No verdicts at all (the identifier is down): nothing thins, and the queue does not grow.
    for k in range(100):
        assert matcher.add_view(view(10.0 + 0.05 * k)) == []
    assert len(matcher.views) <= 21
    assert all(v.stamp_s >= 10.0 + 0.05 * 99 - 1.0 for v in matcher.views)


def test_clear_forgets_everything_after_a_clock_jump():
    matcher = FrameVerdictMatcher()
    matcher.add_view(view(100.0))
    matcher.add_verdict(FrameVerdict(99.0, False))
    matcher.clear()
    assert matcher.add_view(view(1.0)) == [] and matcher.add_verdict(FrameVerdict(1.0, False))


@pytest.mark.parametrize('kwargs', [dict(tolerance_s=-0.1), dict(max_wait_s=0.0), dict(capacity=0)])
def test_bad_settings_are_refused(kwargs):
    with pytest.raises(ValueError):
        FrameVerdictMatcher(**kwargs)


def test_round_an_unidentified_person_the_view_refutes_nothing():
    params = BeliefParams()          # unidentified_person_radius_m 0.6
    points = np.array([[3.0, 0.0], [3.0, 0.5], [3.0, 0.7], [5.0, 0.0]])
    bare = view(0.0)
    assert bare.seen(points, params).tolist() == [True, True, True, True]
    with_person = CameraView(0.0, (0.0, 0.0), 0.0, np.linspace(-0.5, 0.5, 11), np.full(11, np.inf),
                             people_xy=[[3.0, 0.0], [math.nan, 1.0]])      # a NaN position is ignored
    assert with_person.people_xy.shape == (1, 2)
    # 0 and 0.5 m from the person: not refuted; 0.7 m and 2 m away: refuted.
    assert with_person.seen(points, params).tolist() == [False, False, True, True]
