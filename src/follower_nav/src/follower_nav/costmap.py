"""A costmap_2d-style costmap: static layer, obstacle layer and inflation, without rospy.

Cost values are costmap_2d's: 0 free, 253 inscribed (the robot's centre here means a
collision), 254 lethal (an obstacle in the cell), 255 no information. Outside the
inscribed radius and up to ``inflation_radius_m`` a cell at distance ``d`` from the
nearest lethal cell costs ``floor(252 * exp(-cost_scaling_factor * (d - inscribed_radius)))``,
exactly as costmap_2d's InflationLayer::computeCost; distances are Euclidean between
cell centres (scipy's exact distance transform instead of costmap_2d's wavefront).
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from follower_nav.ros_params import Bounds, check_fields, parameter

POSITIVE = Bounds(0.0, low_open=True)
NON_NEGATIVE = Bounds(0.0)

FREE_SPACE = 0
INSCRIBED_INFLATED_OBSTACLE = 253
LETHAL_OBSTACLE = 254
NO_INFORMATION = 255
MAX_NON_OBSTACLE = 252
# Changed obstacle cells are grouped by tiles of this many cells for the incremental update.
CLUSTER_TILE_CELLS = 32


def footprint_radii(footprint=None, robot_radius_m=None):
    """(inscribed, circumscribed) radii in metres of a polygon footprint or a circle.

    ``footprint`` is a list of (x, y) vertices in the robot frame (costmap_2d's
    ``footprint`` parameter); if it is empty, the robot is a circle of ``robot_radius_m``.
    """
    if footprint is None or len(footprint) == 0:
        if robot_radius_m is None or not robot_radius_m > 0:
            raise ValueError('need a footprint polygon or a positive robot_radius_m')
        return float(robot_radius_m), float(robot_radius_m)
    vertices = np.asarray(footprint, dtype=float)
    if vertices.ndim != 2 or vertices.shape[1] != 2 or len(vertices) < 3:
        raise ValueError('footprint must be at least 3 (x, y) vertices, got %r' % (footprint,))
    a = vertices
    b = np.roll(vertices, -1, axis=0)
    edge = b - a
    # Distance from the origin (robot centre) to each edge segment.
    t = np.clip(-(a * edge).sum(axis=1) / np.maximum((edge ** 2).sum(axis=1), 1e-12), 0.0, 1.0)
    closest = a + t[:, None] * edge
    inscribed = float(np.min(np.hypot(closest[:, 0], closest[:, 1])))
    circumscribed = float(np.max(np.hypot(vertices[:, 0], vertices[:, 1])))
    return inscribed, circumscribed


def inflation_cost(distance_m, inscribed_radius_m, inflation_radius_m, cost_scaling_factor):
    """costmap_2d's cost of a cell ``distance_m`` from the nearest lethal cell (uint8 array)."""
    d = np.asarray(distance_m, dtype=float)
    factor = np.exp(-cost_scaling_factor * (d - inscribed_radius_m))
    cost = np.floor(MAX_NON_OBSTACLE * factor)
    cost = np.where(d <= inscribed_radius_m, INSCRIBED_INFLATED_OBSTACLE, cost)
    cost = np.where(d <= 0.0, LETHAL_OBSTACLE, cost)
    # A tiny tolerance so that 0.55 m on a 0.05 m grid (11 cells) is inside, as intended.
    cost = np.where(d > inflation_radius_m + 1e-9, FREE_SPACE, cost)
    return cost.astype(np.uint8)


@dataclass
class CostmapParams:
    robot_radius_m: float = parameter(0.25, 'm', POSITIVE)
    footprint: tuple = parameter([], 'm', doc_range='convex polygon')   # polygon (x, y) vertices; overrides the radius
    inflation_radius_m: float = parameter(0.55, 'm', NON_NEGATIVE)
    cost_scaling_factor: float = parameter(10.0, '1/m', NON_NEGATIVE)
    track_unknown_space: bool = parameter(True, '-')       # unknown map cells stay NO_INFORMATION (else free)
    inflate_unknown: bool = parameter(False, '-')          # inflation may raise unknown cells below inscribed
    obstacle_range_m: float = parameter(2.5, 'm', POSITIVE)          # scan points farther than this are not marked
    raytrace_range_m: float = parameter(3.0, 'm', POSITIVE)          # free space is cleared along rays up to this range
    # points closer to the sensor than this are ignored
    min_obstacle_distance_m: float = parameter(0.0, 'm', NON_NEGATIVE)

    def validate(self):
        """Each field's rule (ros_params.check_fields), then the footprint's shape."""
        check_fields(self, '~costmap/')
        footprint_radii(self.footprint, self.robot_radius_m)


