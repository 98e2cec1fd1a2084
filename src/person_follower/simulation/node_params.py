"""Parameters of nodes/simulator, as a typed dataclass read by follower_nav.ros_params.

The units and ranges below are the ones config/simulator.yaml documents (a unit test
compares them); `read_dataclass(SimulatorParams, rospy.get_param)` checks each against
its rule and raises ros_params.ParamError naming the parameter.
"""
from dataclasses import dataclass

from follower_nav.ros_params import Bounds, OneOf, parameter
from person_follower.simulation.people import PATIENCE_MODES
from person_follower.simulation.sensor_schedule import period_ticks
from person_follower.simulation.world import PERSON_MODELS

POSITIVE = Bounds(0.0, low_open=True)
NON_NEGATIVE = Bounds(0.0)
NOISE_FRACTION = Bounds(0.0, 0.5)
# The base's limits the parameters can override (robot_<key>; 0 keeps the scenario's).
BASE_LIMITS = ('max_linear_mps', 'max_angular_radps', 'max_linear_accel_mps2', 'max_angular_accel_radps2')


@dataclass
class SimulatorParams:
    scenario: str = parameter('', doc_range='path')
    speed_factor: float = parameter(1.0, '-', POSITIVE)
    physics_rate_hz: float = parameter(50.0, 'Hz', Bounds(10.0, 1000.0))
    camera_rate_hz: float = parameter(25.0, 'Hz', Bounds(0.0, 60.0))
    scan_rate_hz: float = parameter(10.0, 'Hz', Bounds(0.0, 40.0))
    odom_rate_hz: float = parameter(50.0, 'Hz', Bounds(0.0, 200.0, low_open=True))
    publish_map_to_odom: bool = parameter(True)
    cmd_vel_timeout_s: float = parameter(0.5, 's', POSITIVE)
    odom_noise_translation: float = parameter(0.0, '-', NOISE_FRACTION)
    odom_noise_rotation: float = parameter(0.0, '-', NOISE_FRACTION)
    scan_beams: int = parameter(360, '-', Bounds(8, 4096))
    scan_range_min_m: float = parameter(0.15, 'm', POSITIVE)
    scan_range_max_m: float = parameter(8.0, 'm', doc_range='> scan_range_min_m')
    scan_noise_std_m: float = parameter(0.01, 'm', NON_NEGATIVE)
    depth_noise_std_m: float = parameter(0.0, 'm', NON_NEGATIVE)
    depth_encoding: str = parameter('32FC1', '-', OneOf(('32FC1', '16UC1')))
    camera_hfov_deg: float = parameter(60.0, 'deg', Bounds(10.0, 170.0, low_open=True))
    camera_height_m: float = parameter(1.47, 'm', POSITIVE)
    seed: int = parameter(0, '-', Bounds(0))
    patience: str = parameter('waits', '-', OneOf(PATIENCE_MODES))
    walker_speed_mps: float = parameter(0.0, 'm/s', Bounds(0.0, 3.0))
    robot_max_linear_mps: float = parameter(0.0, 'm/s', NON_NEGATIVE)
    robot_max_angular_radps: float = parameter(0.0, 'rad/s', NON_NEGATIVE)
    robot_max_linear_accel_mps2: float = parameter(0.0, 'm/s^2', NON_NEGATIVE)
    robot_max_angular_accel_radps2: float = parameter(0.0, 'rad/s^2', NON_NEGATIVE)
    person_model: str = parameter('sprites', '-', OneOf(PERSON_MODELS))
    follower_state_topic: str = parameter('', '-', doc_range='topic')

    def validate(self):
        if not self.scenario:
            raise ValueError('scenario must name a scenario YAML file')
        if not self.scan_range_max_m > self.scan_range_min_m:
            raise ValueError('scan_range_max_m = %g must exceed scan_range_min_m = %g'
                             % (self.scan_range_max_m, self.scan_range_min_m))
        for name in ('camera_rate_hz', 'scan_rate_hz', 'odom_rate_hz'):
            period_ticks(self.physics_rate_hz, getattr(self, name), name)

    def base_limits(self):
        """{limit: value} of the base's limits set here (> 0), to override the scenario's robot."""
        return {key: float(getattr(self, 'robot_' + key)) for key in BASE_LIMITS
                if getattr(self, 'robot_' + key) > 0}
