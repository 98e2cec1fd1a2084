"""Can a detection frame still be paired with its colour and depth frames? (no ROS)

The identifier pairs each detection message with the colour image of the same stamp and the
depth image nearest in time (within max_depth_offset_s). Messages on one topic arrive in the
order they were published, so once a newer colour image is in, a missing one of an older stamp
was dropped on the way (a subscriber queue overflowing on a loaded machine) and will never come;
likewise a depth frame once a depth frame beyond the offset is in. Such a detection frame is
skipped at once: waiting max_pending_s for it holds every newer, complete frame back behind it
(measured: the people input 0.4-0.7 s behind its images after each dropped image, the
controller's watchdog stopping the robot).

A depth frame without one pixel in the sensor's range (all NaN, as a broken driver sends them) is
malformed, as a truncated image is: ``DepthFrames`` never keeps it, so no detection frame is paired
with it. Paired, its people had no positions and the target, described by box fractions, was often
not chosen: the identifier published frames without the target (4 in a "NaN depth" burst of issue
14's fault test), and the controller counted them as frames in which the target was not seen. Now a
detection frame is paired with a real depth frame within max_depth_offset_s, or skipped (nothing
published) when none came.
"""
import collections
from typing import Any, Iterable, List, NamedTuple, Optional

import numpy as np

from person_follower.perception.image_check import depth_problem


def frame_lost(stamp_s: float, image_found: bool, depth_found: bool, image_stamps_s: Iterable[float],
               depth_stamps_s: Iterable[float], max_depth_offset_s: float) -> Optional[str]:
    """'colour image' or 'depth image' when that frame of the detection at stamp_s can no
    longer arrive (a newer one of its topic is already in), else None (complete, or may come)."""
    if not image_found and any(s > stamp_s for s in image_stamps_s):
        return 'colour image'
    if not depth_found and any(s > stamp_s + max_depth_offset_s for s in depth_stamps_s):
        return 'depth image'
    return None


class DepthFrame(NamedTuple):
    stamp_s: float
    metres: np.ndarray     # float32, NaN for no data (position.depth_to_metres)
    source: Any            # what the caller keeps with it (the node: the message's header and encoding)


class DepthFrames:
    """The latest usable depth frames, oldest first, for pairing with detection frames."""

    def __init__(self, min_depth_m: float, max_depth_m: float, keep: int = 15):
        self.min_depth_m = float(min_depth_m)
        self.max_depth_m = float(max_depth_m)
        self.frames = collections.deque(maxlen=int(keep))

    def offer(self, stamp_s: float, metres: np.ndarray, source: Any = None) -> str:
        """Keep a depth frame (metres) unless it is malformed: '' when kept, else why not."""
        problem = depth_problem(metres, self.min_depth_m, self.max_depth_m)
        if not problem:
            self.frames.append(DepthFrame(float(stamp_s), metres, source))
        return problem

    def nearest(self, stamp_s: float, max_offset_s: float) -> Optional[DepthFrame]:
        """The kept frame nearest in time to stamp_s within max_offset_s, or None."""
        best = min(self.frames, key=lambda f: abs(f.stamp_s - stamp_s), default=None)
        if best is None or abs(best.stamp_s - stamp_s) > max_offset_s:
            return None
        return best

    def stamps_s(self) -> List[float]:
        return [f.stamp_s for f in self.frames]

    def clear(self):
        self.frames.clear()
