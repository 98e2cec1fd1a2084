"""How often and how long real pedestrians stand: the belief's stop rate and dwell time from tracks.

The belief's walkers stop at ``stop_rate_per_s`` (per second of walking) and stand an exponentially
distributed ``dwell_mean_s`` before walking on (belief.BeliefParams). Both come from the ETH/UCY train
splits stored under test/data/eth_ucy (``stop_statistics``; test/unit/test_belief_rates.py recomputes
them from the files and checks config/trajectory_predictor.yaml against them), not from a scenario.

A track is split into its 0.4 s annotation intervals. An interval is *standing* when the speed over it
is under ``standing_mps``, *walking* when at least ``walking_mps``. A *stop* is a run of standing
intervals lasting at least ``min_stop_s`` that follows a walking interval (a single slow interval is
mostly annotation noise or a slow step). Its dwell is the run's length; a run that reaches the track's
end is censored (the person was still standing when the annotations end). With exponential dwells the
maximum-likelihood mean over censored and completed runs is the total standing time of the stops over
the number of completed ones; the stop rate is the number of stops over the walking time.
"""
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StopStatistics:
    walking_s: float          # time spent walking (s)
    stops: int                # stops (completed + censored)
    completed: int            # stops that ended in the tracks (the person walked on)
    standing_s: float         # total standing time of the stops (s)
    dwells_s: tuple           # every stop's standing time (s), censored ones included
    censored: tuple           # True for each of dwells_s that reached the track's end

    @property
    def stop_rate_per_s(self):
        return self.stops / self.walking_s if self.walking_s > 0 else 0.0

    @property
    def dwell_mean_s(self):
        """Maximum-likelihood mean of an exponential dwell with right-censoring (inf when none completed)."""
        return self.standing_s / self.completed if self.completed else math.inf


def stop_statistics(tracks, standing_mps=0.15, walking_mps=0.5, min_stop_s=0.8):
    """StopStatistics over tracks: an iterable of (times_s (k,), positions_m (k, 2)), each contiguous."""
    walking_s = standing_s = 0.0
    dwells, censored = [], []
    for times_s, positions_m in tracks:
        times_s = np.asarray(times_s, dtype=float)
        positions_m = np.asarray(positions_m, dtype=float).reshape(-1, 2)
        if times_s.size < 3:
            continue
        dt = np.diff(times_s)
        speed = np.hypot(*np.diff(positions_m, axis=0).T) / dt
        standing, walking = speed < standing_mps, speed >= walking_mps
        walking_s += float(dt[walking].sum())
        i = 0
        while i < speed.size:
            if not standing[i]:
                i += 1
                continue
            j = i
            while j < speed.size and standing[j]:
                j += 1
            duration = float(times_s[j] - times_s[i])
            if i > 0 and walking[i - 1] and duration >= min_stop_s - 1e-9:
                dwells.append(duration)
                censored.append(j == speed.size)
                standing_s += duration
            i = j
    completed = len(dwells) - int(sum(censored))
    return StopStatistics(walking_s, len(dwells), completed, standing_s, tuple(dwells), tuple(censored))
