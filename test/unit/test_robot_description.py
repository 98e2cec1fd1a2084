"""urdf/sim_robot.urdf against the simulator's sensor models, and the mounting check itself."""
import math
import os

import pytest
import yaml

from person_follower.simulation.camera import CameraModel
from person_follower.simulation.robot_description import (OPTICAL_FROM_CAMERA_LINK, RobotDescriptionError,
                                                          fixed_joints, mounting_mismatches, quaternion_from_rpy,
                                                          simulated_sensor_mountings)
from person_follower.simulation.world import LidarModel

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
URDF = os.path.join(ROOT, 'urdf', 'sim_robot.urdf')


def sim_models():
    with open(os.path.join(ROOT, 'config', 'simulator.yaml')) as f:
        config = yaml.safe_load(f)
    camera = CameraModel(hfov_deg=config['camera_hfov_deg'], height_m=config['camera_height_m'])
    return camera, LidarModel()


def test_urdf_has_the_frames_of_the_simulators_messages_under_base_link():
    joints = fixed_joints(open(URDF).read())
    assert set(joints) == {'laser', 'camera_link', 'camera_rgb_optical_frame', 'camera_depth_optical_frame'}
    assert joints['camera_link'].parent == 'base_link' and joints['laser'].parent == 'base_link'
    assert joints['camera_link'].xyz_m[2] == pytest.approx(1.47)   # the paper's camera height


def test_urdf_mountings_equal_the_simulated_sensors():
    camera, lidar = sim_models()
    assert mounting_mismatches(open(URDF).read(), simulated_sensor_mountings(camera, lidar)) == []


def test_optical_rotation_is_the_urdf_convention_rpy():
    # roll -90 deg then yaw -90 deg: z forward, x right, y down.
    assert quaternion_from_rpy(-math.pi / 2, 0.0, -math.pi / 2) == pytest.approx(OPTICAL_FROM_CAMERA_LINK)
    assert quaternion_from_rpy(0.0, 0.0, math.pi / 2) == pytest.approx((0, 0, math.sqrt(0.5), math.sqrt(0.5)))


def test_a_camera_at_another_height_is_reported_with_both_positions():
    camera, lidar = sim_models()
    urdf = open(URDF).read().replace('xyz="0.1 0 1.47"', 'xyz="0.1 0 1.2"')
    problems = mounting_mismatches(urdf, simulated_sensor_mountings(camera, lidar))
    assert len(problems) == 1
    assert 'camera_link' in problems[0] and '1.200' in problems[0] and '1.470' in problems[0]


def test_missing_frame_wrong_parent_and_rotation_are_reported():
    camera, lidar = sim_models()
    urdf = open(URDF).read()
    no_depth = urdf.replace('<child link="camera_depth_optical_frame"/>', '<child link="other"/>')
    assert mounting_mismatches(no_depth, simulated_sensor_mountings(camera, lidar)) == [
        'no fixed joint to camera_depth_optical_frame']
    laser_on_camera = urdf.replace('<parent link="base_link"/>\n    <child link="laser"/>',
                                   '<parent link="camera_link"/>\n    <child link="laser"/>')
    assert mounting_mismatches(laser_on_camera, simulated_sensor_mountings(camera, lidar)) == [
        'laser hangs from camera_link, not base_link']
    unrotated = urdf.replace('rpy="-1.5707963267948966 0 -1.5707963267948966"', 'rpy="0 0 0"', 1)
    problems = mounting_mismatches(unrotated, simulated_sensor_mountings(camera, lidar))
    assert len(problems) == 1 and 'camera_rgb_optical_frame rotated 2.094 rad' in problems[0]


def test_bad_urdf_raises_a_description_error():
    for text in ('<robot', '<notarobot/>',
                 '<robot><joint name="j" type="fixed"><parent link="a"/><child link="b"/>'
                 '<origin xyz="1 2"/></joint></robot>'):
        with pytest.raises(RobotDescriptionError):
            fixed_joints(text)
