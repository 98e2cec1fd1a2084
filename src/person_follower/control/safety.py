"""The safety layer between the control laws and /cmd_vel.

Order in `SafetyLayer.filter` (the watchdog is applied before, by the controller):
obstacle slow-down/stop from the scan with a turn away from the nearest obstacle ahead,
the people predicted round the robot (crossing.yield_scale, then the approach limit for walkers
who may turn at it, crossing.approach_speed_limit),
clamp to the robot's limits (scaled down while the inputs age, `Watchdog.speed_scale`),
then acceleration smoothing.
Scan points the static map does not explain (`MapExplainer`: an unknown obstacle, maybe a person
standing outside the camera's view) are kept `unmapped_clearance_m` away on the arc, the map's
walls and door frames only `clearance_margin_m`.
While following (a target position given), a forward arc that an unknown obstacle or a standing
person limits is first steered round (`SafetyLayer.steer`): the turn within `steer_max_radps` of
the law's that allows the most speed and keeps the target in the camera's view, instead of a
stop and a turn away that loses a fast walker.
Someone at arm's length all round (an unknown scan return within arm_length_m of the
footprint, or a predicted person within it, beside or behind as much as ahead) stops any
translation, away from them too (`arm_length_clearance`): the robot stands while they pass.
Stops (watchdog, obstacle inside the stop distance) bypass the smoothing: a stop must
not wait for a deceleration ramp. Turning in place is never blocked: the footprint is round
(robot_half_width_m, as the simulator's base), so a turn on the spot sweeps nothing new.
"""
import math
from dataclasses import dataclass
from typing import Dict, Optional, Tuple

import numpy as np
from scipy import ndimage

from person_follower.control.crossing import WALKING_MPS, approach_speed_limit, yield_scale
from person_follower.control.interfaces import Scan


@dataclass(frozen=True)
class SafetyLimits:
    max_linear_mps: float = 0.6
    max_reverse_mps: float = 0.3
    max_angular_radps: float = 1.0
    max_linear_accel_mps2: float = 0.8
    max_linear_decel_mps2: float = 1.5
    max_angular_accel_radps2: float = 2.0
    stop_distance_m: float = 0.45
    slow_distance_m: float = 1.0
    robot_half_width_m: float = 0.25
    avoid_turn_radps: float = 0.5
    clearance_margin_m: float = 0.05
    person_clearance_m: float = 0.3
    crossing_horizon_s: float = 2.0
    unmapped_clearance_m: float = 0.25
    steer_max_radps: float = 0.6
    steer_lookahead_s: float = 1.0
    view_half_angle_rad: float = 0.45
    approach_limit: bool = True
    arm_length_m: float = 0.2


# SafetyLayer.steer's candidates are this far apart (rad/s); speeds that differ by less than a
# step (m/s) count as equal.
STEER_STEP_RADPS = 0.1
STEER_SPEED_STEP_MPS = 0.05
# A predicted person this much farther than their radius from the target's last observed
# position is someone else (m): the target itself is never steered round.
TARGET_MATCH_M = 0.3


class MapExplainer:
    """Which scan points the static map explains: a return within `match_distance_m` of an
    occupied map cell is the map's wall (or door frame); any other one (free or unknown cell,
    off the map) is an obstacle the map does not know, which may be a person.

    `match_distance_m` must exceed the localisation error, or a wall seen from a pose that is
    off by more would count as unknown and get the larger clearance (a door would narrow).
    Plain numpy/scipy on any map with `occupied_mask()`, `resolution` and `world_to_cell()`
    (follower_nav.map_io.OccupancyMap)."""

    def __init__(self, occupancy_map, match_distance_m: float):
        self.map = occupancy_map
        self.match_distance_m = float(match_distance_m)
        occupied = np.asarray(occupancy_map.occupied_mask(), dtype=bool)
        # Distance (m) from each cell centre to the nearest occupied cell centre.
        self.wall_distance_m = (ndimage.distance_transform_edt(~occupied) * occupancy_map.resolution
                                if occupied.any() else np.full(occupied.shape, math.inf))

    def unmapped(self, points_xy: np.ndarray, pose: Tuple[float, float, float]) -> np.ndarray:
        """Boolean mask over `points_xy` (N x 2, robot frame) of the points the map does not
        explain, for the robot at `pose` (x, y, yaw) in the map."""
        points_xy = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        world = np.column_stack((x + c * points_xy[:, 0] - s * points_xy[:, 1],
                                 y + s * points_xy[:, 0] + c * points_xy[:, 1]))
        cells = self.map.world_to_cell(world)
        height, width = self.wall_distance_m.shape
        inside = (cells[:, 0] >= 0) & (cells[:, 0] < width) & (cells[:, 1] >= 0) & (cells[:, 1] < height)
        distance_m = np.full(len(points_xy), math.inf)
        distance_m[inside] = self.wall_distance_m[cells[inside, 1], cells[inside, 0]]
        return distance_m > self.match_distance_m


