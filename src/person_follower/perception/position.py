"""People's 3D positions from the depth image (paper Section 3.2).

Camera frame: REP 103 optical frame (x right, y down, z forward), metres.

- eq. 1: pinhole projection ``[u, v, 1]^T ~ K [X, Y, Z]^T`` with
  ``K = [[fx, s, u0], [0, fy, v0], [0, 0, 1]]``; ``back_project`` inverts it for a
  known depth Z.
- eq. 2: ``d = sqrt(X^2 + Y^2 + Z^2)``.
- eq. 3: ``x = d cos(theta_r + phi) + x_r``, ``y = d sin(theta_r + phi) + y_r``, the
  2D form of the camera -> map transform with the paper's linear bearing
  ``phi = -0.09375 c_u + 30`` (degrees, 640 px over 60 deg). The nodes use tf2 and
  the exact pinhole bearing instead; ``paper_bearing_rad`` and
  ``paper_map_position`` are kept as documented helpers (and tested against tf).

``DepthPositionEstimator`` turns a person's box into a robust point: the depth
pixels of the torso ROI (``identifier.TorsoRoi``, scaled by a first rough depth;
NaN, zero and out-of-range values ignored), either their
per-axis median, or a python3-pcl voxel grid + statistical outlier removal and the
centroid of what is left. The point is on the clothes' surface; it is moved along
the viewing ray by ``surface_to_axis_m`` to the body axis, the point the rest of the
system tracks. The top of the box at that depth gives the person's height.
"""
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CameraIntrinsics:
    fx: float
    fy: float
    cx: float
    cy: float
    skew: float = 0.0
    width: int = 0
    height: int = 0

    @classmethod
    def from_k(cls, k, width=0, height=0):
        """From a row-major 3x3 K (sensor_msgs/CameraInfo.K)."""
        k = [float(x) for x in k]
        if len(k) != 9 or k[0] <= 0 or k[4] <= 0:
            raise ValueError('camera matrix K needs 9 values with fx, fy > 0, got %r' % (k,))
        return cls(fx=k[0], fy=k[4], cx=k[2], cy=k[5], skew=k[1], width=int(width), height=int(height))


def median(values, axis=None):
    """``np.median(values, axis)`` for a float array of 1 dimension (``axis`` None) or 2 (``axis`` 0), the
    same value, without np.median's generic machinery (ten times slower than the partition it does on the
    few hundred depths of a person; some 25 medians a frame). NaN anywhere: NaN, as np.median."""
    a = np.asarray(values)
    if a.dtype.kind != 'f' or a.ndim != (1 if axis is None else 2) or axis not in (None, 0) or a.shape[0] == 0:
        return np.median(a, axis=axis)
    n = a.shape[0]
    half = n // 2
    kth = [half - 1, half, n - 1] if n % 2 == 0 else [half, n - 1]
    part = np.partition(a, kth, axis=0)     # NaN sorts last, as np.median checks
    if np.isnan(part[n - 1]).any():
        return np.median(a, axis=axis)
    if n % 2:
        return part[half] if axis is None else part[half].copy()
    return (part[half - 1] + part[half]) / a.dtype.type(2)


def project(points, intrinsics):
    """Eq. 1: pixels (u, v) of camera-frame points (N x 3 or 3,)."""
    p = np.asarray(points, dtype=float)
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    u = (intrinsics.fx * x + intrinsics.skew * y) / z + intrinsics.cx
    v = intrinsics.fy * y / z + intrinsics.cy
    return np.stack([u, v], axis=-1)


def back_project(u, v, z, intrinsics):
    """Inverse of eq. 1 for a known depth: camera-frame points (..., 3) of pixels (u, v) at depth z."""
    u, v, z = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float), np.asarray(z, float))
    y = (v - intrinsics.cy) * z / intrinsics.fy
    x = (u - intrinsics.cx - intrinsics.skew * y / np.where(z == 0, np.nan, z)) * z / intrinsics.fx
    return np.stack([x, y, z], axis=-1)


