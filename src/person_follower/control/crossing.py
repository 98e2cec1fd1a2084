"""People in the way: who moves where, and how fast the robot may drive without meeting them.

The safety layer's scan checks see what is in front of the robot now; a person stepping across
its path from the side is in front only when it is too late. Here the people are predicted:

- PersonTracks: the people the camera sees (the identifier's map positions by track id), with
  their velocity over the last `window_s`;
- ScanMovers: person-sized blobs of the scan that move (the camera sees 60 degrees, the LiDAR
  all round), tracked from scan to scan in the map;
- yield_scale: the largest fraction of the commanded speed at which the robot, driving its arc
  from the speed it has now at the base's acceleration limits, keeps every predicted person
  (constant velocity over `horizon_s`) farther than the robot's radius + the person's radius +
  the clearance; 0 (stand, braking at the base's limit) when no speed keeps them clear and
  standing is no worse (the robot lets them pass), or the speed that puts the first conflict
  off longest (driving away from someone overtaking it from behind);
- approach_speed_limit: speed and separation monitoring (ISO/TS 15066's rule) for the walkers
  ahead who are not walking away: whatever way they turn, the robot can stand before one who
  walks straight at it closes the gap. Constant velocity alone misses a walker who turns at a
  junction into the robot (corner_occluder episode 14: predicted to cross ahead, they turned
  towards the robot 1.3 m away while it drove 0.8 m/s, and it touched them braking).
Plain numpy, no ROS: the controller node and the lockstep runner feed the same objects.
"""
import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np


@dataclass(frozen=True)
class MovingPerson:
    """A person (or a person-sized moving blob) in the map: position now and velocity."""
    x_m: float
    y_m: float
    vx_mps: float
    vy_mps: float
    radius_m: float
    source: str = 'camera'


class PersonTracks:
    """Map positions of the people the camera sees, by track id, and their velocities."""

    def __init__(self, window_s: float = 1.0, max_age_s: float = 0.6, radius_m: float = 0.25):
        self.window_s, self.max_age_s, self.radius_m = window_s, max_age_s, radius_m
        self.tracks: Dict[int, List[Tuple[float, float, float]]] = {}

    def update(self, stamp_s: float, people: Sequence[Tuple[int, float, float]]) -> None:
        for track_id, x, y in people:
            if not (math.isfinite(x) and math.isfinite(y)):
                continue
            history = self.tracks.setdefault(int(track_id), [])
            if history and stamp_s <= history[-1][0]:
                if stamp_s < history[-1][0] - 1.0:      # the clock went back: start again
                    history.clear()
                else:
                    continue
            history.append((stamp_s, float(x), float(y)))
            while history and history[0][0] < stamp_s - self.window_s:
                history.pop(0)

    def current(self, now_s: float) -> List[MovingPerson]:
        out = []
        for track_id in list(self.tracks):
            history = self.tracks[track_id]
            if not history or now_s - history[-1][0] > self.max_age_s or history[-1][0] > now_s + 1.0:
                del self.tracks[track_id]
                continue
            t1, x1, y1 = history[-1]
            t0, x0, y0 = history[0]
            vx = vy = 0.0
            if t1 - t0 >= 0.2:
                vx, vy = (x1 - x0) / (t1 - t0), (y1 - y0) / (t1 - t0)
            lag = max(0.0, now_s - t1)
            out.append(MovingPerson(x1 + vx * lag, y1 + vy * lag, vx, vy, self.radius_m, 'camera'))
        return out


