"""Map-aware trajectory prediction: walk the target's motion on through free space.

Beyond the paper, whose own stated limit is U-turns and more complicated geometry:
a polynomial in time knows nothing of walls, so a target that turns twice (a U-turn)
or may go either way (a T-junction) is predicted into a wall. Here the target is
assumed to keep walking at its current speed through the known free space:

1. Free space becomes a graph on a coarse grid (graph_resolution_m); cells closer
   than body_clearance_m to a wall are left out, and steps near walls cost more
   (wall_cost_gain), so shortest paths run down the middle of corridors, along the
   ridge of the distance transform, as people walk.
2. From the target's position, Dijkstra gives every reachable cell's walking
   distance. The places the target can be after the horizon are the cells at the
   distance it walks in that time (speed * horizon), plus dead ends it would reach
   sooner; each connected group of them is one branch, one goal hypothesis.
3. Each branch is scored by how well the direction of its path agrees with the
   target's heading, extrapolated with the turn rate it had before it was lost, up
   to a bounded extra turn (a walker turning left goes on a little further left).
   Weights exp(heading_concentration * agreement) * reached fraction, made
   into probabilities, rank the hypotheses.
4. The best branch's path, sampled at the walking speed and the history's sampling
   interval, is the predicted path; its end is the LPP, checked as in the paper.
"""
import math

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

from follower_nav.geometry import wrap_angle
from person_follower.prediction.result import GoalHypothesis, PredictionResult
from person_follower.prediction.trajectory import PAPER_NUM_PREDICTED, FreeSpaceCache, validate_history

# The 4 forward neighbour offsets (dix, diy) of an 8-connected grid; the graph is undirected.
_OFFSETS = ((1, 0), (0, 1), (1, 1), (1, -1))
_EIGHT = np.ones((3, 3), dtype=bool)


def _line_fit_velocity(times_s, positions_m):
    """(position at the newest time, velocity) of a least-squares line through the samples."""
    tau = times_s - times_s[-1]
    design = np.column_stack([np.ones_like(tau), tau])
    coefficients, *_ = np.linalg.lstsq(design, positions_m, rcond=None)
    return coefficients[0], coefficients[1]


def _resample(path_m, step_m):
    """Points every step_m along a polyline (k, 2), the first and last included."""
    segment = np.linalg.norm(np.diff(path_m, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(segment)])
    if arc[-1] <= 0:
        return path_m[:1].copy()
    stations = np.append(np.arange(0.0, arc[-1], step_m), arc[-1])
    return np.column_stack([np.interp(stations, arc, path_m[:, 0]), np.interp(stations, arc, path_m[:, 1])])


def _smooth(path_m, window):
    """Moving average with the ends held, removing the grid's staircase."""
    if len(path_m) < 3 or window < 2:
        return path_m
    half = window // 2
    padded = np.concatenate([np.repeat(path_m[:1], half, axis=0), path_m,
                             np.repeat(path_m[-1:], half, axis=0)])
    kernel = np.ones(2 * half + 1) / (2 * half + 1)
    smoothed = np.column_stack([np.convolve(padded[:, i], kernel, mode='valid') for i in range(2)])
    smoothed[0], smoothed[-1] = path_m[0], path_m[-1]
    return smoothed


def _truncate(path_m, length_m):
    """The first length_m of a polyline (all of it when shorter)."""
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path_m, axis=0), axis=1))])
    if arc[-1] <= length_m:
        return path_m
    end = int(np.searchsorted(arc, length_m))
    last = np.array([np.interp(length_m, arc, path_m[:, 0]), np.interp(length_m, arc, path_m[:, 1])])
    return np.vstack([path_m[:end], last])


