"""Simulated people walking waypoint paths at a speed profile, or standing.

Patience: a scenario is written as the paper's experiments ran, with a target who
waits while the robot is far behind (``wait_for_robot_m``). An episode is run in one
of two modes:

- ``waits``: as written (the paper's experiments);
- ``natural``: nobody waits for the robot, and the target walks every segment at one
  speed drawn per episode from NATURAL_SPEED_RANGE_MPS (1.0-1.3 m/s, people's usual
  indoor pace); pauses written in the scenario (``dwell_s``, ``start_delay_s``) stay.
"""
import math
from dataclasses import replace

import numpy as np

PATIENCE_MODES = ('natural', 'waits')
NATURAL_SPEED_RANGE_MPS = (1.0, 1.3)


def with_patience(spec, patience, natural_speed_mps=None):
    """The person as walked in ``patience`` mode; ``natural_speed_mps`` is the target's drawn speed."""
    if patience not in PATIENCE_MODES:
        raise ValueError('patience must be one of %s, got %r' % (', '.join(PATIENCE_MODES), patience))
    if patience == 'waits':
        return spec
    spec = replace(spec, wait_for_robot_m=0.0)
    if spec.is_target and len(spec.path) > 1:
        if natural_speed_mps is None or not natural_speed_mps > 0:
            raise ValueError('a natural walker needs a speed > 0, got %r' % (natural_speed_mps,))
        spec = replace(spec, speed_mps=float(natural_speed_mps), segment_speeds_mps=())
    return spec


def draw_natural_speed(rng):
    """A natural walker's speed for one episode (m/s)."""
    return float(rng.uniform(*NATURAL_SPEED_RANGE_MPS))