class ScanMovers:
    """Person-sized blobs of the scan that move, in the map frame.

    A scan is cut into blobs where neighbouring returns jump by more than `gap_m`; a blob of
    `min_points` to ... returns no wider than `max_width_m` is a candidate; it is matched to the
    nearest candidate of the previous scan within `max_step_m`, and its velocity smoothed; one
    that moved at `min_speed_mps` or more over `min_updates` scans is reported.

    A reported mover whose blob is not found in a scan coasts: it is kept, moved on at its
    velocity, for up to `coast_s` (s) after its last sighting, and a blob found near where it
    coasted to continues it. A walker passing within `gap_m` of someone standing (or of a
    pillar the map lacks) makes one blob with them, too wide for a person; without coasting the
    walker vanished from the prediction at that very moment (fresh15_alcove_wait, belief/belief
    seed 16 episode 0: a target walking out of the alcove past a bystander 0.3 m from the robot
    merged with them for 0.4 s, navigation's pause for it ended, and the robot crept on at
    0.135 m/s while the target passed 0.199 m away). PersonTracks keeps a camera track as long
    (its max_age_s, 0.6 s).
    """

    def __init__(self, gap_m=0.15, min_points=3, max_width_m=0.8, max_step_m=0.35, min_speed_mps=0.3,
                 min_updates=3, smoothing=0.5, radius_m=0.25, max_range_m=5.0, coast_s=0.5):
        self.gap_m, self.min_points, self.max_width_m = gap_m, min_points, max_width_m
        self.max_step_m, self.min_speed_mps, self.min_updates = max_step_m, min_speed_mps, min_updates
        self.smoothing, self.radius_m, self.max_range_m = smoothing, radius_m, max_range_m
        self.coast_s = coast_s
        self.blobs: List[dict] = []          # {xy, v, updates, seen_s: the stamp of its last sighting}
        self.last_stamp_s: Optional[float] = None

    def candidates(self, points_map: np.ndarray, ranges_ok: np.ndarray) -> List[np.ndarray]:
        """Centres of the person-sized blobs among consecutive valid returns."""
        centres = []
        if len(points_map) == 0:
            return centres
        jumps = np.linalg.norm(np.diff(points_map, axis=0), axis=1) > self.gap_m
        starts = np.concatenate(([0], np.nonzero(jumps)[0] + 1))
        ends = np.concatenate((starts[1:], [len(points_map)]))
        for a, b in zip(starts, ends):
            blob = points_map[a:b]
            if len(blob) < self.min_points or not ranges_ok[a:b].all():
                continue
            if np.linalg.norm(blob[-1] - blob[0]) <= self.max_width_m:
                centres.append(blob.mean(axis=0))
        return centres

    def update(self, stamp_s: float, pose_xy_yaw: Tuple[float, float, float], points_robot: np.ndarray) -> None:
        """One scan: its valid returns in the robot frame (in beam order) and the robot's map pose."""
        if self.last_stamp_s is not None and stamp_s <= self.last_stamp_s:
            if stamp_s < self.last_stamp_s - 1.0:
                self.blobs, self.last_stamp_s = [], None
            else:
                return
        x, y, yaw = pose_xy_yaw
        c, s = math.cos(yaw), math.sin(yaw)
        near = np.hypot(points_robot[:, 0], points_robot[:, 1]) <= self.max_range_m if len(points_robot) else \
            np.zeros(0, dtype=bool)
        points_map = points_robot @ np.array([[c, s], [-s, c]]) + np.array([x, y]) if len(points_robot) else \
            np.zeros((0, 2))
        found = self.candidates(points_map, near)
        dt = None if self.last_stamp_s is None else stamp_s - self.last_stamp_s
        blobs = []
        taken = set()
        for centre in found:
            best, best_d = None, self.max_step_m
            for i, old in enumerate(self.blobs):
                d = float(np.linalg.norm(centre - old['xy']))
                if i not in taken and d <= best_d:
                    best, best_d = i, d
            if best is None or not dt or dt <= 0:
                blobs.append({'xy': centre, 'v': np.zeros(2), 'updates': 0, 'seen_s': stamp_s})
                continue
            taken.add(best)
            old = self.blobs[best]
            v = (centre - old['xy']) / dt
            v = self.smoothing * old['v'] + (1.0 - self.smoothing) * v if old['updates'] else v
            blobs.append({'xy': centre, 'v': v, 'updates': old['updates'] + 1, 'seen_s': stamp_s})
        if dt and dt > 0:
            for i, old in enumerate(self.blobs):
                if i not in taken and self._reported(old) and stamp_s - old['seen_s'] <= self.coast_s:
                    blobs.append({'xy': old['xy'] + old['v'] * dt, 'v': old['v'], 'updates': old['updates'],
                                  'seen_s': old['seen_s']})
        self.blobs, self.last_stamp_s = blobs, stamp_s

    def _reported(self, blob: dict) -> bool:
        """A mover: tracked over min_updates scans, moving at min_speed_mps or more."""
        return blob['updates'] >= self.min_updates and float(np.linalg.norm(blob['v'])) >= self.min_speed_mps

    def current(self) -> List[MovingPerson]:
        return [MovingPerson(float(b['xy'][0]), float(b['xy'][1]), float(b['v'][0]), float(b['v'][1]),
                             self.radius_m, 'scan')
                for b in self.blobs if self._reported(b)]


