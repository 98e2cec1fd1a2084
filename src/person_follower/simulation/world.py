"""The simulated world: map, robot, people, LiDAR and RGB-D camera, stepped without ROS.

The ROS node (nodes/simulator) and the lockstep runner both drive this class, so a
many-episode evaluation and a live rviz session see the same physics and sensors.
"""
import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from scipy import ndimage

from follower_nav.geometry import wrap_angle
from follower_nav.map_io import load_map
from person_follower.simulation.camera import CameraModel, PersonView, Renderer
from person_follower.simulation.people import Walker
from person_follower.simulation.raycast import GridRayCaster, cast_circles
from person_follower.simulation.robot import DiffDriveRobot, DriveLimits
from person_follower.simulation.scenario import first_target
from person_follower.simulation.sprites import load_library

PERSON_MODELS = ('sprites', 'blocks')


CONTACT_MARGIN_M = 0.03          # a contact ends only once the robot is this far clear again


@dataclass(frozen=True)
class LidarModel:
    """A 360-degree 2D laser scanner (defaults: an RPLiDAR A2 as used indoors in the paper)."""
    beams: int = 360
    range_min_m: float = 0.15
    range_max_m: float = 8.0
    noise_std_m: float = 0.01
    x_offset_m: float = 0.0          # ahead of base_link
    height_m: float = 0.20

    def angles(self):
        """Beam angles in the laser frame, counter-clockwise from -pi (sensor_msgs/LaserScan order)."""
        return -math.pi + np.arange(self.beams) * (2.0 * math.pi / self.beams)


@dataclass
class SimulationConfig:
    camera: CameraModel = field(default_factory=CameraModel)
    lidar: LidarModel = field(default_factory=LidarModel)
    wall_height_m: float = 2.5
    odom_noise: tuple = (0.0, 0.0)   # (translation, rotation) noise as fractions of the motion
    depth_noise_std_m: float = 0.0   # Gaussian noise added to the depth image
    person_model: str = 'sprites'    # 'sprites': photo-real people from the sprite library; 'blocks': figures
    sprite_dir: Optional[str] = None  # the sprite library's folder (None: data/sprites of the package)
    sprite_texture_contrast: float = 1.6   # x the sprite's own lightness texture the recoloured clothes keep


@dataclass
class CollisionEvent:
    time_s: float
    what: str                        # 'wall' or the person's id
    position: tuple
    robot_moving: bool = True        # False: the robot stood still and someone walked into it


MOVING_MPS = 0.01    # slower than this the robot stands (turning in place, a round base sweeps nobody)


