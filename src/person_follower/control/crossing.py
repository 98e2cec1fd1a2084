"""People in the way: who moves where, and how fast the robot may drive without meeting them.

The safety layer's scan checks see what is in front of the robot now; a person stepping across
its path from the side is in front only when it is too late. Here the people are predicted:

- PersonTracks: the people the camera sees (the identifier's map positions by track id), with
  their velocity over the last `window_s`;
- ScanMovers: person-sized blobs of the scan that move (the camera sees 60 degrees, the LiDAR
  all round), tracked from scan to scan in the map;
- yield_scale: the largest fraction of the commanded speed at which the robot, driving its arc,
  keeps every predicted person (constant velocity over `horizon_s`) farther than the robot's
  radius + the person's radius + the clearance; 0 when even standing, or moving as asked, would
  bring one closer inside that distance (the robot stands and lets them pass).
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
    """

    def __init__(self, gap_m=0.15, min_points=3, max_width_m=0.8, max_step_m=0.35, min_speed_mps=0.3,
                 min_updates=3, smoothing=0.5, radius_m=0.25, max_range_m=5.0):
        self.gap_m, self.min_points, self.max_width_m = gap_m, min_points, max_width_m
        self.max_step_m, self.min_speed_mps, self.min_updates = max_step_m, min_speed_mps, min_updates
        self.smoothing, self.radius_m, self.max_range_m = smoothing, radius_m, max_range_m
        self.blobs: List[dict] = []          # {xy, v, updates, stamp}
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
                blobs.append({'xy': centre, 'v': np.zeros(2), 'updates': 0})
                continue
            taken.add(best)
            old = self.blobs[best]
            v = (centre - old['xy']) / dt
            v = self.smoothing * old['v'] + (1.0 - self.smoothing) * v if old['updates'] else v
            blobs.append({'xy': centre, 'v': v, 'updates': old['updates'] + 1})
        self.blobs, self.last_stamp_s = blobs, stamp_s

    def current(self) -> List[MovingPerson]:
        return [MovingPerson(float(b['xy'][0]), float(b['xy'][1]), float(b['v'][0]), float(b['v'][1]),
                             self.radius_m, 'scan')
                for b in self.blobs
                if b['updates'] >= self.min_updates and float(np.linalg.norm(b['v'])) >= self.min_speed_mps]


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


def yield_scale(v_mps: float, w_radps: float, people_robot: np.ndarray, robot_radius_m: float,
                clearance_m: float, horizon_s: float, dt_s: float = 0.1,
                scales: Sequence[float] = (1.0, 0.8, 0.6, 0.4, 0.2)) -> Tuple[float, int]:
    """(largest scale of v that keeps everyone clear over the horizon, index of the person that
    limits it or -1). A person who gets closer than robot + person radius + clearance while the
    robot drives the arc (scale x v, w) is a conflict; one already that close is a conflict only
    if the distance shrinks. Scale 0 (standing) is the answer when no scale is clear."""
    if not len(people_robot) or v_mps == 0.0:
        return 1.0, -1
    t = np.arange(dt_s, horizon_s + 1e-9, dt_s)
    px = people_robot[:, 0][:, None] + people_robot[:, 2][:, None] * t[None, :]
    py = people_robot[:, 1][:, None] + people_robot[:, 3][:, None] * t[None, :]
    limit = robot_radius_m + people_robot[:, 4] + clearance_m
    now = np.hypot(people_robot[:, 0], people_robot[:, 1])
    worst = -1
    for scale in scales:
        v = scale * v_mps
        if abs(w_radps) < 1e-6:
            rx, ry = v * t, np.zeros_like(t)
        else:
            r = v / w_radps
            rx, ry = r * np.sin(w_radps * t), r * (1.0 - np.cos(w_radps * t))
        d = np.hypot(px - rx[None, :], py - ry[None, :])
        conflict = (d < limit[:, None]) & (d < now[:, None] - 1e-3)
        if not conflict.any():
            return scale, worst
        worst = int(np.argmax(conflict.any(axis=1)))
    return 0.0, worst