def to_robot_frame(people: Sequence[MovingPerson], pose_xy_yaw: Tuple[float, float, float]) -> np.ndarray:
    """(N, 5) array of x, y, vx, vy, radius in the robot frame (velocities rotated, not relative)."""
    if not people:
        return np.zeros((0, 5))
    x, y, yaw = pose_xy_yaw
    c, s = math.cos(yaw), math.sin(yaw)
    out = []
    for p in people:
        dx, dy = p.x_m - x, p.y_m - y
        out.append((c * dx + s * dy, -s * dx + c * dy, c * p.vx_mps + s * p.vy_mps, -s * p.vx_mps + c * p.vy_mps,
                    p.radius_m))
    return np.array(out, dtype=float)


WALKING_MPS = 0.3   # a person this fast is walking (ScanMovers' default min_speed_mps): not to be driven past


def speed_profile(v0_mps: float, target_mps: float, t_s: np.ndarray, accel_mps2: float,
                  decel_mps2: float) -> np.ndarray:
    """The robot's speed at the times t_s going from v0 to target at the base's limits: `accel`
    while |v| rises (same sign), `decel` while it falls or reverses (math.inf: at once)."""
    rising = abs(target_mps) > abs(v0_mps) and v0_mps * target_mps >= 0.0
    rate = accel_mps2 if rising else decel_mps2
    if not math.isfinite(rate):
        return np.full_like(t_s, target_mps)
    # np.clip's own definition, without its dispatch for a scalar (a tenth of a control cycle)
    return v0_mps + np.minimum(np.maximum(target_mps - v0_mps, -rate * t_s), rate * t_s)


def robot_path(v0_mps: float, target_mps: float, w_radps: float, dt_s: float, steps: int,
               accel_mps2: float, decel_mps2: float) -> Tuple[np.ndarray, np.ndarray]:
    """(x, y) of the robot (robot frame) at dt, 2 dt, ... steps dt, turning at w while its speed
    follows speed_profile (each interval driven at its end speed, heading at its middle)."""
    t = dt_s * np.arange(1, steps + 1)
    v = speed_profile(v0_mps, target_mps, t, accel_mps2, decel_mps2)
    heading = w_radps * (t - 0.5 * dt_s)
    return np.cumsum(v * np.cos(heading) * dt_s), np.cumsum(v * np.sin(heading) * dt_s)


