"""Simulator scenarios: the map, the robot's start, the people and the success region.

A scenario is a YAML file (format in README.md, "Scenario format"); loading it
validates every field and raises ScenarioError naming the file and the field, so
that a mistyped experiment stops the simulator before it starts.
"""
import math
import os
from dataclasses import dataclass, replace
from typing import Optional, Tuple

import numpy as np

from follower_nav.map_io import MapFileError, load_map, read_yaml_mapping


class ScenarioError(ValueError):
    """A scenario file is missing or malformed; the message names the file and the field."""


@dataclass(frozen=True)
class PersonSpec:
    """One simulated person: a waypoint path walked at a speed profile, or standing."""
    person_id: str
    path: Tuple[Tuple[float, float], ...]          # map waypoints, m; one waypoint = standing
    speed_mps: float = 0.5                         # walking speed on every segment
    segment_speeds_mps: Tuple[float, ...] = ()     # optional speed per segment, overrides speed_mps
    dwell_s: Tuple[float, ...] = ()                # optional pause at each waypoint
    start_delay_s: float = 0.0                     # standing still at the first waypoint until then
    wait_for_robot_m: float = 0.0                  # > 0: pause while the robot is farther than this
    step_in_m: float = 0.0                         # > 0: once the robot is this close, cross its path
    step_in_ahead_m: float = 1.5                   # ... through the point this far ahead of the robot
    avoids_standing_robot: bool = True             # steps round a robot standing in the way (Walker)
    shirt_rgb: Tuple[int, int, int] = (240, 240, 240)
    trouser_rgb: Tuple[int, int, int] = (40, 40, 60)
    skin_rgb: Tuple[int, int, int] = (200, 160, 130)
    height_m: float = 1.75
    radius_m: float = 0.22
    is_target: bool = False


def first_target(people):
    """The person flagged as the target, or None."""
    return next((person for person in people if person.is_target), None)


@dataclass(frozen=True)
class RobotSpec:
    start: Tuple[float, float, float] = (0.0, 0.0, 0.0)   # x m, y m, yaw rad in map
    radius_m: float = 0.25
    max_linear_mps: float = 1.0
    max_angular_radps: float = 2.0
    max_linear_accel_mps2: float = 1.5
    max_angular_accel_radps2: float = 4.0


@dataclass(frozen=True)
class SuccessRegion:
    center: Tuple[float, float]
    radius_m: float


@dataclass(frozen=True)
class LightRegion:
    """A rectangle of the map lit brighter (gain > 1) or darker (gain < 1) than the rest.

    The camera multiplies the colour of walls, floor, ceiling and people inside it by
    ``gain``; where regions overlap their gains multiply.
    """
    region: Tuple[float, float, float, float]    # x_min, y_min, x_max, y_max in map, m
    gain: float = 1.0

    def contains(self, x, y):
        x_min, y_min, x_max, y_max = self.region
        return (x >= x_min) & (x <= x_max) & (y >= y_min) & (y <= y_max)


MAX_LIGHT_GAIN = 3.0


@dataclass(frozen=True)
class Scenario:
    name: str
    map_path: str
    robot: RobotSpec
    people: Tuple[PersonSpec, ...]
    duration_s: float
    success: Optional[SuccessRegion] = None
    description: str = ''
    source: Optional[str] = None
    lighting: Tuple[LightRegion, ...] = ()

    @property
    def target(self):
        return first_target(self.people)

    def with_people(self, people):
        return replace(self, people=tuple(people))


