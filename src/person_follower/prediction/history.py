"""The target's recent map positions with their timestamps (the paper's D_tr, eq. 4).

The predictor is fitted on the last m positions only (m = 50 in the paper), so the
history is a bounded ring: the oldest sample drops out when a new one arrives.
Samples that would break the fit (NaN, infinite, or a stamp that does not move
forward) are refused with a reason instead of raising.
"""
import math
from collections import deque, namedtuple

import numpy as np

PAPER_HISTORY_SIZE = 50
STAMP_SLACK_S = 1e-3

# accepted: stored; valid: the data was sound (a sample skipped by min_interval_s is
# valid but not stored); reason: why, in words.
SampleResult = namedtuple('SampleResult', 'accepted valid reason')


class TargetHistory:
    """Bounded, strictly time-ordered history of (t_s, x_m, y_m) samples."""

    def __init__(self, capacity=PAPER_HISTORY_SIZE, min_interval_s=0.0, max_gap_s=math.inf):
        """
        capacity: number of samples kept (m of eq. 4), >= 3 for a quadratic fit.
        min_interval_s: samples closer than this to the previous accepted one are
            skipped, so that a fast camera does not shrink the history to a fraction
            of a second (0 keeps every frame, as the paper did).
        max_gap_s: a sample arriving more than this after the previous one starts a
            fresh history: positions from before a long loss describe another walk.
        """
        if int(capacity) != capacity or capacity < 3:
            raise ValueError('capacity must be an integer >= 3, got %r' % (capacity,))
        if not min_interval_s >= 0:
            raise ValueError('min_interval_s must be >= 0, got %r' % (min_interval_s,))
        if not max_gap_s > 0:
            raise ValueError('max_gap_s must be > 0, got %r' % (max_gap_s,))
        self.capacity = int(capacity)
        self.min_interval_s = float(min_interval_s)
        self.max_gap_s = float(max_gap_s)
        self._samples = deque(maxlen=self.capacity)

    def __len__(self):
        return len(self._samples)

    def clear(self):
        self._samples.clear()

    @property
    def last_time_s(self):
        return self._samples[-1][0] if self._samples else None

    @property
    def last_position(self):
        return np.array(self._samples[-1][1:]) if self._samples else None

    def add(self, t_s, x_m, y_m):
        """Append one sample; returns a SampleResult. Never raises on bad data."""
        try:
            t_s, x_m, y_m = float(t_s), float(x_m), float(y_m)
        except (TypeError, ValueError):
            return SampleResult(False, False, 'sample is not numeric: (%r, %r, %r)' % (t_s, x_m, y_m))
        if not all(math.isfinite(v) for v in (t_s, x_m, y_m)):
            return SampleResult(False, False, 'sample has a NaN or infinite value: t=%s x=%s y=%s'
                                % (t_s, x_m, y_m))
        if self._samples:
            last_t = self._samples[-1][0]
            if t_s <= last_t:
                kind = 'duplicate' if t_s == last_t else 'decreasing'
                return SampleResult(False, False, '%s timestamp %.6f s (last accepted %.6f s)'
                                    % (kind, t_s, last_t))
            if t_s - last_t > self.max_gap_s:
                self._samples.clear()
                self._samples.append((t_s, x_m, y_m))
                return SampleResult(True, True, 'gap of %.2f s > max_gap_s: history restarted'
                                    % (t_s - last_t))
            # 1 ms of slack: a 10 Hz camera's stamps, as float seconds near 1.7e9, come out
            # 0.0999999 s apart half of the time and must not lose every other frame.
            if t_s - last_t < self.min_interval_s - STAMP_SLACK_S:
                return SampleResult(False, True, 'only %.3f s after the last sample (min_interval_s %.3f)'
                                    % (t_s - last_t, self.min_interval_s))
        self._samples.append((t_s, x_m, y_m))
        return SampleResult(True, True, 'ok')

    def arrays(self):
        """(times_s (k,), positions_m (k, 2)), oldest first."""
        if not self._samples:
            return np.zeros(0), np.zeros((0, 2))
        data = np.array(self._samples, dtype=float)
        return data[:, 0], data[:, 1:3]