def yield_scale(v_mps: float, w_radps: float, people_robot: np.ndarray, robot_radius_m: float,
                clearance_m: float, horizon_s: float, dt_s: float = 0.1,
                scales: Sequence[float] = (1.0, 0.8, 0.6, 0.4, 0.2), v0_mps: Optional[float] = None,
                accel_mps2: float = math.inf, decel_mps2: float = math.inf) -> Tuple[float, int]:
    """(the scale of v to drive at, index of the person that limits it or -1).

    Each candidate, scale x v for each of `scales` and then standing (0), is driven on the arc
    (w) from the robot's speed now, v0_mps (default: already at the candidate's speed), at the
    base's acceleration and deceleration limits, for horizon_s. A person who gets closer than
    robot + person radius + clearance is a conflict; one already that close is a conflict only
    if the distance shrinks, or, walking (WALKING_MPS or faster), if the robot moves at all: it
    does not drive off past someone walking by at arm's length (nor a robot standing for a
    passer-by creep on beside them). The answer is the largest clear candidate; when none is
    clear, the one whose first conflict comes latest, standing when equal."""
    if not len(people_robot) or v_mps == 0.0:
        return 1.0, -1
    steps = max(1, int(round(horizon_s / dt_s)))
    t = dt_s * np.arange(1, steps + 1)
    px = people_robot[:, 0][:, None] + people_robot[:, 2][:, None] * t[None, :]
    py = people_robot[:, 1][:, None] + people_robot[:, 3][:, None] * t[None, :]
    limit = robot_radius_m + people_robot[:, 4] + clearance_m
    now = np.hypot(people_robot[:, 0], people_robot[:, 1])
    walking_close = (now < limit) & (np.hypot(people_robot[:, 2], people_robot[:, 3]) >= WALKING_MPS)
    best = (-1, 0.0, -1)              # (first conflict step, scale, who) of the least bad candidate
    worst = -1                        # the person limiting the last candidate ruled out
    for scale in tuple(scales) + (0.0,):
        target = scale * v_mps
        start = target if v0_mps is None else v0_mps
        rx, ry = robot_path(start, target, w_radps, dt_s, steps, accel_mps2, decel_mps2)
        d = np.hypot(px - rx[None, :], py - ry[None, :])
        conflict = (d < limit[:, None]) & (d < now[:, None] - 1e-3)
        moves = np.abs(speed_profile(start, target, t, accel_mps2, decel_mps2)) > 1e-6
        conflict |= walking_close[:, None] & moves[None, :]
        if not conflict.any():
            return scale, worst
        step = int(np.argmax(conflict.any(axis=0)))
        who = worst = int(np.argmax(conflict[:, step]))
        if step >= best[0]:
            best = (step, scale, who)
    return best[1], best[2]


# A walker whose heading is within this of straight away from the robot walks away (rad): not
# counted by approach_speed_limit. corner_occluder episode 14: the walker who turned at the robot
# was heading 84 degrees off it, 1 m away, a stride before.
WALKING_AWAY_RAD = math.radians(60.0)


def approach_speed_limit(people_robot: np.ndarray, robot_radius_m: float, clearance_m: float,
                         decel_mps2: float, reaction_s: float) -> Tuple[float, int]:
    """(largest forward speed, m/s, index of the person that sets it or -1): speed and separation
    monitoring for walkers, the rule of ISO/TS 15066 with the person's worst turn.

    A person counts who walks (WALKING_MPS or faster), is ahead (x > 0: driving forward closes on
    them) and does not walk away from the robot (a heading within WALKING_AWAY_RAD of straight
    away; a crossing walker counts: one step turns them at the robot). Such a
    person may turn at any moment and walk straight at the robot at their speed s (a walker at a
    junction, a passer-by stepping in); the robot, driving at v with its heading's part cos(b)
    towards them, reacts within reaction_s and brakes at decel. It must stand before the gap
    S = distance - robot radius - their radius - clearance is closed:
        s (reaction + v / decel) + cos(b) (v reaction + v^2 / (2 decel)) <= S.
    The largest such v over the people counted (inf when nobody counts; 0 when S <= s reaction)."""
    best, who = math.inf, -1
    if not len(people_robot) or not decel_mps2 > 0.0:
        return best, who
    for i, (x, y, vx, vy, r) in enumerate(np.asarray(people_robot, dtype=float)):
        speed = math.hypot(vx, vy)
        distance = math.hypot(x, y)
        if speed < WALKING_MPS or x <= 0.0 or distance < 1e-6 or \
                x * vx + y * vy >= math.cos(WALKING_AWAY_RAD) * speed * distance:
            continue
        gap = distance - robot_radius_m - r - clearance_m
        cos_b = x / distance
        a, b, c = cos_b / (2.0 * decel_mps2), speed / decel_mps2 + cos_b * reaction_s, speed * reaction_s - gap
        v = 0.0 if c >= 0.0 else (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)
        if v < best:
            best, who = v, i
    return best, who
