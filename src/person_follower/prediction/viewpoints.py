"""Where to look for the lost target: viewpoints scored by the belief mass they reveal per second.

A viewpoint is a robot position (on a lattice of the places the robot fits) and a
look direction. It is scored, for the belief forecast to the time the robot would get
there, by the probability mass a camera there would see that the camera does not see
now (a viewpoint only pays for what it adds), divided by the time to get there along
the global planner's route (Dijkstra on the free space the robot fits through) and to
turn to look:

    score = detection_probability * gain / (travel_s + turn_s + viewpoint_overhead_s)

(the overhead, a look's own cost in time, keeps the robot from trading a far place
where most of the belief is for crumbs next to it.)

Visibility is the same model as the negative information of belief.CameraView.seen: a
patch is credited to a look only when a person standing on its centre would be in the image
whole (belief.whole_body_offsets: the body's width at its depth between the image's outermost
columns, the camera's own from its last frame, camera_fov_rad only before the first; its
forward depth between the near limit and the depth range), and in the line of sight past the
map's walls (a table from every lattice place to every patch of walkable floor within range,
computed once per map, by patch of ``bin_cell_m``). Each forecast particle is credited by its own
range and bearing (not its patch's centre: 0.5 m patches are 6 deg wide at 2.5 m), to the looks,
of YAW_BINS headings, in which it is whole. The current viewpoint is kept until another scores
``hysteresis`` times better.

Session 17: the window was 50 deg of patch centres against the camera's 60 deg, whatever the
patch's distance; a person 2 m away at 24 deg is cut by the image's side (the simulator's
truth boxes: visible fraction 0.77 against 0.82 straight ahead; whole at 4 m up to 26 deg), so
a viewpoint was credited for mass its frames never take away.
"""
import math
from dataclasses import dataclass
from typing import List, Optional

import numpy as np
from scipy import ndimage
from scipy.sparse.csgraph import dijkstra

from follower_nav.geometry import wrap_angle

TWO_PI = 2.0 * math.pi
BEARING_BINS = 36          # 10 degrees: the ray casts of a look from where the robot stands
YAW_BINS = 72              # 5 degrees: the headings a look is scored for
MIN_TURN_RAD = 0.35        # a look from where the robot stands must turn it at least this much


@dataclass
class Viewpoint:
    """Where to drive and look: the position, the look direction, and why."""
    xy: np.ndarray
    yaw_rad: float
    score: float                 # revealed mass per second of travel and turning
    mass: float                  # the probability mass it adds to what the camera sees now
    travel_s: float