@dataclass
class _Reader:
    path: str

    def fail(self, where, message):
        raise ScenarioError('%s: field %r %s' % (self.path, where, message))

    def number(self, mapping, key, where, default=None, minimum=None, strictly_positive=False):
        if key not in mapping:
            if default is None:
                self.fail(where + key, 'is missing')
            return float(default)
        value = mapping[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(where + key, 'must be a finite number, got %r' % (value,))
        if strictly_positive and value <= 0:
            self.fail(where + key, 'must be > 0, got %r' % (value,))
        if minimum is not None and value < minimum:
            self.fail(where + key, 'must be >= %g, got %r' % (minimum, value))
        return float(value)

    def flag(self, mapping, key, where, default):
        if key not in mapping:
            return default
        value = mapping[key]
        if not isinstance(value, bool):
            self.fail(where + key, 'must be true or false, got %r' % (value,))
        return value

    def point(self, value, where, size=2):
        if (not isinstance(value, (list, tuple)) or len(value) != size
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                           for v in value)):
            self.fail(where, 'must be a list of %d finite numbers, got %r' % (size, value))
        return tuple(float(v) for v in value)

    def colour(self, mapping, key, where, default):
        if key not in mapping:
            return default
        value = mapping[key]
        if (not isinstance(value, (list, tuple)) or len(value) != 3
                or not all(isinstance(v, int) and 0 <= v <= 255 for v in value)):
            self.fail(where + key, 'must be [r, g, b] integers in 0..255, got %r' % (value,))
        return tuple(value)


def _read_person(reader, entry, index):
    where = 'people[%d].' % index
    if not isinstance(entry, dict):
        reader.fail('people[%d]' % index, 'must be a mapping')
    person_id = entry.get('id')
    if not isinstance(person_id, str) or not person_id:
        reader.fail(where + 'id', 'must be a non-empty string')
    path = entry.get('path')
    if not isinstance(path, list) or not path:
        reader.fail(where + 'path', 'must be a non-empty list of [x, y] waypoints')
    waypoints = tuple(reader.point(p, '%spath[%d]' % (where, i)) for i, p in enumerate(path))
    segments = max(len(waypoints) - 1, 0)
    speeds = entry.get('segment_speeds_mps', [])
    if not isinstance(speeds, list) or (speeds and len(speeds) != segments):
        reader.fail(where + 'segment_speeds_mps', 'must list one speed per path segment (%d)' % segments)
    for i, s in enumerate(speeds):
        if isinstance(s, bool) or not isinstance(s, (int, float)) or not s > 0:
            reader.fail('%ssegment_speeds_mps[%d]' % (where, i), 'must be > 0')
    dwell = entry.get('dwell_s', [])
    if not isinstance(dwell, list) or (dwell and len(dwell) != len(waypoints)):
        reader.fail(where + 'dwell_s', 'must list one pause per waypoint (%d)' % len(waypoints))
    for i, s in enumerate(dwell):
        if isinstance(s, bool) or not isinstance(s, (int, float)) or s < 0:
            reader.fail('%sdwell_s[%d]' % (where, i), 'must be >= 0')
    return PersonSpec(
        person_id=person_id,
        path=waypoints,
        speed_mps=reader.number(entry, 'speed_mps', where, default=0.5, strictly_positive=True),
        segment_speeds_mps=tuple(float(s) for s in speeds),
        dwell_s=tuple(float(s) for s in dwell),
        start_delay_s=reader.number(entry, 'start_delay_s', where, default=0.0, minimum=0.0),
        wait_for_robot_m=reader.number(entry, 'wait_for_robot_m', where, default=0.0, minimum=0.0),
        step_in_m=reader.number(entry, 'step_in_m', where, default=0.0, minimum=0.0),
        step_in_ahead_m=reader.number(entry, 'step_in_ahead_m', where, default=1.5, minimum=0.0),
        avoids_standing_robot=reader.flag(entry, 'avoids_standing_robot', where, True),
        shirt_rgb=reader.colour(entry, 'shirt_rgb', where, PersonSpec.shirt_rgb),
        trouser_rgb=reader.colour(entry, 'trouser_rgb', where, PersonSpec.trouser_rgb),
        skin_rgb=reader.colour(entry, 'skin_rgb', where, PersonSpec.skin_rgb),
        height_m=reader.number(entry, 'height_m', where, default=1.75, strictly_positive=True),
        radius_m=reader.number(entry, 'radius_m', where, default=0.22, strictly_positive=True),
    )