def nearest_front_lateral_m(scan: Optional[Scan]) -> float:
    """Lateral offset y of the nearest scan point in front of the robot (x > 0); 0 if none."""
    return nearest_front_lateral_xy(scan.points_xy() if scan is not None else np.zeros((0, 2)))


def nearest_front_lateral_xy(points: np.ndarray) -> float:
    """nearest_front_lateral_m for robot-frame points (N x 2)."""
    front = points[points[:, 0] > 0.0]
    if not front.size:
        return 0.0
    return float(front[int(np.argmin(np.hypot(front[:, 0], front[:, 1]))), 1])


def arc_blocked(points_xy: np.ndarray, v_mps: float, w_radps: float, radius_m: float, travel_m: float,
                samples: int = 8) -> bool:
    """True when driving (v, w) for `travel_m` brings the round robot (radius_m) closer than
    radius_m to a scan point it is approaching; moving away from a touching point is allowed."""
    if travel_m <= 0.0:
        return False
    return arc_free_m(points_xy, v_mps, w_radps, radius_m, travel_m, travel_m / samples) < travel_m


def arc_free_m(points_xy: np.ndarray, v_mps: float, w_radps: float, radius_m: float, travel_m: float,
               step_m: float = 0.05) -> float:
    """How far (m, along the arc) the round robot (radius_m) can drive (v, w) before it comes
    closer than radius_m to a scan point it is approaching; travel_m when nothing is in the way
    within travel_m. Moving away from a touching point is allowed."""
    if points_xy.size == 0 or v_mps == 0.0 or travel_m <= 0.0:
        return travel_m
    s = np.linspace(0.0, travel_m, max(1, int(math.ceil(travel_m / step_m - 1e-9))) + 1)
    t = s / abs(v_mps)
    if abs(w_radps * t[-1]) < 1e-6:
        centres = np.column_stack((v_mps * t, np.zeros_like(t)))
    else:
        r = v_mps / w_radps
        centres = np.column_stack((r * np.sin(w_radps * t), r * (1.0 - np.cos(w_radps * t))))
    distances = np.linalg.norm(points_xy[None, :, :] - centres[:, None, :], axis=2)
    closer = distances[1:] < distances[0] - 1e-4
    blocked = np.any((distances[1:] < radius_m) & closer, axis=1)
    # The last sample before the first blocked one.
    return float(s[int(np.argmax(blocked))]) if blocked.any() else travel_m


def nearest_ahead(scan: Optional[Scan], half_width_m: float) -> Tuple[float, float]:
    """(distance ahead, lateral offset y) of the nearest return in the front corridor."""
    if scan is None:
        return math.inf, 0.0
    return nearest_ahead_xy(scan.points_xy(), half_width_m)


def nearest_ahead_xy(points: np.ndarray, half_width_m: float) -> Tuple[float, float]:
    """nearest_ahead for robot-frame points (N x 2)."""
    ahead = points[(np.abs(points[:, 1]) <= half_width_m) & (points[:, 0] > 0.0)]
    if not ahead.size:
        return math.inf, 0.0
    nearest = int(np.argmin(ahead[:, 0]))
    return float(ahead[nearest, 0]), float(ahead[nearest, 1])


def clearances_m(scan: Optional[Scan], half_width_m: float) -> Tuple[float, float]:
    """(front, rear) free distance along the robot's swept corridor of width 2*half_width."""
    if scan is None:
        return math.inf, math.inf
    points = scan.points_xy()
    in_corridor = points[np.abs(points[:, 1]) <= half_width_m]
    ahead = in_corridor[in_corridor[:, 0] > 0.0, 0]
    behind = -in_corridor[in_corridor[:, 0] < 0.0, 0]
    return (float(ahead.min()) if ahead.size else math.inf,
            float(behind.min()) if behind.size else math.inf)