class ViewpointPlanner:
    """Lattice of viewpoints, patches of floor, the line of sight between them, routes to them."""

    def __init__(self, params, occupancy_map):
        from person_follower.prediction.map_aware import FreeSpaceGraph
        self.params = p = params
        self.map = occupancy_map
        free = occupancy_map.free_mask()
        resolution = occupancy_map.resolution
        clearance_m = (ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1] - 0.5) * resolution
        self._free = free
        self._clearance_m = clearance_m
        # Patches of floor where a person can stand, and places where the robot fits.
        self.bins_xy = self._lattice(clearance_m >= p.body_clearance_m, p.bin_cell_m)
        self.candidates_xy = self._lattice(clearance_m >= p.viewpoint_clearance_m, p.candidate_spacing_m)
        self.graph = FreeSpaceGraph(occupancy_map, p.graph_resolution_m, p.robot_clearance_m, 0.0, 0.0)
        self._candidate_node = np.array([self.graph.nearest_node(xy, p.candidate_spacing_m)
                                         for xy in self.candidates_xy], dtype=np.int64) \
            if len(self.candidates_xy) else np.zeros(0, dtype=np.int64)
        self._bin_origin = np.array([occupancy_map.origin_x, occupancy_map.origin_y])
        self._bin_shape = (int(math.ceil(occupancy_map.height * resolution / p.bin_cell_m)),
                           int(math.ceil(occupancy_map.width * resolution / p.bin_cell_m)))
        self._bin_of_cell = np.full(self._bin_shape[0] * self._bin_shape[1] + 1, -1, dtype=np.int64)
        if len(self.bins_xy):
            cells = np.floor((self.bins_xy - self._bin_origin) / p.bin_cell_m).astype(np.int64)
            self._bin_of_cell[cells[:, 1] * self._bin_shape[1] + cells[:, 0]] = np.arange(len(self.bins_xy))
        self._line_of_sight()
        self._caster = None

    def _lattice(self, mask, spacing_m):
        """Centres of the lattice cells (spacing_m) whose centre point lies in mask."""
        m = self.map
        if not mask.any():
            return np.zeros((0, 2))
        width_m, height_m = m.width * m.resolution, m.height * m.resolution
        xs = m.origin_x + (np.arange(int(width_m / spacing_m)) + 0.5) * spacing_m
        ys = m.origin_y + (np.arange(int(height_m / spacing_m)) + 0.5) * spacing_m
        gx, gy = np.meshgrid(xs, ys)
        points = np.column_stack([gx.ravel(), gy.ravel()])
        cells = m.world_to_cell(points)
        inside = m.in_bounds(cells)
        ok = np.zeros(len(points), dtype=bool)
        ok[inside] = mask[cells[inside, 1], cells[inside, 0]]
        return points[ok]

    def _line_of_sight(self):
        """Sparse table: for every candidate, the patches within range it sees, and their bearings."""
        p = self.params
        m = self.map
        entries_c, entries_b, entries_bearing, entries_range = [], [], [], []
        if len(self.candidates_xy) and len(self.bins_xy):
            from scipy.spatial import cKDTree
            tree = cKDTree(self.bins_xy)
            step_m = m.resolution
            for c, origin in enumerate(self.candidates_xy):
                near = np.array(tree.query_ball_point(origin, p.max_range_m), dtype=np.int64)
                if near.size == 0:
                    continue
                rel = self.bins_xy[near] - origin
                distance = np.hypot(rel[:, 0], rel[:, 1])
                keep = distance >= p.min_range_m
                near, rel, distance = near[keep], rel[keep], distance[keep]
                if near.size == 0:
                    continue
                samples = int(math.ceil(p.max_range_m / step_m))
                fractions = np.linspace(0.0, 1.0, samples)
                points = origin + fractions[None, :, None] * rel[:, None, :]          # (K, S, 2)
                cells = m.world_to_cell(points)
                inside = m.in_bounds(cells)
                free = np.zeros(inside.shape, dtype=bool)
                free[inside] = self._free[cells[..., 1][inside], cells[..., 0][inside]]
                # Only the samples up to each patch count (the fractions are of its own distance).
                visible = free.all(axis=1)
                near, rel, distance = near[visible], rel[visible], distance[visible]
                entries_c.append(np.full(near.size, c, dtype=np.int64))
                entries_b.append(near)
                entries_bearing.append(np.arctan2(rel[:, 1], rel[:, 0]))
                entries_range.append(distance)
        cat = (lambda parts, dtype: np.concatenate(parts).astype(dtype) if parts else np.zeros(0, dtype=dtype))
        self.los_candidate = cat(entries_c, np.int64)
        self.los_bin = cat(entries_b, np.int64)
        self.los_bearing = cat(entries_bearing, float)
        self.los_range = cat(entries_range, float)

    # -- helpers -----------------------------------------------------------------------
    def bin_index(self, xy):
        """Patch of each point (N, 2), -1 off the walkable floor."""
        cells = np.floor((np.asarray(xy, dtype=float) - self._bin_origin) / self.params.bin_cell_m).astype(np.int64)
        rows, cols = self._bin_shape
        inside = (cells[:, 0] >= 0) & (cells[:, 0] < cols) & (cells[:, 1] >= 0) & (cells[:, 1] < rows)
        flat = np.where(inside, cells[:, 1] * cols + cells[:, 0], rows * cols)
        return self._bin_of_cell[flat]

    def unmapped(self, points_xy, match_m):
        """The points (N, 2) farther than match_m from every wall and unknown cell of the map (on the map)."""
        points = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        if not len(points):
            return points
        cells = self.map.world_to_cell(points)
        inside = self.map.in_bounds(cells)
        clearance = np.zeros(len(points))
        clearance[inside] = self._clearance_m[cells[inside, 1], cells[inside, 0]]
        return points[clearance > match_m]

    def clearance_at(self, xy):
        """Distance (m) from the point to the nearest wall or unknown cell (0 off the map)."""
        cell = self.map.world_to_cell(np.asarray(xy, dtype=float).reshape(1, 2))
        if not self.map.in_bounds(cell)[0]:
            return 0.0
        return float(self._clearance_m[cell[0, 1], cell[0, 0]])

    def bin_masses(self, snapshots):
        """(T, B) probability mass per patch of equally weighted forecast particles (T, M, 2)."""
        count = len(self.bins_xy)
        out = np.zeros((snapshots.shape[0], count))
        for k, positions in enumerate(snapshots):
            index = self.bin_index(positions)
            ok = index >= 0
            out[k] = np.bincount(index[ok], minlength=count) / positions.shape[0]
        return out

    def camera_edges(self, camera=None):
        """(left, right) bearings (rad) of the image's outermost columns: the camera's own, from a frame
        (belief.CameraView), or camera_fov_rad about the axis before the first."""
        if camera is not None:
            return camera.left_rad, camera.right_rad
        half = 0.5 * self.params.camera_fov_rad
        return half, -half

    def look_intervals(self, range_m, bearing_rad, left_rad, right_rad, near_m):
        """(first, count) per point seen at range_m, bearing_rad (map frame) from a place: the looks, of the
        YAW_BINS headings (k + 0.5) 2 pi / YAW_BINS, that show a person standing there whole
        (belief.whole_body_offsets); count 0 where none does."""
        from person_follower.prediction.belief import whole_body_offsets
        lo, hi = whole_body_offsets(range_m, left_rad, right_rad, self.params.person_half_width_m, near_m)
        step = TWO_PI / YAW_BINS
        bearing = np.asarray(bearing_rad, dtype=float)
        first = np.ceil((bearing - hi) / step - 0.5).astype(np.int64)      # yaw = bearing - offset
        last = np.floor((bearing - lo) / step - 0.5).astype(np.int64)
        count = np.clip(last - first + 1, 0, YAW_BINS)
        return np.mod(first, YAW_BINS), count

    def _unseen(self, snapshots, view):
        """(T, M) bool: the forecast particles on the walkable floor that the camera's present frame does not
        show (belief.CameraView.seen, particle by particle): a look gets credit only for those."""
        ok = np.stack([self.bin_index(positions) >= 0 for positions in snapshots])
        if view is not None:
            for k, positions in enumerate(snapshots):
                ok[k] &= ~view.seen(positions, self.params)
        return ok

    def _particle_windows(self, snapshots, unseen, arrival, reachable, left_rad, right_rad, near_m):
        """(candidates, YAW_BINS) forecast mass each look would show whole: every particle, at the candidate's
        arrival time, on a patch in the candidate's line of sight, credited to the looks its own range and
        bearing put it whole in (look_intervals), as a frame would count it (CameraView.seen)."""
        p = self.params
        count_c = len(self.candidates_xy)
        windows = np.zeros((count_c, YAW_BINS))
        if not len(self.los_candidate):
            return windows
        entry_arrival = arrival[self.los_candidate]
        live = reachable[self.los_candidate]
        bins = len(self.bins_xy)
        for k in np.unique(entry_arrival[live]):
            positions = snapshots[k]
            weight = 1.0 / positions.shape[0]
            patch = self.bin_index(positions)
            mine = np.flatnonzero(unseen[k])
            if not mine.size:
                continue
            order = mine[np.argsort(patch[mine], kind='stable')]
            per_patch = np.bincount(patch[mine], minlength=bins)
            starts = np.concatenate([[0], np.cumsum(per_patch)[:-1]])
            entries = np.flatnonzero(live & (entry_arrival == k))
            n = per_patch[self.los_bin[entries]]
            entries, n = entries[n > 0], n[n > 0]
            if not entries.size:
                continue
            total = int(n.sum())
            offset = np.arange(total) - np.repeat(np.cumsum(n) - n, n)
            particle = order[np.repeat(starts[self.los_bin[entries]], n) + offset]
            entry = np.repeat(entries, n)
            candidate = self.los_candidate[entry]
            rel = positions[particle] - self.candidates_xy[candidate]
            distance = np.hypot(rel[:, 0], rel[:, 1])
            near_enough = distance <= p.max_range_m
            first, count = self.look_intervals(distance, np.arctan2(rel[:, 1], rel[:, 0]), left_rad, right_rad,
                                               near_m)
            count = np.where(near_enough, count, 0)
            windows += self.yaw_histogram(candidate, first, count, np.full(total, weight), count_c)
        return windows

    @staticmethod
    def yaw_histogram(rows, first, count, weights, row_count):
        """(row_count, YAW_BINS) sum of weights over the looks each entry is seen whole in (first, count),
        by a difference array along each row (a look's headings wrap round)."""
        width = 2 * YAW_BINS + 1
        keep = count > 0
        rows, first, count, weights = rows[keep], first[keep], count[keep], weights[keep]
        index = np.concatenate([rows * width + first, rows * width + first + count])
        diff = np.bincount(index, weights=np.concatenate([weights, -weights]),
                           minlength=row_count * width).reshape(row_count, width)
        cumulative = np.cumsum(diff, axis=1)
        return cumulative[:, :YAW_BINS] + cumulative[:, YAW_BINS:2 * YAW_BINS]

    def seen_now(self, view, caster_free=None):
        """Boolean per patch: inside what the camera sees from its present pose (belief.CameraView)."""
        if view is None or not len(self.bins_xy):
            return np.zeros(len(self.bins_xy), dtype=bool)
        return view.seen(self.bins_xy, self.params)

    # -- the choice --------------------------------------------------------------------
    def choose(self, robot_xy, robot_yaw, now_s, snapshots_s, snapshots, view=None, current=None, near_m=None,
               blocked_xy=None, camera=None):
        """(best Viewpoint or None, ranked [Viewpoint] best first, up to 8).

        snapshots (T, M, 2): the belief forecast to the times snapshots_s (ascending,
        the first one now). view: what the camera sees now (a belief.CameraView), whose
        mass a viewpoint does not get credit for. current: the viewpoint being driven to.
        near_m: the camera's near limit of re-identification (belief.CameraView.reidentify_near_m; min_range_m
        when None): a viewpoint gets no credit for the floor nearer than that. blocked_xy (N, 2): scan returns the
        map does not explain; no viewpoint within scan_blocked_radius_m of one (the robot cannot stand there).
        camera: a frame (belief.CameraView, however old) whose image columns give the field of view (view's
        when None; camera_fov_rad before any frame).
        """
        p = self.params
        near_m = p.min_range_m if near_m is None else max(p.min_range_m, float(near_m))
        left_rad, right_rad = self.camera_edges(camera if camera is not None else view)
        if not len(self.candidates_xy) or not len(self.los_candidate):
            return None, []
        start = self.graph.nearest_node(robot_xy, 2.0)
        if start < 0:
            return None, []
        distances, predecessors = dijkstra(self.graph.matrix, directed=False, indices=start,
                                           return_predecessors=True, limit=p.max_travel_m)
        node = self._candidate_node
        reachable = (node >= 0)
        travel_m = np.full(len(node), np.inf)
        travel_m[reachable] = distances[node[reachable]]
        reachable &= np.isfinite(travel_m)
        if blocked_xy is not None and len(blocked_xy):
            # fresh14_hall_behind_pillar episode 3 (session 15): sent five times in 14 s to a viewpoint 0.46 m from
            # the standing target, which the camera, that near, could not see whole; move_base never got there.
            from scipy.spatial import cKDTree
            gap, _ = cKDTree(np.asarray(blocked_xy, dtype=float)).query(self.candidates_xy)
            reachable &= gap > p.scan_blocked_radius_m
        if not reachable.any():
            return None, []
        travel_s = travel_m / p.robot_speed_mps
        # Heading on arrival: along the route's last step (the robot's own heading where it is).
        approach = np.full(len(node), robot_yaw)
        before = np.where(reachable, predecessors[np.where(node >= 0, node, 0)], -9999)
        moved = reachable & (before >= 0)
        if moved.any():
            last_step = self.graph.positions_m[node[moved]] - self.graph.positions_m[before[moved]]
            approach[moved] = np.arctan2(last_step[:, 1], last_step[:, 0])
        # The belief at each candidate's arrival time, less what the camera already sees.
        arrival = np.clip(np.searchsorted(snapshots_s, now_s + travel_s), 0, len(snapshots_s) - 1)
        unseen = self._unseen(snapshots, view)
        windows = self._particle_windows(snapshots, unseen, arrival, reachable, left_rad, right_rad, near_m)
        best_window = np.argmax(windows, axis=1)
        gain = np.maximum(windows[np.arange(len(node)), best_window], 0.0)
        yaw = wrap_angle((best_window + 0.5) * (TWO_PI / YAW_BINS))
        turn_s = np.abs(wrap_angle(yaw - approach)) / p.robot_turn_radps
        total_s = travel_s + turn_s + p.viewpoint_overhead_s
        # The view the camera has now is no viewpoint: a place within release_distance_m of the robot,
        # looking within MIN_TURN_RAD of its heading, shows nothing the camera does not show already. The
        # mass this frame could not clear (round a person it did not take for the target, at the image's
        # sides, nearer than the head fits) would bring the robot back to where it stands, "reached" at once,
        # again and again (corner_occluder episode 8: six viewpoints used up on three places in 0.1 s each,
        # then searching and STOPPED with the target 7.7 m ahead). As _look_from_here's rule.
        offset_m = np.hypot(self.candidates_xy[:, 0] - robot_xy[0], self.candidates_xy[:, 1] - robot_xy[1])
        same_view = (offset_m < p.release_distance_m) & (np.abs(wrap_angle(yaw - robot_yaw)) < MIN_TURN_RAD)
        score = np.where(reachable & ~same_view, p.detection_probability * gain / total_s, -1.0)
        order = np.argsort(score)[::-1][:8]
        ranked = [Viewpoint(self.candidates_xy[i].copy(), float(yaw[i]), float(score[i]),
                            float(p.detection_probability * gain[i]), float(travel_s[i]))
                  for i in order if score[i] > 0]
        # Looking from where the robot is (turning only) is a candidate too: near a corner the
        # planner is slow to creep half a metre, and a turn shows the same.
        # Not where the robot stands closer to a wall than a viewpoint may be (hugging a corner it cut
        # while tracking): the wall's edge hides half of what it would see, and eq. 9 cannot drive on.
        here = None
        if self.clearance_at(robot_xy) >= p.viewpoint_clearance_m:
            here = self._look_from_here(np.asarray(robot_xy, dtype=float), robot_yaw, snapshots[0], unseen[0], near_m,
                                        (left_rad, right_rad))
        if here is not None:
            ranked = sorted(ranked + [here], key=lambda v: v.score, reverse=True)[:8]
        if not ranked:
            return None, []
        best = ranked[0]
        if current is not None:
            kept = None
            if current.travel_s == 0.0:          # a look from where the robot stood
                if here is not None and math.dist(here.xy, current.xy) <= 0.5:
                    kept = here
            else:
                i = int(np.argmin(np.hypot(*(self.candidates_xy - current.xy).T)))
                if score[i] > 0:
                    kept = Viewpoint(self.candidates_xy[i].copy(), float(yaw[i]), float(score[i]),
                                     float(p.detection_probability * gain[i]), float(travel_s[i]))
            if kept is not None and best.score < p.hysteresis * kept.score:
                best = kept
        return best, ranked

    def wall_caster(self):
        """The map's walls (occupied and unknown cells) as a GridRayCaster reaching past the camera's range,
        built on first use."""
        if self._caster is None:
            from person_follower.simulation.raycast import GridRayCaster
            m = self.map
            self._caster = GridRayCaster(~self._free, m.resolution, (m.origin_x, m.origin_y),
                                         self.params.max_range_m + 1.0)
        return self._caster

    def _look_from_here(self, origin_xy, robot_yaw, positions, unseen, near_m, edges=None):
        """The Viewpoint of turning where the robot stands (visibility ray cast in the map), or None.
        positions (M, 2): the belief's particles now; unseen (M,): those the present frame does not show."""
        p = self.params
        ray_angles = (np.arange(BEARING_BINS) + 0.5) * (TWO_PI / BEARING_BINS)
        ranges, _ = self.wall_caster().cast(origin_xy, ray_angles, p.max_range_m)
        rel = positions - origin_xy
        distance = np.hypot(rel[:, 0], rel[:, 1])
        bearing = np.arctan2(rel[:, 1], rel[:, 0])
        bearing_bin = (np.floor(np.mod(bearing, TWO_PI) / (TWO_PI / BEARING_BINS)).astype(np.int64) % BEARING_BINS)
        visible = unseen & (distance >= near_m) & (distance <= np.minimum(ranges[bearing_bin], p.max_range_m))
        if not visible.any():
            return None
        left_rad, right_rad = edges if edges is not None else self.camera_edges()
        first, count = self.look_intervals(distance[visible], bearing[visible], left_rad, right_rad, near_m)
        windows = self.yaw_histogram(np.zeros(int(visible.sum()), dtype=np.int64), first, count,
                                     np.full(int(visible.sum()), 1.0 / positions.shape[0]), 1)[0]
        best = int(np.argmax(windows))
        if windows[best] <= 1e-12:
            return None
        yaw = float(wrap_angle((best + 0.5) * (TWO_PI / YAW_BINS)))
        if abs(float(wrap_angle(yaw - robot_yaw))) < MIN_TURN_RAD:
            return None          # that is the view the camera has now: nothing to turn for
        turn_s = abs(float(wrap_angle(yaw - robot_yaw))) / p.robot_turn_radps
        mass = p.detection_probability * float(windows[best])
        return Viewpoint(origin_xy.copy(), yaw, mass / (turn_s + p.viewpoint_overhead_s), mass, 0.0)


def best_first(best: Optional[Viewpoint], ranked: List[Viewpoint]) -> List[Viewpoint]:
    """The chosen viewpoint, then the others of ranked."""
    if best is None:
        return []
    return [best] + [v for v in ranked if math.dist(v.xy, best.xy) > 1e-6][:3]
