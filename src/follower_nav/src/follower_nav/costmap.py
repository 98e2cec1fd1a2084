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
    planners can use directly.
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
        # The static layer alone, inflated: tells a blocked goal from a temporarily blocked one.
        self.static_cost = self._compose(self._static_distance_m, self.static_lethal)
        self._update_master()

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
            self.obstacles[cells[:, 1], cells[:, 0]] = True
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
            self.obstacles[:] = False
        else:
            keep = np.zeros_like(self.obstacles)
            c = self.world_to_cell(np.asarray(center_xy, dtype=float))
            r = int(math.ceil(keep_within_m / self.resolution))
            ys = slice(max(c[1] - r, 0), max(c[1] + r + 1, 0))
            xs = slice(max(c[0] - r, 0), max(c[0] + r + 1, 0))
            keep[ys, xs] = self.obstacles[ys, xs]
            self.obstacles = keep
        self._update_master()

    def _raytrace_clear(self, points, sensor, include_end=False):
        offsets = points - sensor
        lengths = np.hypot(offsets[:, 0], offsets[:, 1])
        scale = np.minimum(1.0, self.params.raytrace_range_m / np.maximum(lengths, 1e-9))
        ends = sensor + offsets * scale[:, None]
        clear_lengths = lengths * scale
        # Sample every ray at a third of a cell: no cell crossed by a ray is skipped
        # except at corners it barely touches.
        step = self.resolution / 3.0
        n = int(math.ceil(clear_lengths.max() / step)) + 1 if len(points) else 0
        if n <= 0:
            return
        t = np.arange(n) * step                                      # (n,)
        unit = offsets / np.maximum(lengths, 1e-9)[:, None]
        samples = sensor + unit[:, None, :] * t[None, :, None]       # (rays, n, 2)
        cells = self.world_to_cell(samples)
        end_cells = self.world_to_cell(ends)
        valid = t[None, :] <= clear_lengths[:, None]
        if not include_end:
            # A cell containing the end point is not cleared (it is about to be marked).
            hit_end = np.all(cells == end_cells[:, None, :], axis=-1)
            valid &= ~hit_end
        valid &= self.in_bounds(cells)
        sel = cells[valid]
        self.obstacles[sel[:, 1], sel[:, 0]] = False

    # -- inflation --------------------------------------------------------------------
    def _distance_to(self, lethal):
        if not lethal.any():
            return np.full(lethal.shape, np.inf)
        return ndimage.distance_transform_edt(~lethal) * self.resolution

    def _update_master(self):
        """Combine the layers and inflate. Obstacle inflation is only recomputed in the
        bounding box of the marked cells grown by the inflation radius."""
        self.lethal = self.static_lethal | self.obstacles
        distance = self._static_distance_m.copy()
        marked = np.nonzero(self.obstacles)
        if marked[0].size:
            pad = self._inflation_cells + 1
            h, w = self.shape
            y0, y1 = max(marked[0].min() - pad, 0), min(marked[0].max() + pad + 1, h)
            x0, x1 = max(marked[1].min() - pad, 0), min(marked[1].max() + pad + 1, w)
            window = self.obstacles[y0:y1, x0:x1]
            local = ndimage.distance_transform_edt(~window) * self.resolution
            # Distances beyond the window's padding are not needed (cost 0 there anyway).
            np.minimum(distance[y0:y1, x0:x1], local, out=distance[y0:y1, x0:x1])
        self.distance_m = distance
        self.cost = self._compose(distance, self.lethal)

    def _compose(self, distance, lethal):
        p = self.params
        cost = inflation_cost(distance, self.inscribed_radius_m, p.inflation_radius_m,
                              p.cost_scaling_factor)
        unknown = self.unknown & ~lethal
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