def arm_length_clearance(points_xy: np.ndarray, unknown: np.ndarray, people: Optional[np.ndarray],
                         radius_m: float) -> Tuple[float, float, float]:
    """(clearance m, x, y) of the nearest possible person all round the round robot (radius_m):
    an unknown scan return (`unknown`, a mask over points_xy: what the map does not explain, a
    person maybe, standing or outside the camera's view) at its distance - radius_m, or a
    predicted person (`people`, rows x, y, vx, vy, radius as in SafetyLayer.filter) at the
    distance between the two circles; (inf, 0, 0) when there is none."""
    best = (math.inf, 0.0, 0.0)
    if len(points_xy) and np.any(unknown):
        near = points_xy[unknown]
        d = np.hypot(near[:, 0], near[:, 1]) - radius_m
        i = int(np.argmin(d))
        best = (float(d[i]), float(near[i, 0]), float(near[i, 1]))
    if people is not None and len(people):
        d = np.hypot(people[:, 0], people[:, 1]) - people[:, 4] - radius_m
        i = int(np.argmin(d))
        if d[i] < best[0]:
            best = (float(d[i]), float(people[i, 0]), float(people[i, 1]))
    return best


def target_in_view(target_xy: Tuple[float, float], v_mps: float, w_radps: float, lookahead_s: float,
                   half_angle_rad: float) -> bool:
    """True when the target at `target_xy` (robot frame, taken as standing) is within half_angle_rad
    of the robot's heading after driving the arc (v, w) for lookahead_s."""
    t = lookahead_s
    if abs(w_radps * t) < 1e-9:
        x, y, heading = v_mps * t, 0.0, 0.0
    else:
        r = v_mps / w_radps
        x, y, heading = r * math.sin(w_radps * t), r * (1.0 - math.cos(w_radps * t)), w_radps * t
    bearing = math.atan2(target_xy[1] - y, target_xy[0] - x) - heading
    return abs(math.atan2(math.sin(bearing), math.cos(bearing))) <= half_angle_rad


def clamp(value: float, low: float, high: float) -> float:
    return min(max(value, low), high)


def obstacle_speed_limit_mps(clearance_m: float, limits: SafetyLimits) -> float:
    """Largest speed allowed towards an obstacle `clearance_m` away: 0 inside the stop
    distance, rising linearly to the maximum at the slow-down distance."""
    if clearance_m <= limits.stop_distance_m:
        return 0.0
    if clearance_m >= limits.slow_distance_m:
        return limits.max_linear_mps
    span_m = limits.slow_distance_m - limits.stop_distance_m
    return limits.max_linear_mps * (clearance_m - limits.stop_distance_m) / span_m


def line_blocked(scan: Optional[Scan], goal_xy: Tuple[float, float], radius_m: float,
                 ignored: Optional[np.ndarray] = None) -> bool:
    """True when a scan point lies in the straight corridor (half width radius_m) from the
    robot to `goal_xy` (robot frame): eq. 10's straight drive there would touch it. `ignored`
    (a boolean mask over scan.points_xy(); None: none) marks returns that do not count."""
    length_m = math.hypot(goal_xy[0], goal_xy[1])
    if scan is None or length_m < 1e-6:
        return False
    ux, uy = goal_xy[0] / length_m, goal_xy[1] / length_m
    points = scan.points_xy()
    along = points[:, 0] * ux + points[:, 1] * uy
    across = np.abs(points[:, 0] * uy - points[:, 1] * ux)
    on_line = (along > 0.0) & (along < length_m) & (across < radius_m)
    if ignored is not None and len(ignored) == len(points):
        on_line &= ~np.asarray(ignored, dtype=bool)
    return bool(np.any(on_line))


def percentile_75(values) -> float:
    """np.percentile(values, 75) (its default, linear method), bit for bit, in plain Python: the
    controller takes it at every cycle and every watch of a 20-value window, where numpy's call
    cost more than the rest of the watchdog's arithmetic (12 % of the node's CPU, session 16)."""
    ordered = sorted(values)
    index = 0.75 * (len(ordered) - 1)
    below = math.floor(index)
    t = index - below
    a, b = ordered[below], ordered[min(below + 1, len(ordered) - 1)]
    diff = b - a
    return float(b - diff * (1.0 - t) if t >= 0.5 else a + diff * t)   # numpy's _lerp


