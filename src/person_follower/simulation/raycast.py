"""Exact, loop-free ray casting on an occupancy grid and against circles.

Grid rays are traversed as Amanatides & Woo do, but all at once: for every ray the
parameters ``t`` at which it crosses the vertical and the horizontal grid lines
form two arithmetic sequences, so the cells it enters are computed for all rays
and all crossings in a few array operations, and the first blocking cell is the
first ``True`` along each row. The range is exact to the cell boundary.
"""
import numpy as np
from scipy import ndimage

SKIP_STEPS = 6            # free-disc steps before the exact traversal
SKIP_MARGIN_CELLS = 1.5   # a cell diagonal (sqrt 2) and a little: the free disc's radius is the clearance less this


class GridRayCaster:
    """Casts rays on a boolean obstacle grid ``blocked[iy, ix]`` with map_server geometry."""

    CHUNK = 40     # grid crossings examined per pass

    def __init__(self, blocked, resolution, origin_xy, max_range_m=20.0, skip_steps=SKIP_STEPS):
        """skip_steps: free-disc steps before the exact traversal (0: traverse every crossing from
        the origin; the ranges are the same either way, test_sim_raycast_skip checks it)."""
        self.skip_steps = int(skip_steps)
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
        # Free radius (cells) around any point of each cell: the distance between cell centres to
        # the nearest blocked cell, less a cell diagonal (the point's and the blocked cell's
        # offsets from their centres). Rays skip ahead through these free discs first.
        clearance = ndimage.distance_transform_edt(~self._padded) if self._padded.any() else \
            np.full(self._padded.shape, np.inf)
        self._free_flat = np.maximum(clearance - SKIP_MARGIN_CELLS, 0.0).ravel()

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

        # Skip ahead: every crossing before t_free lies in free cells (inside free discs), so the
        # exact traversal below starts at each ray's first crossing before t_free, computed by
        # the same formula as from the origin (the same t, bit for bit).
        t_free = self._free_run(gx, gy, dx, dy, max_t)
        kx = self._first_needed(gx, ix0, dx, t_free)
        ky = self._first_needed(gy, iy0, dy, t_free)
        total_steps = int(np.ceil(max_t)) + 2
        steps = np.arange(self.CHUNK)[None, :]
        active = np.arange(angles.size)
        while active.size:
            k_x = kx[active, None] + steps                 # (rays, steps) indices of the crossings examined
            k_y = ky[active, None] + steps
            kx[active] += self.CHUNK
            ky[active] += self.CHUNK
            adx, ady = dx[active], dy[active]
            tx = self._crossings(gx, ix0, adx, k_x)        # (rays, steps) t of x-line crossings
            ty = self._crossings(gy, iy0, ady, k_y)
            sx = np.where(adx > 0, 1, -1)[:, None]
            sy = np.where(ady > 0, 1, -1)[:, None]
            # Cell entered at each crossing: one step across the line, the other index from the point.
            limit = max_t + 2.0                            # parallel rays have t = inf: keep indices finite
            cells_x_iy = np.floor(gy + np.minimum(tx, limit) * ady[:, None]).astype(np.int64)
            cells_y_ix = np.floor(gx + np.minimum(ty, limit) * adx[:, None]).astype(np.int64)
            hit_x = self._is_blocked(ix0 + (k_x + 1) * sx, cells_x_iy) & (tx <= max_t) & (k_x < total_steps)
            hit_y = self._is_blocked(cells_y_ix, iy0 + (k_y + 1) * sy) & (ty <= max_t) & (k_y < total_steps)
            best_x[active] = np.minimum(best_x[active], np.where(hit_x, tx, np.inf).min(axis=1))
            best_y[active] = np.minimum(best_y[active], np.where(hit_y, ty, np.inf).min(axis=1))
            # Later crossings come after both sequences' last ones: a hit before them is final.
            horizon = np.minimum(tx[:, -1], ty[:, -1])
            unresolved = ((np.minimum(best_x[active], best_y[active]) > horizon) & (horizon <= max_t)
                          & ((k_x[:, -1] < total_steps - 1) | (k_y[:, -1] < total_steps - 1)))
            active = active[unresolved]
        best = np.minimum(best_x, best_y)
        vertical = best_x <= best_y
        ranges = np.where(np.isfinite(best), best * self.resolution, np.inf)
        return ranges, vertical

    def _free_run(self, gx, gy, dx, dy, max_t):
        """Per ray, a t (cells) before which the ray crosses only free cells: steps from free disc
        to free disc (sphere tracing on the clearance), skip_steps times, at most max_t."""
        t = np.zeros(dx.shape)
        h, w = self._padded.shape
        for _ in range(self.skip_steps):
            # np.minimum/np.maximum, not np.clip: the same integers, without np.clip's per-call
            # overhead (a tenth of a lockstep episode's ray casting, called ~20 000 times).
            px = np.minimum(np.maximum(np.floor(gx + t * dx).astype(np.int64) + self._pad, 0), w - 1)
            py = np.minimum(np.maximum(np.floor(gy + t * dy).astype(np.int64) + self._pad, 0), h - 1)
            t = np.minimum(t + self._free_flat.take(py * self._row + px), max_t)
        return t

    @staticmethod
    def _first_needed(g, i0, d, t_free):
        """Index of a crossing (lines normal to one axis) at or before the last one ahead of t_free,
        one earlier than needed so rounding cannot skip a crossing."""
        parallel = np.abs(d) < 1e-12
        safe = np.where(parallel, 1.0, d)
        first = np.where(safe > 0, (i0 + 1 - g) / safe, (i0 - g) / safe)
        k = np.floor((t_free - first) * np.abs(safe)) - 1.0
        return np.where(parallel | ~np.isfinite(k), 0, np.maximum(k, 0.0)).astype(np.int64)

    @staticmethod
    def _crossings(g, i0, d, k):
        """t (in cells along the ray) of the k-th crossing of grid lines normal to one axis; k is
        (rays, steps)."""
        d = d[:, None]
        parallel = np.abs(d) < 1e-12                   # never crosses these lines
        safe = np.where(parallel, 1.0, d)
        first = np.where(safe > 0, (i0 + 1 - g) / safe, (i0 - g) / safe)
        t = first + k * np.abs(1.0 / safe)
        return np.where(parallel, np.inf, t)

    def _is_blocked(self, ix, iy):
        px = ix + self._pad
        py = iy + self._pad
        h, w = self._padded.shape
        if px.min() < 0 or py.min() < 0 or px.max() >= w or py.max() >= h:  # origin off the map
            px = np.clip(px, 0, w - 1)
            py = np.clip(py, 0, h - 1)
        return self._flat.take(py * self._row + px)


