"""map_server-format maps (YAML + PGM/PNG) as numpy occupancy grids, without rospy.

The semantics follow ROS map_server: ``image`` is relative to the YAML file,
``origin`` is the pose ``[x, y, yaw]`` of the lower-left pixel, and in ``trinary``
mode a pixel's occupancy probability ``p = (255 - value) / 255`` (``value / 255``
with ``negate``) gives 100 above ``occupied_thresh``, 0 below ``free_thresh`` and
-1 (unknown) between. Grid row 0 is the bottom row of the image, as in
nav_msgs/OccupancyGrid.
"""
import dataclasses
import math
import os

import numpy as np
import yaml

from follower_nav.ros_params import parameter

FREE = 0
OCCUPIED = 100
UNKNOWN = -1

# Pixel values map_saver writes.
PGM_FREE = 254
PGM_OCCUPIED = 0
PGM_UNKNOWN = 205


class MapFileError(ValueError):
    """A map file is missing or malformed; the message names the file and the field."""


@dataclasses.dataclass
class MapServerParams:
    """nodes/map_server's parameters (config/map_server.yaml); the map file may be the argument instead."""
    map_file: str = parameter('', doc_range='path')
    frame_id: str = parameter('map', doc_range='frame name')

    def validate(self):
        if not self.frame_id:
            raise ValueError('frame_id must be a non-empty frame name')


class OccupancyMap:
    """An occupancy grid in map_server conventions.

    ``data[iy, ix]`` is FREE, OCCUPIED or UNKNOWN (or 1..99 in ``scale`` mode);
    cell ``(ix, iy)`` covers ``[origin + ix * resolution, origin + (ix + 1) * resolution)``.
    """

    def __init__(self, data, resolution, origin=(0.0, 0.0, 0.0), source=None):
        data = np.asarray(data, dtype=np.int8)
        if data.ndim != 2 or data.size == 0:
            raise ValueError('occupancy data must be a non-empty 2D array')
        if not resolution > 0:
            raise ValueError('resolution must be positive, got %r' % (resolution,))
        self.data = data
        self.resolution = float(resolution)
        self.origin_x, self.origin_y, self.origin_yaw = (float(v) for v in origin)
        self.source = source
        self._cos = math.cos(self.origin_yaw)
        self._sin = math.sin(self.origin_yaw)

    @property
    def height(self):
        return self.data.shape[0]

    @property
    def width(self):
        return self.data.shape[1]

    @property
    def size_m(self):
        return self.width * self.resolution, self.height * self.resolution

    def occupied_mask(self):
        return self.data >= 65

    def free_mask(self):
        return (self.data >= 0) & (self.data < 25)

    def unknown_mask(self):
        return self.data < 0

    def world_to_grid(self, xy):
        """Continuous grid coordinates (ix, iy), in cells, of world points ``(..., 2)``."""
        xy = np.asarray(xy, dtype=float)
        dx = xy[..., 0] - self.origin_x
        dy = xy[..., 1] - self.origin_y
        gx = (self._cos * dx + self._sin * dy) / self.resolution
        gy = (-self._sin * dx + self._cos * dy) / self.resolution
        return np.stack([gx, gy], axis=-1)

    def world_to_cell(self, xy):
        """Integer cell indices ``(..., 2)`` as (ix, iy); may lie outside the grid."""
        return np.floor(self.world_to_grid(xy)).astype(int)

    def cell_to_world(self, cells):
        """World coordinates of cell centres for integer cells ``(..., 2)`` as (ix, iy)."""
        cells = np.asarray(cells, dtype=float) + 0.5
        gx = cells[..., 0] * self.resolution
        gy = cells[..., 1] * self.resolution
        x = self.origin_x + self._cos * gx - self._sin * gy
        y = self.origin_y + self._sin * gx + self._cos * gy
        return np.stack([x, y], axis=-1)

    def in_bounds(self, cells):
        cells = np.asarray(cells)
        return ((cells[..., 0] >= 0) & (cells[..., 0] < self.width)
                & (cells[..., 1] >= 0) & (cells[..., 1] < self.height))

    def values_at(self, xy, outside=UNKNOWN):
        """Cell values at world points; ``outside`` for points off the grid."""
        cells = self.world_to_cell(xy)
        inside = self.in_bounds(cells)
        values = np.full(cells.shape[:-1], outside, dtype=np.int16)
        values[inside] = self.data[cells[..., 1][inside], cells[..., 0][inside]]
        return values

    def is_free(self, xy):
        """True where world points lie in known free space."""
        values = self.values_at(xy)
        return (values >= 0) & (values < 25)

    def copy(self):
        return OccupancyMap(self.data.copy(), self.resolution,
                            (self.origin_x, self.origin_y, self.origin_yaw), self.source)


