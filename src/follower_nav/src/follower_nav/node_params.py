"""The ROS wiring of nodes/move_base and nodes/localizer as parameter dataclasses (no rospy):
frames, tf waits, input timeouts, publishing rates and the localizer's start. What the cores
read (the navigator, its costmap and planners; the filter) is in their own modules; these keys
the lockstep runner, with no master and no tf, has no use for (test_one_wiring.py says why,
key by key). Read with follower_nav.ros_params.read_dataclass; ParamError names a bad one."""
from dataclasses import dataclass

from follower_nav.ros_params import Bounds, Each, NonEmpty, parameter

POSITIVE = Bounds(0.0, low_open=True)
NON_NEGATIVE = Bounds(0.0)
FRAME = NonEmpty()


@dataclass(frozen=True)
class MoveBaseNodeParams:
    """nodes/move_base's own keys of config/move_base.yaml (beside navigator.NavigationParams)."""
    global_frame: str = parameter('map', '-', FRAME, doc_range='frame name')
    robot_base_frame: str = parameter('base_link', '-', FRAME, doc_range='frame name')
    costmap_publish_frequency_hz: float = parameter(1.0, 'Hz', NON_NEGATIVE)
    transform_tolerance_s: float = parameter(0.5, 's', POSITIVE)
    odom_timeout_s: float = parameter(0.5, 's', POSITIVE)
    scan_timeout_s: float = parameter(1.0, 's', POSITIVE)
    scan_tf_timeout_s: float = parameter(0.3, 's', POSITIVE)
    planner_process: bool = parameter(True, '-')


@dataclass(frozen=True)
class LocalizerNodeParams:
    """nodes/localizer's own keys of config/localizer.yaml (beside localization.read_localizer_params's)."""
    global_frame_id: str = parameter('map', '-', FRAME, doc_range='frame name')
    odom_frame_id: str = parameter('odom', '-', FRAME, doc_range='frame name')
    base_frame_id: str = parameter('base_link', '-', FRAME, doc_range='frame name')
    tf_timeout_s: float = parameter(0.3, 's', POSITIVE)
    startup_backdate_s: float = parameter(10.0, 's', NON_NEGATIVE)
    tf_broadcast: bool = parameter(True, '-')
    initial_pose_x: float = parameter(0.0, 'm')            # any finite number (a float field's type rule)
    initial_pose_y: float = parameter(0.0, 'm')
    initial_pose_a: float = parameter(0.0, 'rad')
    seed: int = parameter(0, '-', Bounds(0))
    save_pose_period_s: float = parameter(1.0, 's', NON_NEGATIVE)
    saved_odom_pose: list = parameter([], '-', Each(Bounds(), 3, or_empty=True), doc_range='[] or [x, y, yaw]')

    def initial_pose(self):
        return (self.initial_pose_x, self.initial_pose_y, self.initial_pose_a)
