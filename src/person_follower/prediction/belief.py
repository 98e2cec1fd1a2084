"""A belief over where the lost target is: particles walking the map's free space,
thinned by what the camera saw without finding the target.

Past the paper, whose recovery drives to one extrapolated point: after a loss the
target may be anywhere it could have walked to since, and every camera frame that
does not show it says where it is not (negative information).

1. **Seed** (``TargetBelief.seed``): N particles of position, heading and speed drawn
   round the last observed track (a line fit over the last ``velocity_window_s``),
   a few with a random heading (the target turned back) or stopping.
2. **Walk** (``TargetBelief.advance``): each particle walks on at its speed, its
   heading diffusing; near a wall the component of its heading into the wall is
   removed (people walk along corridors and round corners; head-on it slides either
   way, so a T-junction splits), and a step into a wall slides along it or stays. As
   a side opening (a doorway, a branch) appears beside it, a particle turns into it
   with probability ``branch_probability``. A walking particle stops at the rate
   ``stop_rate_per_s`` and stands an exponentially distributed time of mean ``dwell_mean_s``
   before it walks on (how often and how long the ETH/UCY walkers stand: belief_rates.py).
   Without a map (an open scene) this is a constant-velocity walk with a diffusing heading.
3. **Negative information** (``TargetBelief.observe_unseen``): a CameraView is what
   one frame saw: for each image column the depth of the first surface (from the
   depth image: walls and other people both occlude). A particle inside the field of
   view, within the depth range and in front of its column's surface would have been
   seen: its weight is multiplied by 1 - ``detection_probability``. No column sees past
   the map's walls (``bounded_by_walls``: a wall nearer than the depth camera's minimum
   gives no depth at all). Nothing of the simulator's truth is used, only the depth the
   robot measured and the map it was given.
4. **Viewpoints** (viewpoints.ViewpointPlanner): robot positions scored, with the
   same visibility model (field of view, depth range, occlusion by the map's walls),
   by the mass they would reveal beyond what the camera sees now, per second of travel
   along the planner's route, the particles forecast to the arrival time.

The numbers (speeds, noise, probabilities) are in ``BeliefParams`` and
config/trajectory_predictor.yaml (``belief/``).
"""
import math
from dataclasses import dataclass, field, replace
from typing import List, Optional

import numpy as np
from scipy import ndimage

from follower_nav.geometry import wrap_angle
from follower_nav.ros_params import Bounds, parameter, read_config_strict
from person_follower.prediction.result import GoalHypothesis, PredictionResult
from person_follower.prediction.trajectory import PAPER_NUM_PREDICTED, FreeSpaceCache, validate_history
from person_follower.prediction.viewpoints import Viewpoint, ViewpointPlanner, best_first

TWO_PI = 2.0 * math.pi
UNIT = Bounds(0.0, 1.0)
POSITIVE = Bounds(0.0, low_open=True)
NON_NEGATIVE = Bounds(0.0)


@dataclass(frozen=True)
class BeliefParams:
    """Every tunable of the belief: unit and range as data (follower_nav.ros_params.parameter), their
    meanings in config/trajectory_predictor.yaml (belief/), whose comments must give these ranges."""
    num_particles: int = parameter(2000, '-', Bounds(100, 20000))
    step_s: float = parameter(0.1, 's', POSITIVE)
    velocity_window_s: float = parameter(1.0, 's', POSITIVE)
    heading_window_s: float = parameter(0.25, 's', POSITIVE)
    seed_position_std_m: float = parameter(0.1, 'm', NON_NEGATIVE)
    seed_heading_std_rad: float = parameter(0.2, 'rad', NON_NEGATIVE)
    seed_speed_std_fraction: float = parameter(0.2, '-', NON_NEGATIVE)
    random_heading_fraction: float = parameter(0.02, '-', UNIT)
    stop_fraction: float = parameter(0.02, '-', UNIT)
    stop_rate_per_s: float = parameter(0.0067, '1/s', NON_NEGATIVE)
    dwell_mean_s: float = parameter(2.7, 's', POSITIVE)
    standing_speed_mps: float = parameter(0.15, 'm/s', NON_NEGATIVE)
    walking_speed_mps: float = parameter(0.8, 'm/s', POSITIVE)
    max_speed_mps: float = parameter(3.0, 'm/s', POSITIVE)
    heading_diffusion_rad: float = parameter(0.1, 'rad/sqrt(s)', NON_NEGATIVE)
    speed_diffusion_mps: float = parameter(0.05, 'm/s/sqrt(s)', NON_NEGATIVE)
    speed_relaxation_s: float = parameter(2.0, 's', POSITIVE)
    body_clearance_m: float = parameter(0.2, 'm', NON_NEGATIVE)
    wall_comfort_m: float = parameter(0.5, 'm', POSITIVE, '> body_clearance_m')
    opening_range_m: float = parameter(3.0, 'm', POSITIVE)
    branch_probability: float = parameter(0.35, '-', UNIT)
    opening_lookback_m: float = parameter(1.0, 'm', NON_NEGATIVE)
    dead_end_stop_probability: float = parameter(0.8, '-', UNIT)
    detection_probability: float = parameter(0.85, '-', UNIT)
    person_height_max_m: float = parameter(1.95, 'm', POSITIVE)
    reidentify_legs_height_m: float = parameter(0.5, 'm', NON_NEGATIVE)
    person_half_width_m: float = parameter(0.25, 'm', NON_NEGATIVE)
    occlusion_margin_m: float = parameter(0.1, 'm', NON_NEGATIVE)
    unidentified_person_radius_m: float = parameter(0.6, 'm', NON_NEGATIVE)
    scan_detection_probability: float = parameter(0.0, '-', UNIT)
    scan_person_radius_m: float = parameter(0.2, 'm', POSITIVE)
    scan_margin_m: float = parameter(0.1, 'm', NON_NEGATIVE)
    scan_range_m: float = parameter(6.0, 'm', POSITIVE)
    scan_wait_s: float = parameter(0.3, 's', NON_NEGATIVE)
    scan_map_match_m: float = parameter(0.2, 'm', NON_NEGATIVE)
    scan_blocked_radius_m: float = parameter(0.6, 'm', NON_NEGATIVE)
    scan_standing_s: float = parameter(1.0, 's', NON_NEGATIVE)
    min_range_m: float = parameter(0.5, 'm', NON_NEGATIVE)
    max_range_m: float = parameter(7.0, 'm', POSITIVE, '> min_range_m')
    resample_fraction: float = parameter(0.5, '-', UNIT)
    forecast_particles: int = parameter(400, '-', Bounds(1))
    forecast_horizon_s: float = parameter(8.0, 's', POSITIVE)
    forecast_period_s: float = parameter(0.5, 's', POSITIVE)
    forecast_step_s: float = parameter(0.25, 's', POSITIVE)
    exhausted_evidence: float = parameter(0.02, '-', UNIT)
    max_reseeds: int = parameter(3, '-', Bounds(0, 100))
    reseed_any_heading_fraction: float = parameter(0.5, '-', UNIT)
    reseed_heading_std_rad: float = parameter(0.8, 'rad', NON_NEGATIVE)
    reseed_speed_std_fraction: float = parameter(0.4, '-', NON_NEGATIVE)
    reseed_stop_fraction: float = parameter(0.5, '-', UNIT)
    loss_settle_s: float = parameter(0.3, 's', NON_NEGATIVE)
    # viewpoints
    robot_speed_mps: float = parameter(0.5, 'm/s', POSITIVE)
    robot_turn_radps: float = parameter(0.8, 'rad/s', POSITIVE)
    robot_clearance_m: float = parameter(0.35, 'm', NON_NEGATIVE)
    viewpoint_clearance_m: float = parameter(0.5, 'm', NON_NEGATIVE)
    graph_resolution_m: float = parameter(0.2, 'm', POSITIVE)
    candidate_spacing_m: float = parameter(0.75, 'm', POSITIVE)
    bin_cell_m: float = parameter(0.5, 'm', POSITIVE)
    max_travel_m: float = parameter(20.0, 'm', POSITIVE)
    camera_fov_rad: float = parameter(1.047, 'rad', POSITIVE)
    viewpoint_overhead_s: float = parameter(3.0, 's', POSITIVE)
    hysteresis: float = parameter(1.3, '-', Bounds(1.0))
    release_distance_m: float = parameter(0.5, 'm', POSITIVE)
    near_last_seen_radius_m: float = parameter(1.0, 'm', POSITIVE)
    seed: int = parameter(0, '-', Bounds(0))

    @classmethod
    def from_dict(cls, values):
        """From a mapping of belief/'s keys (some or all), read as the node reads ~belief/: a key
        not declared, of the wrong type or outside its range is a ParamError naming it."""
        return read_config_strict(cls, dict(values or {}), '~belief/', required=False)

    def validate(self):
        def need(name, ok, what):
            if not ok:
                raise ValueError('belief parameter %s = %r: must be %s' % (name, getattr(self, name), what))
        for name in ('num_particles', 'forecast_particles'):
            need(name, getattr(self, name) >= 1, '>= 1')
        for name in ('step_s', 'velocity_window_s', 'heading_window_s', 'max_speed_mps', 'speed_relaxation_s',
                     'wall_comfort_m',
                     'opening_range_m', 'max_range_m', 'forecast_horizon_s', 'forecast_period_s',
                     'forecast_step_s',
                     'robot_speed_mps', 'robot_turn_radps', 'graph_resolution_m', 'candidate_spacing_m',
                     'max_travel_m', 'bin_cell_m', 'camera_fov_rad', 'viewpoint_overhead_s',
                     'near_last_seen_radius_m', 'walking_speed_mps', 'dwell_mean_s', 'release_distance_m',
                     'person_height_max_m', 'scan_person_radius_m', 'scan_range_m'):
            need(name, getattr(self, name) > 0, '> 0')
        for name in ('seed_position_std_m', 'seed_heading_std_rad', 'seed_speed_std_fraction',
                     'heading_diffusion_rad', 'speed_diffusion_mps', 'body_clearance_m',
                     'occlusion_margin_m', 'min_range_m', 'robot_clearance_m', 'viewpoint_clearance_m',
                     'standing_speed_mps', 'stop_rate_per_s', 'opening_lookback_m', 'unidentified_person_radius_m',
                     'loss_settle_s',
                     'seed', 'person_half_width_m', 'max_reseeds', 'reidentify_legs_height_m', 'reseed_heading_std_rad',
                     'reseed_speed_std_fraction', 'scan_margin_m', 'scan_wait_s', 'scan_map_match_m',
                     'scan_blocked_radius_m', 'scan_standing_s'):
            need(name, getattr(self, name) >= 0, '>= 0')
        for name in ('random_heading_fraction', 'stop_fraction', 'branch_probability', 'detection_probability',
                     'resample_fraction', 'exhausted_evidence', 'dead_end_stop_probability',
                     'reseed_any_heading_fraction', 'reseed_stop_fraction', 'scan_detection_probability'):
            need(name, 0.0 <= getattr(self, name) <= 1.0, 'in [0, 1]')
        need('random_heading_fraction', self.random_heading_fraction + self.stop_fraction <= 1.0,
             'such that random_heading_fraction + stop_fraction <= 1')
        need('wall_comfort_m', self.wall_comfort_m > self.body_clearance_m, '> body_clearance_m')
        need('max_range_m', self.max_range_m > self.min_range_m, '> min_range_m')
        need('hysteresis', self.hysteresis >= 1.0, '>= 1')