class CyclePeriod:
    """The control loop's period as it runs: the 75th percentile of the last `window` intervals
    between cycles (a timer on sim time alternates 0.04 and 0.06 s for 20 Hz on a 0.02 s clock;
    one late tick under load does not move it, a loop that keeps running slow does). Intervals
    of `max_interval_s` or more are pauses (the node idle, the clock jumping), not the period."""

    def __init__(self, window: int = 20, max_interval_s: float = 1.0):
        self.window, self.max_interval_s = window, max_interval_s
        self.intervals: list = []
        self.last_s: Optional[float] = None
        self.period_s = 0.0

    def reset(self) -> None:
        self.intervals, self.last_s, self.period_s = [], None, 0.0

    def tick(self, now_s: float) -> float:
        """Note a cycle at now_s; the period (s, 0 until a first interval)."""
        if self.last_s is not None and 0.0 < now_s - self.last_s < self.max_interval_s:
            self.intervals = (self.intervals + [now_s - self.last_s])[-self.window:]
            self.period_s = percentile_75(self.intervals)
        self.last_s = now_s
        return self.period_s


class Watchdog:
    """Names the inputs that are missing, too old, or from the future (a stamp ahead of the
    clock: the clock jumped back, e.g. a bag played again).

    A timeout is a budget: from an input's last message (its stamp) to a zero command at the
    base. The command sent now is the base's until the next cycle's command arrives, `lead_s`
    later (one control period plus the command's way to the base), so an input is stale as soon
    as it would be older than its timeout then: age + lead_s > timeout. Judged at the cycle
    itself (age > timeout) the zero would come up to a period and a latency late."""
    FUTURE_TOLERANCE_S = 0.05

    def __init__(self, timeouts_s: Dict[str, float], optional: Tuple[str, ...] = ()):
        self.timeouts_s = dict(timeouts_s)
        self.optional = frozenset(optional)     # judged only when their stamp is given at all

    def stale(self, now_s: float, stamps_s: Dict[str, Optional[float]], lead_s: float = 0.0) -> str:
        """'' when every input is fresh, else e.g. 'people stale (0.23 + 0.08 s > 0.30 s)'."""
        problems = []
        for name, timeout_s in self.timeouts_s.items():
            if name in self.optional and name not in stamps_s:
                continue
            stamp_s = stamps_s.get(name)
            if stamp_s is None or not math.isfinite(stamp_s):
                problems.append('no %s' % name)
            elif now_s - stamp_s + lead_s > timeout_s + 1e-6:   # 1 us: float clock noise is not staleness
                if lead_s > 0.0:
                    problems.append('%s stale (%.2f + %.2f s > %.2f s)' % (name, now_s - stamp_s, lead_s, timeout_s))
                else:
                    problems.append('%s stale (%.2f s > %.2f s)' % (name, now_s - stamp_s, timeout_s))
            elif stamp_s - now_s > self.FUTURE_TOLERANCE_S:
                problems.append('%s from %.2f s in the future' % (name, stamp_s - now_s))
        return ', '.join(problems)

    def speed_scale(self, now_s: float, stamps_s: Dict[str, Optional[float]],
                    slowdown_fraction: float, lead_s: float = 0.0,
                    start_lead_s: Optional[float] = None) -> Tuple[float, str]:
        """(scale in [0, 1], the oldest input's name): 1 while every input, aged by start_lead_s
        more (default lead_s), is younger than slowdown_fraction x its timeout, falling linearly
        to 0 where, aged by lead_s more (as in `stale`), it reaches the timeout, so that the robot
        brakes while an input may be stopping and a late message costs speed, not a stop. With
        the node's watch the stop comes at the watch's lead (lead_s) but braking still begins at
        the control cycle's (start_lead_s): as early as without the watch, for the standing goal."""
        scale, oldest = 1.0, ''
        start_lead_s = lead_s if start_lead_s is None else start_lead_s
        for name, timeout_s in self.timeouts_s.items():
            stamp_s = stamps_s.get(name)
            if stamp_s is None or not math.isfinite(stamp_s) or slowdown_fraction >= 1.0:
                continue
            start_age_s = slowdown_fraction * timeout_s - start_lead_s     # actual ages, s
            end_age_s = timeout_s - lead_s
            if end_age_s <= start_age_s:
                continue
            own = clamp((end_age_s - (now_s - stamp_s)) / (end_age_s - start_age_s), 0.0, 1.0)
            if own < scale:
                scale, oldest = own, name
        return scale, oldest


