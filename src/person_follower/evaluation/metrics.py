"""Episode records and the paper's performance measures (Tables 1 and 2), without ROS.

An ``EpisodeRecord`` is filled while an episode runs — by the lockstep pipeline or by
the ROS demo recorder — and ``compute_metrics`` turns it into the measures of the
paper's Table 1: success, travel distances and time, frames and tracking rate, and
per loss of the target the times, the robot's travel distance (TDR) when losing and
when recovering, the recovery distance and velocity, and the recovery states passed.
"""
import math
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

RECOVERY_STATE_NAMES = ('LOP', 'LPP', 'SEARCHING')


@dataclass
class Sample:
    time_s: float
    robot_xy: Tuple[float, float]
    target_xy: Optional[Tuple[float, float]]


@dataclass
class Frame:
    """One processed camera frame: was the target identified, and was it really the target."""
    time_s: float
    target_identified: bool
    correct: bool = True            # the identified person is the true target (ground truth)


@dataclass
class StateChange:
    time_s: float
    previous: str
    current: str
    reason: str


@dataclass
class EpisodeRecord:
    scenario: str
    strategy: str = ''
    model: str = ''
    seed: int = 0
    samples: List[Sample] = field(default_factory=list)
    frames: List[Frame] = field(default_factory=list)
    transitions: List[StateChange] = field(default_factory=list)
    predictions: list = field(default_factory=list)   # (time_s, [(x, y), ...] path, goal_xy) at each loss
    collisions: int = 0
    success_center: Optional[Tuple[float, float]] = None
    success_radius_m: float = 0.0
    target_final_xy: Optional[Tuple[float, float]] = None
    wall_time_s: float = 0.0

    def add_sample(self, time_s, robot_xy, target_xy):
        self.samples.append(Sample(float(time_s), tuple(robot_xy), None if target_xy is None else tuple(target_xy)))

    def add_transition(self, time_s, previous, current, reason):
        self.transitions.append(StateChange(float(time_s), str(previous), str(current), str(reason)))


def _path_length(points):
    return sum(math.dist(a, b) for a, b in zip(points, points[1:]))


def _distance_travelled_until(samples, time_s):
    """Robot's travelled distance (TDR) from the start to time_s."""
    points = [s.robot_xy for s in samples if s.time_s <= time_s]
    return _path_length(points)


def success_time(record):
    """First time the robot is in the destination region while the target is there too
    and the controller is TRACKING; None when it never happens."""
    if record.success_center is None:
        return None
    state = 'INIT'
    changes = iter(record.transitions)
    change = next(changes, None)
    for sample in record.samples:
        while change is not None and change.time_s <= sample.time_s:
            state = change.current
            change = next(changes, None)
        if sample.target_xy is None:
            continue
        robot_in = math.dist(sample.robot_xy, record.success_center) <= record.success_radius_m
        target_in = math.dist(sample.target_xy, record.success_center) <= record.success_radius_m + 0.5
        if robot_in and target_in and state == 'TRACKING':
            return sample.time_s
    return None


def recoveries(record):
    """One entry per loss: from leaving TRACKING for a recovery state to re-entering TRACKING."""
    result = []
    current = None
    for change in record.transitions:
        if change.previous == 'TRACKING' and change.current in RECOVERY_STATE_NAMES + ('STOPPED',):
            current = {'lost_at_s': change.time_s, 'states': [change.current], 'reasons': [change.reason]}
            result.append(current)
        elif current is not None and 'recovered_at_s' not in current:
            if change.current == 'TRACKING':
                current['recovered_at_s'] = change.time_s
            else:
                current['states'].append(change.current)
                current['reasons'].append(change.reason)
    for loss in result:
        loss['tdr_lost_m'] = _distance_travelled_until(record.samples, loss['lost_at_s'])
        if 'recovered_at_s' in loss:
            loss['recovery_time_s'] = loss['recovered_at_s'] - loss['lost_at_s']
            loss['tdr_recovered_m'] = _distance_travelled_until(record.samples, loss['recovered_at_s'])
            loss['recovery_distance_m'] = loss['tdr_recovered_m'] - loss['tdr_lost_m']
            loss['recovery_velocity_mps'] = (loss['recovery_distance_m'] / loss['recovery_time_s']
                                             if loss['recovery_time_s'] > 0 else 0.0)
            loss['recovered'] = True
        else:
            loss.update(recovered_at_s=None, recovery_time_s=None, tdr_recovered_m=None,
                        recovery_distance_m=None, recovery_velocity_mps=None, recovered=False)
    return result


def compute_metrics(record):
    """The measures of the paper's Table 1 for one episode, as a JSON-ready dict."""
    end_s = success_time(record)
    success = end_s is not None
    if end_s is None:
        end_s = record.samples[-1].time_s if record.samples else 0.0
    start_s = record.samples[0].time_s if record.samples else 0.0
    robot_points = [s.robot_xy for s in record.samples if s.time_s <= end_s]
    target_points = [s.target_xy for s in record.samples if s.time_s <= end_s and s.target_xy is not None]
    travel_time_s = end_s - start_s
    robot_distance_m = _path_length(robot_points)
    frames = [f for f in record.frames if f.time_s <= end_s]
    tracked = [f for f in frames if f.target_identified and f.correct]
    wrong = [f for f in frames if f.target_identified and not f.correct]
    losses = recoveries(record)
    return {
        'scenario': record.scenario,
        'strategy': record.strategy,
        'model': record.model,
        'seed': record.seed,
        'success': bool(success),      # the paper's criterion: followed the target to the destination
        'collisions': int(record.collisions),
        'target_distance_m': _path_length(target_points),
        'robot_distance_m': robot_distance_m,
        'travel_time_s': travel_time_s,
        'average_velocity_mps': robot_distance_m / travel_time_s if travel_time_s > 0 else 0.0,
        'frames': len(frames),
        'tracked_frames': len(tracked),
        'wrong_target_frames': len(wrong),
        'tracking_rate': len(tracked) / len(frames) if frames else 0.0,
        'fps': len(frames) / travel_time_s if travel_time_s > 0 else 0.0,
        'recoveries': [loss for loss in losses if loss['lost_at_s'] <= end_s],
        'transitions': [{'time_s': c.time_s, 'from': c.previous, 'to': c.current, 'reason': c.reason}
                        for c in record.transitions if c.time_s <= end_s],
        'wall_time_s': record.wall_time_s,
    }