def camera_distance(point):
    """Eq. 2: distance from the camera centre, metres."""
    return float(np.linalg.norm(np.asarray(point, dtype=float)))


def bearing_rad(point):
    """Horizontal angle of a camera-frame point from the optical axis, positive to the left."""
    return math.atan2(-float(point[0]), float(point[2]))


def paper_bearing_rad(center_u, image_width_px=640, hfov_rad=math.radians(60.0)):
    """The paper's linear bearing: phi = -0.09375 c_u + 30 deg for 640 px and 60 deg."""
    return hfov_rad * (0.5 - float(center_u) / float(image_width_px))


def paper_map_position(distance_m, bearing, robot_pose):
    """Eq. 3: (x, y) of a person at distance d and bearing phi from a robot at (x_r, y_r, theta_r).

    This treats the camera as sitting at the robot's origin with its axis along the
    heading, and uses the 3D distance as if it were horizontal (exact only when the
    point is at camera height); the nodes use the full tf2 transform instead.
    """
    x_r, y_r, theta_r = robot_pose
    return (distance_m * math.cos(theta_r + bearing) + x_r,
            distance_m * math.sin(theta_r + bearing) + y_r)


def quaternion_matrix(x, y, z, w):
    """3x3 rotation matrix of a unit quaternion (x, y, z, w)."""
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if n < 1e-9:
        raise ValueError('zero quaternion')
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def transform_points(points, translation, quaternion):
    """Apply a rigid transform (translation xyz, quaternion xyzw) to N x 3 points."""
    rotation = quaternion_matrix(*quaternion)
    return np.asarray(points, dtype=float) @ rotation.T + np.asarray(translation, dtype=float)


def depth_to_metres(depth, encoding):
    """float32 metres with NaN for no data, from a 32FC1 (m) or 16UC1 (mm) depth image."""
    if encoding == '32FC1':
        out = np.array(depth, dtype=np.float32, copy=True)
    elif encoding in ('16UC1', 'mono16'):
        out = np.asarray(depth, dtype=np.float32) * 0.001
    else:
        raise ValueError('unsupported depth encoding %r (expected 32FC1 or 16UC1)' % encoding)
    out[~np.isfinite(out) | (out <= 0.0)] = np.nan
    return out


@dataclass
class PositionEstimate:
    point: np.ndarray          # body-axis point in the camera frame (x right, y down, z forward), m
    top_point: np.ndarray      # the top of the head at the body's depth, camera frame; None if cut off
    bottom_point: np.ndarray   # the feet (box bottom) at the body's depth, camera frame; None if cut off
    distance_m: float          # eq. 2 of the axis point
    bearing_rad: float         # left positive
    valid_pixels: int          # depth pixels used
    roi: tuple                 # (u0, v0, u1, v1) torso ROI the depth came from, px
    surface_depth_m: float     # median depth (z) of the person's ROI pixels


# First pass: a central strip of the box's upper half gives the rough depth that scales
# the torso ROI (rows, columns as fractions of the box).
_STRIP_ROWS = (0.1, 0.5)
_STRIP_COLS = (0.4, 0.6)