def _require(meta, key, path, kind):
    if key not in meta:
        raise MapFileError('%s: missing field %r' % (path, key))
    try:
        return kind(meta[key])
    except (TypeError, ValueError):
        raise MapFileError('%s: field %r has an invalid value %r' % (path, key, meta[key]))


def _read_image(path):
    """Read a PGM/PNG as a 2D uint8 array (colour images averaged, as map_server does)."""
    import cv2  # imported here so that map_io stays importable without OpenCV
    if not os.path.isfile(path):
        raise MapFileError('%s: image file does not exist' % path)
    image = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if image is None or image.size == 0:
        raise MapFileError('%s: image could not be read' % path)
    if image.ndim == 3:
        image = image[..., :3].mean(axis=2)
    if image.dtype != np.uint8:
        image = np.clip(image, 0, 255)
    return image.astype(np.uint8)


def read_yaml_mapping(path, error, what):
    """The mapping in a YAML file, or ``error(message)`` naming the file: missing, not YAML, not a mapping."""
    if not os.path.isfile(path):
        raise error('%s: %s file does not exist' % (path, what))
    try:
        with open(path) as f:
            content = yaml.safe_load(f)
    except yaml.YAMLError as exc:
        raise error('%s: not valid YAML (%s)' % (path, exc))
    if not isinstance(content, dict):
        raise error('%s: expected a mapping of %s fields' % (path, what))
    return content


def load_map(yaml_path):
    """Load a map_server YAML file and its image into an OccupancyMap."""
    meta = read_yaml_mapping(yaml_path, MapFileError, 'map')

    image_name = _require(meta, 'image', yaml_path, str)
    resolution = _require(meta, 'resolution', yaml_path, float)
    if not resolution > 0:
        raise MapFileError('%s: field \'resolution\' must be positive' % yaml_path)
    origin = meta.get('origin')
    if (not isinstance(origin, (list, tuple)) or len(origin) != 3
            or not all(isinstance(v, (int, float)) for v in origin)):
        raise MapFileError('%s: field \'origin\' must be [x, y, yaw], got %r' % (yaml_path, origin))
    negate = _require(meta, 'negate', yaml_path, int)
    occupied_thresh = _require(meta, 'occupied_thresh', yaml_path, float)
    free_thresh = _require(meta, 'free_thresh', yaml_path, float)
    if not 0.0 <= free_thresh <= occupied_thresh <= 1.0:
        raise MapFileError('%s: need 0 <= free_thresh <= occupied_thresh <= 1' % yaml_path)
    mode = str(meta.get('mode', 'trinary'))
    if mode not in ('trinary', 'scale', 'raw'):
        raise MapFileError('%s: field \'mode\' must be trinary, scale or raw, got %r' % (yaml_path, mode))

    image_path = image_name if os.path.isabs(image_name) else os.path.join(
        os.path.dirname(os.path.abspath(yaml_path)), image_name)
    pixels = _read_image(image_path)[::-1]  # image row 0 is the top; grid row 0 the bottom

    if mode == 'raw':
        data = pixels.astype(np.int16)
        data[data > 100] = UNKNOWN
    else:
        occ = pixels / 255.0 if negate else (255.0 - pixels) / 255.0
        data = np.full(pixels.shape, UNKNOWN, dtype=np.int16)
        data[occ > occupied_thresh] = OCCUPIED
        data[occ < free_thresh] = FREE
        if mode == 'scale':
            between = (occ >= free_thresh) & (occ <= occupied_thresh)
            scaled = 99 * (occ - free_thresh) / max(occupied_thresh - free_thresh, 1e-9)
            data[between] = np.rint(scaled[between])
    return OccupancyMap(data.astype(np.int8), resolution, tuple(float(v) for v in origin), source=yaml_path)


def save_map(occupancy_map, yaml_path, image_name=None):
    """Write an OccupancyMap as map_saver does (trinary PGM + YAML)."""
    if image_name is None:
        image_name = os.path.splitext(os.path.basename(yaml_path))[0] + '.pgm'
    image = np.full(occupancy_map.data.shape, PGM_UNKNOWN, dtype=np.uint8)
    image[occupancy_map.free_mask()] = PGM_FREE
    image[occupancy_map.occupied_mask()] = PGM_OCCUPIED
    image = image[::-1]
    image_path = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), image_name)
    with open(image_path, 'wb') as f:
        f.write(b'P5\n# person_follower map\n%d %d\n255\n' % (image.shape[1], image.shape[0]))
        f.write(np.ascontiguousarray(image).tobytes())
    meta = {
        'image': image_name,
        'resolution': occupancy_map.resolution,
        'origin': [occupancy_map.origin_x, occupancy_map.origin_y, occupancy_map.origin_yaw],
        'negate': 0,
        'occupied_thresh': 0.65,
        'free_thresh': 0.196,
        'mode': 'trinary',
    }
    with open(yaml_path, 'w') as f:
        yaml.safe_dump(meta, f, default_flow_style=None, sort_keys=False)