class FreeSpaceGraph:
    """Walkable coarse cells of one OccupancyMap as an undirected weighted graph."""

    def __init__(self, occupancy_map, graph_resolution_m, body_clearance_m, comfort_clearance_m,
                 wall_cost_gain):
        factor = max(1, int(round(graph_resolution_m / occupancy_map.resolution)))
        self.resolution_m = factor * occupancy_map.resolution
        free = occupancy_map.free_mask()
        rows, cols = free.shape[0] // factor, free.shape[1] // factor
        # A coarse cell is walkable only if all its fine cells are free (doors stay doors).
        blocks = free[:rows * factor, :cols * factor].reshape(rows, factor, cols, factor)
        coarse_free = blocks.all(axis=(1, 3))
        clearance = ndimage.distance_transform_edt(np.pad(coarse_free, 1))[1:-1, 1:-1] * self.resolution_m
        walkable = coarse_free & (clearance >= body_clearance_m)

        self.shape = walkable.shape
        self.node_of_cell = np.full(walkable.shape, -1, dtype=int)
        iy, ix = np.nonzero(walkable)
        self.node_of_cell[iy, ix] = np.arange(len(ix))
        self.cells = np.column_stack([ix, iy])                       # (N, 2) coarse (ix, iy)
        fine = self.cells * factor + (factor - 1) / 2.0              # centre of the block in fine cells
        self.positions_m = occupancy_map.cell_to_world(fine) if len(ix) else np.zeros((0, 2))
        self.clearance_m = clearance[iy, ix]
        self.tree = cKDTree(self.positions_m) if len(ix) else None

        # Step cost = length * (1 + gain * how far inside the comfort band the step runs).
        sources, targets, weights = [], [], []
        discomfort = np.clip((comfort_clearance_m - self.clearance_m) / comfort_clearance_m, 0.0, 1.0) \
            if comfort_clearance_m > 0 else np.zeros(len(ix))
        for dix, diy in _OFFSETS:
            nx, ny = ix + dix, iy + diy
            ok = (nx >= 0) & (nx < walkable.shape[1]) & (ny >= 0) & (ny < walkable.shape[0])
            neighbour = np.full(len(ix), -1)
            neighbour[ok] = self.node_of_cell[ny[ok], nx[ok]]
            ok = neighbour >= 0
            a, b = np.nonzero(ok)[0], neighbour[ok]
            step_m = self.resolution_m * math.hypot(dix, diy)
            sources.append(a)
            targets.append(b)
            weights.append(step_m * (1.0 + wall_cost_gain * np.maximum(discomfort[a], discomfort[b])))
        n = len(ix)
        self.matrix = coo_matrix((np.concatenate(weights) if weights else [],
                                  (np.concatenate(sources), np.concatenate(targets))), shape=(n, n)).tocsr()

    def nearest_node(self, xy, max_distance_m):
        if self.tree is None:
            return -1
        distance, index = self.tree.query(np.asarray(xy, dtype=float))
        return int(index) if distance <= max_distance_m else -1


