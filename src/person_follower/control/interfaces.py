"""The data the follower controller takes in and gives out (no ROS).

Everything is in SI units and REP 103 conventions: positions in the map frame (m),
angles in radians, positive yaw and positive angular velocity counter-clockwise (left).
Every input carries the time it was measured (`stamp_s`, on the same clock as the
`now_s` given to `FollowerController.update`), so that the controller can tell a
fresh input from a stale one.
"""
import enum
from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Tuple

import numpy as np

Point2D = Tuple[float, float]


class State(enum.IntEnum):
    """States of Figure 7 (values equal to person_follower/FollowerState's constants)."""
    INIT = 0
    TRACKING = 1
    LOP = 2         # going to the last observed position (eq. 10)
    LPP = 3         # navigating to the last predicted position or a goal hypothesis
    SEARCHING = 4   # rotating / randomly searching
    STOPPED = 5     # search timed out or inputs failed: zero velocity


RECOVERY_STATES = (State.LOP, State.LPP, State.SEARCHING)


@dataclass(frozen=True)
class RobotPose:
    """Robot pose in the map; `stamp_s` is when odometry last produced it; its measured
    velocity (odometry's twist), which matters while navigation drives; `localized_s`, when
    the source of map -> odom (the localizer, or the simulator) last published it, by arrival
    (None: not watched). A localizer post-dates map -> odom (amcl's transform_tolerance), so
    the transform's own stamp stays fresh for that long after the localizer died."""
    stamp_s: float
    x_m: float
    y_m: float
    yaw_rad: float
    v_mps: float = 0.0
    w_radps: float = 0.0
    localized_s: Optional[float] = None

    @property
    def xy(self) -> Point2D:
        return (self.x_m, self.y_m)


@dataclass(frozen=True)
class TargetObservation:
    """The identified target in one camera frame.

    `center_u_px` and `box_area_px` are c_u and a of eq. 9; `position_xy` is the
    target's ground point in the map, None when the box had no valid depth.
    """
    center_u_px: float
    box_area_px: float
    position_xy: Optional[Point2D] = None
    distance_m: float = float('nan')


@dataclass(frozen=True)
class PeopleFrame:
    """One PersonArray: its stamp, the image size and the target if it was seen.

    A frame without the target (`target=None`) still proves the camera pipeline is
    alive; no frame at all (None given to update) or an old one trips the watchdog.
    `people` are everyone located in the frame, target included: (track id, x, y) in the
    map, for predicting who may walk into the robot's way.
    """
    stamp_s: float
    target: Optional[TargetObservation]
    image_width_px: int = 640
    image_height_px: int = 480
    people: Tuple[Tuple[int, float, float], ...] = ()


@dataclass(frozen=True)
class Prediction:
    """A trajectory prediction (what PredictTrajectory returns), or why there is none.

    `goal_xy` is the LPP when it lies in known free space, otherwise the secondary
    goal; `hypotheses_xy` are the map-aware predictor's ranked goal hypotheses (best
    first), empty for the paper's models. The belief predictor's goal is a viewpoint:
    `goal_yaw_rad` is where to look from it (None: any heading), and
    `near_last_seen_probability` how likely the target is still near the last observed
    position when the robot gets there.
    """
    stamp_s: float
    success: bool
    reason: str = ''
    goal_xy: Optional[Point2D] = None
    lpp_xy: Optional[Point2D] = None
    goal_is_secondary: bool = False
    confidence: float = 0.0
    path_xy: Tuple[Point2D, ...] = ()
    hypotheses_xy: Tuple[Point2D, ...] = ()
    goal_yaw_rad: Optional[float] = None
    near_last_seen_probability: float = 0.0
    unanswered: bool = False     # a failure because the predictor did not answer (slow, away), not a verdict

    @staticmethod
    def failure(stamp_s: float, reason: str, unanswered: bool = False) -> 'Prediction':
        return Prediction(stamp_s=stamp_s, success=False, reason=reason, unanswered=unanswered)

    def ranked_goals(self) -> Tuple[Point2D, ...]:
        """Goal hypotheses best first; the single goal when there are none."""
        if self.hypotheses_xy:
            return tuple(self.hypotheses_xy)
        return (self.goal_xy,) if self.goal_xy is not None else ()