class SimulationWorld:
    """Everything the simulator simulates, advanced by ``step``."""

    def __init__(self, scenario, seed=0, config=None):
        self.scenario = scenario
        self.config = config or SimulationConfig()
        self.rng = np.random.default_rng(seed)
        self.map = load_map(scenario.map_path)
        occupied = self.map.occupied_mask()
        origin = (self.map.origin_x, self.map.origin_y)
        self.wall_caster = GridRayCaster(occupied, self.map.resolution, origin,
                                         max(self.config.camera.max_wall_range_m, self.config.lidar.range_max_m))
        # Distance (m) from each cell centre to the nearest wall cell's edge, for collisions.
        self._wall_distance_m = (ndimage.distance_transform_edt(~occupied) - 0.5) * self.map.resolution
        self._map_rotation = (math.cos(self.map.origin_yaw), math.sin(self.map.origin_yaw))
        spec = scenario.robot
        limits = DriveLimits(spec.max_linear_mps, spec.max_angular_radps,
                             spec.max_linear_accel_mps2, spec.max_angular_accel_radps2)
        self.robot = DiffDriveRobot(spec.start, spec.radius_m, limits, self.config.odom_noise, self.rng)
        self.people = [Walker(p) for p in scenario.people]
        if self.config.person_model not in PERSON_MODELS:
            raise ValueError('person_model must be one of %s, got %r' % (PERSON_MODELS, self.config.person_model))
        sprites = load_library(self.config.sprite_dir) if self.config.person_model == 'sprites' else None
        self.renderer = Renderer(self.config.camera, self.wall_caster, self.config.wall_height_m,
                                 lighting=scenario.lighting, sprites=sprites,
                                 texture_contrast=self.config.sprite_texture_contrast)
        self.time_s = 0.0
        # True while the follower is still learning its target (INIT): the target then stays at
        # its start even after its start_delay_s, as the paper's target stood in front of the
        # robot until it was learned. A stack that starts slowly (loaded cores) would otherwise
        # watch its target walk out of INIT's 2 m before it had seen it. The runners set it.
        self.hold_target = False
        self.collisions = []
        self._moving = False
        self.min_person_clearance_moving_m = math.inf   # closest the robot came to a person while moving
        self._in_contact = set()
        self.robot_distance_m = 0.0

    # -- state ---------------------------------------------------------------------------
    @property
    def camera(self):
        return self.config.camera

    @property
    def lidar(self):
        return self.config.lidar

    @property
    def target(self):
        return first_target(self.people)

    def camera_pose(self):
        """Optical centre (x, y) in the map and the camera's yaw."""
        x, y, yaw = self.robot.pose
        off = self.camera.x_offset_m
        return (x + off * math.cos(yaw), y + off * math.sin(yaw)), yaw

    def laser_pose(self):
        x, y, yaw = self.robot.pose
        off = self.lidar.x_offset_m
        return (x + off * math.cos(yaw), y + off * math.sin(yaw)), yaw

    def map_to_odom(self):
        """The map -> odom transform (x, y, yaw) that makes map -> base_link the true pose."""
        xt, yt, tt = self.robot.pose
        xo, yo, to = self.robot.odom_pose
        yaw = wrap_angle(tt - to)
        c, s = math.cos(yaw), math.sin(yaw)
        return xt - (c * xo - s * yo), yt - (s * xo + c * yo), yaw

    # -- dynamics ------------------------------------------------------------------------
    def step(self, dt_s, v_cmd, w_cmd):
        """Advance people and robot by dt under the velocity command (non-finite commands stop)."""
        if not (math.isfinite(v_cmd) and math.isfinite(w_cmd)):
            v_cmd = w_cmd = 0.0
        robot_xy = self.robot.pose[:2]
        standing = abs(self.robot.velocity[0]) <= MOVING_MPS
        for person in self.people:
            person.step(dt_s, robot_xy, may_leave=not (person.is_target and self.hold_target),
                        robot_standing=standing, robot_radius_m=self.robot.radius_m,
                        wall_clearance=self._wall_clearance)
        pose, velocity = self.robot.propose(v_cmd, w_cmd, dt_s)
        self._moving = abs(velocity[0]) > MOVING_MPS
        blocked_by = self._blocking(pose)
        if blocked_by:
            self.robot.stop()                      # a bump: the base stalls instead of passing through
        else:
            self.robot_distance_m += math.dist(self.robot.pose[:2], pose[:2])
            self.robot.commit(pose, velocity, dt_s)
        self.time_s += dt_s
        self._record_contacts(blocked_by)
        if self._moving and self.people:
            clearance = min(math.dist(self.robot.pose[:2], p.position) - self.robot.radius_m - p.radius_m
                            for p in self.people)
            self.min_person_clearance_moving_m = min(self.min_person_clearance_moving_m, clearance)

    def _wall_clearance(self, xy):
        """Clearance (m) of one point from the walls; -1 off the map. Scalar arithmetic: this
        runs a few times per physics step, where numpy's per-call overhead dominated."""
        m = self.map
        c, s = self._map_rotation
        dx, dy = xy[0] - m.origin_x, xy[1] - m.origin_y
        ix = math.floor((c * dx + s * dy) / m.resolution)
        iy = math.floor((-s * dx + c * dy) / m.resolution)
        if not (0 <= ix < m.width and 0 <= iy < m.height):
            return -1.0
        return float(self._wall_distance_m[iy, ix])

    def _contacts(self, pose, margin_m=0.0):
        """Names of what a robot at ``pose`` would touch (or come within ``margin_m`` of)."""
        touching = set()
        radius = self.robot.radius_m + margin_m
        if self._wall_clearance(pose[:2]) < radius:
            touching.add('wall')
        for person in self.people:
            if math.dist(pose[:2], person.position) < radius + person.radius_m:
                touching.add(person.person_id)
        return touching

    def _blocking(self, pose):
        """What stops the proposed motion: a wall, or a person it would get closer to."""
        blocking = set()
        for what in self._contacts(pose):
            if what == 'wall':
                if self._wall_clearance(pose[:2]) < self._wall_clearance(self.robot.pose[:2]):
                    blocking.add(what)
                continue
            person = next(p for p in self.people if p.person_id == what)
            if math.dist(pose[:2], person.position) < math.dist(self.robot.pose[:2], person.position):
                blocking.add(what)
        return blocking

    def _record_contacts(self, blocked_by):
        """Count a collision each time the robot starts touching (or bumping into) something.

        A contact lasts until the robot is CONTACT_MARGIN_M clear again, so a robot
        held against an obstacle makes one collision, not one per step.
        """
        touching = self._contacts(self.robot.pose) | blocked_by
        for what in sorted(touching - self._in_contact):
            moving = what in blocked_by or self._moving     # blocked: it was driving into them
            self.collisions.append(CollisionEvent(self.time_s, what, tuple(self.robot.pose[:2]), moving))
        self._in_contact = (self._in_contact & self._contacts(self.robot.pose, CONTACT_MARGIN_M)) | touching

    # -- sensors -------------------------------------------------------------------------
    def scan(self):
        """LiDAR ranges (m) in beam order; ``inf`` where nothing is within range (REP 117)."""
        lidar = self.lidar
        origin, yaw = self.laser_pose()
        angles = yaw + lidar.angles()
        walls, _ = self.wall_caster.cast(origin, angles, lidar.range_max_m)
        if self.people:
            bodies, _ = cast_circles(origin, angles, [p.position for p in self.people],
                                     [p.radius_m for p in self.people])
            walls = np.minimum(walls, bodies)
        if lidar.noise_std_m > 0:
            walls = walls + self.rng.normal(0.0, lidar.noise_std_m, walls.shape)
        walls[(walls < lidar.range_min_m) | (walls > lidar.range_max_m)] = np.inf
        return walls.astype(np.float32)

    def person_views(self):
        """What the camera draws of each person. The people, sorted by id, look like the sprite
        library's people in its order, so a scenario's list order changes nothing."""
        def bgr(rgb):
            return (rgb[2], rgb[1], rgb[0])
        appearance = {pid: k for k, pid in enumerate(sorted(p.person_id for p in self.people))}
        return [PersonView(p.person_id, p.position, p.radius_m, p.spec.height_m, bgr(p.spec.shirt_rgb),
                           bgr(p.spec.trouser_rgb), bgr(p.spec.skin_rgb), p.is_target,
                           heading_rad=p.heading_rad, walked_m=p.walked_m, speed_mps=math.hypot(*p.velocity),
                           appearance=appearance[p.person_id]) for p in self.people]

    def render_camera(self):
        """(bgr uint8, depth float32 metres with NaN outside range, [TruthBox]) for the current pose."""
        xy, yaw = self.camera_pose()
        image, depth, boxes = self.renderer.render(xy, yaw, self.person_views())
        if self.config.depth_noise_std_m > 0:
            np.add(depth, self._depth_noise(depth.shape), out=depth)   # the renderer's own new array
        return image, depth, boxes

    def _depth_noise(self, shape):
        """Gaussian depth noise (float32, std ``depth_noise_std_m``) for one frame.

        Drawing 300 k normals per frame was a quarter of an evaluation's time: each frame
        takes instead a window at a random offset into a pool of two frames' worth of iid
        normals drawn once, so a frame's pixels are iid and consecutive frames unrelated.
        """
        size = int(np.prod(shape))
        pool = getattr(self, '_depth_noise_pool', None)
        if pool is None or pool.size < 2 * size:
            pool = self.rng.standard_normal(2 * size, dtype=np.float32) * np.float32(self.config.depth_noise_std_m)
            self._depth_noise_pool = pool
        offset = int(self.rng.integers(0, pool.size - size + 1))
        return pool[offset:offset + size].reshape(shape)

    def in_success_region(self):
        region = self.scenario.success
        return region is not None and math.dist(self.robot.pose[:2], region.center) <= region.radius_m