class DepthPositionEstimator:
    """Robust camera-frame position of a person from the depth pixels of the torso ROI."""

    METHODS = ('median', 'pcl')

    def __init__(self, torso_roi=None, min_depth_m=0.3, max_depth_m=8.0, min_valid_pixels=20, method='median',
                 pixel_stride=2, depth_band_m=0.4, voxel_size_m=0.03, outlier_mean_k=10, outlier_std_mul=1.0,
                 surface_to_axis_m=0.15, feet_margin_px=10):
        if not 0.0 < min_depth_m < max_depth_m:
            raise ValueError('need 0 < min_depth_m < max_depth_m, got %r, %r' % (min_depth_m, max_depth_m))
        if method not in self.METHODS:
            raise ValueError('method must be one of %s, got %r' % (self.METHODS, method))
        if pixel_stride < 1 or min_valid_pixels < 1 or depth_band_m <= 0:
            raise ValueError('pixel_stride and min_valid_pixels must be >= 1, depth_band_m > 0')
        if torso_roi is None:
            from .identifier import TorsoRoi
            torso_roi = TorsoRoi()
        self.torso_roi = torso_roi
        self.min_depth_m = float(min_depth_m)
        self.max_depth_m = float(max_depth_m)
        self.min_valid_pixels = int(min_valid_pixels)
        self.method = method
        self.pixel_stride = int(pixel_stride)
        self.depth_band_m = float(depth_band_m)
        self.voxel_size_m = float(voxel_size_m)
        self.outlier_mean_k = int(outlier_mean_k)
        self.outlier_std_mul = float(outlier_std_mul)
        self.surface_to_axis_m = float(surface_to_axis_m)
        # A box ending this close to the image bottom may be cut there (boxes are a few px
        # off): its bottom row is not the feet.
        self.feet_margin_px = int(feet_margin_px)
        if method == 'pcl':
            import pcl  # noqa: F401  (fail at start-up, not on the first person)

    def _valid_depths(self, depth_m, u0, v0, u1, v1, stride):
        """(u, v, z) of the valid pixels of a clipped region, sampled every ``stride`` pixels."""
        height, width = depth_m.shape[:2]
        u0, u1 = max(0, u0), min(width - 1, u1)
        v0, v1 = max(0, v0), min(height - 1, v1)
        if u1 < u0 or v1 < v0:
            return None
        patch = depth_m[v0:v1 + 1:stride, u0:u1 + 1:stride]
        with np.errstate(invalid='ignore'):
            valid = (patch > self.min_depth_m) & (patch < self.max_depth_m)   # NaN compares false
        rows, cols = np.nonzero(valid)
        return u0 + cols * stride, v0 + rows * stride, patch[rows, cols].astype(float)

    def _banded(self, samples):
        """Keep the depths near the median: the person, not a wall seen past an arm or a nearer person."""
        if samples is None or len(samples[2]) < self.min_valid_pixels:
            return None
        u, v, z = samples
        keep = np.abs(z - median(z)) <= self.depth_band_m
        if int(keep.sum()) < self.min_valid_pixels:
            return None
        return u[keep], v[keep], z[keep]

    def person_mask(self, depth_m, estimate):
        """uint8 mask of the estimate's ROI: 255 where the pixel is this person's (depth in the
        band round the person's depth, or no depth), 0 where it is someone or something else."""
        u0, v0, u1, v1 = estimate.roi
        patch = depth_m[v0:v1 + 1, u0:u1 + 1]
        with np.errstate(invalid='ignore'):
            other = np.abs(patch - estimate.surface_depth_m) > self.depth_band_m   # NaN: False, kept
        return np.where(other, 0, 255).astype(np.uint8)

    def rough_depth_m(self, depth_m, box):
        """Median depth of a central strip of the box's upper half, or None."""
        u_min, v_min, u_max, v_max = box
        w, h = u_max - u_min + 1, v_max - v_min + 1
        strip = self._banded(self._valid_depths(
            depth_m, u_min + int(_STRIP_COLS[0] * w), v_min + int(_STRIP_ROWS[0] * h),
            u_min + int(math.ceil(_STRIP_COLS[1] * w)), v_min + int(math.ceil(_STRIP_ROWS[1] * h)),
            self.pixel_stride))
        return None if strip is None else float(median(strip[2]))

    def estimate(self, depth_m, box, intrinsics):
        """PositionEstimate of the person in ``box``, or None without enough valid depth.

        ``depth_m`` is float metres (NaN, 0 and out-of-range pixels are ignored);
        ``box`` is (u_min, v_min, u_max, v_max) in pixels of the same image.
        """
        rough = self.rough_depth_m(depth_m, box)
        if rough is None:
            return None
        roi = self.torso_roi.of_box(*box, depth_m=rough, fy_px=intrinsics.fy)
        if roi is None:
            return None
        samples = self._banded(self._valid_depths(depth_m, *roi, self.pixel_stride))
        if samples is None:
            return None
        surface = self._robust_centre(back_project(*samples, intrinsics))
        if surface is None:
            return None
        # From the clothes' surface to the body axis, along the viewing ray.
        surface_distance = float(np.linalg.norm(surface))
        axis = surface * (surface_distance + self.surface_to_axis_m) / surface_distance
        # The box's top and bottom rows at the body's depth, above / below the body axis: only
        # their heights matter (the person's height; the feet must be on the floor).
        margin = self.torso_roi.top_margin_px
        top = bottom = None
        if box[1] >= margin:
            top = np.array([axis[0], (box[1] - intrinsics.cy) * axis[2] / intrinsics.fy, axis[2]])
        if intrinsics.height and box[3] <= intrinsics.height - 1 - self.feet_margin_px:
            bottom = np.array([axis[0], (box[3] - intrinsics.cy) * axis[2] / intrinsics.fy, axis[2]])
        return PositionEstimate(point=axis, top_point=top, bottom_point=bottom,
                                distance_m=camera_distance(axis), bearing_rad=bearing_rad(axis),
                                valid_pixels=len(samples[2]), roi=roi,
                                surface_depth_m=float(median(samples[2])))

    def is_background(self, depth_m, box, estimate, side_fraction=0.15):
        """The estimate's depth is what lies behind the box, not a person: at the torso ROI's rows, the
        pixels just left and right of the box (``side_fraction`` of its width, valid ones only; a side at
        the image's border or without depth does not count) are at that depth too, on every side that
        shows any. A person's depth ends at their outline; a wall seen past an occluder goes on. Used for
        a box a nearer person covers: what is left of it may be the wall behind both."""
        height, width = depth_m.shape[:2]
        u_min, _, u_max, _ = box
        _, v0, _, v1 = estimate.roi
        margin = max(2, int(round(side_fraction * (u_max - u_min + 1))))
        sides = 0
        for u0, u1 in ((u_min - margin, u_min - 1), (u_max + 1, u_max + margin)):
            if u1 < 0 or u0 > width - 1:
                continue
            samples = self._valid_depths(depth_m, u0, v0, u1, v1, self.pixel_stride)
            if samples is None or len(samples[2]) < max(3, self.min_valid_pixels // 4):
                continue
            if abs(float(median(samples[2])) - estimate.surface_depth_m) > self.depth_band_m:
                return False
            sides += 1
        return sides > 0

    def _robust_centre(self, points):
        if self.method == 'median':
            return median(points, axis=0)
        import pcl
        cloud = pcl.PointCloud(points.astype(np.float32))
        if self.voxel_size_m > 0:
            grid = cloud.make_voxel_grid_filter()
            grid.set_leaf_size(self.voxel_size_m, self.voxel_size_m, self.voxel_size_m)
            cloud = grid.filter()
        if cloud.size > self.outlier_mean_k:
            outliers = cloud.make_statistical_outlier_filter()
            outliers.set_mean_k(self.outlier_mean_k)
            outliers.set_std_dev_mul_thresh(self.outlier_std_mul)
            cloud = outliers.filter()
        if cloud.size == 0:
            return None
        return cloud.to_array().astype(float).mean(axis=0)


def matrix_quaternion(rotation):
    """Unit quaternion (x, y, z, w) of a 3x3 rotation matrix (Shepperd's method)."""
    m = np.asarray(rotation, dtype=float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        q = [0.0, 0.0, 0.0, (m[k, j] - m[j, k]) / s]
        q[i] = 0.25 * s
        q[j] = (m[j, i] + m[i, j]) / s
        q[k] = (m[k, i] + m[i, k]) / s
    return tuple(float(x) for x in q)


def optical_frame_in_map(camera_xy, camera_height_m, camera_yaw_rad):
    """(translation, quaternion) of a level camera's optical frame in map (z forward, x right, y down)."""
    c, s = math.cos(camera_yaw_rad), math.sin(camera_yaw_rad)
    rotation = np.array([[s, 0.0, c],      # columns: optical x (right), y (down), z (forward) in map
                         [-c, 0.0, s],
                         [0.0, -1.0, 0.0]])
    return (float(camera_xy[0]), float(camera_xy[1]), float(camera_height_m)), matrix_quaternion(rotation)