class NavStatus(enum.Enum):
    """Status of the goal last sent to navigation (move_base's action, simplified)."""
    IDLE = 'idle'             # no goal sent, or it was cancelled
    ACTIVE = 'active'         # PENDING or ACTIVE
    SUCCEEDED = 'succeeded'
    FAILED = 'failed'         # ABORTED, REJECTED, LOST, or no action server


@dataclass(frozen=True)
class NavFeedback:
    """Navigation's answer about goal `goal_id` (ignored when it is not the current goal)."""
    status: NavStatus = NavStatus.IDLE
    goal_id: int = -1
    reason: str = ''


@dataclass(frozen=True)
class NavGoal:
    """A goal for follower_nav's move_base action, in the map frame."""
    goal_id: int
    x_m: float
    y_m: float
    yaw_rad: float

    @property
    def xy(self) -> Point2D:
        return (self.x_m, self.y_m)


@dataclass(frozen=True)
class Scan:
    """A planar laser scan in the robot frame (laser at `origin_x_m` ahead of base_link).

    `ranges_m` may hold inf/NaN/out-of-range values: they are ignored.
    """
    stamp_s: float
    ranges_m: Sequence[float]
    angle_min_rad: float
    angle_increment_rad: float
    range_min_m: float = 0.05
    range_max_m: float = 30.0
    origin_x_m: float = 0.0
    _points: Optional[np.ndarray] = field(default=None, init=False, repr=False, compare=False)

    def points_xy(self) -> np.ndarray:
        """Valid returns as an (N, 2) array in base_link (x forward, y left); read-only, computed at
        the first call (a control cycle asks for them several times: the safety layer, the map's
        explanation, navigation's pause), so the ranges must not change after it."""
        if self._points is None:
            ranges = np.asarray(self.ranges_m, dtype=float)
            angles = self.angle_min_rad + self.angle_increment_rad * np.arange(ranges.size)
            valid = np.isfinite(ranges) & (ranges >= self.range_min_m) & (ranges <= self.range_max_m)
            r, a = ranges[valid], angles[valid]
            points = np.column_stack((r * np.cos(a) + self.origin_x_m, r * np.sin(a)))
            points.setflags(write=False)
            object.__setattr__(self, '_points', points)
        return self._points


@dataclass(frozen=True)
class Transition:
    """One change of state, with why it happened."""
    stamp_s: float
    previous: State
    current: State
    reason: str

    def __str__(self) -> str:
        return '%.2f s %s -> %s: %s' % (self.stamp_s, self.previous.name, self.current.name, self.reason)


@dataclass
class ControlOutput:
    """What the controller wants done after one update.

    - `cmd_v_mps`, `cmd_w_radps`: the safe velocity command; publish it when
      `publish_cmd` is true. It is false while navigation drives the robot (LPP, or LOP
      handed to navigation: move_base publishes /cmd_vel then) and while the follower is
      idle (INIT; STOPPED after `stop_hold_s` of zero velocity), leaving the base to others;
      except that an input aging while navigation drives makes the controller brake over
      navigation (its own last command, which the base keeps within `handover_hold_s` of the
      hand-over, or navigation's motion as odometry measures it).
    - `cancel_nav`: cancel the current navigation goal now (before sending `nav_goal`).
    - `nav_goal`: a new goal to send to navigation now (None: keep the current one);
      it pre-empts the previous goal.
    - `state`, `previous_state`, `reason`: the state and the last transition's reason;
      `transitions`: the transitions made during this update (usually none).
    - `note`: what limited the command this cycle (watchdog, obstacle stop, ...), '' if nothing.
    """
    cmd_v_mps: float
    cmd_w_radps: float
    publish_cmd: bool
    state: State
    previous_state: State
    reason: str
    nav_goal: Optional[NavGoal] = None
    cancel_nav: bool = False
    transitions: List[Transition] = field(default_factory=list)
    note: str = ''
    target_visible: bool = False
    last_observed_xy: Optional[Point2D] = None
    last_predicted_xy: Optional[Point2D] = None
    goal_xy: Optional[Point2D] = None
    time_lost_s: float = 0.0
    time_in_state_s: float = 0.0
    strategy: str = ''