class SafetyLayer:
    """Clamp, obstacle-limit and smooth velocity commands; remembers the last output."""

    def __init__(self, limits: SafetyLimits):
        self.limits = limits
        self.last_v_mps = 0.0
        self.last_w_radps = 0.0
        self.last_s: Optional[float] = None

    def reset(self) -> None:
        self.last_v_mps = self.last_w_radps = 0.0

    def stop(self, now_s: float) -> Tuple[float, float]:
        self.last_v_mps = self.last_w_radps = 0.0
        self.last_s = now_s
        return 0.0, 0.0

    def filter(self, now_s: float, v_mps: float, w_radps: float,
               scan: Optional[Scan], speed_scale: float = 1.0,
               people: Optional[np.ndarray] = None,
               unmapped: Optional[np.ndarray] = None,
               target_xy: Optional[Tuple[float, float]] = None,
               reaction_s: float = 0.0) -> Tuple[float, float, str]:
        """Safe (v, w) for the raw command, and a note on what limited it ('' if nothing).
        `speed_scale` (0..1) scales the speed and turn-rate limits (aging inputs); `people`
        (N x [x, y, vx, vy, radius] in the robot frame, crossing.to_robot_frame) are kept
        person_clearance_m away over crossing_horizon_s (crossing.yield_scale); `unmapped`
        (a boolean mask over scan.points_xy(), MapExplainer.unmapped) marks the returns kept
        unmapped_clearance_m away on the arc instead of clearance_margin_m (None: none);
        `target_xy` (robot frame, while following; None: not following) lets `steer` turn round
        what limits the arc keeping the target in view; `reaction_s` (the time until the next
        command reaches the base, the watchdog's lead) is the robot's reaction time in the
        approach limit (crossing.approach_speed_limit, when limits.approach_limit)."""
        lim = self.limits
        if not (math.isfinite(v_mps) and math.isfinite(w_radps)):
            v, w = self.stop(now_s)
            return v, w, 'non-finite command'
        dt_s = 0.0 if self.last_s is None else max(0.0, now_s - self.last_s)
        v = clamp(v_mps, -lim.max_reverse_mps * speed_scale, lim.max_linear_mps * speed_scale)
        w = w_radps
        note = ''
        points = scan.points_xy() if scan is not None else np.zeros((0, 2))
        blocker = points     # the returns a forward stop turns away from
        unknown = (np.asarray(unmapped, dtype=bool) if unmapped is not None and len(unmapped) == len(points)
                   else np.zeros(len(points), dtype=bool))
        if v != 0.0:
            # Someone at arm's length, beside or behind as much as ahead: no translation at all,
            # away from them neither (corner_occluder episode 29: the robot, standing, drove off at
            # 0.03-0.15 m/s as a walker passed 0.03 m behind it). Turning in place sweeps nothing.
            close_m, x, y = arm_length_clearance(points, unknown, people, lim.robot_half_width_m)
            if close_m < lim.arm_length_m:
                v = v_mps = 0.0
                note = 'standing: someone %.2f m away at (%.1f, %.1f) m' % (max(close_m, 0.0), x, y)
        if v > 0.0 and lim.avoid_turn_radps > 0.0:
            # Eq. 9/10 steer at the target, not round the door frame it walked past: turn away
            # from the nearest obstacle in the swept corridor, harder the closer it is, so a
            # robot cutting a corner slides past it instead of stopping against it for good.
            # An unknown obstacle counts in a corridor as much wider as its larger clearance.
            ahead_m, lateral_m = nearest_ahead_xy(points[~unknown], lim.robot_half_width_m)
            unknown_ahead_m, unknown_lateral_m = nearest_ahead_xy(
                points[unknown], lim.robot_half_width_m + lim.unmapped_clearance_m - lim.clearance_margin_m)
            if unknown_ahead_m < ahead_m:
                ahead_m, lateral_m = unknown_ahead_m, unknown_lateral_m
            span_m = lim.slow_distance_m - lim.stop_distance_m
            closeness = clamp((lim.slow_distance_m - ahead_m) / span_m, 0.0, 1.0)
            if closeness > 0.0:
                away = -1.0 if lateral_m > 0.0 else 1.0 if lateral_m < 0.0 else math.copysign(1.0, w or 1.0)
                w += away * lim.avoid_turn_radps * closeness
        w = clamp(w, -lim.max_angular_radps * speed_scale, lim.max_angular_radps * speed_scale)
        if v != 0.0:
            front_m, rear_m = clearances_m(scan, lim.robot_half_width_m)
            clearance_m = front_m if v > 0.0 else rear_m
            allowed_mps = obstacle_speed_limit_mps(clearance_m, lim)
            if allowed_mps < abs(v):
                v = math.copysign(allowed_mps, v)
                kind = 'stop' if allowed_mps == 0.0 else 'slow-down'
                note = 'obstacle %s (%.2f m %s)' % (kind, clearance_m, 'ahead' if v_mps > 0 else 'behind')
        if v > 0.0 and scan is not None and target_xy is not None and lim.steer_max_radps > 0.0:
            steered_w = self.steer(points, unknown, v, w, people, target_xy, speed_scale)
            if steered_w is not None:
                note = '; '.join(n for n in (note, 'steering round (w %.2f -> %.2f)' % (w, steered_w)) if n)
                w = steered_w
        if v != 0.0 and scan is not None:
            # The corridor check above is straight; an arc can still clip a door frame beside it
            # (see _arc_speed).
            allowed_mps, what, free_m = self._arc_speed(points, unknown, v, w)
            if allowed_mps == 0.0:
                note = '%s on the arc (v %.2f, w %.2f)' % (what, v_mps, w)
                v = 0.0
                if what == 'unknown obstacle':
                    blocker = points[unknown]     # turn away from the unknown obstacle, not the nearest wall
            elif allowed_mps < abs(v):
                note = '%s slow-down on the arc (%.2f m free, v %.2f, w %.2f)' % (what, free_m, v_mps, w)
                v = math.copysign(allowed_mps, v)
        if v != 0.0 and people is not None and len(people):
            scale, who = yield_scale(v, w, people, lim.robot_half_width_m, lim.person_clearance_m,
                                     lim.crossing_horizon_s, v0_mps=self.last_v_mps,
                                     accel_mps2=lim.max_linear_accel_mps2, decel_mps2=lim.max_linear_decel_mps2)
            if scale < 1.0:
                v *= scale
                x, y = people[who, 0], people[who, 1]
                note = '; '.join(n for n in (note, '%s for a person at (%.1f, %.1f) m' % (
                    'yielding' if scale == 0.0 else 'slowing x%.1f' % scale, x, y)) if n)
                if scale == 0.0:
                    v_mps = 0.0         # standing for someone is not a turn away from an obstacle
        if v > 0.0 and people is not None and len(people) and lim.approach_limit:
            # Constant velocity cannot tell that a walker will turn at the robot: drive no faster
            # than lets the robot stand before one that does (crossing.approach_speed_limit).
            others = np.ones(len(people), dtype=bool)     # the target followed is not one: eq. 9 keeps its distance
            if target_xy is not None:
                others = (np.hypot(people[:, 0] - target_xy[0], people[:, 1] - target_xy[1])
                          > people[:, 4] + TARGET_MATCH_M)
            limit_mps, who = approach_speed_limit(people[others], lim.robot_half_width_m, lim.person_clearance_m,
                                                  lim.max_linear_decel_mps2, reaction_s)
            who = int(np.flatnonzero(others)[who]) if who >= 0 else who
            if limit_mps < v:
                v = limit_mps
                note = '; '.join(n for n in (note, '%s for a walker approaching at (%.1f, %.1f) m' % (
                    'standing' if v == 0.0 else 'slowing to %.2f m/s' % v, people[who, 0], people[who, 1])) if n)
                if v == 0.0:
                    v_mps = 0.0
        if v_mps > 0.0 and v == 0.0 and note and lim.avoid_turn_radps > 0.0:
            # Blocked going forward: turn away from the nearest obstacle in front at no less
            # than avoid_turn_radps, whatever the law asks, or eq. 9 pulling towards a target
            # behind a corner and the avoidance pushing away would balance for ever.
            lateral_m = nearest_front_lateral_xy(blocker)
            away = -1.0 if lateral_m > 0.0 else 1.0
            w = away * max(lim.avoid_turn_radps, abs(w) if w * away > 0.0 else 0.0)
            w = clamp(w, -lim.max_angular_radps, lim.max_angular_radps)
            note += ', turning away'
        if v == 0.0 and note:
            v_out = 0.0  # an obstacle stop is immediate, not ramped
        else:
            v_out = self._ramp(self.last_v_mps, v, lim.max_linear_accel_mps2,
                               lim.max_linear_decel_mps2, dt_s)
        w_out = self._ramp(self.last_w_radps, w, lim.max_angular_accel_radps2,
                           lim.max_angular_accel_radps2, dt_s)
        if speed_scale < 1.0:   # aging inputs brake at once, not at the smoothing's deceleration
            v_out = clamp(v_out, -lim.max_reverse_mps * speed_scale, lim.max_linear_mps * speed_scale)
            w_out = clamp(w_out, -lim.max_angular_radps * speed_scale, lim.max_angular_radps * speed_scale)
        self.last_v_mps, self.last_w_radps, self.last_s = v_out, w_out, now_s
        return v_out, w_out, note

    def steer(self, points: np.ndarray, unknown: np.ndarray, v: float, w: float, people: Optional[np.ndarray],
              target_xy: Tuple[float, float], speed_scale: float = 1.0) -> Optional[float]:
        """The turn rate to drive forward speed v at instead of w when an unknown obstacle or a
        standing person is in the way of the arc (v, w); None to keep w.

        In the way: an unknown obstacle within the arc's look-ahead (v x steer_lookahead_s, kept
        robot_half_width_m + unmapped_clearance_m away), or a speed limit (_speed_on: the arc's,
        then the crossing check's) that an unknown obstacle or a standing person (slower than
        WALKING_MPS: waiting will not clear them) sets. Candidates are w + k STEER_STEP_RADPS
        within steer_max_radps (and the turn-rate limit) that keep the target (`target_xy`, robot
        frame) within view_half_angle_rad of the heading at the end of the look-ahead. The one
        taken allows the most speed (in STEER_SPEED_STEP_MPS), then drives furthest along the
        look-ahead before it comes too close to a wall or an unknown obstacle (in the arc's 0.05 m
        steps), then deviates least from w; w itself wins a tie. Only when every candidate in view
        must stop are those that lose the target tried. Points, unknown and people as in filter."""
        lim = self.limits
        travel_m = v * lim.steer_lookahead_s
        speed0, steerable = self._speed_on(points, unknown, v, w, people, target_xy)
        unknown_clear_m = arc_free_m(points[unknown], v, w, lim.robot_half_width_m + lim.unmapped_clearance_m,
                                     travel_m)
        if not ((speed0 < v and steerable) or unknown_clear_m < travel_m):
            return None

        def key(speed, w_c):
            return (math.floor(speed / STEER_SPEED_STEP_MPS + 1e-9), self._clear_m(points, unknown, v, w_c, travel_m),
                    -abs(w_c - w))

        w_max = lim.max_angular_radps * speed_scale
        n = int(round(lim.steer_max_radps / STEER_STEP_RADPS))
        offsets = sorted((round(k * STEER_STEP_RADPS, 6) for k in range(-n, n + 1) if k), key=lambda d: (abs(d), -d))
        best_key, best_w, best_speed = key(speed0, w), None, speed0
        for keep_view in (True, False):
            for offset in offsets:
                w_c = clamp(w + offset, -w_max, w_max)
                if w_c == w or (keep_view and not target_in_view(target_xy, v, w_c, lim.steer_lookahead_s,
                                                                 lim.view_half_angle_rad)):
                    continue
                speed, _ = self._speed_on(points, unknown, v, w_c, people, target_xy)
                candidate = key(speed, w_c)
                if speed > 0.0 and candidate > best_key:
                    best_key, best_w, best_speed = candidate, w_c, speed
            if best_speed > 0.0:
                break
        return best_w

    def _clear_m(self, points: np.ndarray, unknown: np.ndarray, v: float, w: float, travel_m: float) -> float:
        """How far (m) the arc (v, w) runs, up to travel_m, before it brings a wall return within
        robot_half_width_m + clearance_margin_m or an unknown one within robot_half_width_m +
        unmapped_clearance_m."""
        lim = self.limits
        return min(arc_free_m(points[~unknown], v, w, lim.robot_half_width_m + lim.clearance_margin_m, travel_m),
                   arc_free_m(points[unknown], v, w, lim.robot_half_width_m + lim.unmapped_clearance_m, travel_m))

    def _speed_on(self, points: np.ndarray, unknown: np.ndarray, v: float, w: float,
                  people: Optional[np.ndarray], target_xy: Optional[Tuple[float, float]] = None) -> Tuple[float, bool]:
        """(the forward speed, <= v, the arc (v, w) allows after _arc_speed and the crossing check,
        whether an unknown obstacle or a standing person limits it). The person at `target_xy`
        (within their radius + TARGET_MATCH_M) is the target: followed, never steered round."""
        lim = self.limits
        allowed_mps, what, _ = self._arc_speed(points, unknown, v, w)
        speed = min(v, allowed_mps)
        steerable = speed < v and what == 'unknown obstacle'
        if speed > 0.0 and people is not None and len(people):
            scale, who = yield_scale(speed, w, people, lim.robot_half_width_m, lim.person_clearance_m,
                                     lim.crossing_horizon_s, v0_mps=self.last_v_mps,
                                     accel_mps2=lim.max_linear_accel_mps2, decel_mps2=lim.max_linear_decel_mps2)
            if scale < 1.0:
                standing = who >= 0 and math.hypot(people[who, 2], people[who, 3]) < WALKING_MPS
                is_target = (who >= 0 and target_xy is not None and math.hypot(
                    people[who, 0] - target_xy[0], people[who, 1] - target_xy[1]) <= people[who, 4] + TARGET_MATCH_M)
                steerable = steerable or (standing and not is_target)
                speed *= scale
        return speed, steerable

    def _arc_speed(self, points: np.ndarray, unknown: np.ndarray, v: float, w: float) -> Tuple[float, str, float]:
        """(largest |v| allowed on the arc (v, w), what limits it: 'obstacle', 'unknown obstacle'
        or '', the free travel beyond the stop margin in m). A scan point the robot approaches
        within robot_half_width_m + clearance_margin_m (a wall) inside the stop margin
        (stop_distance_m - robot_half_width_m), or within robot_half_width_m +
        unmapped_clearance_m (an unknown obstacle: that clearance is its margin) at once, stops
        it; one further on, but within the distance the base needs to brake from v
        (v^2 / 2 max_linear_decel_mps2), limits it to what can still stop before the margin:
        sqrt(2 decel free) (at 1.3 m/s braking takes 0.56 m, more than the margin alone)."""
        lim = self.limits
        margin_m = lim.stop_distance_m - lim.robot_half_width_m
        brake_m = v * v / (2.0 * lim.max_linear_decel_mps2)
        wall_free_m = arc_free_m(points[~unknown], v, w, lim.robot_half_width_m + lim.clearance_margin_m,
                                 margin_m + brake_m) - margin_m
        unknown_free_m = arc_free_m(points[unknown], v, w, lim.robot_half_width_m + lim.unmapped_clearance_m,
                                    brake_m)
        free_m = min(wall_free_m, unknown_free_m)
        what = 'unknown obstacle' if unknown_free_m < wall_free_m else 'obstacle'
        if wall_free_m < 0.0 or unknown_free_m <= 0.0:
            return 0.0, what, free_m
        if free_m < brake_m:
            allowed_mps = math.sqrt(2.0 * lim.max_linear_decel_mps2 * free_m)
            if allowed_mps < abs(v):
                return allowed_mps, what, free_m
        return abs(v), '', free_m

    @staticmethod
    def _ramp(previous: float, target: float, accel: float, decel: float, dt_s: float) -> float:
        """Move from `previous` towards `target`, speeding up by at most `accel`*dt and
        slowing down (towards zero, or through it) by at most `decel`*dt."""
        speeding_up = abs(target) > abs(previous) and previous * target >= 0.0
        step = (accel if speeding_up else decel) * dt_s
        return previous + clamp(target - previous, -step, step)
