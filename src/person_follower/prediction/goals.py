"""The LPP check against the known map (paper Section 3.4, Figure 10f).

A goal must lie in known free space: the LPP when it does; otherwise the secondary
goal, the last predicted point before the path first leaves known free space (the
"nearest position to the boundary of the known map" of the paper); otherwise, when
no predicted point is free, the free cell nearest the LPP.

Known free space is optionally shrunk by a clearance so that the goal is one the
robot's planner can reach: a goal touching a wall lies inside the inflated costmap.
"""
import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree


class FreeSpace:
    """Admissible goal cells of one OccupancyMap: known free with clearance_m to anything else."""

    def __init__(self, occupancy_map, clearance_m=0.0):
        if not clearance_m >= 0:
            raise ValueError('clearance_m must be >= 0, got %r' % (clearance_m,))
        self.map = occupancy_map
        self.clearance_m = float(clearance_m)
        free = occupancy_map.free_mask()
        # Distance from a free cell's centre to the nearest edge of a non-free cell (half a
        # cell less than centre to centre); the grid's edge counts as non-free.
        padded = np.pad(free, 1, constant_values=False)
        centre_to_centre = ndimage.distance_transform_edt(padded)[1:-1, 1:-1]
        self.clearance_field_m = np.where(free, centre_to_centre - 0.5, 0.0) * occupancy_map.resolution
        self.admissible_mask = free & (self.clearance_field_m >= self.clearance_m - 1e-9)
        iy, ix = np.nonzero(self.admissible_mask)
        self._cells = np.column_stack([ix, iy])
        self._tree = cKDTree(occupancy_map.cell_to_world(self._cells)) if len(self._cells) else None

    @property
    def empty(self):
        return self._tree is None

    def is_admissible(self, xy):
        """Boolean per world point (..., 2): in known free space with the clearance."""
        cells = self.map.world_to_cell(xy)
        inside = self.map.in_bounds(cells)
        result = np.zeros(cells.shape[:-1], dtype=bool)
        result[inside] = self.admissible_mask[cells[..., 1][inside], cells[..., 0][inside]]
        return result

    def nearest_admissible(self, xy):
        """Centre of the admissible cell nearest to the world point xy (2,), or None."""
        if self._tree is None:
            return None
        _, index = self._tree.query(np.asarray(xy, dtype=float))
        return self.map.cell_to_world(self._cells[index])

    def select_goal(self, path_m, check_whole_path=False):
        """(goal (2,) or None, is_secondary, reason) for a predicted path (n, 2).

        The paper checks the LPP only; check_whole_path also refuses an LPP reached
        through a wall (the path left free space on the way).
        """
        path_m = np.asarray(path_m, dtype=float)
        if self._tree is None:
            return None, False, 'the map has no known free space'
        free = self.is_admissible(path_m)
        first_free = int(np.argmax(free)) if free.any() else -1
        if first_free < 0:
            goal = self.nearest_admissible(path_m[-1])
            return goal, True, 'no predicted point in known free space: nearest free cell to the LPP'
        # End of the first run of free points: where the path first leaves the known map.
        leaves = np.nonzero(~free[first_free:])[0]
        last_of_run = first_free + (int(leaves[0]) - 1 if len(leaves) else len(free) - 1 - first_free)
        if free[-1] and (not check_whole_path or last_of_run == len(free) - 1):
            return path_m[-1].copy(), False, 'LPP in known free space'
        return (path_m[last_of_run].copy(), True,
                'LPP outside known free space: secondary goal at predicted point %d of %d'
                % (last_of_run, len(free)))
