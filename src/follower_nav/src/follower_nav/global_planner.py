"""Global planners on a Costmap: a small interface and a cost-aware grid planner.

``CostmapPlanner`` is a Dijkstra search on the 8-connected grid as ROS's
global_planner does it, with the traversal weight of a cell
``neutral_cost + cost_factor * cost / 252`` (cells of cost >= 253, i.e. inside the
inscribed radius of an obstacle, are impassable) and the cost of a step between
two cells ``step_length * (w_a + w_b) / 2`` — scikit-image's ``MCP_Geometric``
convention, so the compiled search does the work.

Large maps are searched coarse-to-fine: a search on blocks of ``f x f`` cells
(a block is passable when any of its cells is, so a fine path always has a coarse
one) gives a corridor, and the fine search runs only inside it (scipy's csgraph
Dijkstra on the corridor's cells). If the corridor holds no fine path, the full
grid is searched, so the planner stays complete.
"""
import abc
import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from skimage.graph import MCP_Geometric

from follower_nav.costmap import INSCRIBED_INFLATED_OBSTACLE, MAX_NON_OBSTACLE, NO_INFORMATION, NON_NEGATIVE, POSITIVE
from follower_nav.ros_params import Bounds, check_fields, parameter

# 8-connected neighbour offsets (dx, dy) and their lengths in cells.
NEIGHBOURS = np.array([(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)])
NEIGHBOUR_LENGTHS = np.hypot(NEIGHBOURS[:, 0], NEIGHBOURS[:, 1])


class PlanningError(Exception):
    """No plan; ``code`` says why (one of the class constants), ``str()`` explains."""
    START_OUTSIDE_MAP = 'start_outside_map'
    GOAL_OUTSIDE_MAP = 'goal_outside_map'
    START_IN_OBSTACLE = 'start_in_obstacle'
    GOAL_IN_OBSTACLE = 'goal_in_obstacle'
    NO_PATH = 'no_path'

    def __init__(self, code, message, permanent=False):
        super().__init__(message)
        self.code = code
        # True when retrying cannot help (the map itself is the reason), so a
        # navigator aborts at once instead of waiting for its planner patience.
        self.permanent = permanent


class GlobalPlanner(abc.ABC):
    """nav_core::BaseGlobalPlanner in Python."""

    @abc.abstractmethod
    def make_plan(self, start_xy, goal_xy):
        """A collision-free path ``(N, 2)`` of map points from start to goal, N >= 2.

        Raises PlanningError when there is none. The last point is the goal, or the
        nearest reachable free point within the goal tolerance when the goal is blocked.
        """


@dataclass
class GlobalPlannerParams:
    allow_unknown: bool = parameter(True, '-')          # plan through NO_INFORMATION cells
    neutral_cost: float = parameter(1.0, '-', POSITIVE)           # weight of a free cell (per cell length)
    cost_factor: float = parameter(3.0, '-', NON_NEGATIVE)            # extra weight of a cell of cost 252
    unknown_cost: float = parameter(50.0, '-', Bounds(0.0, 252.0))  # costmap cost assumed for unknown cells (0..252)
    goal_tolerance_m: float = parameter(0.5, 'm', NON_NEGATIVE)       # a blocked goal moves to a free cell this close
    start_escape_m: float = parameter(0.5, 'm', NON_NEGATIVE)  # a blocked start (robot in inflation) moves this far
    smooth_iterations: int = parameter(30, '-', NON_NEGATIVE)         # gradient smoothing passes over the path
    smooth_weight_data: float = parameter(0.2, '-', Bounds(0.0, 1.0))     # pull of each point towards the grid path
    # pull of each point towards its neighbours' mean
    smooth_weight_smooth: float = parameter(0.3, '-', Bounds(0.0, 0.5))
    # grids larger than this are searched coarse-to-fine
    hierarchical_min_cells: int = parameter(250000, '-', Bounds(1))
    coarse_target_cells: int = parameter(40000, '-', Bounds(1))    # the coarse grid gets about this many cells
    corridor_blocks: int = parameter(1, '-', NON_NEGATIVE)            # coarse path dilated by this many blocks

    def validate(self):
        """Each field's rule (ros_params.check_fields; unknown_cost's [0, 252] is MAX_NON_OBSTACLE)."""
        assert MAX_NON_OBSTACLE == 252
        check_fields(self, '~global_planner/')


