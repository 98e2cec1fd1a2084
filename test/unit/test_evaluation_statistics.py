"""Kaplan-Meier with censored losses, bootstrap intervals and the paired ratio, by hand."""
import math

import pytest

from person_follower.evaluation.experiment import recovery_time_ratios, summarise_cell
from person_follower.evaluation.statistics import (bootstrap_quantile_ci, kaplan_meier, km_quantile, paired_ratio,
                                                   pooled_quantile, ratio)


def test_kaplan_meier_by_hand():
    # Recovered after 1, 2 and 3 s; one loss censored at 2 s (episode over), one at 4 s.
    durations, observed = [1, 2, 2, 3, 4], [True, True, False, True, False]
    # t=1: 5 at risk, 1 event -> 0.8; t=2: 4 at risk (the censored one still), 1 event -> 0.6;
    # t=3: 2 at risk, 1 event -> 0.3.
    steps = kaplan_meier(durations, observed)
    assert [t for t, _ in steps] == [1.0, 2.0, 3.0]
    assert [s for _, s in steps] == pytest.approx([0.8, 0.6, 0.3])
    assert km_quantile(durations, observed, 0.5) == 3.0
    assert km_quantile(durations, observed, 0.9) is None          # S never falls to 0.1
    # The mean over recovered losses alone would say 2.0 s: censoring moves the median to 3 s.
    assert km_quantile([1, 2, 3, 4], [True] * 4, 0.5) == 2.0      # S(2) = 0.5 exactly
    assert kaplan_meier([], []) == []


def test_unrecovered_losses_make_the_median_longer_not_shorter():
    easy = [(1.0, True), (1.2, True)]
    assert pooled_quantile([easy], 0.5) == 1.0
    # Three more losses never recovered, censored at 30 s: S(1) = 4/5, S(1.2) = 4/5 * 3/4 = 0.6 > 0.5.
    assert pooled_quantile([easy, [(30.0, False)] * 3], 0.5) is None
    # Two more: S(1.2) = 3/4 * 2/3 = 0.5, the median is 1.2 s.
    assert pooled_quantile([easy, [(30.0, False)] * 2], 0.5) == 1.2


def test_bootstrap_interval_brackets_the_estimate_and_is_reproducible():
    episodes = [[(t, True)] for t in (2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0)]
    low, high = bootstrap_quantile_ci(episodes, 0.5)
    assert low <= pooled_quantile(episodes, 0.5) <= high
    assert 2.0 <= low < high <= 9.0
    assert bootstrap_quantile_ci(episodes, 0.5) == [low, high]
    assert bootstrap_quantile_ci([[], []], 0.5) is None
    # All losses censored: the median is never reached, so is the interval's upper end.
    assert bootstrap_quantile_ci([[(5.0, False)], [(2.0, True)], [(6.0, False)]], 0.5)[1] is None


def test_paired_ratio_of_twice_as_slow_is_two():
    fast = [[(t, True)] for t in (1.0, 2.0, 3.0, 4.0, 5.0)]
    slow = [[(2 * t, True)] for t in (1.0, 2.0, 3.0, 4.0, 5.0)]
    value, interval = paired_ratio(slow, fast)
    assert value == pytest.approx(2.0) and interval == pytest.approx([2.0, 2.0])
    assert ratio(None, 4.0) == math.inf and ratio(4.0, None) == 0.0 and ratio(None, None) is None
    with pytest.raises(ValueError):
        paired_ratio(slow, fast[:2])


def metrics(episode, losses, success=True):
    return {'episode': episode, 'success': success, 'strict_success': success, 'reached_destination': success,
            'tracking_rate': 0.8, 'travel_time_s': 30.0, 'collisions': 0, 'wrong_target_frames': 0,
            'false_recoveries': 0, 'identity_switches': 0, 'wrong_target_time_fraction': 0.0,
            'recoveries': [{'recovered': r, 'recovery_time_s': d if r else None, 'censored_time_s': d,
                            'recovery_distance_m': 1.0 if r else None,
                            'goals': [{'hit': r, 'distance_m': 1.0 if r else 5.0, 'kind': 'lpp'}]}
                           for d, r in losses]}


def test_a_cell_keeps_the_failures_in_its_recovery_times():
    cell = summarise_cell([metrics(0, [(2.0, True)]), metrics(1, [(4.0, True)]),
                           metrics(2, [(50.0, False)], success=False)], 'natural')
    assert cell['patience'] == 'natural' and cell['episodes'] == 3
    assert cell['success_rate'] == pytest.approx(2 / 3) and cell['strict_success_rate'] == pytest.approx(2 / 3)
    assert cell['recovery_time_s_mean'] == pytest.approx(3.0)      # survivors only: the old, flattering measure
    assert cell['recovery_time_s_median'] == 4.0                  # KM: S(2) = 2/3, S(4) = 1/3
    assert cell['recovery_time_s_p90'] is None
    assert cell['censored_losses'] == 1 and cell['censored_times_s'] == [50.0]
    assert cell['goals'] == 3 and cell['goal_hit_rate_2m'] == pytest.approx(2 / 3)
    for key in ('false_recoveries', 'strict_success_rate', 'recovery_time_s_ci95', 'identity_switches',
                'wrong_target_time_fraction', 'goal_hit_rate_2m', 'patience', 'success_rate', 'success_ci95',
                'losses', 'recovery_success_rate', 'recovery_time_s_std', 'tracking_rate_mean', 'collisions',
                'wrong_target_frames', 'recovery_times_s', 'travel_time_s_mean', 'unmatched_choice_frames',
                'unmatched_choice_time_fraction'):
        assert key in cell


def test_a_cell_counts_unmatched_choices_apart_from_wrong_targets():
    followed_a_false_detection = dict(metrics(1, []), unmatched_choice_frames=3, unmatched_choice_time_fraction=0.03)
    cell = summarise_cell([metrics(0, []), followed_a_false_detection], 'natural')
    assert cell['unmatched_choice_frames'] == 3 and cell['wrong_target_frames'] == 0
    assert cell['unmatched_choice_time_fraction'] == pytest.approx(0.015)


def test_recovery_time_ratio_pairs_episodes():
    results = {('paper/lr', 'a'): [metrics(i, [(1.0 + i, True)]) for i in range(4)],
               ('lop_search/lr', 'a'): [metrics(i, [(3.0 * (1.0 + i), True)]) for i in range(4)]}
    table = recovery_time_ratios(results)
    assert table['paper_ratio'] == pytest.approx(15.6 / 4.13)
    row = table['scenarios']['a']
    assert row['ratio'] == pytest.approx(3.0) and row['ratio_ci95'] == pytest.approx([3.0, 3.0])
    assert table['scenarios']['all']['episodes'] == 4


def test_the_fast_bootstrap_quantile_is_the_product_limit_one():
    import numpy as np
    from person_follower.evaluation.statistics import _fast_quantile
    rng = np.random.default_rng(5)
    for _ in range(200):
        n = int(rng.integers(1, 12))
        durations = rng.integers(1, 6, n).astype(float)       # many ties
        observed = rng.random(n) < 0.6
        for q in (0.5, 0.9):
            assert _fast_quantile(durations, observed, q) == km_quantile(durations, observed, q)