# ---------------------------------------------------------------------------------- the map
class WalkableSpace:
    """Where a person can walk in one OccupancyMap: clearance to walls, its gradient and side openings.

    Occupied and unknown cells are walls. Directions are the 16 compass directions;
    ``open[d]`` is True at a cell from which the free space extends at least
    ``opening_range_m`` in direction d.
    """

    DIRECTIONS = 16

    def __init__(self, occupancy_map, body_clearance_m, opening_range_m):
        self.map = occupancy_map
        self.resolution = occupancy_map.resolution
        free = occupancy_map.free_mask()
        # Distance from a cell centre to the nearest non-free cell's edge (the grid's edge counts).
        centre_to_centre, nearest = ndimage.distance_transform_edt(np.pad(free, 1), return_indices=True)
        self.clearance_m = ((centre_to_centre[1:-1, 1:-1] - 0.5) * self.resolution).clip(min=0.0)
        self.clearance_m[~free] = 0.0
        smooth = ndimage.gaussian_filter(self.clearance_m, 1.0)
        grad_y, grad_x = np.gradient(smooth)
        norm = np.hypot(grad_x, grad_y)
        norm[norm < 1e-9] = 1.0
        c, s = math.cos(occupancy_map.origin_yaw), math.sin(occupancy_map.origin_yaw)
        gx, gy = grad_x / norm, grad_y / norm
        self.gradient = np.stack([c * gx - s * gy, s * gx + c * gy], axis=-1)     # world frame, away from walls
        self.walkable = self.clearance_m >= body_clearance_m
        # Nearest walkable cell of every cell (to put a seed measured inside a wall back in free space).
        _, self._nearest_walkable = ndimage.distance_transform_edt(~self.walkable, return_indices=True)
        self.has_walkable = bool(self.walkable.any())
        self.direction_angles = np.arange(self.DIRECTIONS) * TWO_PI / self.DIRECTIONS
        self.open = self._openings(opening_range_m)
        self._flatten()

    def _openings(self, range_m):
        height, width = self.walkable.shape
        steps = max(1, int(math.ceil(range_m / self.resolution)))
        result = np.zeros((self.DIRECTIONS,) + self.walkable.shape, dtype=bool)
        for d, angle in enumerate(self.direction_angles):
            ok = self.walkable.copy()
            for k in range(1, steps + 1):
                dx = int(round(k * math.cos(angle + self.map.origin_yaw)))
                dy = int(round(k * math.sin(angle + self.map.origin_yaw)))
                shifted = np.zeros_like(ok)
                ys, yd = (slice(dy, height), slice(0, height - dy)) if dy >= 0 else \
                    (slice(0, height + dy), slice(-dy, height))
                xs, xd = (slice(dx, width), slice(0, width - dx)) if dx >= 0 else \
                    (slice(0, width + dx), slice(-dx, width))
                shifted[yd, xd] = self.walkable[ys, xs]
                ok &= shifted
            result[d] = ok
        return result

    def _flatten(self):
        """Flat copies of the fields with one extra 'outside the map' cell at the end."""
        height, width = self.walkable.shape
        self._shape = (height, width)
        self._outside = height * width
        self._clearance_flat = np.append(self.clearance_m.ravel(), 0.0)
        self._walkable_flat = np.append(self.walkable.ravel(), False)
        self._gradient_flat = np.vstack([self.gradient.reshape(-1, 2), np.zeros((1, 2))])
        self._open_flat = np.hstack([self.open.reshape(self.DIRECTIONS, -1),
                                     np.zeros((self.DIRECTIONS, 1), dtype=bool)])
        m = self.map
        self._cos, self._sin = math.cos(m.origin_yaw) / m.resolution, math.sin(m.origin_yaw) / m.resolution
        self._origin = (m.origin_x, m.origin_y)

    def index(self, xy):
        """Flat cell index of each world point (N, 2); points off the map get the 'outside' cell."""
        dx = xy[:, 0] - self._origin[0]
        dy = xy[:, 1] - self._origin[1]
        ix = np.floor(self._cos * dx + self._sin * dy).astype(np.int64)
        iy = np.floor(-self._sin * dx + self._cos * dy).astype(np.int64)
        height, width = self._shape
        inside = (ix >= 0) & (ix < width) & (iy >= 0) & (iy < height)
        return np.where(inside, iy * width + ix, self._outside)

    def cells(self, xy):
        """(ix, iy, inside) of world points (N, 2)."""
        index = self.index(np.asarray(xy, dtype=float).reshape(-1, 2))
        inside = index < self._outside
        index = np.where(inside, index, 0)
        return index % self._shape[1], index // self._shape[1], inside

    def clearance_at(self, xy, index=None):
        return self._clearance_flat[self.index(xy) if index is None else index]

    def is_walkable(self, xy, index=None):
        return self._walkable_flat[self.index(xy) if index is None else index]

    def gradient_at(self, xy, index=None):
        return self._gradient_flat[self.index(xy) if index is None else index]

    def is_open(self, xy, angles_rad, index=None):
        """Whether the free space extends opening_range_m from each point along its angle."""
        d = np.round(np.mod(angles_rad, TWO_PI) * (self.DIRECTIONS / TWO_PI)).astype(np.int64) % self.DIRECTIONS
        return self._open_flat[d, self.index(xy) if index is None else index]

    def dead_end(self, xy, index=None):
        """Whether each point (N, 2) is at a dead end: the directions in which the free space extends
        opening_range_m all lie within 45 deg of one another's mean (only back the way it came: the end of
        a corridor, a room's corner), or there are none. A corridor, a junction or the outer corner of a
        turn has open directions farther apart."""
        index = self.index(xy) if index is None else index
        open_ = self._open_flat[:, index].T                       # (N, 16)
        unit = np.exp(1j * self.direction_angles)
        mean = np.angle(open_ @ unit)                              # circular mean of the open directions
        apart = np.abs(np.angle(np.exp(1j * (self.direction_angles[None, :] - mean[:, None]))))
        return ~np.any(open_ & (apart > 0.25 * math.pi + 1e-6), axis=1)

    def nearest_walkable(self, xy):
        """The centre of the walkable cell nearest to each point (the point itself when walkable)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        out = xy.copy()
        ix, iy, inside = self.cells(xy)
        fix = inside & ~self.walkable[iy, ix]
        if np.any(fix) and self.has_walkable:
            ny = self._nearest_walkable[0][iy[fix], ix[fix]]
            nx = self._nearest_walkable[1][iy[fix], ix[fix]]
            out[fix] = self.map.cell_to_world(np.column_stack([nx, ny]))
        return out


# ---------------------------------------------------------------------------------- the camera
@dataclass
class CameraView:
    """What one camera frame saw (all in the map frame).

    ``bearings_rad`` (k,), ascending: the horizontal angle of each sampled image column
    from the optical axis, left positive. ``depths_m`` (k,): forward depth (along the
    axis) of the first surface that column saw at the height of a person's body; inf
    where it measured nothing (the belief then bounds it by the map's walls,
    ``bounded_by_walls``). ``people_xy`` (p, 2): where the frame
    showed people the identifier did not take for the target (bystanders, or the target
    not recognised in this frame): the frame proves nothing round them.
    ``fy_px``, ``cy_px``, ``camera_height_m``: the camera's vertical focal length and
    principal row and its optical centre's height above the floor (NaN: unknown), which
    give the nearest depth at which a standing person's head is inside the image
    (``identification_near_m``): nearer, the box is cut by the image's top and the frame
    proves nothing there. ``image_height_px`` (NaN: unknown) gives, with them, the nearest depth at
    which a standing person's legs are in the image (``legs_near_m``): nearer, the target is seen
    but not re-identified, so a viewpoint gets no credit for it (``reidentify_near_m``).
    """
    stamp_s: float
    origin_xy: tuple
    yaw_rad: float
    bearings_rad: np.ndarray
    depths_m: np.ndarray
    people_xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    fy_px: float = float('nan')
    cy_px: float = float('nan')
    camera_height_m: float = float('nan')
    image_height_px: float = float('nan')

    def __post_init__(self):
        self.bearings_rad = np.asarray(self.bearings_rad, dtype=float).reshape(-1)
        self.depths_m = np.asarray(self.depths_m, dtype=float).reshape(-1)
        people = np.asarray(self.people_xy, dtype=float).reshape(-1, 2)
        self.people_xy = people[np.all(np.isfinite(people), axis=1)]
        if self.bearings_rad.size < 2 or self.bearings_rad.shape != self.depths_m.shape:
            raise ValueError('a camera view needs >= 2 columns of bearing and depth, got %s and %s'
                             % (self.bearings_rad.shape, self.depths_m.shape))
        if np.any(np.diff(self.bearings_rad) <= 0):
            order = np.argsort(self.bearings_rad)
            self.bearings_rad, self.depths_m = self.bearings_rad[order], self.depths_m[order]
        self.depths_m = np.where(np.isnan(self.depths_m), np.inf, self.depths_m)
        if not (math.isfinite(self.stamp_s) and all(math.isfinite(v) for v in self.origin_xy)
                and math.isfinite(self.yaw_rad)):
            raise ValueError('camera view pose or stamp is not finite')

    @property
    def left_rad(self):
        """Bearing (rad, left positive) of the image's leftmost column: the field of view from camera_info."""
        return float(self.bearings_rad[-1])

    @property
    def right_rad(self):
        """Bearing (rad, negative) of the image's rightmost column."""
        return float(self.bearings_rad[0])

    def near_m(self, params):
        """Nearest forward depth (m) at which this frame would have shown a standing person whole enough to
        identify: the depth camera's own minimum, or, farther, where the tallest person's head leaves the image."""
        return max(params.min_range_m, identification_near_m(self.fy_px, self.cy_px, self.camera_height_m,
                                                             params.person_height_max_m))

    def reidentify_near_m(self, params):
        """Nearest forward depth (m) from which this camera would re-identify a standing target, not only see
        it: near_m, or, farther, where the image's bottom row reaches down to reidentify_legs_height_m above the
        floor (legs_near_m). A new track must show the legs the identifier's model knows (its legs region lies
        1.05-1.35 m under the head top: 0.40-0.70 m above the floor for a 1.75 m person); nearer, they are below the
        image, an unverified cue, and the target scores under the re-identification bar (fresh10_t_right_stop_by_wall
        episode 4: the target 1.2-1.9 m ahead, in view and located, P 0.65-0.74 against 0.8, never identified; its
        legs were described from 2.16 m and farther, never from 2.14 m or nearer; 0.5 m gives 2.25 m).
        Viewpoints are credited from this depth (negative information from near_m: a person nearer is still
        detected and located, so the frame proves nothing round them, unidentified_person_radius_m)."""
        return max(self.near_m(params), legs_near_m(self.fy_px, self.cy_px, self.image_height_px,
                                                    self.camera_height_m, params.reidentify_legs_height_m))

    def seen(self, xy, params):
        """Boolean per point (N, 2): a person standing there would have been in this frame, whole: its body's
        width (person_half_width_m each side) inside the image's columns, its head below the image's top
        (near_m), within the depth range and in front of the surface its column saw."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        rel = xy - np.asarray(self.origin_xy, dtype=float)
        forward = rel[:, 0] * c + rel[:, 1] * s
        left = -rel[:, 0] * s + rel[:, 1] * c
        bearing = np.arctan2(left, forward)
        # Half the body's angular width at its depth: a person whose box the image's side cuts is not
        # there whole (the identifier sees a sliver, or nothing).
        half = np.arctan2(params.person_half_width_m, np.maximum(forward, 1e-6))
        in_view = (forward > 0) & (bearing - half >= self.bearings_rad[0]) & (bearing + half <= self.bearings_rad[-1])
        column = np.clip(np.searchsorted(self.bearings_rad, bearing), 0, self.bearings_rad.size - 1)
        in_range = (forward >= self.near_m(params)) & (forward <= params.max_range_m)
        unoccluded = forward <= self.depths_m[column] - params.occlusion_margin_m
        seen = in_view & in_range & unoccluded
        if self.people_xy.size:
            # A person there who was not identified may be the target, unrecognised (seen from a
            # new side, half hidden, in other light): the frame only shows the target is not
            # elsewhere.
            gap = np.hypot(xy[:, None, 0] - self.people_xy[None, :, 0], xy[:, None, 1] - self.people_xy[None, :, 1])
            seen &= ~np.any(gap <= params.unidentified_person_radius_m, axis=1)
        return seen


def whole_body_offsets(range_m, left_rad, right_rad, half_width_m, near_m):
    """(lo, hi) arrays: the bearings of a point from the optical axis (rad, left positive) between which a
    person standing range_m away (horizontally) is inside the image whole, as CameraView.seen counts it: its
    body (half_width_m each side, at its forward depth range cos(offset)) between the image's outermost columns
    (left_rad > right_rad, their bearings) and its forward depth at least near_m. lo > hi where no look shows
    the person whole (nearer than near_m, or wider than the image). The inverse of seen for one look: the
    viewpoints credit a patch for the looks in which a frame would take its mass away, no other.

    The edge solves o + atan(half_width / (range cos o)) = limit by fixed-point steps from the flat-ground
    value; an odd number of them lands below the root (never credit what the camera does not see whole)."""
    r = np.maximum(np.asarray(range_m, dtype=float), 1e-9)
    near_limit = np.arccos(np.clip(float(near_m) / r, 0.0, 1.0))     # forward depth >= near_m

    def edge(limit):
        o = limit - np.arctan2(half_width_m, r)
        for _ in range(3):
            o = limit - np.arctan2(half_width_m, r * np.cos(np.clip(o, -1.5, 1.5)))
        return o

    hi = np.minimum(edge(float(left_rad)), near_limit)
    lo = np.maximum(-edge(-float(right_rad)), -near_limit)
    empty = r < float(near_m)
    return np.where(empty, 1.0, lo), np.where(empty, -1.0, hi)


def identification_near_m(fy_px, cy_px, camera_height_m, person_height_m):
    """Nearest forward depth (m) at which the top of a person person_height_m tall, standing on the floor, is
    inside the image of a horizontal camera camera_height_m above the floor (row cy_px - fy_px * (person
    - camera) / depth >= 0); 0 when the camera is above the head or a value is unknown (NaN).

    Nearer, the person's box is cut by the image's top: the detector and identifier see a torso without a
    head (stop_past_corner episode 4: the target 0.65-0.8 m from the camera was not identified)."""
    values = (fy_px, cy_px, camera_height_m, person_height_m)
    if not all(math.isfinite(v) for v in values) or cy_px <= 0 or fy_px <= 0:
        return 0.0
    return max(0.0, person_height_m - camera_height_m) * fy_px / cy_px


def legs_near_m(fy_px, cy_px, image_height_px, camera_height_m, legs_height_m):
    """Nearest forward depth (m) at which a point legs_height_m above the floor is inside the image of a
    horizontal camera camera_height_m above the floor: on or above the bottom row, cy_px + fy_px * (camera -
    legs) / depth <= image_height_px - 1. 0 when the camera is at or below that height, legs_height_m is 0, or a
    value is unknown (NaN)."""
    values = (fy_px, cy_px, image_height_px, camera_height_m, legs_height_m)
    if not all(math.isfinite(v) for v in values) or fy_px <= 0 or legs_height_m <= 0:
        return 0.0
    below_px = image_height_px - 1.0 - cy_px
    if below_px <= 0:
        return 0.0
    return max(0.0, camera_height_m - legs_height_m) * fy_px / below_px


def view_from_depth_image(stamp_s, depth_m, fx, cx, cy, origin_xy, yaw_rad, band_rows=10, column_step=4,
                          people_xy=(), fy=None, camera_height_m=float('nan')):
    """A CameraView from a depth image (metres, NaN/0 invalid) and the camera's pose in the map.

    The horizon band (rows cy +- band_rows, where a standing person's chest and head
    are for a camera at head height) gives each column's first surface: the band's
    median of the valid depths; a column with no valid depth in the band saw nothing
    within range (inf). ``yaw_rad`` is the optical axis's heading in the map; ``fy`` (fx when not
    given) and ``camera_height_m`` give the view its near limit (CameraView.near_m).
    """
    depth = np.asarray(depth_m, dtype=np.float32)
    if depth.ndim != 2 or depth.size == 0:
        raise ValueError('depth image must be 2D, got shape %s' % (depth.shape,))
    height, width = depth.shape
    top = int(max(0, math.floor(cy - band_rows)))
    bottom = int(min(height, math.ceil(cy + band_rows) + 1))
    columns = np.arange(column_step // 2, width, column_step)
    band = depth[top:bottom][:, columns].astype(float)
    band[~np.isfinite(band) | (band <= 0)] = np.nan
    valid = np.isfinite(band).any(axis=0)
    depths = np.full(columns.size, np.inf)
    if np.any(valid):
        depths[valid] = np.nanmedian(band[:, valid], axis=0)
    bearings = np.arctan2(cx - columns.astype(float), fx)
    return CameraView(stamp_s, (float(origin_xy[0]), float(origin_xy[1])), float(yaw_rad),
                      bearings[::-1], depths[::-1], np.asarray(people_xy, dtype=float).reshape(-1, 2),
                      float(fx if fy is None else fy), float(cy), float(camera_height_m), float(height))


def optical_axis_yaw(quaternion_xyzw):
    """Heading in the map of an optical frame's z axis (its viewing direction), or None when it
    does not look roughly horizontally."""
    qx, qy, qz, qw = quaternion_xyzw
    zx = 2.0 * (qx * qz + qw * qy)
    zy = 2.0 * (qy * qz - qw * qx)
    if math.hypot(zx, zy) < 0.3:
        return None
    return math.atan2(zy, zx)


def bounded_by_walls(view: CameraView, wall_caster, max_range_m: float) -> CameraView:
    """The view with each column that measured no depth (inf) ending at the first wall of the map along it
    (its forward depth: the ray's range times the cosine of the column's bearing; inf where there is none
    within max_range_m). The columns that measured a depth keep it: no surface is seen behind a wall.

    A column without a valid depth is inf (``view_from_depth_image``), and the depth camera gives none for a
    surface nearer than its minimum (the simulator's 0.35 m) as for one beyond its maximum: a camera turning
    0.3 m from a wall's corner counted the corridor behind the wall as seen and refuted all the belief there
    (fresh18_t_split seed 20 episode 4 at 15.7-16.0 s: 60-82 of 160 columns without depth, the whole belief
    "seen" in three frames, re-seeded, the target found 6.4 s later 4.4 m up that corridor). The map's walls
    are known: the camera sees through none of them. wall_caster: a GridRayCaster of the map's walls
    (ViewpointPlanner.wall_caster)."""
    unmeasured = np.isinf(view.depths_m)
    if not unmeasured.any():
        return view
    bearings = view.bearings_rad[unmeasured]
    ranges, _ = wall_caster.cast(view.origin_xy, view.yaw_rad + bearings, max_range_m)
    depths = view.depths_m.copy()
    depths[unmeasured] = ranges * np.cos(bearings)
    return replace(view, depths_m=depths)


def view_from_camera(stamp_s, depth_m, fx, cx, cy, translation, quaternion_xyzw, band_rows=10, column_step=4,
                     people_xy=(), fy=None, floor_z_m=0.0):
    """A CameraView from a depth image and the optical frame's pose in the map (translation xyz,
    quaternion xyzw), as the node and the lockstep pipeline both have them; None when the camera
    does not look horizontally. The camera's height is the translation's z above floor_z_m."""
    yaw = optical_axis_yaw(quaternion_xyzw)
    if yaw is None:
        return None
    height_m = float(translation[2]) - floor_z_m if len(translation) > 2 else float('nan')
    return view_from_depth_image(stamp_s, depth_m, fx, cx, cy, translation[:2], yaw, band_rows, column_step,
                                 people_xy, fy=fy, camera_height_m=height_m)


@dataclass
class ScanView:
    """One planar laser scan in the map frame: beam k leaves ``origin_xy`` at heading ``yaw_rad`` +
    ``angle_min_rad`` + k ``angle_increment_rad`` and returned at ``ranges_m[k]`` (inf or NaN: nothing between
    ``range_min_m`` and ``range_max_m``).

    The laser sees people the camera does not: all round, and nearer than a standing person fits in the image
    (fresh14_hall_behind_pillar episode 4 of session 15: the target stood 0.5-1.2 m from the camera, never in the
    frame's people, and the robot was sent five times in 14 s to a viewpoint 0.46 m from it). Where its beams
    went on past a place, nobody stood there: a person there would have returned them (``clears``).
    """
    stamp_s: float
    origin_xy: tuple
    yaw_rad: float
    angle_min_rad: float
    angle_increment_rad: float
    ranges_m: np.ndarray
    range_min_m: float = 0.0
    range_max_m: float = float('inf')

    def __post_init__(self):
        self.ranges_m = np.asarray(self.ranges_m, dtype=float).reshape(-1)
        values = (self.stamp_s, self.origin_xy[0], self.origin_xy[1], self.yaw_rad, self.angle_min_rad,
                  self.angle_increment_rad)
        if self.ranges_m.size < 2 or not all(math.isfinite(float(v)) for v in values) \
                or self.angle_increment_rad <= 0 or not self.range_max_m > self.range_min_m >= 0:
            raise ValueError('a scan needs >= 2 beams, a finite pose, stamp and angles, a positive increment and '
                             '0 <= range_min < range_max')
        bad = ~np.isfinite(self.ranges_m) | (self.ranges_m < self.range_min_m) | (self.ranges_m > self.range_max_m)
        self.ranges_m = np.where(bad, np.inf, self.ranges_m)

    def clears(self, xy, params):
        """Boolean per point (N, 2): a person (radius scan_person_radius_m) standing there would have returned
        this scan's beams, and every beam across that body went on farther than its near side (less
        scan_margin_m): nobody stood there. Only within scan_range_m and the laser's own range (its near side
        beyond range_min_m), inside the beams' span; and nearer the laser than robot_clearance_m +
        scan_person_radius_m, where the robot itself is."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        n = self.ranges_m.size
        radius = params.scan_person_radius_m
        rel = xy - np.asarray(self.origin_xy, dtype=float)
        distance = np.hypot(rel[:, 0], rel[:, 1])
        bearing = np.mod(np.arctan2(rel[:, 1], rel[:, 0]) - self.yaw_rad - self.angle_min_rad, TWO_PI)
        full_circle = n * self.angle_increment_rad >= TWO_PI - 1e-6
        centre = np.round(bearing / self.angle_increment_rad).astype(np.int64)
        span = full_circle | (centre <= n - 1)
        near_side = distance - radius
        ok = span & (near_side >= self.range_min_m) & (distance <= min(params.scan_range_m, self.range_max_m))
        # Nobody stands where the robot is (the laser on it; its body robot_clearance_m round it): nearer than
        # the laser's minimum its beams say nothing, and the mass there would stay on the robot.
        out = distance < params.robot_clearance_m + radius
        ok &= ~out
        if not ok.any():
            return out
        half = np.arcsin(np.clip(radius / np.maximum(distance[ok], radius), 0.0, 1.0))
        width = np.floor(half / self.angle_increment_rad).astype(np.int64)
        need = near_side[ok] + params.scan_margin_m
        passed = np.ones(width.size, dtype=bool)
        for k in range(-int(width.max()), int(width.max()) + 1):
            beam = centre[ok] + k
            beam = np.mod(beam, n) if full_circle else np.clip(beam, 0, n - 1)
            passed &= (np.abs(k) > width) | (self.ranges_m[beam] >= need)
        out[np.nonzero(ok)[0]] = passed
        return out

    def points_xy(self):
        """(N, 2) map positions of the beams' returns (those within range)."""
        k = np.nonzero(np.isfinite(self.ranges_m))[0]
        angle = self.yaw_rad + self.angle_min_rad + k * self.angle_increment_rad
        r = self.ranges_m[k]
        return np.column_stack([self.origin_xy[0] + r * np.cos(angle), self.origin_xy[1] + r * np.sin(angle)])


