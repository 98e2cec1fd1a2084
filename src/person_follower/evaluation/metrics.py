"""Episode records: what the stack decided and what really happened, without ROS.

An ``EpisodeRecord`` is filled while an episode runs, by the lockstep harness
(evaluation/closed_loop.py) or from ROS topics (nodes/episode_recorder, the
rostests). It keeps the two sides apart:

- the stack's outputs: the identifier's choice in each camera frame (``choices``),
  the controller's state changes (``transitions``), the navigation goals it sent
  (``goals``) and the predictions;
- the simulator's truth: the robot's and the target's true positions (``samples``),
  the labelled boxes of the people visible in each camera frame (``truth_frames``)
  and the collisions.

The one judge (evaluation/judge.py) turns a record into the measures; the helpers
here only measure distances along the recorded paths.
"""
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

RECOVERY_STATE_NAMES = ('LOP', 'LPP', 'SEARCHING')
LOSS_STATE_NAMES = RECOVERY_STATE_NAMES + ('STOPPED',)
Box = Tuple[int, int, int, int]          # (u_min, v_min, u_max, v_max), inclusive pixels


@dataclass
class Sample:
    """Truth at one instant: the robot's and the target's true positions in the map."""
    time_s: float
    robot_xy: Tuple[float, float]
    target_xy: Optional[Tuple[float, float]]


@dataclass
class Choice:
    """The identifier's answer for one camera frame: the box and map position of the person
    it reported as the target (both None when it reported nobody)."""
    time_s: float
    box: Optional[Box] = None
    position_xy: Optional[Tuple[float, float]] = None

    @property
    def identified(self):
        return self.box is not None or self.position_xy is not None


@dataclass(frozen=True)
class LabelledBox:
    """Truth: a visible person's box in one camera frame, with who it is."""
    person_id: str
    is_target: bool
    box: Box
    visible_fraction: float = 1.0


@dataclass
class StateChange:
    time_s: float
    previous: str
    current: str
    reason: str


@dataclass
class GoalSent:
    """A navigation goal the controller sent, in the state it was in and with its reason."""
    time_s: float
    xy: Tuple[float, float]
    state: str
    reason: str


def time_key(time_s):
    """The key of a frame's stamp in ``truth_frames`` (stamps are matched to the microsecond)."""
    return int(round(float(time_s) * 1e6))


@dataclass
class EpisodeRecord:
    scenario: str
    strategy: str = ''
    model: str = ''
    seed: int = 0
    patience: str = ''
    samples: List[Sample] = field(default_factory=list)
    choices: List[Choice] = field(default_factory=list)
    truth_frames: Dict[int, List[LabelledBox]] = field(default_factory=dict)   # time_key -> boxes
    transitions: List[StateChange] = field(default_factory=list)
    goals: List[GoalSent] = field(default_factory=list)
    predictions: list = field(default_factory=list)   # (time_s, [(x, y), ...] path, goal_xy)
    pose_estimates: list = field(default_factory=list)   # (time_s, x, y): the localizer's map -> base_link
    collisions: int = 0
    collisions_moving: Optional[int] = None      # the robot moving into something (None: not known)
    collisions_standing: Optional[int] = None    # someone walking into the standing robot
    min_person_clearance_moving_m: Optional[float] = None   # closest to a person while moving
    success_center: Optional[Tuple[float, float]] = None
    success_radius_m: float = 0.0
    target_final_xy: Optional[Tuple[float, float]] = None
    horizon_s: Optional[float] = None   # unrecovered losses are censored here (None: the last sample)
    wall_time_s: float = 0.0

    def add_sample(self, time_s, robot_xy, target_xy):
        self.samples.append(Sample(float(time_s), tuple(robot_xy), None if target_xy is None else tuple(target_xy)))

    def add_choice(self, time_s, box=None, position_xy=None):
        self.choices.append(Choice(float(time_s), None if box is None else tuple(int(v) for v in box),
                                   None if position_xy is None else (float(position_xy[0]), float(position_xy[1]))))

    def add_truth_frame(self, time_s, boxes):
        self.truth_frames[time_key(time_s)] = list(boxes)

    def add_transition(self, time_s, previous, current, reason):
        self.transitions.append(StateChange(float(time_s), str(previous), str(current), str(reason)))

    def add_goal(self, time_s, xy, state, reason):
        self.goals.append(GoalSent(float(time_s), (float(xy[0]), float(xy[1])), str(state), str(reason)))

    def add_pose_estimate(self, time_s, pose):
        self.pose_estimates.append((float(time_s), float(pose[0]), float(pose[1])))

    def truth_at(self, time_s):
        """The labelled boxes of the frame stamped ``time_s``, or None when the truth has none."""
        return self.truth_frames.get(time_key(time_s))


def path_length(points):
    return sum(math.dist(a, b) for a, b in zip(points, points[1:]))


def distance_travelled_until(samples, time_s):
    """The robot's travelled distance (TDR of the paper) from the start to ``time_s``."""
    return path_length([s.robot_xy for s in samples if s.time_s <= time_s])


def sample_at(samples, time_s):
    """The sample nearest in time to ``time_s`` (samples sorted by time), or None."""
    if not samples:
        return None
    lo, hi = 0, len(samples) - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if samples[mid].time_s < time_s:
            lo = mid + 1
        else:
            hi = mid
    if lo > 0 and abs(samples[lo - 1].time_s - time_s) <= abs(samples[lo].time_s - time_s):
        return samples[lo - 1]
    return samples[lo]