def cast_circles(origin_xy, angles_rad, centers_xy, radii_m):
    """Distance along each ray to the nearest circle, and which circle (-1 for none).

    Rays start at ``origin_xy``; a ray starting inside a circle hits it at 0.
    Returns ``(ranges (rays,), index (rays,))`` with ``inf`` / -1 for misses.
    """
    angles = np.asarray(angles_rad, dtype=float)
    centers = np.asarray(centers_xy, dtype=float).reshape(-1, 2)
    if centers.shape[0] == 0:
        return np.full(angles.shape, np.inf), np.full(angles.shape, -1)
    radii = np.asarray(radii_m, dtype=float).reshape(-1)
    rel = centers - np.asarray(origin_xy, dtype=float)       # (people, 2)
    d = np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # (rays, 2)
    b = d @ rel.T                                            # projection of centre on ray
    c = np.sum(rel ** 2, axis=1)[None, :] - radii[None, :] ** 2
    disc = b ** 2 - c
    with np.errstate(invalid='ignore'):
        root = np.sqrt(disc)
    t_near = b - root
    t = np.where(c <= 0, 0.0, t_near)                        # inside the circle
    valid = (disc >= 0) & ((t_near >= 0) | (c <= 0))
    t = np.where(valid, t, np.inf)
    index = np.argmin(t, axis=1)
    ranges = t[np.arange(len(angles)), index]
    index = np.where(np.isfinite(ranges), index, -1)
    return ranges, index
