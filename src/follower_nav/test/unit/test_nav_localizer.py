"""Localizer core: map -> odom post-dated so that tf lookups at sensor times interpolate,
and an initial pose carried forward by the odometry since its stamp."""
import math

import numpy as np
import pytest

from follower_nav.localization import LocalizationParams, Localizer, compose
from follower_nav.map_io import OccupancyMap

SCAN_PERIOD_S = 0.1          # the simulator's and an RPLiDAR's 10 Hz
ODOM_PERIOD_S = 0.02         # 50 Hz odometry (odom -> base_link)
LASER_IN_BASE = (0.1, 0.0, 0.0)
NO_NOISE = dict(odom_alpha1=0.0, odom_alpha2=0.0, odom_alpha3=0.0, odom_alpha4=0.0)


def open_floor():
    """A 10 m x 10 m free map: every scan beam is at max range, so only the odometry moves the cloud."""
    return OccupancyMap(np.zeros((200, 200), dtype=np.int8), 0.05, origin=(-5.0, -5.0, 0.0))


def no_returns(n=16):
    return np.full(n, np.inf), np.linspace(-math.pi, math.pi, n, endpoint=False)


def localizer(transform_tolerance_s, **params):
    values = dict(NO_NOISE, min_particles=50, max_particles=50, update_min_d=0.05)
    values.update(params)
    core = Localizer(open_floor(), LocalizationParams(**values), transform_tolerance_s,
                     rng=np.random.default_rng(0))
    core.set_initial_pose((0.0, 0.0, 0.0), np.diag([1e-6, 1e-6, 1e-6]), (0.0, 0.0, 0.0))
    return core


def tf_buffer():
    tf2_ros = pytest.importorskip('tf2_ros')
    import rospy
    return tf2_ros.Buffer(rospy.Duration(30.0), debug=False), rospy   # debug=False: no master needed


def transform(rospy, parent, child, stamp_s, pose):
    from geometry_msgs.msg import TransformStamped
    t = TransformStamped()
    t.header.stamp = rospy.Time.from_sec(stamp_s)
    t.header.frame_id, t.child_frame_id = parent, child
    t.transform.translation.x, t.transform.translation.y = pose[0], pose[1]
    t.transform.rotation.z, t.transform.rotation.w = math.sin(pose[2] / 2.0), math.cos(pose[2] / 2.0)
    return t


