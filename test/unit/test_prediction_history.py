"""TargetHistory: bounded, strictly time-ordered, refusing bad samples with a reason."""
import math

import numpy as np
import pytest

from person_follower.prediction.history import TargetHistory


def test_keeps_the_newest_capacity_samples_oldest_first():
    history = TargetHistory(capacity=50)
    for i in range(60):
        assert history.add(0.1 * i, i, -i).accepted
    times, positions = history.arrays()
    assert len(history) == 50
    assert times[0] == pytest.approx(1.0) and times[-1] == pytest.approx(5.9)
    assert positions[0].tolist() == [10.0, -10.0] and positions[-1].tolist() == [59.0, -59.0]
    assert history.last_time_s == pytest.approx(5.9)
    assert history.last_position.tolist() == [59.0, -59.0]


@pytest.mark.parametrize('sample, word', [
    ((1.0, math.nan, 0.0), 'NaN'),
    ((1.0, 0.0, math.inf), 'NaN or infinite'),
    ((math.nan, 0.0, 0.0), 'NaN'),
    ((0.5, 0.0, 0.0), 'duplicate'),
    ((0.4, 0.0, 0.0), 'decreasing'),
    (('now', 0.0, 0.0), 'not numeric'),
])
def test_bad_samples_are_refused_with_a_reason(sample, word):
    history = TargetHistory()
    history.add(0.5, 1.0, 2.0)
    result = history.add(*sample)
    assert not result.accepted and not result.valid
    assert word in result.reason
    assert len(history) == 1 and history.last_time_s == 0.5


def test_min_interval_skips_frames_that_are_valid():
    history = TargetHistory(min_interval_s=0.1)
    assert history.add(0.0, 0, 0).accepted
    skipped = history.add(0.04, 0, 0)
    assert skipped.valid and not skipped.accepted
    assert history.add(0.1, 0, 0).accepted
    assert len(history) == 2


def test_min_interval_tolerates_the_rounding_of_large_stamps():
    # 1.7e9 + 0.1 k as float64 is off by up to 2.4e-7 s: every 10 Hz frame must still be kept.
    history = TargetHistory(min_interval_s=0.1)
    base = 1.7e9 + 0.123
    assert all(history.add(base + 0.1 * k, k, 0).accepted for k in range(30))
    assert len(history) == 30


def test_a_long_gap_starts_a_fresh_history():
    history = TargetHistory(max_gap_s=2.0)
    for i in range(10):
        history.add(0.1 * i, i, 0)
    result = history.add(5.0, 7.0, 7.0)
    assert result.accepted and 'restarted' in result.reason
    times, positions = history.arrays()
    assert times.tolist() == [5.0] and positions.tolist() == [[7.0, 7.0]]


def test_empty_history_arrays_have_the_right_shapes():
    times, positions = TargetHistory().arrays()
    assert times.shape == (0,) and positions.shape == (0, 2)
    assert TargetHistory().last_position is None


@pytest.mark.parametrize('kwargs', [dict(capacity=2), dict(capacity=10.5), dict(min_interval_s=-1),
                                    dict(max_gap_s=0)])
def test_bad_configuration_raises(kwargs):
    with pytest.raises(ValueError):
        TargetHistory(**kwargs)


def test_clear_empties():
    history = TargetHistory()
    history.add(0, 0, 0)
    history.clear()
    assert len(history) == 0 and np.size(history.arrays()[0]) == 0
