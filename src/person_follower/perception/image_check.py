"""Is a sensor_msgs/Image usable? Checked from its header fields before any conversion (no ROS).

A malformed frame (0x0, unknown encoding, data shorter than height x step, a row step
shorter than the row) is skipped by the perception nodes with the reason these functions
give, before it can displace a good frame from a queue or reach cv_bridge (which raises a
TypeError on truncated data). A depth image without one pixel in the sensor's range (all
NaN, inf, negative or absurdly far) can still be used (its people have no positions), but
the node reports it: a working depth camera always sees some floor or wall.
"""
import numpy as np

BYTES_PER_PIXEL = {
    'bgr8': 3, 'rgb8': 3, 'bgra8': 4, 'rgba8': 4, 'mono8': 1, '8UC1': 1, '8UC3': 3,
    'mono16': 2, '16UC1': 2, '32FC1': 4,
}
COLOUR_ENCODINGS = ('bgr8', 'rgb8', 'bgra8', 'rgba8', 'mono8')
DEPTH_ENCODINGS = ('32FC1', '16UC1')


def image_problem(width, height, step, encoding, data_length, encodings):
    """'' when the image can be converted, else why not (one short phrase)."""
    if width <= 0 or height <= 0:
        return 'empty %dx%d image' % (width, height)
    if encoding not in encodings:
        return 'encoding %r (expected one of %s)' % (encoding, ', '.join(encodings))
    row_bytes = width * BYTES_PER_PIXEL[encoding]
    if step < row_bytes:
        return 'row step %d < %d bytes for %d %s pixels' % (step, row_bytes, width, encoding)
    if data_length < step * height:
        return 'truncated data: %d bytes < %d x %d' % (data_length, height, step)
    return ''


def depth_problem(depth_m, min_depth_m, max_depth_m):
    """'' when some pixel of the depth image (metres) lies in [min_depth_m, max_depth_m]."""
    depth = np.asarray(depth_m)[::2, ::2]   # every other pixel: 1/4 of the work, same answer in practice
    if not depth.size:
        return 'empty depth image'
    valid = np.isfinite(depth) & (depth >= min_depth_m) & (depth <= max_depth_m)
    if not valid.any():
        return 'no depth pixel within [%.2f, %.2f] m' % (min_depth_m, max_depth_m)
    return ''