def failed_lookups_at_scan_times(transform_tolerance_s, latencies_s):
    """Drive at 0.5 m/s with 50 Hz odometry and 10 Hz scans; scan k is filtered latencies_s[k]
    after its stamp. At each scan's arrival, look up map -> laser at its stamp in a real tf2
    buffer, as move_base does (and the identifier at image times between scans): the
    stamps at which the lookup fails (no data, or extrapolation)."""
    buffer, rospy = tf_buffer()
    core = localizer(transform_tolerance_s)
    buffer.set_transform_static(transform(rospy, 'base_link', 'laser', 0.0, LASER_IN_BASE), 'test')
    odom_at = lambda t: (0.5 * t, 0.0, 0.0)              # noqa: E731
    events = []                                          # (wall time, kind, stamp)
    ticks_per_scan = int(round(SCAN_PERIOD_S / ODOM_PERIOD_S))
    for j in range(len(latencies_s) * ticks_per_scan):
        t = j * ODOM_PERIOD_S                            # one clock for both, as the simulator's
        events.append((t, -1, 'odom', t))
        if j % ticks_per_scan == 0:
            events.append((t, 0, 'scan_arrives', t))
            events.append((t + latencies_s[j // ticks_per_scan], 1, 'scan_filtered', t))
    events = [(when, order, kind, stamp, when) for when, order, kind, stamp in events]
    failures = []
    ranges, angles = no_returns()
    for _, _, kind, stamp, now_s in sorted(events):
        if kind == 'odom':
            buffer.set_transform(transform(rospy, 'odom', 'base_link', stamp, odom_at(stamp)), 'test')
        elif kind == 'scan_arrives':
            if stamp > 0.0 and not buffer.can_transform_core('map', 'laser', rospy.Time.from_sec(stamp))[0]:
                failures.append(round(stamp, 3))
        else:
            for map_to_odom, stamp_s in core.update(stamp, odom_at(stamp), ranges, angles, LASER_IN_BASE,
                                                    now_s=now_s):
                buffer.set_transform(transform(rospy, 'map', 'odom', stamp_s, map_to_odom), 'test')
    return failures, core


def test_map_to_odom_stamp_covers_a_lookup_at_the_newest_scans_time():
    # Filter latencies up to 0.15 s (a loaded 2-core machine): with the configured 0.3 s
    # tolerance every lookup at the newest scan's stamp finds map -> odom to interpolate.
    latencies = np.random.default_rng(1).uniform(0.0, 0.15, 60)
    failures, core = failed_lookups_at_scan_times(0.3, latencies)
    assert failures == []
    assert core.uncovered_scans == 0


def test_a_tolerance_of_one_scan_period_makes_lookups_at_the_next_scan_extrapolate():
    # amcl's default 0.1 s equals the scan period here: when a scan is still being filtered
    # as the next one arrives, that next scan's stamp lies beyond the newest map -> odom.
    latencies = np.random.default_rng(1).uniform(0.0, 0.15, 60)
    failures, core = failed_lookups_at_scan_times(0.1, latencies)
    assert len(failures) >= 5 and core.uncovered_scans > 0      # and the localizer says so


def test_a_filter_lagging_behind_its_scans_posts_date_from_when_it_filtered():
    core = localizer(0.3)
    ranges, angles = no_returns()
    core.update(1.0, (0.0, 0.0, 0.0), ranges, angles, now_s=1.0)
    # Filtered 0.5 s after its stamp (a starved process): valid until 0.3 s after that, not before.
    assert [stamp for _, stamp in core.update(1.1, (0.05, 0.0, 0.0), ranges, angles, now_s=1.6)] == \
        [pytest.approx(1.9)]


def test_first_transform_is_also_stamped_at_its_scan_and_stamps_increase():
    core = localizer(0.3)
    ranges, angles = no_returns()
    first = core.update(5.0, (0.0, 0.0, 0.0), ranges, angles)
    assert [stamp for _, stamp in first] == [5.0, pytest.approx(5.3)]
    assert [stamp for _, stamp in core.update(5.1, (0.01, 0.0, 0.0), ranges, angles)] == [pytest.approx(5.4)]
    assert core.update(5.1, (0.01, 0.0, 0.0), ranges, angles) == []      # the same scan again: nothing new
    assert core.update(5.05, (0.01, 0.0, 0.0), ranges, angles) == []     # an older one: nothing


def test_initial_pose_is_carried_forward_by_the_odometry_since_its_stamp():
    core = localizer(0.3)
    ranges, angles = no_returns()
    core.update(0.0, (0.0, 0.0, 0.0), ranges, angles)
    core.update(1.0, (0.5, 0.0, 0.0), ranges, angles)        # filtered at odometry (0.5, 0, 0)
    # rviz's 2D Pose Estimate: the robot was at (2, 1) facing +y when the odometry read (0.8, 0, 0);
    # the next scan is taken at odometry (1.0, 0, 0): 0.2 m further along the robot's heading.
    core.set_initial_pose((2.0, 1.0, math.pi / 2), np.diag([1e-6, 1e-6, 1e-6]), (0.8, 0.0, 0.0))
    assert core.pose_of((0.8, 0.0, 0.0)) == pytest.approx((2.0, 1.0, math.pi / 2), abs=1e-9)
    core.update(2.0, (1.0, 0.0, 0.0), ranges, angles)
    assert core.filter.pose == pytest.approx((2.0, 1.2, math.pi / 2), abs=1e-3)
    assert core.pose_of((1.0, 0.0, 0.0)) == pytest.approx((2.0, 1.2, math.pi / 2), abs=1e-3)
    assert compose(core.map_to_odom, (1.0, 0.0, 0.0)) == pytest.approx(core.filter.pose, abs=1e-9)


def test_initial_pose_without_its_odometry_holds_at_the_next_scan():
    core = localizer(0.3)
    ranges, angles = no_returns()
    core.update(0.0, (0.0, 0.0, 0.0), ranges, angles)
    core.update(1.0, (0.5, 0.0, 0.0), ranges, angles)
    core.set_initial_pose((2.0, 1.0, 0.0), np.diag([1e-6, 1e-6, 1e-6]))
    core.update(2.0, (1.0, 0.0, 0.0), ranges, angles)
    # Not moved by the 0.5 m driven since the last filter update (the old behaviour moved it).
    assert core.filter.pose == pytest.approx((2.0, 1.0, 0.0), abs=1e-3)


def test_a_forced_update_applies_a_motion_below_update_min_d():
    # amcl moves the particles by the odometry on the forced update after an initial pose too.
    core = localizer(0.3, update_min_d=0.5)
    ranges, angles = no_returns()
    core.set_initial_pose((1.0, 0.0, 0.0), np.diag([1e-6, 1e-6, 1e-6]), (0.0, 0.0, 0.0))
    core.update(0.1, (0.1, 0.0, 0.0), ranges, angles)
    assert core.filter.pose == pytest.approx((1.1, 0.0, 0.0), abs=1e-3)


def image_before_the_first_scan_transforms(startup_backdate_s):
    """The stack starting up: odometry from 0 s, the first scan the localizer filters is
    stamped 0.1 s (the one at 0 s came before its map), and the identifier then looks up
    map -> camera for an image stamped 0.04 s (as the demo's identifier did)."""
    buffer, rospy = tf_buffer()
    core = Localizer(open_floor(), LocalizationParams(**dict(NO_NOISE, min_particles=50, max_particles=50)),
                     0.3, rng=np.random.default_rng(0), startup_backdate_s=startup_backdate_s)
    core.set_initial_pose((1.0, 2.0, 0.0), np.diag([1e-6, 1e-6, 1e-6]))
    buffer.set_transform_static(transform(rospy, 'base_link', 'laser', 0.0, LASER_IN_BASE), 'test')
    for j in range(11):
        buffer.set_transform(transform(rospy, 'odom', 'base_link', 0.02 * j, (0.0, 0.0, 0.0)), 'test')
    ranges, angles = no_returns()
    published = core.update(0.1, (0.0, 0.0, 0.0), ranges, angles, LASER_IN_BASE)
    for map_to_odom, stamp_s in published:
        buffer.set_transform(transform(rospy, 'map', 'odom', stamp_s, map_to_odom), 'test')
    return [stamp for _, stamp in published], buffer.can_transform_core('map', 'laser', rospy.Time.from_sec(0.04))[0]


def test_on_a_fresh_start_the_first_transform_also_covers_images_before_the_first_scan():
    stamps, covered = image_before_the_first_scan_transforms(1.0)
    assert stamps == [pytest.approx(1e-9), 0.1, pytest.approx(0.4)]    # 0.1 - 1.0 s clamped to 1 ns
    assert covered
    stamps, covered = image_before_the_first_scan_transforms(0.0)     # amcl's: from the first scan on
    assert stamps == [0.1, pytest.approx(0.4)]
    assert not covered


def test_the_startup_backdate_stays_after_zero_and_is_refused_negative():
    core = localizer(0.3)
    core.startup_backdate_s = 0.5
    ranges, angles = no_returns()
    assert [s for _, s in core.update(5.0, (0.0, 0.0, 0.0), ranges, angles)] == [4.5, 5.0, pytest.approx(5.3)]
    with pytest.raises(ValueError):
        Localizer(open_floor(), LocalizationParams(), 0.3, startup_backdate_s=-1.0)