class Costmap:
    """Layered costmap on the grid of an OccupancyMap (map_io).

    ``cost[iy, ix]`` (uint8) is the master grid; ``distance_m[iy, ix]`` the distance
    from each cell centre to the nearest lethal cell (static or obstacle layer), which
    planners can use directly; obstacle-layer cells count only within the inflation
    radius + 1 cell (``_reach_m``; farther, the cost is 0 whatever the distance).
    Each scan recomputes only near the obstacle cells it changed (``_update_master``).
    """

    def __init__(self, occupancy_map, params=None):
        self.params = params if params is not None else CostmapParams()
        self.params.validate()
        self.map = occupancy_map
        self.resolution = occupancy_map.resolution
        self.inscribed_radius_m, self.circumscribed_radius_m = footprint_radii(
            self.params.footprint, self.params.robot_radius_m)
        self.static_lethal = occupancy_map.occupied_mask()
        self.unknown = occupancy_map.unknown_mask() if self.params.track_unknown_space else \
            np.zeros_like(self.static_lethal)
        self.obstacles = np.zeros_like(self.static_lethal)   # obstacle layer: marked cells
        self._static_distance_m = self._distance_to(self.static_lethal)
        self._inflation_cells = int(math.ceil(self.params.inflation_radius_m / self.resolution)) + 1
        # Obstacle-layer distances matter (cost > 0) only this close; farther ones are inf.
        self._reach_cells = self._inflation_cells + 1
        self._reach_m = self._reach_cells * self.resolution
        # The static layer alone, inflated: tells a blocked goal from a temporarily blocked one.
        self.static_cost = self._compose(self._static_distance_m, self.static_lethal)
        self._recompute_all()

    # -- geometry ---------------------------------------------------------------------
    @property
    def shape(self):
        return self.static_lethal.shape

    def world_to_cell(self, xy):
        return self.map.world_to_cell(xy)

    def cell_to_world(self, cells):
        return self.map.cell_to_world(cells)

    def in_bounds(self, cells):
        return self.map.in_bounds(cells)

    def cost_at(self, xy, outside=NO_INFORMATION):
        """Master cost at world points ``(..., 2)``; ``outside`` off the grid."""
        cells = self.world_to_cell(xy)
        inside = self.in_bounds(cells)
        cost = np.full(cells.shape[:-1], outside, dtype=np.uint8)
        cost[inside] = self.cost[cells[..., 1][inside], cells[..., 0][inside]]
        return cost

    def static_distance_at(self, xy):
        """Distance (m) from world points ``(..., 2)`` to the nearest static lethal cell (the map's
        walls); inf off the grid or without any."""
        cells = self.world_to_cell(np.asarray(xy, dtype=float))
        inside = self.in_bounds(cells)
        distance = np.full(cells.shape[:-1], np.inf)
        distance[inside] = self._static_distance_m[cells[..., 1][inside], cells[..., 0][inside]]
        return distance

    def lethal_points_near(self, center_xy, radius_m):
        """World centres of lethal cells (static + obstacle layer) within a square window."""
        h, w = self.shape
        c = self.world_to_cell(np.asarray(center_xy, dtype=float))
        r = int(math.ceil(radius_m / self.resolution))
        x0, x1 = max(c[0] - r, 0), min(c[0] + r + 1, w)
        y0, y1 = max(c[1] - r, 0), min(c[1] + r + 1, h)
        if x0 >= x1 or y0 >= y1:
            return np.zeros((0, 2))
        window = self.lethal[y0:y1, x0:x1]
        # Only the boundary of an obstacle can be the nearest cell to a free point.
        boundary = window & ~ndimage.binary_erosion(window, border_value=1)
        iy, ix = np.nonzero(boundary)
        return self.cell_to_world(np.stack([ix + x0, iy + y0], axis=-1))

    # -- obstacle layer ---------------------------------------------------------------
    def update_obstacles(self, points_xy, sensor_xy):
        """Mark scan end points and clear the cells their rays crossed (ObstacleLayer).

        ``points_xy`` (N, 2) are obstacle points in the map frame seen from
        ``sensor_xy``. A ray clears every cell from the sensor up to (not including)
        its end point's cell, within ``raytrace_range_m``; end points within
        ``obstacle_range_m`` are then marked, so a point seen now wins over clearing.
        Points that are NaN or inf are ignored. Static obstacles are never cleared.
        """
        points = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        points = points[np.all(np.isfinite(points), axis=1)]
        sensor = np.asarray(sensor_xy, dtype=float).reshape(2)
        if points.shape[0]:
            self._raytrace_clear(points, sensor)
            distance = np.hypot(*(points - sensor).T)
            keep = (distance <= self.params.obstacle_range_m) & \
                (distance >= self.params.min_obstacle_distance_m)
            cells = self.world_to_cell(points[keep])
            cells = cells[self.in_bounds(cells)]
            self._set_obstacles(cells, True)
        self._update_master()

    def clear_points(self, free_end_points_xy, sensor_xy, update=True):
        """Clear along rays that saw nothing (max-range readings), without marking;
        ``update=False`` defers the re-inflation to the next update_obstacles."""
        points = np.asarray(free_end_points_xy, dtype=float).reshape(-1, 2)
        points = points[np.all(np.isfinite(points), axis=1)]
        if points.shape[0]:
            self._raytrace_clear(points, np.asarray(sensor_xy, dtype=float).reshape(2), include_end=True)
            if update:
                self._update_master()

    def clear_obstacle_layer(self, keep_within_m=None, center_xy=None):
        """Forget marked obstacles (move_base's clear_costmaps / conservative reset).

        With ``keep_within_m`` and ``center_xy``, obstacles in that square window
        around the centre are kept, as the conservative reset does.
        """
        if keep_within_m is None or center_xy is None:
            forget = self.obstacles.copy()
        else:
            forget = self.obstacles.copy()
            c = self.world_to_cell(np.asarray(center_xy, dtype=float))
            r = int(math.ceil(keep_within_m / self.resolution))
            ys = slice(max(c[1] - r, 0), max(c[1] + r + 1, 0))
            xs = slice(max(c[0] - r, 0), max(c[0] + r + 1, 0))
            forget[ys, xs] = False
        iy, ix = np.nonzero(forget)
        self._set_obstacles(np.stack([ix, iy], axis=-1), False)
        self._update_master()

    def _set_obstacles(self, cells, value):
        """Set the obstacle layer at in-bounds cells ``(N, 2)`` (ix, iy); the cells that change
        are remembered for the next ``_update_master``."""
        if len(cells) == 0:
            return
        ix, iy = cells[:, 0], cells[:, 1]
        changing = self.obstacles[iy, ix] != value
        if changing.any():
            self.obstacles[iy[changing], ix[changing]] = value
            self._changed.append((iy[changing], ix[changing]))

    def _raytrace_clear(self, points, sensor, include_end=False):
        offsets = points - sensor
        lengths = np.hypot(offsets[:, 0], offsets[:, 1])
        scale = np.minimum(1.0, self.params.raytrace_range_m / np.maximum(lengths, 1e-9))
        ends = sensor + offsets * scale[:, None]
        clear_lengths = lengths * scale
        # Sample every ray at a third of a cell: no cell crossed by a ray is skipped
        # except at corners it barely touches. Each ray is sampled only up to its own
        # length: samples k * step for k = 0, 1, ... while k * step <= its length.
        step = self.resolution / 3.0
        if not len(points):
            return
        counts = np.floor(clear_lengths / step).astype(int) + 2      # candidates; the exact test below
        unit = offsets / np.maximum(lengths, 1e-9)[:, None]
        ray, k = self._samples_near_marked_cells(sensor, unit, clear_lengths, counts, step)
        if not ray.size:
            return
        t = k * step
        samples = sensor + unit[ray] * t[:, None]                    # (samples, 2)
        cells = self.world_to_cell(samples)
        valid = t <= clear_lengths[ray]
        if not include_end:
            # A cell containing the end point is not cleared (it is about to be marked).
            end_cells = self.world_to_cell(ends)[ray]
            valid &= ~((cells[:, 0] == end_cells[:, 0]) & (cells[:, 1] == end_cells[:, 1]))
        valid &= self.in_bounds(cells)
        self._set_obstacles(cells[valid], False)

    def _samples_near_marked_cells(self, sensor, unit, clear_lengths, counts, step):
        """(ray index, sample index k) of the ray samples that can fall in a marked cell; only
        those can clear anything. A superset of them, never fewer: a sample at ``k * step`` along
        a ray lies in a cell only if that cell's circumscribed circle (radius ``hr``, with a margin)
        meets the ray within the cell's angular half-width ``asin(hr / rho)`` and ``|t - proj| <= hr``
        (``proj``: the cell centre's projection on the ray). The samples are then computed exactly
        as if every sample of every ray were (the same ``k``, the same arithmetic)."""
        h, w = self.shape
        none = np.zeros(0, dtype=int)
        c = self.world_to_cell(sensor)
        r = int(math.ceil(float(clear_lengths.max()) / self.resolution)) + 2
        y0, y1 = max(c[1] - r, 0), min(c[1] + r + 1, h)
        x0, x1 = max(c[0] - r, 0), min(c[0] + r + 1, w)
        if x0 >= x1 or y0 >= y1:
            return none, none
        iy, ix = np.nonzero(self.obstacles[y0:y1, x0:x1])
        if not iy.size:
            return none, none
        rel = self.cell_to_world(np.stack([ix + x0, iy + y0], axis=-1)) - sensor
        rho = np.hypot(rel[:, 0], rel[:, 1])
        hr = self.resolution * 0.7072 + 1e-6                        # > res / sqrt(2), with a margin
        near = rho <= 1.5 * hr
        alpha = np.where(near, math.pi, np.arcsin(np.minimum(1.0, hr / np.maximum(rho, hr))) + 1e-6)
        phi = np.arctan2(rel[:, 1], rel[:, 0])
        theta = np.arctan2(unit[:, 1], unit[:, 0])
        order = np.argsort(theta)
        sorted_theta = theta[order]
        pair_ray, pair_cell = [], []
        cell_index = np.arange(len(rho))
        for shift in (-2.0 * math.pi, 0.0, 2.0 * math.pi):
            lo = np.searchsorted(sorted_theta, phi - alpha + shift, 'left')
            hi = np.searchsorted(sorted_theta, phi + alpha + shift, 'right')
            n = np.maximum(hi - lo, 0)
            if not n.sum():
                continue
            cell = np.repeat(cell_index, n)
            first = np.cumsum(n) - n
            pair_ray.append(order[np.repeat(lo, n) + np.arange(cell.size) - np.repeat(first, n)])
            pair_cell.append(cell)
        if not pair_ray:
            return none, none
        pr, pc = np.concatenate(pair_ray), np.concatenate(pair_cell)
        proj = rel[pc, 0] * unit[pr, 0] + rel[pc, 1] * unit[pr, 1]
        k_lo = np.maximum(np.ceil((proj - hr) / step), 0).astype(int)
        k_hi = np.minimum(np.floor((proj + hr) / step).astype(int), counts[pr] - 1)
        n = np.maximum(k_hi - k_lo + 1, 0)
        first = np.cumsum(n) - n
        ray = np.repeat(pr, n)
        k = np.repeat(k_lo, n) + np.arange(ray.size) - np.repeat(first, n)
        return ray, k

    # -- inflation --------------------------------------------------------------------
    def _distance_to(self, lethal):
        if not lethal.any():
            return np.full(lethal.shape, np.inf)
        return ndimage.distance_transform_edt(~lethal) * self.resolution

    def _obstacle_distance(self, obstacles):
        """Distance (m) to the nearest marked cell of ``obstacles``, inf beyond
        ``_reach_cells`` cells (no cost there): the same values in any window that holds
        every marked cell within reach of the cells that are read."""
        distance = self._distance_to(obstacles)
        distance[distance > self._reach_m] = np.inf
        return distance

    def _recompute_all(self):
        """The master grid from scratch: lethal, distance_m (to the nearest lethal cell,
        obstacle-layer distances only within ``_reach_m``) and cost."""
        self._changed = []
        self.lethal = self.static_lethal | self.obstacles
        self.distance_m = np.minimum(self._static_distance_m, self._obstacle_distance(self.obstacles))
        self.cost = self._compose(self.distance_m, self.lethal)

    def _update_master(self):
        """Combine the layers and inflate, only where the obstacle cells changed since the last
        update can have an effect: for each cluster of changed cells, the cells within reach
        (inflation radius + 1 cell) of them are recomputed from the marked cells within reach of
        those. Equal, bit for bit, to ``_recompute_all`` (test_nav_costmap_incremental).
        ``cost`` and ``lethal`` are new arrays when anything changed (the planner may hold the
        old ones); ``distance_m`` is updated in place."""
        changed, self._changed = self._changed, []
        if not changed:
            return
        iy = np.concatenate([c[0] for c in changed])
        ix = np.concatenate([c[1] for c in changed])
        boxes = self._clusters(iy, ix)
        h, w = self.shape
        reach = self._reach_cells
        if sum((y1 - y0 + 4 * reach) * (x1 - x0 + 4 * reach) for y0, y1, x0, x1 in boxes) >= h * w:
            self._recompute_all()       # e.g. clear_costmaps after a long run: one pass is cheaper
            return
        lethal = self.lethal.copy()
        lethal[iy, ix] = self.static_lethal[iy, ix] | self.obstacles[iy, ix]
        cost = self.cost.copy()
        for y0, y1, x0, x1 in boxes:
            # Cells whose distance can change, and the marked cells that can be their nearest.
            ay0, ay1, ax0, ax1 = max(y0 - reach, 0), min(y1 + reach, h), max(x0 - reach, 0), min(x1 + reach, w)
            ey0, ey1, ex0, ex1 = max(ay0 - reach, 0), min(ay1 + reach, h), max(ax0 - reach, 0), min(ax1 + reach, w)
            local = self._obstacle_distance(self.obstacles[ey0:ey1, ex0:ex1])
            inner = (slice(ay0, ay1), slice(ax0, ax1))
            distance = np.minimum(self._static_distance_m[inner], local[ay0 - ey0:ay1 - ey0, ax0 - ex0:ax1 - ex0])
            self.distance_m[inner] = distance
            cost[inner] = self._compose(distance, lethal[inner], self.unknown[inner])
        self.lethal = lethal
        self.cost = cost

    def _clusters(self, iy, ix):
        """Bounding boxes (y0, y1, x0, x1), end exclusive, of groups of changed cells: cells in
        tiles that touch (8-connected) share a box, so far-apart changes are not one big box."""
        tile = CLUSTER_TILE_CELLS
        ty, tx = iy // tile, ix // tile
        h, w = self.shape
        grid = np.zeros(((h + tile - 1) // tile, (w + tile - 1) // tile), dtype=bool)
        grid[ty, tx] = True
        labels, count = ndimage.label(grid, structure=np.ones((3, 3), dtype=bool))
        if count == 1:
            return [(int(iy.min()), int(iy.max()) + 1, int(ix.min()), int(ix.max()) + 1)]
        label = labels[ty, tx]
        boxes = []
        for k in range(1, count + 1):
            mine = label == k
            boxes.append((int(iy[mine].min()), int(iy[mine].max()) + 1,
                          int(ix[mine].min()), int(ix[mine].max()) + 1))
        return boxes

    def _compose(self, distance, lethal, unknown=None):
        p = self.params
        cost = inflation_cost(distance, self.inscribed_radius_m, p.inflation_radius_m,
                              p.cost_scaling_factor)
        unknown = (self.unknown if unknown is None else unknown) & ~lethal
        if unknown.any():
            # costmap_2d: an unknown cell only takes an inflated cost that is at least
            # inscribed (or any positive one with inflate_unknown).
            threshold = 1 if p.inflate_unknown else INSCRIBED_INFLATED_OBSTACLE
            cost[unknown & (cost < threshold)] = NO_INFORMATION
        return cost

    def to_occupancy_values(self):
        """The master grid as OccupancyGrid data (int8): 0..100, -1 unknown, as
        costmap_2d_publisher's translation table does (253 -> 99, 254 -> 100)."""
        cost = self.cost.astype(np.int32)
        values = np.empty(cost.shape, dtype=np.int8)
        values[...] = 1 + (97 * (cost - 1)) // 251   # cells 1..252 -> 1..98
        values[cost == FREE_SPACE] = 0
        values[cost == INSCRIBED_INFLATED_OBSTACLE] = 99
        values[cost == LETHAL_OBSTACLE] = 100
        values[cost == NO_INFORMATION] = -1
        return values
