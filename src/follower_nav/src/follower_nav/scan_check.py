"""Is a sensor_msgs/LaserScan usable? From its fields, before its ranges are turned into points.

A scan with a non-finite or zero angle increment, a non-finite start angle or range limits,
or no ranges at all is malformed: its points would be NaN or absent, and counting it as a
fresh scan would let a robot drive on without seeing. The localizer, move_base and the
follower's controller skip such a scan (logged, throttled); NaN or inf ranges inside a good
scan are simply no return (REP 117).
"""
import math


def scan_problem(angle_min, angle_increment, range_min, range_max, n_ranges):
    """'' when the scan can be used, else why not."""
    if n_ranges == 0:
        return 'no ranges'
    if not (math.isfinite(angle_min) and math.isfinite(angle_increment)) or angle_increment == 0.0:
        return 'angles not usable (angle_min %r, angle_increment %r)' % (angle_min, angle_increment)
    if not (math.isfinite(range_min) and math.isfinite(range_max)) or range_max <= range_min:
        return 'range limits not usable (range_min %r, range_max %r)' % (range_min, range_max)
    return ''
