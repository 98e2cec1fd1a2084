"""GridRayCaster as it was before session 4 (no skip-ahead), kept verbatim as the oracle of
test_sim_raycast_skip.py."""
import numpy as np


class ReferenceGridRayCaster:
    """Casts rays on a boolean obstacle grid ``blocked[iy, ix]`` with map_server geometry."""

    CHUNK = 40     # grid crossings examined per pass

    def __init__(self, blocked, resolution, origin_xy, max_range_m=20.0):
        self.blocked = np.asarray(blocked, dtype=bool)
        self.resolution = float(resolution)
        self.origin = np.asarray(origin_xy, dtype=float)
        self.max_range_m = float(max_range_m)
        height, width = self.blocked.shape
        # A free border as wide as the longest ray lets rays from inside the grid step
        # off it without bounds checks: each cell lookup is one flat index.
        self._pad = int(np.ceil(self.max_range_m / self.resolution)) + 3
        self._padded = np.zeros((height + 2 * self._pad, width + 2 * self._pad), dtype=bool)
        self._padded[self._pad:-self._pad, self._pad:-self._pad] = self.blocked
        self._flat = self._padded.ravel()
        self._row = self._padded.shape[1]

    def cast(self, origin_xy, angles_rad, max_range_m):
        """Distances (m) from ``origin_xy`` along world angles to the first blocked cell.

        Returns ``(ranges, hit_vertical_face)``; rays that hit nothing within
        ``max_range_m`` get ``inf``. ``hit_vertical_face`` tells, per ray, whether it
        entered the blocking cell through a line of constant x (useful for shading).
        Crossings are examined CHUNK at a time, and only for rays not yet resolved,
        since indoors most rays end a few metres away.
        """
        angles = np.asarray(angles_rad, dtype=float)
        gx, gy = (np.asarray(origin_xy, dtype=float) - self.origin) / self.resolution
        max_range_m = min(max_range_m, self.max_range_m)
        max_t = max_range_m / self.resolution          # in cells
        dx, dy = np.cos(angles), np.sin(angles)
        # First hit so far through a line of constant x and of constant y, in cells along the ray.
        best_x = np.full(angles.shape, np.inf)
        best_y = np.full(angles.shape, np.inf)
        vertical = np.zeros(angles.shape, dtype=bool)

        ix0, iy0 = int(np.floor(gx)), int(np.floor(gy))
        if self._is_blocked(np.array([ix0]), np.array([iy0]))[0]:
            return np.zeros(angles.shape), vertical

        total_steps = int(np.ceil(max_t)) + 2
        active = np.arange(angles.size)
        for k0 in range(0, total_steps, self.CHUNK):
            if active.size == 0:
                break
            k = np.arange(k0, min(k0 + self.CHUNK, total_steps))
            adx, ady = dx[active], dy[active]
            tx = self._crossings(gx, ix0, adx, k)          # (rays, steps) t of x-line crossings
            ty = self._crossings(gy, iy0, ady, k)
            sx = np.where(adx > 0, 1, -1)[:, None]
            sy = np.where(ady > 0, 1, -1)[:, None]
            # Cell entered at each crossing: one step across the line, the other index from the point.
            limit = max_t + 2.0                            # parallel rays have t = inf: keep indices finite
            cells_x_iy = np.floor(gy + np.minimum(tx, limit) * ady[:, None]).astype(np.int64)
            cells_y_ix = np.floor(gx + np.minimum(ty, limit) * adx[:, None]).astype(np.int64)
            hit_x = self._is_blocked(ix0 + (k[None, :] + 1) * sx, cells_x_iy) & (tx <= max_t)
            hit_y = self._is_blocked(cells_y_ix, iy0 + (k[None, :] + 1) * sy) & (ty <= max_t)
            best_x[active] = np.minimum(best_x[active], np.where(hit_x, tx, np.inf).min(axis=1))
            best_y[active] = np.minimum(best_y[active], np.where(hit_y, ty, np.inf).min(axis=1))
            # Later crossings come after both sequences' last ones: a hit before them is final.
            horizon = np.minimum(tx[:, -1], ty[:, -1])
            unresolved = (np.minimum(best_x[active], best_y[active]) > horizon) & (horizon <= max_t)
            active = active[unresolved]
        best = np.minimum(best_x, best_y)
        vertical = best_x <= best_y
        ranges = np.where(np.isfinite(best), best * self.resolution, np.inf)
        return ranges, vertical

    @staticmethod
    def _crossings(g, i0, d, k):
        """t (in cells along the ray) of the k-th crossing of grid lines normal to one axis."""
        d = d[:, None]
        parallel = np.abs(d) < 1e-12                   # never crosses these lines
        safe = np.where(parallel, 1.0, d)
        first = np.where(safe > 0, (i0 + 1 - g) / safe, (i0 - g) / safe)
        t = first + k[None, :] * np.abs(1.0 / safe)
        return np.where(parallel, np.inf, t)

    def _is_blocked(self, ix, iy):
        px = ix + self._pad
        py = iy + self._pad
        h, w = self._padded.shape
        if px.min() < 0 or py.min() < 0 or px.max() >= w or py.max() >= h:  # origin off the map
            px = np.clip(px, 0, w - 1)
            py = np.clip(py, 0, h - 1)
        return self._flat.take(py * self._row + px)