def scan_view(stamp_s, ranges_m, angle_min_rad, angle_increment_rad, range_min_m, range_max_m, laser_pose):
    """A ScanView from a LaserScan's fields and the laser's pose (x, y, yaw) in the map."""
    x, y, yaw = laser_pose
    return ScanView(float(stamp_s), (float(x), float(y)), float(yaw), float(angle_min_rad),
                    float(angle_increment_rad), np.asarray(ranges_m, dtype=float), float(range_min_m),
                    float(range_max_m))


# ---------------------------------------------------------------------------------- the particles
class TargetBelief:
    """Particles of where the lost target is (no rospy; numpy in, numpy out)."""

    def __init__(self, params: BeliefParams, space: Optional[WalkableSpace], rng=None):
        self.params = params
        self.space = space
        self.rng = rng if rng is not None else np.random.default_rng(params.seed)
        self.time_s = self.seed_time_s = None
        self.last_seen_xy = None
        self.log_evidence = 0.0
        self.frames_seen = 0
        self.reseeds = 0
        self._track = None        # (heading, speed) of the last observed track, for a re-seed
        self._forecast_seed = None  # the forecasts' own random draws, the same for every ask (see forecast)
        n = params.num_particles
        self.xy = np.zeros((n, 2))
        self.heading = np.zeros(n)
        self.speed = np.zeros(n)
        self.walk_speed = np.zeros(n)
        self.dwell_left = np.zeros(n)       # s: > 0 while a particle stands out a dwell (then walks on)
        self.resume_speed = np.zeros(n)     # m/s: the walking speed it walks on at after the dwell
        self.weights = np.full(n, 1.0 / n)
        self.left_open = np.zeros(n, dtype=bool)
        self.right_open = np.zeros(n, dtype=bool)

    @property
    def active(self):
        return self.time_s is not None

    # -- seeding -------------------------------------------------------------------
    def seed(self, times_s, positions_m):
        """Start from the last observed track (times (k,), positions (k, 2), k >= 2)."""
        p = self.params
        n = p.num_particles
        times_s = np.asarray(times_s, dtype=float)
        positions_m = np.asarray(positions_m, dtype=float)
        position, velocity = track_velocity(times_s, positions_m, p.velocity_window_s)
        speed0 = float(np.hypot(*velocity))
        heading0 = seed_heading(times_s, positions_m, velocity, p.heading_window_s)
        rng = self.rng
        self.time_s = self.seed_time_s = float(times_s[-1])
        self.last_seen_xy = position.copy()
        self.log_evidence = 0.0
        self.frames_seen = 0
        self.reseeds = 0
        self._track = (heading0, speed0)
        self._forecast_seed = int(rng.integers(2 ** 63))
        self.xy = position + rng.normal(0.0, p.seed_position_std_m, (n, 2))
        if self.space is not None:
            self.xy = self.space.nearest_walkable(self.xy)
        kind = rng.random(n)
        random_heading = kind < p.random_heading_fraction
        stopping = (kind >= p.random_heading_fraction) & (kind < p.random_heading_fraction + p.stop_fraction)
        if speed0 < p.standing_speed_mps:
            # A standing target: any direction, at a walking speed if it starts walking.
            self.heading = rng.uniform(-math.pi, math.pi, n)
            self.walk_speed = np.abs(rng.normal(p.walking_speed_mps, 0.2 * p.walking_speed_mps, n))
            self.walk_speed[rng.random(n) < 0.5] = 0.0
            self.speed = self.walk_speed * 0.5
        else:
            self.heading = heading0 + rng.normal(0.0, p.seed_heading_std_rad, n)
            self.heading[random_heading] = rng.uniform(-math.pi, math.pi, np.count_nonzero(random_heading))
            self.walk_speed = speed0 * (1.0 + rng.normal(0.0, p.seed_speed_std_fraction, n))
            self.speed = self.walk_speed.copy()
        self.walk_speed[stopping] = 0.0
        self.walk_speed = np.clip(self.walk_speed, 0.0, p.max_speed_mps)
        self.speed = np.clip(self.speed, 0.0, p.max_speed_mps)
        self.dwell_left, self.resume_speed = np.zeros(n), np.zeros(n)
        self.weights = np.full(n, 1.0 / n)
        self._reset_openings(p.opening_lookback_m)

    def reseed(self, time_s):
        """The camera has seen nearly all of the belief without the target (it is exhausted): start again
        from the last observed position with wide spreads, walked on to time_s, rather than give up.

        The seed's model of the walk was wrong (the target turned where few particles did, stopped
        sooner, walked slower or faster): a fraction ``reseed_any_heading_fraction`` of the particles
        takes any heading, the rest the track's heading with ``reseed_heading_std_rad``; speeds spread
        by ``reseed_speed_std_fraction`` round the track's (a standing track's: walking_speed_mps); a
        fraction ``reseed_stop_fraction`` stops at a time drawn uniformly since the loss, so the new
        particles cover every place the target could have reached on foot, at every distance along the
        way. Walked through the map as the seed is; the frames already seen are not replayed (the next
        ones thin what they show again). The evidence starts again at 1.
        """
        p = self.params
        n = p.num_particles
        rng = self.rng
        time_s = max(float(time_s), self.seed_time_s)
        elapsed_s = time_s - self.seed_time_s
        heading0, speed0 = self._track if self._track is not None else (0.0, 0.0)
        xy = self.last_seen_xy + rng.normal(0.0, p.seed_position_std_m, (n, 2))
        if self.space is not None:
            xy = self.space.nearest_walkable(xy)
        heading = heading0 + rng.normal(0.0, p.reseed_heading_std_rad, n)
        any_heading = rng.random(n) < p.reseed_any_heading_fraction
        heading[any_heading] = rng.uniform(-math.pi, math.pi, np.count_nonzero(any_heading))
        base_mps = speed0 if speed0 >= p.standing_speed_mps else p.walking_speed_mps
        walk_speed = np.clip(base_mps * (1.0 + rng.normal(0.0, p.reseed_speed_std_fraction, n)), 0.0,
                             p.max_speed_mps)
        stop_at = np.where(rng.random(n) < p.reseed_stop_fraction, rng.uniform(0.0, elapsed_s, n), np.inf)
        self.xy, self.heading, self.walk_speed, self.speed = xy, heading, walk_speed, walk_speed.copy()
        self.dwell_left, self.resume_speed = np.zeros(n), np.zeros(n)
        self._reset_openings(p.opening_lookback_m)
        steps = int(math.ceil(elapsed_s / p.step_s - 1e-9))
        t = 0.0
        for _ in range(steps):
            dt = elapsed_s / steps
            self._step(dt)
            t += dt
            stopped = stop_at <= t
            self.speed[stopped] = 0.0
            self.walk_speed[stopped] = 0.0
            self.dwell_left[stopped] = 0.0      # these stay (the re-seed's own stops)
        self.time_s = time_s
        self.weights = np.full(n, 1.0 / n)
        self.log_evidence = 0.0
        self.reseeds += 1

    def _reset_openings(self, lookback_m=0.0):
        """Which side openings each particle already walks beside (those do not make it turn).

        With lookback_m, an opening counts as beside the particle only if it was open all along the
        last lookback_m of its way (back along its heading): a target lost just as it reached a doorway
        (the loss is noticed a few tenths of a second after the last sighting) may still turn into it.
        """
        if self.space is None:
            self.left_open = np.ones(self.xy.shape[0], dtype=bool)
            self.right_open = np.ones(self.xy.shape[0], dtype=bool)
            return
        space, heading = self.space, self.heading
        self.left_open = space.is_open(self.xy, heading + 0.5 * math.pi)
        self.right_open = space.is_open(self.xy, heading - 0.5 * math.pi)
        back = np.column_stack([-np.cos(heading), -np.sin(heading)])
        step_m = space.resolution
        for k in range(1, int(math.floor(lookback_m / step_m + 1e-9)) + 1):
            behind = self.xy + back * (k * step_m)
            index = space.index(behind)
            walkable = space.is_walkable(behind, index)    # behind a wall the target was not
            self.left_open &= space.is_open(behind, heading + 0.5 * math.pi, index) | ~walkable
            self.right_open &= space.is_open(behind, heading - 0.5 * math.pi, index) | ~walkable

    # -- motion --------------------------------------------------------------------
    def advance(self, time_s):
        """Walk every particle on to time_s (no-op for an earlier time)."""
        if not self.active:
            raise RuntimeError('the belief has not been seeded')
        total = float(time_s) - self.time_s
        if total <= 0:
            return
        steps = max(1, int(math.ceil(total / self.params.step_s - 1e-9)))
        dt = total / steps
        for _ in range(steps):
            self._step(dt)
        self.time_s = float(time_s)

    def _step(self, dt):
        self._walk(self.xy, self.heading, self.speed, self.walk_speed, self.left_open, self.right_open, dt,
                   self.rng, self.dwell_left, self.resume_speed)

    def _walk(self, xy, heading, speed, walk_speed, left_open, right_open, dt, rng, dwell_left, resume_speed):
        """One step of the walk on the given state arrays, in place."""
        p = self.params
        n = xy.shape[0]
        sqrt_dt = math.sqrt(dt)
        self._stop_and_dwell(speed, walk_speed, dwell_left, resume_speed, dt, rng)
        heading += rng.normal(0.0, p.heading_diffusion_rad * sqrt_dt, n)
        speed += (walk_speed - speed) * min(1.0, dt / p.speed_relaxation_s) \
            + rng.normal(0.0, p.speed_diffusion_mps * sqrt_dt, n) * (walk_speed > 0)
        np.clip(speed, 0.0, p.max_speed_mps, out=speed)
        space = self.space
        if space is None:
            xy[:, 0] += speed * np.cos(heading) * dt
            xy[:, 1] += speed * np.sin(heading) * dt
            return
        index = space.index(xy)
        # Side openings appearing beside a walker: it may turn into them.
        new_left = space.is_open(xy, heading + 0.5 * math.pi, index)
        new_right = space.is_open(xy, heading - 0.5 * math.pi, index)
        appear_left = new_left & ~left_open
        appear_right = new_right & ~right_open
        turn = (appear_left | appear_right) & (rng.random(n) < p.branch_probability) & (speed > 0.05)
        if np.any(turn):
            both = appear_left & appear_right
            go_left = np.where(both, rng.random(n) < 0.5, appear_left)
            side = np.where(go_left, 0.5 * math.pi, -0.5 * math.pi)
            heading[turn] = heading[turn] + side[turn] + rng.normal(0.0, 0.15, np.count_nonzero(turn))
            new_left[turn] = space.is_open(xy[turn], heading[turn] + 0.5 * math.pi, index[turn])
            new_right[turn] = space.is_open(xy[turn], heading[turn] - 0.5 * math.pi, index[turn])
        left_open[:] = new_left
        right_open[:] = new_right
        # Turn along walls: remove the heading's component into a near wall.
        clearance = space.clearance_at(xy, index)
        gradient = space.gradient_at(xy, index)
        direction = np.column_stack([np.cos(heading), np.sin(heading)])
        into = np.sum(direction * gradient, axis=1)
        near = (clearance < p.wall_comfort_m) & (into < 0)
        if np.any(near):
            strength = np.clip((p.wall_comfort_m - clearance[near]) / (p.wall_comfort_m - p.body_clearance_m),
                               0.0, 1.0)
            d = direction[near] - (strength * into[near])[:, None] * gradient[near]
            norm = np.hypot(d[:, 0], d[:, 1])
            head_on = norm < 0.25
            if np.any(head_on):     # facing the wall: along it, either way
                g = gradient[near][head_on]
                sign = np.where(rng.random(np.count_nonzero(head_on)) < 0.5, 1.0, -1.0)
                d[head_on] = np.column_stack([-g[:, 1], g[:, 0]]) * sign[:, None]
            heading[near] = np.arctan2(d[:, 1], d[:, 0])
            direction[near] = np.column_stack([np.cos(heading[near]), np.sin(heading[near])])
        step = direction * (speed * dt)[:, None]
        target = xy + step
        blocked = ~space.is_walkable(target)
        if np.any(blocked):
            g = gradient[blocked]
            along = step[blocked] - np.sum(step[blocked] * g, axis=1)[:, None] * g
            slid = xy[blocked] + along
            still = ~space.is_walkable(slid)
            slid[still] = xy[blocked][still]
            target[blocked] = slid
            stuck = np.nonzero(blocked)[0][still]
            if stuck.size:
                # Stuck against a wall at a dead end (the only way on is back: the end of a corridor, a
                # room's far corner): a walker there has most likely reached where it was going and
                # stays. Turned round, it walked back into the robot's view and refuted the belief while
                # the target stood at the corridor's end (paper_two_corners episode 9, docs/prediction.md).
                # Elsewhere (the outer corner of a turn), or when it does not stop, it turns round, roughly.
                stops = space.dead_end(xy[stuck]) & (rng.random(stuck.size) < p.dead_end_stop_probability)
                speed[stuck[stops]] = 0.0
                walk_speed[stuck[stops]] = 0.0
                turns = stuck[~stops]
                heading[turns] += math.pi + rng.normal(0.0, 0.5, turns.size)
        xy[:] = target

    def _stop_and_dwell(self, speed, walk_speed, dwell_left, resume_speed, dt, rng):
        """Walkers stop at stop_rate_per_s and stand a drawn dwell (exponential, mean dwell_mean_s), then walk
        on at their own walking speed. Stops for good (a dead end, the seed's stop_fraction) have no dwell.

        Pedestrians stand now and then (ETH/UCY: 11 stops in 1644 s of walking, 0.0067 per s; exponential
        mean standing time 2.7 s, 10 of them seen to end; belief_rates.py). Without it only the seed's 2 %
        stopped, at the last position: a target that stopped a few metres on, out of view, kept almost no
        mass where it stood once the camera had seen the way on empty (fresh14_hall_behind_pillar episode 4)."""
        p = self.params
        standing = dwell_left > 0
        if np.any(standing):
            dwell_left[standing] -= dt
            resumed = standing & (dwell_left <= 0)
            walk_speed[resumed] = resume_speed[resumed]
            dwell_left[resumed] = 0.0
        if p.stop_rate_per_s <= 0:
            return
        stops = (dwell_left <= 0) & (walk_speed > 0) & (rng.random(speed.size) < -math.expm1(-p.stop_rate_per_s * dt))
        count = int(np.count_nonzero(stops))
        if count:
            resume_speed[stops] = walk_speed[stops]
            walk_speed[stops] = 0.0
            speed[stops] = 0.0
            dwell_left[stops] = rng.exponential(p.dwell_mean_s, count)

    # -- negative information -----------------------------------------------------
    def observe_unseen(self, view: CameraView):
        """A frame at view.stamp_s without the target: walk on to it, then thin what it saw.

        Returns the probability mass (before the update) inside what the camera saw.
        """
        self.advance(view.stamp_s)
        seen = view.seen(self.xy, self.params)
        mass = float(np.sum(self.weights[seen]))
        if mass <= 0:
            return 0.0
        keep = 1.0 - self.params.detection_probability * mass
        self.weights[seen] *= 1.0 - self.params.detection_probability
        total = float(np.sum(self.weights))
        if total <= 0 or not math.isfinite(total):     # everything seen with certainty: start again
            self.weights[:] = 1.0 / self.weights.size
        else:
            self.weights /= total
        if view.stamp_s - self.seed_time_s >= self.params.loss_settle_s:
            # The frames before the loss is declared show where the target just went out of view:
            # they condition the seed (its spread round a last position measured at the edge of an
            # occluder falls partly on the visible side) but are no evidence against it: the target
            # was lost because it was hidden. Counted, they refuted 94 % of a seed whose hidden part
            # was right (tune_door_after_corner: the belief was then "refuted" with the target in
            # the room where 72 % of it was; docs/prediction.md).
            self.log_evidence += math.log(max(keep, 1e-300))
        self.frames_seen += 1
        self._maybe_resample()
        return mass

    def observe_scan(self, scan: ScanView):
        """A laser scan while the target is lost: walk on to it, then thin where its beams show nobody stood
        (ScanView.clears). The scan does not identify anyone: the mass on whatever it returned from (a wall the
        map has, a bystander, the target) stays. Returns the mass (before the update) it cleared."""
        if self.params.scan_detection_probability <= 0:
            return 0.0
        self.advance(scan.stamp_s)
        cleared = scan.clears(self.xy, self.params)
        mass = float(np.sum(self.weights[cleared]))
        if mass <= 0:
            return 0.0
        # Not counted as evidence against the belief (the camera's frames are): all round and ten times a second,
        # the laser would use the re-seeds up in a second wherever the target stands somewhere the belief gave
        # little mass, and each re-seed spreads again the mass the scans had gathered on it.
        self.weights[cleared] *= 1.0 - self.params.scan_detection_probability
        total = float(np.sum(self.weights))
        if total <= 0 or not math.isfinite(total):
            self.weights[:] = 1.0 / self.weights.size
        else:
            self.weights /= total
        self._maybe_resample()
        return mass

    @property
    def evidence(self):
        """How much of the seeded belief (conditioned on the frames of the loss, the first loss_settle_s
        after the last sighting) the later frames have left unrefuted, in (0, 1]."""
        return math.exp(self.log_evidence)

    @property
    def exhausted(self):
        return self.evidence < self.params.exhausted_evidence

    def effective_sample_size(self):
        return 1.0 / float(np.sum(self.weights ** 2))

    def _maybe_resample(self):
        n = self.weights.size
        if self.effective_sample_size() >= self.params.resample_fraction * n:
            return
        index = systematic_resample(self.weights, n, self.rng)
        self.xy = self.xy[index] + self.rng.normal(0.0, 0.03, (n, 2))
        if self.space is not None:
            self.xy = self.space.nearest_walkable(self.xy)
        self.heading = self.heading[index] + self.rng.normal(0.0, 0.05, n)
        self.speed = self.speed[index]
        self.walk_speed = self.walk_speed[index]
        self.dwell_left = self.dwell_left[index]
        self.resume_speed = self.resume_speed[index]
        self.left_open = self.left_open[index]
        self.right_open = self.right_open[index]
        self.weights = np.full(n, 1.0 / n)

    # -- what it says ------------------------------------------------------------
    def mean(self):
        return np.sum(self.xy * self.weights[:, None], axis=0)

    def forecast(self, times_s, count=None):
        """Positions (T, M, 2) of M particles (drawn by weight) walked on to each of times_s (ascending).

        The belief itself is not changed (nor its random stream); M = forecast_particles by default. The
        draws are common random numbers: every forecast of one seeded belief starts its own generator from
        the same seed, so two asks of the same belief give the same forecast, and of a belief one frame
        apart nearly the same one. With fresh draws each ask (400 particles, their own walk noise), ten
        asks of one belief gave its best viewpoint scores 0.023-0.032 and flipped it between two places
        (fresh13_office_stop_inside_door episode 1, the robot standing; 21 goals in one 30 s LPP state):
        the choice changed with the draws, not with what the camera saw.
        """
        times_s = np.asarray(times_s, dtype=float)
        count = count or self.params.forecast_particles
        rng = self.rng if self._forecast_seed is None else np.random.default_rng(self._forecast_seed)
        index = systematic_resample(self.weights, count, rng)
        xy = self.xy[index].copy()
        heading = self.heading[index].copy()
        speed = self.speed[index].copy()
        walk_speed = self.walk_speed[index].copy()
        dwell_left, resume_speed = self.dwell_left[index].copy(), self.resume_speed[index].copy()
        left, right = self.left_open[index].copy(), self.right_open[index].copy()
        out = np.zeros((times_s.size, count, 2))
        t = self.time_s
        for i, target_s in enumerate(times_s):
            total = target_s - t
            if total > 0:
                steps = max(1, int(math.ceil(total / self.params.forecast_step_s - 1e-9)))
                dt = total / steps
                for _ in range(steps):
                    self._walk(xy, heading, speed, walk_speed, left, right, dt, rng, dwell_left, resume_speed)
                t = target_s
            out[i] = xy
        return out

    def mass_near(self, xy, radius_m, positions=None):
        """Probability mass within radius_m of xy (of the given equally weighted positions, or now)."""
        if positions is None:
            d = np.hypot(*(self.xy - np.asarray(xy)).T)
            return float(np.sum(self.weights[d <= radius_m]))
        d = np.hypot(*(positions - np.asarray(xy)).T)
        return float(np.mean(d <= radius_m))


