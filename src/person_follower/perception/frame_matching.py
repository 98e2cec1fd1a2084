"""Can a detection frame still be paired with its colour and depth frames? (no ROS)

The identifier pairs each detection message with the colour image of the same stamp and the
depth image nearest in time (within max_depth_offset_s). Messages on one topic arrive in the
order they were published, so once a newer colour image is in, a missing one of an older stamp
was dropped on the way (a subscriber queue overflowing on a loaded machine) and will never come;
likewise a depth frame once a depth frame beyond the offset is in. Such a detection frame is
skipped at once: waiting max_pending_s for it holds every newer, complete frame back behind it
(measured: the people input 0.4-0.7 s behind its images after each dropped image, the
controller's watchdog stopping the robot).
"""
from typing import Iterable, Optional


def frame_lost(stamp_s: float, image_found: bool, depth_found: bool, image_stamps_s: Iterable[float],
               depth_stamps_s: Iterable[float], max_depth_offset_s: float) -> Optional[str]:
    """'colour image' or 'depth image' when that frame of the detection at stamp_s can no
    longer arrive (a newer one of its topic is already in), else None (complete, or may come)."""
    if not image_found and any(s > stamp_s for s in image_stamps_s):
        return 'colour image'
    if not depth_found and any(s > stamp_s + max_depth_offset_s for s in depth_stamps_s):
        return 'depth image'
    return None
