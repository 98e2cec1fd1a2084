"""When the belief's prediction is computed, and when an earlier one answers: one policy for
nodes/trajectory_predictor and the lockstep runner (evaluation/closed_loop.py).

While the target is lost the belief's prediction (its viewpoint) is recomputed every
``1 / belief_predict_rate_hz`` s, as long as the belief is active and the target unseen: the node's
timer does it, the runner's stepped clock asks ``refresh_due``. A request (the controller's ~predict
call) is answered with the latest prediction when it is at most ``1 / rate + 0.1`` s old, else computed
afresh (and kept). A frame in which the target is seen drops the kept one: it was of the last loss.
The controller's belief strategy asks at every step; so the node answers at once instead of
computing while the controller waits, and the runner answers what the node would have.
"""
import math


class BeliefPredictionCache:
    """The latest belief prediction and the refresh clock; no rospy, times in seconds."""

    def __init__(self, rate_hz):
        if not (math.isfinite(rate_hz) and rate_hz > 0):
            raise ValueError('belief_predict_rate_hz must be > 0, got %r' % (rate_hz,))
        self.period_s = 1.0 / float(rate_hz)
        self.max_age_s = self.period_s + 0.1
        self.latest = None              # (result, time_s)
        self._next_refresh_s = None

    def target_seen(self):
        """The target is in view: the kept prediction was of the last loss."""
        self.latest = None

    def store(self, result, now_s, active):
        """A prediction just computed (by a refresh or a request); kept while the belief is active."""
        self.latest = (result, float(now_s)) if active else None

    def answer(self, now_s, active):
        """The kept prediction if a request at ``now_s`` may be answered with it, else None (compute)."""
        if self.latest is None or not active:
            return None
        age_s = float(now_s) - self.latest[1]
        return self.latest[0] if 0.0 <= age_s <= self.max_age_s else None

    def refresh_due(self, now_s):
        """The node's timer on a stepped clock: True once per period (the first period from the first
        call), a stall skipping the missed ones."""
        now_s = float(now_s)
        if self._next_refresh_s is None or now_s < self._next_refresh_s - 2.0 * self.period_s:
            self._next_refresh_s = now_s + self.period_s       # first call, or the clock jumped back
            return False
        if now_s + 1e-9 < self._next_refresh_s:
            return False
        missed = math.floor((now_s - self._next_refresh_s) / self.period_s + 1e-9)
        self._next_refresh_s += (missed + 1) * self.period_s
        return True
