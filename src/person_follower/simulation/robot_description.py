"""The robot's URDF, read as the fixed sensor mountings tf will carry (no ROS).

robot_state_publisher publishes a URDF's fixed joints as static tf. The simulator
renders its camera and LiDAR from its own models (CameraModel, LidarModel); this
module compares those mountings with a URDF so that what the simulator renders and
what tf says can never disagree: the simulator refuses to start when they do, and a
unit test checks urdf/sim_robot.urdf.
"""
import math
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from typing import Dict, List, Tuple

Vector3 = Tuple[float, float, float]
Quaternion = Tuple[float, float, float, float]   # x, y, z, w

# camera_link (x forward, y left, z up) -> optical frames (z forward, x right, y down), REP 103.
OPTICAL_FROM_CAMERA_LINK: Quaternion = (-0.5, 0.5, -0.5, 0.5)


class RobotDescriptionError(ValueError):
    """A URDF that cannot be read, or that disagrees with the simulated sensors."""


@dataclass(frozen=True)
class Mounting:
    """A fixed transform parent -> child: translation (m) and rotation (unit quaternion)."""
    parent: str
    xyz_m: Vector3
    quaternion: Quaternion


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> Quaternion:
    """URDF's fixed-axis roll, pitch, yaw (rad) as a quaternion (x, y, z, w)."""
    cr, sr = math.cos(roll / 2.0), math.sin(roll / 2.0)
    cp, sp = math.cos(pitch / 2.0), math.sin(pitch / 2.0)
    cy, sy = math.cos(yaw / 2.0), math.sin(yaw / 2.0)
    return (sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def _triple(text: str, what: str) -> Vector3:
    try:
        values = tuple(float(v) for v in text.split())
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise RobotDescriptionError('%s: expected three numbers, got %r' % (what, text))
    return values


def fixed_joints(urdf_xml: str) -> Dict[str, Mounting]:
    """Every fixed joint of a URDF, by child link: {child: Mounting(parent, xyz, quaternion)}."""
    try:
        root = ElementTree.fromstring(urdf_xml)
    except ElementTree.ParseError as exc:
        raise RobotDescriptionError('robot_description is not XML: %s' % exc) from None
    if root.tag != 'robot':
        raise RobotDescriptionError('robot_description has <%s> at its root, not <robot>' % root.tag)
    joints = {}
    for joint in root.findall('joint'):
        if joint.get('type') != 'fixed':
            continue
        name = joint.get('name', '?')
        parent, child = joint.find('parent'), joint.find('child')
        if parent is None or child is None:
            raise RobotDescriptionError('joint %s has no parent or child link' % name)
        origin = joint.find('origin')
        origin = {} if origin is None else origin.attrib
        xyz = _triple(origin.get('xyz', '0 0 0'), 'joint %s origin xyz' % name)
        rpy = _triple(origin.get('rpy', '0 0 0'), 'joint %s origin rpy' % name)
        joints[child.get('link')] = Mounting(parent.get('link'), xyz, quaternion_from_rpy(*rpy))
    return joints


def simulated_sensor_mountings(camera, lidar) -> Dict[str, Mounting]:
    """The mountings the simulator renders with (a CameraModel and a LidarModel), by child frame."""
    identity = (0.0, 0.0, 0.0, 1.0)
    return {
        'camera_link': Mounting('base_link', (camera.x_offset_m, 0.0, camera.height_m), identity),
        'camera_rgb_optical_frame': Mounting('camera_link', (0.0, 0.0, 0.0), OPTICAL_FROM_CAMERA_LINK),
        'camera_depth_optical_frame': Mounting('camera_link', (0.0, 0.0, 0.0), OPTICAL_FROM_CAMERA_LINK),
        'laser': Mounting('base_link', (lidar.x_offset_m, 0.0, lidar.height_m), identity),
    }


def mounting_mismatches(urdf_xml: str, expected: Dict[str, Mounting],
                        tolerance_m: float = 1e-3, tolerance_rad: float = 1e-3) -> List[str]:
    """What in the URDF differs from `expected` (one line each); [] when they agree."""
    joints = fixed_joints(urdf_xml)
    problems = []
    for child, want in expected.items():
        got = joints.get(child)
        if got is None:
            problems.append('no fixed joint to %s' % child)
            continue
        if got.parent != want.parent:
            problems.append('%s hangs from %s, not %s' % (child, got.parent, want.parent))
        offset_m = math.dist(got.xyz_m, want.xyz_m)
        if offset_m > tolerance_m:
            problems.append('%s at %s, the simulator renders it at %s (%.3f m apart)'
                            % (child, _fmt(got.xyz_m), _fmt(want.xyz_m), offset_m))
        dot = min(1.0, abs(sum(a * b for a, b in zip(got.quaternion, want.quaternion))))
        angle_rad = 2.0 * math.acos(dot)
        if angle_rad > tolerance_rad:
            problems.append('%s rotated %.3f rad from the simulator\'s mounting' % (child, angle_rad))
    return problems


def _fmt(xyz: Vector3) -> str:
    return '(%s)' % ', '.join('%.3f' % v for v in xyz)
