"""Evaluation: Table-1 metrics from a hand-built episode, Wilson intervals, determinism from the seed."""
import math
import os

import pytest

from person_follower.evaluation.experiment import (EpisodeSpec, episode_seed, run_spec, summarise,
                                                   wilson_interval)
from person_follower.evaluation.metrics import EpisodeRecord, Frame, compute_metrics, recoveries

HERE = os.path.dirname(os.path.abspath(__file__))


def hand_built_record():
    """Robot drives along x at 0.5 m/s for 20 s; the target 1 m ahead; lost 6-10 s, re-found."""
    record = EpisodeRecord('hand', 'paper', 'lr', success_center=(10.0, 0.0), success_radius_m=0.6)
    for i in range(201):
        t = 0.1 * i
        record.add_sample(t, (0.5 * t, 0.0), (min(0.5 * t + 1.0, 10.4), 0.0))
    for i in range(100):                            # 100 frames at 5 Hz over 20 s
        t = 0.2 * i
        record.frames.append(Frame(t, not 6.0 <= t < 10.0, correct=(i != 3)))
    record.add_transition(0.2, 'INIT', 'TRACKING', 'target identified')
    record.add_transition(6.0, 'TRACKING', 'LOP', 'lost')
    record.add_transition(7.0, 'LOP', 'LPP', 'not at LOP')
    record.add_transition(10.0, 'LPP', 'TRACKING', 're-identified')
    return record


def test_metrics_of_a_hand_built_episode():
    m = compute_metrics(hand_built_record())
    # The robot enters the 0.6 m region round (10, 0) at x = 9.4 m, t = 18.8 s (target at 10.4 m, inside + 0.5).
    assert m['success'] is True
    assert m['travel_time_s'] == pytest.approx(18.8)
    assert m['robot_distance_m'] == pytest.approx(9.4)
    assert m['average_velocity_mps'] == pytest.approx(0.5)
    assert m['target_distance_m'] == pytest.approx(9.4)
    # Frames up to 18.8 s: t = 0, 0.2, ..., 18.8 -> 95; unseen in [6, 10) -> 20; frame 3 wrong.
    assert m['frames'] == 95
    assert m['tracked_frames'] == 95 - 20 - 1
    assert m['wrong_target_frames'] == 1
    assert m['tracking_rate'] == pytest.approx(74 / 95)
    [loss] = m['recoveries']
    assert loss['states'] == ['LOP', 'LPP']
    assert loss['recovery_time_s'] == pytest.approx(4.0)
    assert loss['tdr_lost_m'] == pytest.approx(3.0)
    assert loss['tdr_recovered_m'] == pytest.approx(5.0)
    assert loss['recovery_distance_m'] == pytest.approx(2.0)
    assert loss['recovery_velocity_mps'] == pytest.approx(0.5)


def test_an_unrecovered_loss_and_no_success():
    record = hand_built_record()
    record.transitions = record.transitions[:3]          # never back to TRACKING
    [loss] = recoveries(record)
    assert loss['recovered'] is False and loss['recovery_time_s'] is None
    m = compute_metrics(record)
    assert m['success'] is False
    assert m['travel_time_s'] == pytest.approx(20.0)


def test_wilson_interval_by_hand():
    low, high = wilson_interval(9, 10)
    # p = 0.9, n = 10, z = 1.96: centre (0.9 + z²/20) / (1 + z²/10) = 0.7890, half-width 0.1931
    assert (low, high) == pytest.approx((0.5958, 0.9821), abs=1e-3)
    assert wilson_interval(0, 0) == (0.0, 0.0)


def test_episode_seed_depends_on_seed_scenario_and_episode_only():
    assert episode_seed(1, 'a', 0) == episode_seed(1, 'a', 0)
    assert len({episode_seed(1, 'a', 0), episode_seed(2, 'a', 0), episode_seed(1, 'b', 0),
                episode_seed(1, 'a', 1)}) == 4


def test_same_seed_gives_an_identical_summary():
    spec = EpisodeSpec(os.path.join(HERE, 'data', 'short_corner.yaml'), 'paper', 'lr', 0, seed=3)

    def summary():
        metrics = run_spec(spec)
        metrics.pop('wall_time_s')
        return summarise({(spec.key, metrics['scenario']): [metrics]}, 1, 3)
    first, second = summary(), summary()
    assert first == second
    cell = first['results']['paper/lr']['short_corner']
    assert cell['episodes'] == 1 and not math.isnan(cell['success_rate'])
