"""Which depth frame goes with a detection frame (nodes/target_identifier), without rospy.

The detections carry their colour image's stamp; the registered depth frame is the one nearest in time
within ``max_offset_s``. The pairing waits until the nearest cannot change any more, as message_filters'
ApproximateTime does: a depth frame at or after the detection's stamp has arrived, or frames more than
``max_offset_s`` newer have (depth that lags or stopped). Paired at once with what had arrived, a frame
whose own depth was still on its way took the one before it, 40 ms older: its people were located from
the older frame's depth and the PersonArray, stamped with the older of its colour and depth frames, put
this frame's boxes at the older frame's time, where the judge found no true person under one of them
(``(nobody)`` in follow_distractors and follow_same_colour on a loaded machine).
"""

WAIT = 'wait'


def pair_depth(stamp_s, depth_stamps_s, newest_s, max_offset_s):
    """Index into ``depth_stamps_s`` of the depth frame for the detection frame at ``stamp_s``, None when
    none is within ``max_offset_s``, or WAIT while a nearer one may still arrive. ``newest_s``: the newest
    stamp of any colour or depth frame received. Equally near: the newer (its stamp is not older than the
    colour frame's)."""
    if any(s == stamp_s for s in depth_stamps_s):
        return list(depth_stamps_s).index(stamp_s)
    settled = any(s >= stamp_s for s in depth_stamps_s) or (newest_s is not None and newest_s - stamp_s > max_offset_s)
    if not settled:
        return WAIT
    near = [(abs(s - stamp_s), -s, i) for i, s in enumerate(depth_stamps_s) if abs(s - stamp_s) <= max_offset_s]
    return min(near)[2] if near else None
