"""The ROS wiring parameters of nodes/follower_controller (topics, frames, tf, services, the
mux), beside the core's ControllerConfig in the same config/follower_controller.yaml; read
with follower_nav.ros_params.read_dataclass, every one required as ControllerConfig's are."""
from dataclasses import dataclass

from follower_nav.ros_params import Bounds, NonEmpty, parameter

POSITIVE = Bounds(0.0, low_open=True)


@dataclass(frozen=True)
class FollowerControllerNodeParams:
    rate_hz: float = parameter(20.0, 'Hz', POSITIVE)
    watch_rate_hz: float = parameter(50.0, 'Hz', Bounds(0.0))                 # 0 = no watch between cycles
    people_topic: str = parameter('/target_identifier/people', '-', NonEmpty())
    people_age_from_stamp: bool = parameter(True)
    sensors_age_from_stamp: bool = parameter(True)
    odom_topic: str = parameter('/odom', '-', NonEmpty())
    scan_topic: str = parameter('/scan', '-', NonEmpty())
    cmd_vel_topic: str = parameter('/cmd_vel', '-', NonEmpty())
    base_owner_topic: str = parameter('', '-')                  # '' = no mux
    mux_input: str = parameter('follower', '-', NonEmpty())
    map_frame: str = parameter('map', '-', NonEmpty())
    base_frame: str = parameter('base_link', '-', NonEmpty())
    tf_timeout_s: float = parameter(0.05, 's', POSITIVE)
    tf_max_age_s: float = parameter(1.0, 's', POSITIVE)
    predict_service: str = parameter('/trajectory_predictor/predict', '-')    # '' = not used
    predict_goal_topic: str = parameter('/trajectory_predictor/goal', '-')    # '' = not used
    service_timeout_s: float = parameter(0.2, 's', POSITIVE)
    move_base_action: str = parameter('move_base', '-', NonEmpty())