class MapAwarePredictor:
    """Predicts along the free space of the map; same interface as TrajectoryPredictor."""

    model_name = 'map_aware'

    def __init__(self, num_predicted=PAPER_NUM_PREDICTED, min_points=10, goal_clearance_m=0.0,
                 graph_resolution_m=0.1, body_clearance_m=0.15, comfort_clearance_m=0.6, wall_cost_gain=2.0,
                 velocity_window_s=1.0, min_speed_mps=0.1, max_curvature_per_m=1.0, max_extra_turn_rad=0.785,
                 heading_lookahead_m=3.0, heading_concentration=4.0, max_hypotheses=4,
                 frontier_band_m=0.3, min_branch_length_m=0.5, max_start_offset_m=1.0):
        positive = dict(graph_resolution_m=graph_resolution_m, velocity_window_s=velocity_window_s,
                        heading_lookahead_m=heading_lookahead_m, frontier_band_m=frontier_band_m,
                        max_start_offset_m=max_start_offset_m)
        non_negative = dict(goal_clearance_m=goal_clearance_m, body_clearance_m=body_clearance_m,
                            comfort_clearance_m=comfort_clearance_m, wall_cost_gain=wall_cost_gain,
                            min_speed_mps=min_speed_mps, max_curvature_per_m=max_curvature_per_m,
                            max_extra_turn_rad=max_extra_turn_rad,
                            heading_concentration=heading_concentration,
                            min_branch_length_m=min_branch_length_m)
        for name, value in positive.items():
            if not value > 0:
                raise ValueError('%s must be > 0, got %r' % (name, value))
        for name, value in non_negative.items():
            if not value >= 0:
                raise ValueError('%s must be >= 0, got %r' % (name, value))
        if int(num_predicted) != num_predicted or num_predicted < 1:
            raise ValueError('num_predicted must be an integer >= 1, got %r' % (num_predicted,))
        if int(max_hypotheses) != max_hypotheses or max_hypotheses < 1:
            raise ValueError('max_hypotheses must be an integer >= 1, got %r' % (max_hypotheses,))
        self.num_predicted = int(num_predicted)
        self.min_points = max(int(min_points), 3)
        self.graph_params = (graph_resolution_m, body_clearance_m, comfort_clearance_m, wall_cost_gain)
        self.wall_cost_gain = float(wall_cost_gain)
        self.velocity_window_s = float(velocity_window_s)
        self.min_speed_mps = float(min_speed_mps)
        self.max_curvature_per_m = float(max_curvature_per_m)
        self.max_extra_turn_rad = float(max_extra_turn_rad)
        self.heading_lookahead_m = float(heading_lookahead_m)
        self.heading_concentration = float(heading_concentration)
        self.max_hypotheses = int(max_hypotheses)
        self.frontier_band_m = float(frontier_band_m)
        self.min_branch_length_m = float(min_branch_length_m)
        self.max_start_offset_m = float(max_start_offset_m)
        self._free_space = FreeSpaceCache(goal_clearance_m)
        self._graph_map = None
        self._graph = None

    def graph(self, occupancy_map):
        if occupancy_map is not self._graph_map:
            self._graph_map = occupancy_map
            self._graph = FreeSpaceGraph(occupancy_map, *self.graph_params)
        return self._graph

    # -- motion state from the history -------------------------------------------------
    def motion_state(self, times_s, positions_m):
        """(position (2,), speed m/s, heading rad, curvature 1/m) at the newest sample.

        Velocity is a line fit over the last velocity_window_s; the curvature compares
        it with the window before, so a turn in progress is carried on.
        """
        w = self.velocity_window_s
        recent = times_s >= times_s[-1] - w
        if np.count_nonzero(recent) < 2:
            recent[-2:] = True
        position, velocity = _line_fit_velocity(times_s[recent], positions_m[recent])
        speed = float(np.hypot(*velocity))
        heading = math.atan2(velocity[1], velocity[0])
        earlier = (times_s >= times_s[-1] - 2 * w) & (times_s < times_s[-1] - w)
        curvature = 0.0
        if np.count_nonzero(earlier) >= 2 and speed > self.min_speed_mps:
            _, earlier_velocity = _line_fit_velocity(times_s[earlier], positions_m[earlier])
            if np.hypot(*earlier_velocity) > self.min_speed_mps:
                turn = wrap_angle(heading - math.atan2(earlier_velocity[1], earlier_velocity[0]))
                mean_speed = 0.5 * (speed + float(np.hypot(*earlier_velocity)))
                curvature = float(np.clip(turn / (mean_speed * w), -self.max_curvature_per_m,
                                          self.max_curvature_per_m))
        return np.asarray(position, dtype=float), speed, heading, curvature

    def heading_agreement(self, path_m, heading_rad, curvature_per_m):
        """Mean cos between the path's direction and the heading turning at curvature_per_m."""
        stations = _resample(path_m, 0.25)
        segments = np.diff(stations, axis=0)
        if len(segments) == 0:
            return 0.0
        segment_m = np.linalg.norm(segments, axis=1)
        start_m = np.concatenate([[0.0], np.cumsum(segment_m)[:-1]])
        keep = start_m < self.heading_lookahead_m
        directions = segments[keep]
        s_mid = start_m[keep] + 0.5 * segment_m[keep]
        # A turn in progress goes on, but only up to max_extra_turn_rad: a walker coming out of
        # a corner was turning hard a second ago and is now walking straight.
        extra_rad = np.clip(curvature_per_m * s_mid, -self.max_extra_turn_rad, self.max_extra_turn_rad)
        expected = heading_rad + extra_rad
        actual = np.arctan2(directions[:, 1], directions[:, 0])
        return float(np.mean(np.cos(actual - expected)))

    # -- prediction ----------------------------------------------------------------------
    def predict(self, times_s, positions_m, occupancy_map):
        if occupancy_map is None:
            return PredictionResult.failure('no map received yet', self.model_name)
        times_s, positions_m, reason = validate_history(times_s, positions_m, self.min_points)
        if reason:
            return PredictionResult.failure(reason, self.model_name)
        graph = self.graph(occupancy_map)
        if graph.tree is None:
            return PredictionResult.failure('the map has no walkable free space', self.model_name)

        interval_s = float(np.median(np.diff(times_s)))
        times_ahead = times_s[-1] + interval_s * np.arange(1, self.num_predicted + 1)
        position, speed, heading, curvature = self.motion_state(times_s, positions_m)
        start = graph.nearest_node(position, self.max_start_offset_m)
        if start < 0:
            return PredictionResult.failure('target position (%.2f, %.2f) is not near known free space'
                                            % tuple(position), self.model_name)
        start_xy = graph.positions_m[start]

        if speed < self.min_speed_mps:
            path = np.repeat(start_xy[None], self.num_predicted, axis=0)
            hypothesis = GoalHypothesis(goal=start_xy.copy(), probability=1.0, path_m=path[:1], length_m=0.0,
                                        heading_agreement=1.0)
            return self._finish(times_ahead, path, [hypothesis], occupancy_map,
                                'target standing (%.2f m/s): predicted where it is' % speed)

        horizon_m = speed * interval_s * self.num_predicted
        hypotheses = self._hypotheses(graph, start, horizon_m, heading, curvature)
        if not hypotheses:
            return PredictionResult.failure('no walkable branch leaves the target position', self.model_name)
        best = hypotheses[0]
        # From the target itself (the graph starts at the walkable cell nearest to it).
        route = np.vstack([position, best.path_m])
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(route, axis=0), axis=1))])
        walked = np.minimum(speed * interval_s * np.arange(1, self.num_predicted + 1), arc[-1])
        path = np.column_stack([np.interp(walked, arc, route[:, 0]), np.interp(walked, arc, route[:, 1])])
        return self._finish(times_ahead, path, hypotheses, occupancy_map,
                            '%d branch(es); best p=%.2f, heading agreement %.2f, %.1f m at %.2f m/s'
                            % (len(hypotheses), best.probability, best.heading_agreement, best.length_m,
                               speed))

    def _finish(self, times_ahead, path, hypotheses, occupancy_map, why):
        free_space = self._free_space.get(occupancy_map)
        goal, secondary, goal_why = free_space.select_goal(path)
        if goal is None:
            return PredictionResult.failure(goal_why, self.model_name)
        # Every hypothesis is a goal the planner may be sent to: admissible like the main one.
        hypotheses[0].goal = goal
        for hypothesis in hypotheses[1:]:
            if not free_space.is_admissible(hypothesis.goal):
                hypothesis.goal = free_space.nearest_admissible(hypothesis.goal)
        return PredictionResult(success=True, reason='%s; %s' % (why, goal_why), model=self.model_name,
                                times_s=times_ahead, path_m=path, last_predicted_position=path[-1].copy(),
                                goal=goal, goal_is_secondary=secondary, confidence=hypotheses[0].probability,
                                hypotheses=hypotheses)

    def _hypotheses(self, graph, start, horizon_m, heading, curvature):
        """Ranked GoalHypothesis list, one per branch of free space reachable from start."""
        # Search a little beyond the horizon: the smoothed path cuts the grid's corners, and
        # is then cut back to exactly the distance walked in the horizon.
        search_m = 1.15 * horizon_m + self.frontier_band_m
        cost, predecessors = dijkstra(graph.matrix, directed=False, indices=start,
                                      limit=search_m * (1.0 + self.wall_cost_gain) + graph.resolution_m,
                                      return_predecessors=True)
        reached = np.nonzero(np.isfinite(cost))[0]
        # Walking distance along the cheapest-path tree, filled in order of cost.
        length = np.full(len(cost), np.inf)
        length[start] = 0.0
        order = reached[np.argsort(cost[reached])]
        parents = predecessors[order]
        steps = np.linalg.norm(graph.positions_m[order] - graph.positions_m[np.maximum(parents, 0)], axis=1)
        for node, parent, step in zip(order[1:], parents[1:], steps[1:]):
            length[node] = length[parent] + step

        # Length on the coarse grid: -inf off the graph, +inf where not reached.
        grid = np.full(graph.shape, -np.inf)
        grid[graph.cells[:, 1], graph.cells[:, 0]] = length
        neighbour_max = ndimage.maximum_filter(grid, size=3, mode='constant', cval=-np.inf)
        within = np.isfinite(grid) & (grid <= search_m)
        frontier = within & (grid >= search_m - self.frontier_band_m)
        local_max = within & ~frontier & (grid >= neighbour_max - 1e-9) & (grid >= self.min_branch_length_m)
        candidates = frontier | self._dead_ends(grid, local_max)
        labels, count = ndimage.label(candidates, structure=_EIGHT)

        hypotheses, log_weights = [], []
        for label in range(1, count + 1):
            iy, ix = np.nonzero(labels == label)
            nodes = graph.node_of_cell[iy, ix]
            # A few cells spread over the branch's end; keep the one whose path agrees best.
            picks = nodes[np.linspace(0, len(nodes) - 1, min(len(nodes), 9)).astype(int)]
            best = None
            for node in picks:
                path = self._path_to(graph, predecessors, start, node)
                agreement = self.heading_agreement(path, heading, curvature)
                # Agreement first; among near-equals the cell further from the walls.
                key = agreement + 0.2 * min(graph.clearance_m[node], 1.0)
                if best is None or key > best[0]:
                    best = (key, node, path, agreement)
            _, node, path, agreement = best
            path = _truncate(path, horizon_m)
            walked_m = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
            reach = min(1.0, walked_m / horizon_m)     # < 1 for a dead end short of the horizon
            hypotheses.append(GoalHypothesis(goal=path[-1].copy(), probability=0.0, path_m=path,
                                             length_m=walked_m, heading_agreement=agreement))
            log_weights.append(self.heading_concentration * agreement + math.log(max(reach, 1e-6)))
        if not hypotheses:
            return []
        log_weights = np.array(log_weights)
        weights = np.exp(log_weights - log_weights.max())
        ranked = np.argsort(-weights)[:self.max_hypotheses]
        total = weights[ranked].sum()
        for index in ranked:
            hypotheses[index].probability = float(weights[index] / total)
        return [hypotheses[i] for i in ranked]

    def _dead_ends(self, grid, local_max):
        """The local maxima of walking distance that end a branch at least min_branch_length_m deep.

        The far corner of an L-shaped turn is a local maximum too, but going back
        min_branch_length_m from it one reaches cells that lead further on: its
        superlevel set {length >= L - depth} joins cells longer than L. A real dead end
        (a corridor's end) stays an island of that set.
        """
        labels, count = ndimage.label(local_max, structure=_EIGHT)
        dead_end = np.zeros_like(local_max)
        for label in range(1, count + 1):
            cells = labels == label
            peak_m = grid[cells].max()
            around, _ = ndimage.label(grid >= peak_m - self.min_branch_length_m, structure=_EIGHT)
            island = around == around[cells][0]
            if not np.any(grid[island] > peak_m + 1e-6):
                dead_end |= cells
        return dead_end

    def _path_to(self, graph, predecessors, start, node):
        nodes = [node]
        while nodes[-1] != start:
            nodes.append(predecessors[nodes[-1]])
        path = graph.positions_m[np.array(nodes[::-1])]
        return _smooth(path, int(round(0.5 / graph.resolution_m)))