def systematic_resample(weights, count, rng):
    """Indices of count draws by weight, low variance."""
    cumulative = np.cumsum(weights)
    cumulative /= cumulative[-1]
    points = (rng.random() + np.arange(count)) / count
    return np.minimum(np.searchsorted(cumulative, points), weights.size - 1)


def track_velocity(times_s, positions_m, window_s):
    """(position at the newest sample, velocity) of a line fit over the last window_s (>= 2 samples)."""
    recent = times_s >= times_s[-1] - window_s
    if np.count_nonzero(recent) < 2:
        recent = np.arange(times_s.size) >= times_s.size - 2
    tau = times_s[recent] - times_s[-1]
    design = np.column_stack([np.ones_like(tau), tau])
    coefficients, *_ = np.linalg.lstsq(design, positions_m[recent], rcond=None)
    return np.asarray(coefficients[0], dtype=float), np.asarray(coefficients[1], dtype=float)


def seed_heading(times_s, positions_m, velocity, window_s):
    """Heading (rad) of the newest window_s of the track; the longer fit's velocity when that stretch
    is too short (fewer than 3 samples) or moved less than 0.1 m (a standing target's noise).

    A target turning a corner or into a door as it vanishes walks on along its newest heading,
    not along the average of the last second (which points between the old and new headings)."""
    recent = times_s >= times_s[-1] - window_s
    if np.count_nonzero(recent) >= 3:
        _, short = track_velocity(times_s[recent], positions_m[recent], window_s)
        if float(np.hypot(*short)) * (times_s[-1] - times_s[recent][0]) >= 0.1:
            return math.atan2(short[1], short[0])
    return math.atan2(velocity[1], velocity[0])


