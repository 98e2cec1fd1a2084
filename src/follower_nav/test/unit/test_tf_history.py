"""tf_history: a frame from before a node's tf data began, told from one the buffer lost."""
import rospy
import tf2_py
from geometry_msgs.msg import TransformStamped

from follower_nav.tf_history import before_history, chain, parse_frames


def transform(parent, child, stamp_s):
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = parent, child
    t.header.stamp = rospy.Time.from_sec(stamp_s)
    t.transform.rotation.w = 1.0
    return t


def buffer_from(odom_from_s, odom_to_s, step_s=0.1):
    """map -> odom at 1 ns (back-dated), odom -> base_link from odom_from_s to odom_to_s, a static camera."""
    b = tf2_py.BufferCore(rospy.Duration(10.0))
    b.set_transform(transform('map', 'odom', 1e-9), 'localizer')
    t = odom_from_s
    while t <= odom_to_s + 1e-9:
        b.set_transform(transform('odom', 'base_link', t), 'simulator')
        t = round(t + step_s, 6)
    b.set_transform_static(transform('base_link', 'camera', 0.0), 'static')
    return b


def test_a_frame_from_before_the_nodes_odometry_is_before_its_history():
    b = buffer_from(0.6, 1.0)      # the node heard odometry from 0.6 s on
    frames = b.all_frames_as_yaml()
    assert list(chain(parse_frames(frames), 'camera')) == ['camera', 'base_link', 'odom']
    assert before_history(frames, 'camera', 'map', 0.28)
    assert not before_history(frames, 'camera', 'map', 0.7)     # inside the data: a real problem


def test_a_frame_the_full_buffer_has_dropped_is_not():
    b = buffer_from(0.0, 12.0)     # odometry for 12 s: the 10 s cache holds 2.0-12.0
    frames = b.all_frames_as_yaml()
    assert not before_history(frames, 'camera', 'map', 1.0)


def test_a_missing_transform_or_an_empty_buffer_is_not():
    assert not before_history('', 'camera', 'map', 0.1)
    b = tf2_py.BufferCore(rospy.Duration(10.0))
    b.set_transform_static(transform('base_link', 'camera', 0.0), 'static')
    assert not before_history(b.all_frames_as_yaml(), 'camera', 'map', 0.1)


def test_tf_errors_cover_a_message_with_an_empty_or_malformed_frame_id():
    # A LaserScan with header.frame_id '' made move_base's scan callback raise tf2's
    # InvalidArgumentException (not a Lookup/Connectivity/Extrapolation error) out of the callback on
    # every malformed scan of fault_inputs; every node's lookups catch TF_ERRORS (tf2_ros.Buffer's
    # lookups are BufferCore's, which raise the same errors).
    from follower_nav.ros_tf import TF_ERRORS

    buffer = tf2_py.BufferCore(rospy.Duration(10.0))
    buffer.set_transform(transform('map', 'laser', 1.0), 'test')
    caught = []
    for frame in ('', '/laser', 'nowhere'):
        try:
            buffer.lookup_transform_core('map', frame, rospy.Time.from_sec(1.0))
        except TF_ERRORS as exc:
            caught.append(type(exc).__name__)
    assert caught == ['InvalidArgumentException', 'InvalidArgumentException', 'LookupException']