class CostmapPlanner(GlobalPlanner):
    """Cost-aware shortest paths on a Costmap (reads ``costmap.cost`` at each call)."""

    def __init__(self, costmap, params=None):
        self.params = params if params is not None else GlobalPlannerParams()
        self.params.validate()
        self.costmap = costmap
        self.last_cost = None          # cost of the last grid path (weight x cells)
        self.last_cells = None         # (K, 2) cells (ix, iy) of the last grid path
        self.last_goal_moved = False   # whether the last goal was moved to a free cell

    # -- weights ----------------------------------------------------------------------
    def weights(self, cost=None):
        """Traversal weight per cell of ``cost`` (default: the master grid); inf where impassable."""
        p = self.params
        cost = self.costmap.cost if cost is None else cost
        weight = p.neutral_cost + p.cost_factor * cost.astype(float) / MAX_NON_OBSTACLE
        weight[cost >= INSCRIBED_INFLATED_OBSTACLE] = np.inf
        unknown = cost == NO_INFORMATION
        if p.allow_unknown:
            weight[unknown] = p.neutral_cost + p.cost_factor * p.unknown_cost / MAX_NON_OBSTACLE
        else:
            weight[unknown] = np.inf
        return weight

    # -- planning ---------------------------------------------------------------------
    def make_plan(self, start_xy, goal_xy):
        start_xy = np.asarray(start_xy, dtype=float).reshape(2)
        goal_xy = np.asarray(goal_xy, dtype=float).reshape(2)
        if not np.all(np.isfinite(np.r_[start_xy, goal_xy])):
            raise PlanningError(PlanningError.NO_PATH, 'start or goal is not finite')
        costmap = self.costmap
        start_cell = costmap.world_to_cell(start_xy)
        goal_cell = costmap.world_to_cell(goal_xy)
        if not costmap.in_bounds(start_cell):
            raise PlanningError(PlanningError.START_OUTSIDE_MAP,
                                'start (%.2f, %.2f) is outside the map' % tuple(start_xy), True)
        if not costmap.in_bounds(goal_cell):
            raise PlanningError(PlanningError.GOAL_OUTSIDE_MAP,
                                'goal (%.2f, %.2f) is outside the map' % tuple(goal_xy), True)
        weight = self.weights()
        res = costmap.resolution
        start_free = nearest_passable(weight, start_cell, self.params.start_escape_m / res)
        if start_free is None:
            raise PlanningError(PlanningError.START_IN_OBSTACLE,
                                'start (%.2f, %.2f) is in an obstacle with no free cell within %.2f m'
                                % (start_xy[0], start_xy[1], self.params.start_escape_m))
        goal_free = nearest_passable(weight, goal_cell, self.params.goal_tolerance_m / res)
        if goal_free is None:
            static_weight = self.weights(costmap.static_cost)
            permanent = nearest_passable(static_weight, goal_cell, self.params.goal_tolerance_m / res) is None
            raise PlanningError(PlanningError.GOAL_IN_OBSTACLE,
                                'goal (%.2f, %.2f) is in an obstacle with no free cell within the '
                                'goal tolerance of %.2f m' % (goal_xy[0], goal_xy[1],
                                                              self.params.goal_tolerance_m),
                                permanent)
        self.last_goal_moved = bool(np.any(goal_free != goal_cell))
        cells, cost = self.search(weight, start_free, goal_free)
        if cells is None:
            raise PlanningError(PlanningError.NO_PATH, 'no path from (%.2f, %.2f) to (%.2f, %.2f)'
                                % (start_xy[0], start_xy[1], goal_xy[0], goal_xy[1]))
        self.last_cells, self.last_cost = cells, cost
        points = costmap.cell_to_world(cells)
        points[0] = start_xy            # the path starts at the robot, not its cell centre
        if not self.last_goal_moved:
            points[-1] = goal_xy
        if len(points) == 1:
            points = np.vstack([points, points])
        return self.smooth(points, weight)

    def search(self, weight, start_cell, goal_cell):
        """(cells (K, 2) as (ix, iy), path cost) of the cheapest path, or (None, inf)."""
        start = (int(start_cell[1]), int(start_cell[0]))
        goal = (int(goal_cell[1]), int(goal_cell[0]))
        if weight.size > self.params.hierarchical_min_cells:
            result = self._search_coarse_to_fine(weight, start, goal)
            if result[0] is not None:
                return result
        return _mcp_search(weight, start, goal)

    def _search_coarse_to_fine(self, weight, start, goal):
        h, w = weight.shape
        f = max(2, int(math.ceil(math.sqrt(weight.size / self.params.coarse_target_cells))))
        ch, cw = -(-h // f), -(-w // f)
        if (ch * f, cw * f) != weight.shape:
            padded = np.full((ch * f, cw * f), np.inf)
            padded[:h, :w] = weight
        else:
            padded = weight
        # Mean weight of the passable cells of each block (a view, summed over its two block axes).
        finite = np.isfinite(padded)
        count = finite.reshape(ch, f, cw, f).sum(axis=(1, 3))
        total = np.where(finite, padded, 0.0).reshape(ch, f, cw, f).sum(axis=(1, 3))
        coarse = np.where(count > 0, total / np.maximum(count, 1), np.inf)
        coarse_cells, _ = _mcp_search(coarse, (start[0] // f, start[1] // f), (goal[0] // f, goal[1] // f))
        if coarse_cells is None:
            return None, np.inf
        band = np.zeros((ch, cw), dtype=bool)
        band[coarse_cells[:, 1], coarse_cells[:, 0]] = True
        k = self.params.corridor_blocks
        if k > 0:
            band = ndimage.binary_dilation(band, structure=np.ones((2 * k + 1, 2 * k + 1), bool))
        return _corridor_search(weight, band, f, start, goal)

    # -- smoothing --------------------------------------------------------------------
    def smooth(self, points, weight):
        """Gradient smoothing of the staircase grid path; a point never moves into an
        impassable cell and both ends stay fixed."""
        p = self.params
        original = points.copy()
        smoothed = points.copy()
        if len(points) < 3:
            return smoothed
        for _ in range(p.smooth_iterations):
            inner = smoothed[1:-1]
            proposal = inner + p.smooth_weight_data * (original[1:-1] - inner) + \
                p.smooth_weight_smooth * (smoothed[:-2] + smoothed[2:] - 2.0 * inner)
            cells = self.costmap.world_to_cell(proposal)
            ok = self.costmap.in_bounds(cells)
            ok[ok] = np.isfinite(weight[cells[ok, 1], cells[ok, 0]])
            inner[ok] = proposal[ok]
        return smoothed


def nearest_passable(weight, cell, radius_cells):
    """The passable cell (ix, iy) nearest to ``cell`` within ``radius_cells``, or None."""
    ix, iy = int(cell[0]), int(cell[1])
    if np.isfinite(weight[iy, ix]):
        return np.array([ix, iy])
    r = int(math.floor(radius_cells))
    if r <= 0:
        return None
    h, w = weight.shape
    x0, x1, y0, y1 = max(ix - r, 0), min(ix + r + 1, w), max(iy - r, 0), min(iy + r + 1, h)
    gy, gx = np.mgrid[y0:y1, x0:x1]
    d2 = (gx - ix) ** 2 + (gy - iy) ** 2
    ok = np.isfinite(weight[y0:y1, x0:x1]) & (d2 <= radius_cells ** 2)
    if not ok.any():
        return None
    i = np.argmin(np.where(ok, d2, np.iinfo(d2.dtype).max))
    return np.array([gx.flat[i], gy.flat[i]])


def _mcp_search(weight, start, goal):
    """Dijkstra with skimage's MCP_Geometric; start/goal are (row, col)."""
    if not (np.isfinite(weight[start]) and np.isfinite(weight[goal])):
        return None, np.inf
    mcp = MCP_Geometric(weight, fully_connected=True)
    cumulative, _ = mcp.find_costs([start], [goal])
    cost = float(cumulative[goal])
    if not np.isfinite(cost):
        return None, np.inf
    rows_cols = np.asarray(mcp.traceback(goal))
    return rows_cols[:, ::-1].copy(), cost


def _corridor_search(weight, band, f, start, goal):
    """Dijkstra (scipy csgraph) on the 8-connected graph of the cells inside the coarse
    blocks marked in ``band``. A cell's node id is its block's slot * f^2 + its offset
    in the block, so neighbours are found by offset arithmetic within a block and
    through the small block table across blocks, without any full-size array."""
    h, w = weight.shape
    ch, cw = band.shape
    by, bx = np.nonzero(band)
    cells = f * f
    slot = np.full((ch + 2, cw + 2), -1, dtype=np.int64)        # one block of -1 around
    slot[by + 1, bx + 1] = np.arange(len(by))
    oy, ox = np.divmod(np.arange(cells), f)
    ys = by[:, None] * f + oy[None, :]                          # (blocks, f^2)
    xs = bx[:, None] * f + ox[None, :]
    inside = (ys < h) & (xs < w)
    node_weight = np.full(ys.shape, np.inf)
    node_weight[inside] = weight[ys[inside], xs[inside]]
    ids = np.arange(ys.size).reshape(ys.shape)
    flat_weight = node_weight.ravel()
    rows, cols, vals = [], [], []
    for (dx, dy), length in zip(NEIGHBOURS, NEIGHBOUR_LENGTHS):
        ny, nx = oy + dy, ox + dx                               # neighbour offsets, may leave the block
        step_y, step_x = np.floor_divide(ny, f), np.floor_divide(nx, f)
        block = slot[by[:, None] + 1 + step_y[None, :], bx[:, None] + 1 + step_x[None, :]]
        other = block * cells + ((ny % f) * f + (nx % f))[None, :]
        ok = (block >= 0) & np.isfinite(node_weight)
        ok[ok] = np.isfinite(flat_weight[other[ok]])
        src, dst = ids[ok], other[ok]
        rows.append(src)
        cols.append(dst)
        vals.append(length * 0.5 * (flat_weight[src] + flat_weight[dst]))
    ys, xs = ys.ravel(), xs.ravel()
    valid = np.isfinite(flat_weight)
    n = len(ys)
    graph = csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))

    def node_of(cell):
        r, c = cell
        b = slot[r // f + 1, c // f + 1]
        return -1 if b < 0 else b * cells + (r % f) * f + (c % f)
    s, g = node_of(start), node_of(goal)
    if s < 0 or g < 0 or not (valid[s] and valid[g]):
        return None, np.inf
    dist, pred = dijkstra(graph, directed=True, indices=s, return_predecessors=True)
    if not np.isfinite(dist[g]):
        return None, np.inf
    chain = [g]
    while chain[-1] != s:
        chain.append(pred[chain[-1]])
    chain = np.array(chain[::-1])
    return np.stack([xs[chain], ys[chain]], axis=-1), float(dist[g])