# ---------------------------------------------------------------------------------- the predictor
class BeliefPredictor:
    """The belief as a predictor (same interface as TrajectoryPredictor) and as an online tracker.

    ``predict(times, positions, map)`` seeds a belief from the history and returns its
    mean path (for benchmarks; the goal is the mean's last point). Online, the
    OnlinePredictor calls ``start`` on a loss, ``observe_unseen`` on every camera frame
    without the target, ``stop`` when it is seen again, and ``online_result`` for the
    current belief: the mean path from now, the chosen viewpoint as the goal (its look
    direction in ``goal_yaw_rad``), the next viewpoints as hypotheses.
    """

    model_name = 'belief'

    def __init__(self, num_predicted=PAPER_NUM_PREDICTED, min_points=10, goal_clearance_m=0.0, belief=None):
        if int(num_predicted) != num_predicted or num_predicted < 1:
            raise ValueError('num_predicted must be an integer >= 1, got %r' % (num_predicted,))
        self.params = belief if isinstance(belief, BeliefParams) else BeliefParams.from_dict(belief)
        self.num_predicted = int(num_predicted)
        self.min_points = max(int(min_points), 2)
        self._free_space = FreeSpaceCache(goal_clearance_m)
        self.rng = np.random.default_rng(self.params.seed)
        self._space_map = self._space = None
        self._planner_map = self._planner = None
        self.belief: Optional[TargetBelief] = None
        self.robot_pose = None           # (x, y, yaw) of the camera, from the latest view
        self.last_view: Optional[CameraView] = None
        self.viewpoint: Optional[Viewpoint] = None
        self.ranked: List[Viewpoint] = []
        self.last_interval_s = 0.1
        self.occupancy_map = None
        self._scans: List[ScanView] = []     # scans waiting for the camera frames of their time
        self._recent_unmapped = []           # (stamp, scan returns the map does not explain) of the last scans

    # -- caches ----------------------------------------------------------------------
    def space(self, occupancy_map):
        if occupancy_map is None:
            return None
        if occupancy_map is not self._space_map:
            self._space_map = occupancy_map
            self._space = WalkableSpace(occupancy_map, self.params.body_clearance_m, self.params.opening_range_m)
        return self._space

    def planner(self, occupancy_map):
        if occupancy_map is None:
            return None
        if occupancy_map is not self._planner_map:
            self._planner_map = occupancy_map
            self._planner = ViewpointPlanner(self.params, occupancy_map)
        return self._planner

    def prepare(self, occupancy_map):
        """Build the map's walkable space and viewpoint tables now (they take a second), not on the first loss."""
        self.space(occupancy_map)
        self.planner(occupancy_map)

    # -- as a predictor ------------------------------------------------------------
    def predict(self, times_s, positions_m, occupancy_map):
        """Seed from the history and forecast num_predicted points at its sampling interval."""
        if occupancy_map is None:
            return PredictionResult.failure('no map received yet', self.model_name)
        return self._predict(times_s, positions_m, occupancy_map)

    def extrapolate(self, times_s, positions_m):
        """As predict in an open scene, without walls: the walk is then constant velocity with a
        diffusing heading (and a few stopping or turned-back particles), so the mean is a damped
        constant-velocity prediction. The goal is the mean's last point."""
        return self._predict(times_s, positions_m, None)

    def _predict(self, times_s, positions_m, occupancy_map):
        times_s, positions_m, reason = validate_history(times_s, positions_m, self.min_points)
        if reason:
            return PredictionResult.failure(reason, self.model_name)
        belief = TargetBelief(self.params, self.space(occupancy_map), self.rng)
        belief.seed(times_s, positions_m)
        interval_s = float(np.median(np.diff(times_s)))
        times_ahead = times_s[-1] + interval_s * np.arange(1, self.num_predicted + 1)
        return self._result(belief, times_ahead, occupancy_map, viewpoint=None,
                            why='belief of %d particles seeded at the last position' % belief.xy.shape[0])

    def _result(self, belief, times_ahead, occupancy_map, viewpoint, why, ranked=(), forecast=None):
        """PredictionResult: the forecast mean at times_ahead (forecast: (times, positions) to
        interpolate it from, else walked at exactly those times)."""
        if forecast is None:
            positions = belief.forecast(times_ahead)
            path, last = positions.mean(axis=1), positions[-1]
        else:
            snapshot_s, positions = forecast
            means = positions.mean(axis=1)
            path = np.column_stack([np.interp(times_ahead, snapshot_s, means[:, 0]),
                                    np.interp(times_ahead, snapshot_s, means[:, 1])])
            last = positions[min(int(np.searchsorted(snapshot_s, times_ahead[-1])), len(snapshot_s) - 1)]
        lpp = path[-1].copy()
        spread = float(np.sqrt(np.mean(np.sum((last - lpp) ** 2, axis=1))))
        result = PredictionResult(success=True, reason=why, model=self.model_name, times_s=times_ahead,
                                  path_m=path, last_predicted_position=lpp,
                                  confidence=float(math.exp(-spread / 2.0)))
        if viewpoint is not None:
            result.goal = viewpoint.xy.copy()
            result.goal_yaw_rad = viewpoint.yaw_rad
            # The chosen viewpoint first (hysteresis may keep it over a slightly better one).
            order = best_first(viewpoint, ranked)
            result.hypotheses = [GoalHypothesis(goal=v.xy.copy(), probability=v.mass, path_m=v.xy[None].copy(),
                                                length_m=v.travel_s * self.params.robot_speed_mps,
                                                heading_agreement=1.0) for v in order]
            return result
        if occupancy_map is None:
            result.goal = lpp.copy()
            return result
        free_space = self._free_space.get(occupancy_map)
        goal, secondary, why_goal = free_space.select_goal(path, True)
        if goal is None:
            return PredictionResult.failure(why_goal, self.model_name)
        result.goal, result.goal_is_secondary = goal, secondary
        result.reason = '%s; %s' % (why, why_goal)
        return result

    # -- online ----------------------------------------------------------------------
    def start(self, times_s, positions_m, occupancy_map):
        """The target was just lost: seed a belief from its history (False when it is too short)."""
        times_s, positions_m, reason = validate_history(times_s, positions_m, self.min_points)
        self.viewpoint, self.ranked = None, []
        self._scans, self._recent_unmapped = [], []
        if reason:
            self.belief = None
            return False
        self.occupancy_map = occupancy_map
        self.last_interval_s = float(np.median(np.diff(times_s)))
        self.belief = TargetBelief(self.params, self.space(occupancy_map), self.rng)
        self.belief.seed(times_s, positions_m)
        return True

    def stop(self):
        self.belief = None
        self.viewpoint, self.ranked = None, []
        self._scans, self._recent_unmapped = [], []

    @property
    def active(self):
        return self.belief is not None

    def observe_unseen(self, view: CameraView):
        """One camera frame without the target; returns the mass it saw (0 with no belief). With a map, the
        frame sees through none of its walls (bounded_by_walls), for the belief and for the viewpoints
        (last_view: what the camera sees now is no viewpoint's gain)."""
        self.robot_pose = (float(view.origin_xy[0]), float(view.origin_xy[1]), float(view.yaw_rad))
        self.last_view = view
        if self.belief is None:
            return 0.0
        planner = self.planner(self.occupancy_map)
        if planner is not None:
            view = self.last_view = bounded_by_walls(view, planner.wall_caster(), self.params.max_range_m + 1.0)
        self._apply_scans(view.stamp_s)
        if view.stamp_s < self.belief.time_s:
            return 0.0
        return self.belief.observe_unseen(view)

    def observe_scan(self, scan: ScanView):
        """A laser scan while the target is lost. It waits (up to scan_wait_s) for the camera frames of its
        time: the belief walks forward only, and a frame older than the belief is skipped (in the node the
        identifier's verdict on a frame comes later than the scan of its time)."""
        if self.belief is None or scan.stamp_s < self.belief.time_s:
            return
        planner = self.planner(self.occupancy_map)
        if planner is not None:
            p = self.params
            self._recent_unmapped.append((scan.stamp_s, planner.unmapped(scan.points_xy(), p.scan_map_match_m)))
            keep_s = scan.stamp_s - p.scan_standing_s - 1.0
            self._recent_unmapped = [(t, xy) for t, xy in self._recent_unmapped if t >= keep_s]
        self._scans.append(scan)
        del self._scans[:-50]

    def standing_unmapped(self, now_s):
        """The newest scan's returns the map does not explain that a scan scan_standing_s or more older had too
        (within scan_person_radius_m), or None without such scans (or when the newest is over 1 s old)."""
        if not self._recent_unmapped:
            return None
        p = self.params
        newest_s, newest = self._recent_unmapped[-1]
        if abs(newest_s - now_s) > 1.0 or not len(newest):
            return None
        older = [xy for t, xy in self._recent_unmapped if t <= newest_s - p.scan_standing_s]
        if not older or not len(older[-1]):
            return None
        from scipy.spatial import cKDTree
        gap, _ = cKDTree(older[-1]).query(newest)
        return newest[gap <= p.scan_person_radius_m]

    def _apply_scans(self, until_s):
        """The waiting scans stamped up to until_s, in order (those older than the belief are dropped)."""
        if not self._scans:
            return
        due = sorted((s for s in self._scans if s.stamp_s <= until_s), key=lambda s: s.stamp_s)
        self._scans = [s for s in self._scans if s.stamp_s > until_s]
        for scan in due:
            if scan.stamp_s >= self.belief.time_s:
                self.belief.observe_scan(scan)

    def set_robot_pose(self, x_m, y_m, yaw_rad):
        self.robot_pose = (float(x_m), float(y_m), float(yaw_rad))

    def online_result(self, now_s):
        """PredictionResult of the current belief at now_s, the goal a viewpoint when the robot's pose is known."""
        belief = self.belief
        if belief is None:
            return PredictionResult.failure('no belief: the target has not been lost', self.model_name)
        self._apply_scans(now_s - self.params.scan_wait_s)
        belief.advance(now_s)
        p = self.params
        reseeded = ''
        if belief.exhausted and belief.reseeds < p.max_reseeds:
            # Refuted, the belief would leave the robot with nothing to look for but a search in place
            # (stop_past_corner episode 4: the target 0.65-0.8 m from the camera, unidentified, refuted it).
            seen_pct = 100.0 * (1.0 - belief.evidence)
            belief.reseed(belief.time_s)
            reseeded = '; re-seeded (%d of %d) after the camera saw %.0f %% of it without the target' % (
                belief.reseeds, p.max_reseeds, seen_pct)
        if belief.exhausted:
            return PredictionResult.failure(
                'belief refuted: the camera saw %.0f %% of it without the target (re-seeded %d times)'
                % (100.0 * (1.0 - belief.evidence), belief.reseeds), self.model_name)
        times_ahead = belief.time_s + self.last_interval_s * np.arange(1, self.num_predicted + 1)
        viewpoint, ranked = None, []
        planner = self.planner(self.occupancy_map)
        why = 'belief of %d particles, %.2f s after the loss, %d frames without the target (%.0f %% left)' % (
            belief.xy.shape[0], belief.time_s - belief.seed_time_s, belief.frames_seen, 100.0 * belief.evidence)
        why += reseeded
        near = 0.0
        horizon_s = max(p.forecast_horizon_s, times_ahead[-1] - belief.time_s)
        snapshots_s = belief.time_s + np.arange(0.0, horizon_s + p.forecast_period_s - 1e-9, p.forecast_period_s)
        snapshots = belief.forecast(snapshots_s)
        if planner is not None and self.robot_pose is not None:
            x, y, yaw = self.robot_pose
            view = self.last_view if (self.last_view is not None
                                      and self.last_view.stamp_s >= belief.time_s - 0.5) else None
            # A viewpoint reached and looked from is no longer kept by the hysteresis. (On the way,
            # what the camera already sees of a viewpoint's view does not count for it, so
            # another wins once the current one's view is seen.)
            current = self.viewpoint
            if current is not None and math.dist((x, y), current.xy) < p.release_distance_m \
                    and abs(float(wrap_angle(yaw - current.yaw_rad))) < 0.35:
                current = None
            near_m = self.last_view.reidentify_near_m(p) if self.last_view is not None else None
            # Where the laser has returned, for scan_standing_s, from something the map does not explain (a person
            # standing, maybe the target, too near the camera to be seen whole): no viewpoint there, the robot
            # cannot stand on it. Not where someone walks (fresh15_alcove_wait episode 1: the viewpoint beside the
            # walking target dropped, the robot sent back the other way).
            blocked = self.standing_unmapped(belief.time_s)
            viewpoint, ranked = planner.choose(np.array([x, y]), yaw, belief.time_s, snapshots_s, snapshots,
                                               view, current, near_m, blocked, camera=self.last_view)
            if blocked is not None and len(blocked):
                why += '; %d scan returns the map does not explain' % len(blocked)
            # Is the target most likely still near the LOP by the time the robot gets there?
            lop_m = math.dist((x, y), belief.last_seen_xy)
            lop_travel_s = lop_m / p.robot_speed_mps
            k = int(np.clip(np.searchsorted(snapshots_s, belief.time_s + lop_travel_s), 0, len(snapshots_s) - 1))
            near = belief.mass_near(belief.last_seen_xy, p.near_last_seen_radius_m, snapshots[k])
            if near_m is not None and lop_m < near_m and near > 0.0:
                # The camera is already nearer the LOP than a target standing there can be re-identified from:
                # the drive there only brings it nearer (fresh10_t_right_stop_by_wall episode 4: lost 1.9 m from
                # the standing target, p 0.80 near the LOP, the robot drove to 0.7 m of it and waited out the
                # LOP's 15 s). The viewpoints, credited from near_m, look at it from farther back.
                why += '; the LOP is %.2f m away, nearer than a target there is re-identified from (%.2f m, ' \
                       'p %.2f near it): no LOP first' % (lop_m, near_m, near)
                near = 0.0
            self.viewpoint, self.ranked = viewpoint, ranked
            if viewpoint is not None:
                why += '; viewpoint (%.2f, %.2f) looking %.0f deg reveals %.2f in %.1f s' % (
                    viewpoint.xy[0], viewpoint.xy[1], math.degrees(viewpoint.yaw_rad), viewpoint.mass,
                    viewpoint.travel_s)
        result = self._result(belief, times_ahead, self.occupancy_map, viewpoint, why, ranked,
                              forecast=(snapshots_s, snapshots))
        if result.success:
            result.near_last_seen_probability = near
            result.particles_xy = belief.xy
            result.particle_weights = belief.weights
        return result
