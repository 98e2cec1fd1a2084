"""Pair each depth frame with the identifier's verdict on that same frame (no rospy).

A belief is thinned by the frames in which the target was *not* found (negative
information). On a robot the depth image and the identifier's verdict on it arrive on
different topics, the verdict later: detection, tracking and identification take
0.1-0.3 s on two loaded cores. Thinning a depth frame on arrival, by whether the target
was being seen at that moment, took frames that showed the target - identified a moment
later - for frames without it, and erased the belief where the target was: in CI's
follow_belief_door the belief was "refuted: the camera saw 99 % of it without the target"
while the target stood in the room it had walked into, in 3 of 26 runs at load 6-10.

So a view waits here for the verdict with its own stamp (the identifier stamps its
PersonArray with the image's stamp; a registered RGB-D camera stamps colour and depth
alike). A view whose frame the identifier examined and found without the target is
released, with the people that frame showed but did not identify (perhaps the target,
unrecognised: the belief refutes nothing round them). A view whose frame showed the
target is dropped. A view the identifier never examined (the detector keeps only the
newest frame; the identifier is down) is dropped when a later verdict arrives or when it
is older than ``max_wait_s``: a frame nobody looked at proves nothing.
"""
import bisect
import dataclasses
from collections import deque
from typing import List, Sequence

import numpy as np

from person_follower.prediction.belief import CameraView


@dataclasses.dataclass(frozen=True)
class FrameVerdict:
    """What the identifier said about the frame taken at stamp_s."""
    stamp_s: float
    target_seen: bool
    people_xy: tuple = ()        # ((x, y), ...) people shown but not identified as the target, map frame


class FrameVerdictMatcher:
    """Views (belief.CameraView) and verdicts (FrameVerdict) in, the views to thin the belief with out.

    tolerance_s: a view and a verdict this close in stamp are of the same frame.
    max_wait_s: a view (or verdict) this much older than the newest stamp seen is dropped.
    capacity: at most this many views wait (the oldest go first).
    """

    def __init__(self, tolerance_s: float = 0.005, max_wait_s: float = 1.0, capacity: int = 64):
        if not tolerance_s >= 0 or not max_wait_s > 0 or capacity < 1:
            raise ValueError('frame matching needs tolerance_s >= 0, max_wait_s > 0 and capacity >= 1, got '
                             '%r, %r, %r' % (tolerance_s, max_wait_s, capacity))
        self.tolerance_s = float(tolerance_s)
        self.max_wait_s = float(max_wait_s)
        self.views = deque(maxlen=int(capacity))     # ascending stamps
        self.verdicts = deque()                     # ascending stamps
        self.newest_s = -np.inf
        self.dropped_unexamined = 0
        self.dropped_with_target = 0

    def clear(self):
        self.views.clear()
        self.verdicts.clear()
        self.newest_s = -np.inf

    def add_view(self, view: CameraView) -> List[CameraView]:
        stamps = [v.stamp_s for v in self.views]
        self.views.insert(bisect.bisect_right(stamps, view.stamp_s), view)
        self.newest_s = max(self.newest_s, view.stamp_s)
        return self._match()

    def add_verdict(self, verdict: FrameVerdict) -> List[CameraView]:
        if self.verdicts and verdict.stamp_s < self.verdicts[-1].stamp_s:
            stamps = [v.stamp_s for v in self.verdicts]
            self.verdicts.insert(bisect.bisect_right(stamps, verdict.stamp_s), verdict)
        else:
            self.verdicts.append(verdict)
        self.newest_s = max(self.newest_s, verdict.stamp_s)
        return self._match()

    def _verdict_for(self, stamp_s: float):
        best = None
        for verdict in self.verdicts:
            gap = abs(verdict.stamp_s - stamp_s)
            if gap <= self.tolerance_s and (best is None or gap < abs(best.stamp_s - stamp_s)):
                best = verdict
        return best

    def _match(self) -> List[CameraView]:
        ready = []
        latest_verdict_s = self.verdicts[-1].stamp_s if self.verdicts else -np.inf
        waiting = deque(maxlen=self.views.maxlen)
        for view in self.views:
            verdict = self._verdict_for(view.stamp_s)
            if verdict is not None:
                if verdict.target_seen:
                    self.dropped_with_target += 1
                else:
                    ready.append(dataclasses.replace(view, people_xy=_people_array(verdict.people_xy)))
            elif view.stamp_s < latest_verdict_s - self.tolerance_s or view.stamp_s < self.newest_s - self.max_wait_s:
                self.dropped_unexamined += 1      # the identifier went past this frame without examining it
            else:
                waiting.append(view)
        self.views = waiting
        while self.verdicts and self.verdicts[0].stamp_s < self.newest_s - self.max_wait_s:
            self.verdicts.popleft()
        return ready


def _people_array(people_xy: Sequence) -> np.ndarray:
    return np.asarray(people_xy, dtype=float).reshape(-1, 2)
