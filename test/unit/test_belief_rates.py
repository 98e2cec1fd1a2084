"""The belief's stop rate and dwell time come from the real pedestrian tracks under test/data (belief_rates.py)."""
import math
import os

import numpy as np
import pytest

from person_follower.prediction.belief import BeliefParams
from person_follower.prediction.belief_rates import stop_statistics

DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'data', 'eth_ucy')
FRAME_S = 0.04          # the benchmark's frames are 25 Hz; annotations every 10 frames (README there)


def tracks(name):
    """(times, xy) of every contiguous run of every pedestrian in one file."""
    data = np.loadtxt(os.path.join(DATA, name))
    out = []
    for pid in np.unique(data[:, 1]):
        rows = data[data[:, 1] == pid]
        rows = rows[np.argsort(rows[:, 0])]
        breaks = np.nonzero(np.diff(rows[:, 0]) != 10)[0] + 1
        out += [(run[:, 0] * FRAME_S, run[:, 2:4]) for run in np.split(rows, breaks)]
    return out


def test_stops_and_dwells_are_counted_with_the_censored_ones():
    t = np.arange(12) * 0.4
    # Walks 1 m/s, stands 1.2 s (3 intervals), walks on; a second track ends standing 1.6 s (censored).
    x = np.concatenate([np.arange(4) * 0.4, np.full(3, 1.2), 1.2 + np.arange(1, 6) * 0.4])
    ends_standing = np.concatenate([np.arange(8) * 0.4, np.full(4, 2.8)])
    noisy = np.concatenate([np.arange(6) * 0.4, [2.0], 2.0 + np.arange(1, 6) * 0.4])    # one slow interval: no stop
    stats = stop_statistics([(t, np.column_stack([x, 0 * x])), (t, np.column_stack([ends_standing, 0 * t])),
                             (t, np.column_stack([noisy, 0 * t]))])
    assert stats.stops == 2 and stats.completed == 1
    assert stats.dwells_s == pytest.approx((1.2, 1.6)) and stats.censored == (False, True)
    assert stats.dwell_mean_s == pytest.approx(2.8)            # 2.8 s standing over 1 completed stop
    assert stats.walking_s == pytest.approx(0.4 * (8 + 7 + 10))
    assert stop_statistics([]).stop_rate_per_s == 0.0 and math.isinf(stop_statistics([]).dwell_mean_s)


def test_the_configured_rates_are_the_real_pedestrians():
    stats = stop_statistics(tracks('biwi_eth_train.txt') + tracks('crowds_zara01_train.txt'))
    assert (stats.stops, stats.completed) == (11, 10)
    assert stats.walking_s == pytest.approx(1643.6, abs=0.1)
    params = BeliefParams()
    assert params.stop_rate_per_s == pytest.approx(stats.stop_rate_per_s, abs=5e-5)      # 0.00669 per s
    assert params.dwell_mean_s == pytest.approx(stats.dwell_mean_s, abs=0.05)            # 2.72 s