def _read_lighting(reader, raw):
    """The optional ``lighting`` list: [{region: [x_min, y_min, x_max, y_max], gain: g}, ...]."""
    entries = raw.get('lighting', [])
    if entries is None:
        return ()
    if not isinstance(entries, list):
        reader.fail('lighting', 'must be a list of {region: [x_min, y_min, x_max, y_max], gain: g}')
    regions = []
    for i, entry in enumerate(entries):
        where = 'lighting[%d]' % i
        if not isinstance(entry, dict) or set(entry) - {'region', 'gain'}:
            reader.fail(where, 'must be a mapping with only region and gain, got %r' % (entry,))
        x_min, y_min, x_max, y_max = reader.point(entry.get('region'), where + '.region', size=4)
        if not (x_min < x_max and y_min < y_max):
            reader.fail(where + '.region', 'must have x_min < x_max and y_min < y_max, got %r'
                        % (entry.get('region'),))
        gain = reader.number(entry, 'gain', where + '.', strictly_positive=True)
        if gain > MAX_LIGHT_GAIN:
            reader.fail(where + '.gain', 'must be in (0, %g], got %r' % (MAX_LIGHT_GAIN, gain))
        regions.append(LightRegion((x_min, y_min, x_max, y_max), gain))
    return tuple(regions)


def resolve_scenario_path(name, scenario_dirs):
    """A scenario file path from a path, or from a bare name looked up in ``scenario_dirs``."""
    if os.path.isfile(name):
        return os.path.abspath(name)
    for folder in scenario_dirs:
        for candidate in (os.path.join(folder, name), os.path.join(folder, name + '.yaml')):
            if os.path.isfile(candidate):
                return candidate
    return name


def _require_text(path):
    """A scenario must be a UTF-8 text file (a binary file is named as such, not a decoding error)."""
    if not os.path.isfile(path):
        raise ScenarioError('%s: scenario file does not exist' % path)
    try:
        with open(path, 'rb') as f:
            data = f.read()
        data.decode('utf-8')
    except UnicodeDecodeError as exc:
        raise ScenarioError('%s: not a text (YAML) file: byte %d is not UTF-8' % (path, exc.start))
    if b'\x00' in data:
        raise ScenarioError('%s: not a text (YAML) file: it contains NUL bytes' % path)


def _first_blocked_point(occupancy, a, b):
    """The first point of segment a-b (sampled every half cell) outside known free space, or None."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    steps = max(1, int(math.ceil(np.linalg.norm(b - a) / (0.5 * occupancy.resolution))))
    points = a + np.linspace(0.0, 1.0, steps + 1)[:, None] * (b - a)
    free = occupancy.is_free(points)
    if free.all():
        return None
    return tuple(float(v) for v in points[int(np.argmin(free))])


def check_geometry(scenario, path, occupancy=None):
    """ScenarioError naming the field when a person's path leaves known free space (through a
    wall or into unknown space), or the robot's start or the success centre is not free."""
    reader = _Reader(path)
    if occupancy is None:
        try:
            occupancy = load_map(scenario.map_path)
        except MapFileError as exc:
            reader.fail('map', 'is not a valid map: %s' % exc)
    if not occupancy.is_free(np.array([scenario.robot.start[:2]]))[0]:
        reader.fail('robot.start', 'lies outside the map\'s free space: %r' % (scenario.robot.start[:2],))
    if scenario.success is not None and not occupancy.is_free(np.array([scenario.success.center]))[0]:
        reader.fail('success.center', 'lies outside the map\'s free space: %r' % (scenario.success.center,))
    for index, person in enumerate(scenario.people):
        points = person.path
        for j, (a, b) in enumerate(zip(points, points[1:] if len(points) > 1 else points)):
            blocked = _first_blocked_point(occupancy, a, b)
            if blocked is not None:
                where = ('people[%d].path[%d]' % (index, j) if len(points) == 1 else
                         'people[%d].path[%d..%d]' % (index, j, j + 1))
                reader.fail(where, 'of %r crosses a wall or unknown space at (%.2f, %.2f)'
                            % (person.person_id, blocked[0], blocked[1]))