class Walker:
    """Moves one person along ``spec.path``.

    The person stands at the first waypoint for ``start_delay_s``, then walks each
    segment at its speed, pausing ``dwell_s[i]`` at waypoint i. With
    ``wait_for_robot_m`` > 0 the person stops while the robot is farther away than
    that, as the paper's walkers did so as not to outpace the robot. With ``step_in_m``
    > 0 the person steps into the robot's way, once: when the moving robot comes that
    close, they walk (at ``speed_mps``) across its path through the point
    ``step_in_ahead_m`` ahead of it on its heading, 2 m on past it, and stand there.

    A robot standing still (the runner says so) is an obstacle like a wall: with
    ``avoids_standing_robot`` (the default) a person whose way it stands in, up to
    AVOID_LOOKAHEAD_M ahead, steps aside (at up to SIDESTEP_MPS, to pass AVOID_MARGIN_M clear,
    away from the robot's side unless a wall is there), and never steps closer to it once within
    touching distance: they wait instead. A moving robot is not avoided (the robot must yield):
    the step aside is held while it moves, and given up once it is behind them or far.
    """
    STEP_IN_BEYOND_M = 2.0
    AVOID_LOOKAHEAD_M = 2.5     # a standing robot this far ahead on their way is stepped round (m)
    AVOID_MARGIN_M = 0.2        # ... passed this far clear (m)
    SIDESTEP_MPS = 0.6          # how fast a person steps aside, or back onto their way (m/s)
    TOUCH_MARGIN_M = 0.02       # within radii + this of a standing robot, no step closer (m)

    def __init__(self, spec):
        self.spec = spec
        self.person_id = spec.person_id
        self.is_target = spec.is_target
        self.radius_m = spec.radius_m
        self._path = np.asarray(spec.path, dtype=float)
        self._segment = 0                  # index of the segment being walked
        self._along_m = 0.0                # distance walked on it
        self._dwell_left_s = spec.dwell_s[0] if spec.dwell_s else 0.0
        self._delay_left_s = spec.start_delay_s
        self.position = tuple(self._path[0])
        self.velocity = (0.0, 0.0)
        self.walked_m = 0.0
        self._robot_xy = None              # the robot's last position (its heading, for step_in)
        self.stepped_in_s = None
        self._clock_s = 0.0
        self._aside = np.zeros(2)          # the step aside from the path, map frame (m)

    @property
    def finished(self):
        return self._segment >= len(self._path) - 1

    @property
    def heading_rad(self):
        if self.finished:
            if len(self._path) < 2:
                return 0.0
            d = self._path[-1] - self._path[-2]
        else:
            d = self._path[self._segment + 1] - self._path[self._segment]
        return math.atan2(d[1], d[0])

    def _speed(self, segment):
        if self.spec.segment_speeds_mps:
            return self.spec.segment_speeds_mps[segment]
        return self.spec.speed_mps

    def _step_in(self, robot_xy):
        """Cross the robot's path now, if it is moving and close enough (see the class docstring)."""
        previous, self._robot_xy = self._robot_xy, robot_xy
        if self.spec.step_in_m <= 0 or self.stepped_in_s is not None or previous is None or robot_xy is None:
            return
        heading = np.asarray(robot_xy) - np.asarray(previous)
        if np.linalg.norm(heading) < 1e-4 or math.dist(self.position, robot_xy) > self.spec.step_in_m:
            return
        crossing = np.asarray(robot_xy) + self.spec.step_in_ahead_m * heading / np.linalg.norm(heading)
        here = np.asarray(self.position)
        across = crossing - here
        if np.linalg.norm(across) < 1e-6:
            return
        beyond = crossing + self.STEP_IN_BEYOND_M * across / np.linalg.norm(across)
        self._path = np.array([here, crossing, beyond])
        self._segment, self._along_m, self._dwell_left_s, self._delay_left_s = 0, 0.0, 0.0, 0.0
        self.spec = replace(self.spec, segment_speeds_mps=(), dwell_s=(), wait_for_robot_m=0.0)
        self.stepped_in_s = self._clock_s

    @property
    def at_start(self):
        """True until the person has taken a step from the first waypoint."""
        return self._segment == 0 and self._along_m == 0.0

    def _heading(self):
        """Unit direction of the segment walked (None when standing or finished)."""
        if self.finished:
            return None
        d = self._path[self._segment + 1] - self._path[self._segment]
        n = float(np.linalg.norm(d))
        return d / n if n > 0 else None

    def _new_aside(self, point, dt_s, robot_xy, robot_standing, robot_radius_m, wall_clearance):
        """The step aside at path point ``point`` after dt (see the class docstring)."""
        aside, step = self._aside, self.SIDESTEP_MPS * dt_s
        heading = self._heading()
        if robot_xy is None or heading is None:
            return aside
        need = self.radius_m + robot_radius_m + self.AVOID_MARGIN_M
        normal = np.array([-heading[1], heading[0]])
        rel = np.asarray(robot_xy, dtype=float) - (point + aside)
        along, lateral = float(rel @ heading), float(rel @ normal)
        in_way = -need < along < self.AVOID_LOOKAHEAD_M and abs(lateral) < need
        if in_way and robot_standing:
            first = -1.0 if lateral > 0 else 1.0 if lateral < 0 else 1.0
            for side, shift in ((first, need - abs(lateral)), (-first, need + abs(lateral))):
                candidate = aside + side * min(shift, step) * normal
                if wall_clearance is None or wall_clearance(tuple(point + candidate)) >= self.radius_m:
                    return candidate
            return aside
        if in_way or (not robot_standing and float(np.linalg.norm(rel)) < need + 1.0):
            return aside                   # held while the robot is in the way or moves close by
        size = float(np.linalg.norm(aside))
        if size == 0:
            return aside
        back = aside * (max(0.0, size - step) / size)
        rel_back = np.asarray(robot_xy, dtype=float) - (point + back)
        if -need < float(rel_back @ heading) < self.AVOID_LOOKAHEAD_M and abs(float(rel_back @ normal)) < need:
            return aside                   # back onto the way only once past the robot
        return back

    def step(self, dt_s, robot_xy=None, may_leave=True, robot_standing=False, robot_radius_m=0.25,
             wall_clearance=None):
        """Advance by dt; returns the new position. ``may_leave`` False keeps a person still at
        their start once their start delay is over (the delay itself runs on). ``robot_standing``
        (the robot at ``robot_xy``, radius ``robot_radius_m``, stands still) and
        ``wall_clearance`` (xy -> m from the nearest wall) let them step round a standing robot."""
        self._clock_s += dt_s
        self._step_in(robot_xy)
        before = np.asarray(self.position)
        progress = (self._segment, self._along_m, self._dwell_left_s)
        budget_s = dt_s
        if self._delay_left_s > 0:
            used = min(self._delay_left_s, budget_s)
            self._delay_left_s -= used
            budget_s -= used
        if not may_leave and self.at_start:
            budget_s = 0.0
        if (budget_s > 0 and self.spec.wait_for_robot_m > 0 and robot_xy is not None
                and math.dist(self.position, robot_xy) > self.spec.wait_for_robot_m):
            budget_s = 0.0
        while budget_s > 1e-12 and not self.finished:
            if self._dwell_left_s > 0:
                used = min(self._dwell_left_s, budget_s)
                self._dwell_left_s -= used
                budget_s -= used
                continue
            start, end = self._path[self._segment], self._path[self._segment + 1]
            length = float(np.linalg.norm(end - start))
            speed = self._speed(self._segment)
            remaining = length - self._along_m
            if remaining <= speed * budget_s:
                budget_s -= remaining / speed
                self._segment += 1
                self._along_m = 0.0
                if self.spec.dwell_s:
                    self._dwell_left_s = self.spec.dwell_s[self._segment]
            else:
                self._along_m += speed * budget_s
                budget_s = 0.0
        point = self._path_point()
        avoiding = self.spec.avoids_standing_robot and robot_xy is not None
        if avoiding:
            aside = self._new_aside(point, dt_s, robot_xy, robot_standing, robot_radius_m, wall_clearance)
            point = point + aside
            if robot_standing and self._closer_to_touch(point, before, robot_xy, robot_radius_m):
                # Not into a standing robot: stay on the spot, stepping aside only if that is clear.
                self._segment, self._along_m, self._dwell_left_s = progress
                point = self._path_point() + aside
                if self._closer_to_touch(point, before, robot_xy, robot_radius_m):
                    point, aside = before, self._aside
            self._aside = aside
        self.position = (float(point[0]), float(point[1]))
        moved = np.asarray(self.position) - before
        self.walked_m += float(np.linalg.norm(moved))
        self.velocity = tuple(moved / dt_s) if dt_s > 0 else (0.0, 0.0)
        return self.position

    def _path_point(self):
        """The point on the path walked so far (before any step aside)."""
        if self.finished:
            return np.array(self._path[-1], dtype=float)
        start, end = self._path[self._segment], self._path[self._segment + 1]
        length = float(np.linalg.norm(end - start))
        return start + (end - start) * (self._along_m / length if length > 0 else 0.0)

    def _closer_to_touch(self, point, before, robot_xy, robot_radius_m):
        """True when ``point`` is within touching distance (+ TOUCH_MARGIN_M) of the robot and closer
        than ``before``."""
        touch = self.radius_m + robot_radius_m + self.TOUCH_MARGIN_M
        d_new = math.dist(point, robot_xy)
        return d_new < touch and d_new < math.dist(before, robot_xy) - 1e-9