def load_scenario(path, check_paths=True):
    """Read and validate a scenario YAML file; relative map paths are resolved from its folder.

    With ``check_paths`` the map is loaded too, and every person's path, the robot's start
    and the success centre must lie in its known free space.
    """
    _require_text(path)
    raw = read_yaml_mapping(path, ScenarioError, 'scenario')
    reader = _Reader(path)

    map_name = raw.get('map')
    if not isinstance(map_name, str) or not map_name:
        reader.fail('map', 'must be the path of a map_server YAML file')
    map_path = map_name if os.path.isabs(map_name) else os.path.normpath(
        os.path.join(os.path.dirname(os.path.abspath(path)), map_name))
    if not os.path.isfile(map_path):
        reader.fail('map', 'names a file that does not exist: %s' % map_path)

    robot_raw = raw.get('robot')
    if not isinstance(robot_raw, dict):
        reader.fail('robot', 'must be a mapping with at least "start: [x, y, yaw_deg]"')
    x, y, yaw_deg = reader.point(robot_raw.get('start'), 'robot.start', size=3)
    defaults = RobotSpec()
    robot = RobotSpec(
        start=(x, y, math.radians(yaw_deg)),
        radius_m=reader.number(robot_raw, 'radius_m', 'robot.', defaults.radius_m, strictly_positive=True),
        max_linear_mps=reader.number(robot_raw, 'max_linear_mps', 'robot.', defaults.max_linear_mps,
                                     strictly_positive=True),
        max_angular_radps=reader.number(robot_raw, 'max_angular_radps', 'robot.', defaults.max_angular_radps,
                                        strictly_positive=True),
        max_linear_accel_mps2=reader.number(robot_raw, 'max_linear_accel_mps2', 'robot.',
                                            defaults.max_linear_accel_mps2, strictly_positive=True),
        max_angular_accel_radps2=reader.number(robot_raw, 'max_angular_accel_radps2', 'robot.',
                                               defaults.max_angular_accel_radps2, strictly_positive=True),
    )

    people_raw = raw.get('people', [])
    if not isinstance(people_raw, list):
        reader.fail('people', 'must be a list of people')
    people = [_read_person(reader, entry, i) for i, entry in enumerate(people_raw)]
    ids = [p.person_id for p in people]
    if len(set(ids)) != len(ids):
        reader.fail('people', 'has duplicate ids: %s' % ids)

    target_id = raw.get('target')
    if target_id is not None:
        if target_id not in ids:
            reader.fail('target', 'names %r, which is not among people %s' % (target_id, ids))
        people = [replace(p, is_target=(p.person_id == target_id)) for p in people]

    success = None
    if raw.get('success') is not None:
        region = raw['success']
        if not isinstance(region, dict):
            reader.fail('success', 'must be a mapping {center: [x, y], radius_m: r}')
        success = SuccessRegion(center=reader.point(region.get('center'), 'success.center'),
                                radius_m=reader.number(region, 'radius_m', 'success.', strictly_positive=True))

    name = raw.get('name', os.path.splitext(os.path.basename(path))[0])
    scenario = Scenario(
        name=str(name),
        map_path=map_path,
        robot=robot,
        people=tuple(people),
        duration_s=reader.number(raw, 'duration_s', '', strictly_positive=True),
        success=success,
        description=str(raw.get('description', '')),
        source=os.path.abspath(path),
        lighting=_read_lighting(reader, raw),
    )
    if check_paths:
        check_geometry(scenario, path)
    return scenario
