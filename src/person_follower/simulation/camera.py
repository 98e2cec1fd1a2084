"""A pinhole RGB-D camera rendering walls, floor, ceiling and people by column ray casting.

Geometry: the camera looks horizontally from ``height_m`` above the floor. Column
``u`` looks along the horizontal angle ``atan((cx - u) / fx)`` (left positive);
a wall hit at range ``r`` has depth ``Z = r cos(angle)``. A pixel row ``v`` meets
the floor (``v > cy``) at depth ``height_m * fy / (v - cy)`` and the ceiling
(``v < cy``) at ``(wall_height_m - height_m) * fy / (cy - v)``, so the depth image
is the per-pixel minimum of the column's wall depth and the row's plane depth.
People are drawn one of two ways (``person_model``):

- ``sprites`` (given a SpriteLibrary): a photo-real billboard of a walking person
  from the library (person_follower.simulation.sprites), scaled to the person's
  height at their distance, standing on the floor at their position, its view
  (back, front, left, right) chosen by the walking direction relative to the line
  of sight, its gait frame by the distance walked (STRIDE_PER_HEIGHT), the standing
  frame when still; torso and legs recoloured to the scenario's shirt and trousers.
  Alpha-blended and z-buffered against walls and other people (drawn far to near);
  where the sprite is opaque (alpha >= 0.5) the depth image holds the surface of an
  upright cylinder of the person's radius, and truth boxes and visible fractions
  come from the opaque pixels left visible.
- ``blocks`` (no library): upright cylinders in three bands (legs, torso in the
  shirt colour, head), z-buffered the same way.

Lighting: the scenario's light regions (rectangles of the map with a gain) scale
the colour of what lies in them: a floor or ceiling pixel by the map point it
shows, a wall pixel by the point the ray hits, a person by where they stand.
Gains are quantised to 1/LIGHT_STEPS (at most 255/LIGHT_STEPS) in a per-pixel gain
image that multiplies the frame once at the end.
"""
import math
import threading
from dataclasses import dataclass

import cv2
import numpy as np

from person_follower.simulation.sprites import OPAQUE

# Colours in BGR, as the image is bgr8.
FLOOR_BGR = np.array([150, 160, 170], dtype=float)
CEILING_BGR = np.array([215, 215, 210], dtype=float)
WALL_X_FACE_BGR = np.array([150, 200, 215], dtype=float)   # faces of constant x (a pale yellow)
WALL_Y_FACE_BGR = np.array([125, 175, 190], dtype=float)   # faces of constant y, a little darker

# Body bands as fractions of the person's height, and their half widths as fractions of the radius.
LEGS = (0.00, 0.47, 0.70)
TORSO = (0.47, 0.82, 1.00)
HEAD = (0.83, 1.00, 0.45)
TORSO_CENTRE_FRACTION = 0.5 * (TORSO[0] + TORSO[1])
STRIDE_PER_HEIGHT = 0.7          # a gait cycle (two steps) covers this many body heights of walking
SPRITE_INTERPOLATION = cv2.INTER_LINEAR  # the warp onto the image, after any pre-upscale (below)
# A library sprite is 64-131 px tall, a person 1.4 m ahead 690 px: a bilinear warp at 5x blurs them
# into a smooth blob the SSD does not take for a person (the demo's INIT frame scored 0.22, a real
# camera sees a near person sharper, not blurrier). Sprites drawn at PRESCALE_FROM times their size
# or more are first enlarged by Lanczos (cv2.resize, separable: 0.1-1 ms) by the largest power of
# PRESCALE_STEP not above the scale, then warped bilinearly by the rest (1 to 1.41x). Below 4.5x
# the plain bilinear warp is found as often (300 random placements, seed 1: from 1.5x 92 of 134
# well-visible people at 1-6 m, from 4.5x 96 as without; seed 2: 96 of 125 against 95 of 124).
PRESCALE_FROM = 4.5
PRESCALE_STEP = math.sqrt(2.0)
PRESCALE_CACHE_BYTES = 64 << 20  # enlarged sprites kept per renderer (the oldest evicted first)
SPRITE_WIDTH_FACTOR = 1.0        # sprites are drawn this much narrower than their height scale
MOVING_MPS = 0.05                # slower people are drawn standing
NEAREST_BEYOND_RADIUS_M = 0.05   # a person whose axis is nearer than radius + this in front is not drawn

LIGHT_STEPS = 64                 # gains are quantised to 1/64
LIGHT_GRID_PX = 4                # floor and ceiling gains are looked up every this many pixels
WALL_LIGHT_INSET_M = 0.05        # a wall's gain is read this far in front of its face (inside the room)


def prescale_factor(scale):
    """The Lanczos pre-upscale of a sprite drawn at ``scale`` image px per sprite px (1.0: none)."""
    if scale < PRESCALE_FROM:
        return 1.0
    return PRESCALE_STEP ** math.floor(math.log(scale) / math.log(PRESCALE_STEP) + 1e-9)


def prescaled(picture, factor):
    """``picture`` (a sprite's colour, alpha or both) enlarged ``factor`` times by Lanczos."""
    if factor == 1.0:
        return picture
    h, w = picture.shape[:2]
    size = (int(round(w * factor)), int(round(h * factor)))
    return cv2.resize(picture, size, interpolation=cv2.INTER_LANCZOS4)


def sprite_warp(scale_u, scale, u_of_su0, v_of_sv0, original_shape, enlarged_shape):
    """The affine matrix that puts sprite pixel (su, sv) at (u_of_su0 + su scale_u, v_of_sv0 + sv scale)
    when drawing the sprite enlarged (``prescaled``) from ``original_shape`` to ``enlarged_shape``:
    cv2.resize maps enlarged pixel x to sprite pixel (x + 0.5) / f - 0.5, f = enlarged / original size."""
    fv = enlarged_shape[0] / original_shape[0]
    fu = enlarged_shape[1] / original_shape[1]
    return np.array([[scale_u / fu, 0.0, u_of_su0 + 0.5 * scale_u * (1.0 / fu - 1.0)],
                     [0.0, scale / fv, v_of_sv0 + 0.5 * scale * (1.0 / fv - 1.0)]])


def in_camera_frame(xy, camera_xy, camera_yaw):
    """(forward, left) metres of the floor point xy from a camera at camera_xy looking along camera_yaw."""
    dx = xy[0] - camera_xy[0]
    dy = xy[1] - camera_xy[1]
    return (dx * math.cos(camera_yaw) + dy * math.sin(camera_yaw),
            -dx * math.sin(camera_yaw) + dy * math.cos(camera_yaw))


def lighting_gain(lighting, x, y):
    """Gain (float array shaped like x) at map points: the product of the regions containing each."""
    gain = np.ones(np.shape(x), dtype=float)
    for light in lighting:
        gain = np.where(light.contains(x, y), gain * light.gain, gain)
    return gain


def light_level(gain):
    """Quantised gain as uint8 (LIGHT_STEPS is a gain of 1; clipped to [1, 255])."""
    return np.clip(np.rint(np.asarray(gain) * LIGHT_STEPS), 1, 255).astype(np.uint8)


@dataclass(frozen=True)
class CameraModel:
    """Intrinsics and mounting of the simulated RGB-D camera (defaults: the paper's Astra)."""
    width: int = 640
    height: int = 480
    hfov_deg: float = 60.0
    height_m: float = 1.47          # optical centre above the floor
    x_offset_m: float = 0.10        # optical centre ahead of base_link
    min_depth_m: float = 0.35       # depth image is NaN outside [min, max]
    max_depth_m: float = 8.0
    max_wall_range_m: float = 12.0  # walls farther than this are not drawn
    wall_column_step: int = 2       # cast one wall ray per this many columns (walls are smooth)

    @property
    def fx(self):
        return 0.5 * self.width / math.tan(math.radians(self.hfov_deg) / 2.0)

    @property
    def fy(self):
        return self.fx

    @property
    def cx(self):
        return 0.5 * self.width

    @property
    def cy(self):
        return 0.5 * self.height

    def k_matrix(self):
        return [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]

    def column_angles(self):
        """Horizontal angle (rad, left positive) of the ray through each column's centre."""
        u = np.arange(self.width, dtype=float)
        return np.arctan2(self.cx - u, self.fx)

    def project(self, forward_m, left_m, up_m):
        """Pixel (u, v) of a point given in camera-centred (forward, left, up) metres."""
        return self.cx - self.fx * left_m / forward_m, self.cy - self.fy * up_m / forward_m


@dataclass
class PersonView:
    """What the renderer needs of a person."""
    person_id: str
    position: tuple
    radius_m: float
    height_m: float
    shirt_bgr: tuple
    trouser_bgr: tuple
    skin_bgr: tuple
    is_target: bool = False
    heading_rad: float = 0.0        # walking direction in the map
    walked_m: float = 0.0           # distance walked so far (the gait phase)
    speed_mps: float = 0.0
    appearance: int = 0             # which person of the sprite library (modulo its size)


@dataclass
class TruthBox:
    """A visible person's true box in the image (simulator ground truth)."""
    person_id: str
    u_min: int
    v_min: int
    u_max: int
    v_max: int
    visible_fraction: float
    is_target: bool
    position: tuple
    distance_m: float               # horizontal distance from the optical centre to the body axis


class Renderer:
    """Renders colour and depth images for a camera pose in a ray-cast world."""

    def __init__(self, camera, wall_caster, wall_height_m=2.5, min_box_pixels=40, lighting=(), sprites=None,
                 texture_contrast=1.0):
        self.camera = camera
        self.caster = wall_caster
        self.wall_height_m = wall_height_m
        self.min_box_pixels = min_box_pixels
        self.lighting = tuple(lighting)
        self.sprites = sprites                    # a SpriteLibrary: photo-real people; None: blocks
        self.texture_contrast = float(texture_contrast)
        self.recolour_clothes = True              # False: sprites in the video's own clothes (a benchmark's probe)
        self._angles = camera.column_angles()
        self._cos_angles = np.cos(self._angles)
        step = max(1, int(camera.wall_column_step))
        self._wall_columns = np.arange(0, camera.width, step)
        self._wall_repeat = np.minimum(np.arange(camera.width) // step, len(self._wall_columns) - 1)
        v = np.arange(camera.height, dtype=float)
        below = v - camera.cy
        with np.errstate(divide='ignore'):
            self._plane_depth = np.where(
                below > 0, camera.height_m * camera.fy / below,
                np.where(below < 0, (wall_height_m - camera.height_m) * camera.fy / -below, np.inf))
        # Floor and ceiling colours per row, dimmer with distance.
        shade = self._distance_shade(self._plane_depth)[:, None]
        self._plane_rows = np.where((below > 0)[:, None], FLOOR_BGR * shade, CEILING_BGR * shade).astype(np.uint8)
        # Floor and ceiling alone, copied at each frame before the walls are drawn over them.
        self._background = np.ascontiguousarray(np.broadcast_to(self._plane_rows[:, None, :],
                                                                (camera.height, camera.width, 3)))
        self._background_depth = np.ascontiguousarray(np.broadcast_to(
            self._plane_depth.astype(np.float32)[:, None], (camera.height, camera.width)))
        # The plane depth falls monotonically away from the horizon row on both sides, so a
        # wall at depth Z covers the contiguous rows whose plane depth is at least Z.
        horizon = int(np.ceil(camera.cy))
        self._upper_depth = self._plane_depth[:horizon]          # rising towards the horizon
        self._lower_depth = self._plane_depth[horizon:][::-1]    # rising towards the horizon
        self._horizon = horizon
        # Each pixel's row, to tell the rows [top, bottom) of a column that show its wall.
        self._row_index = np.ascontiguousarray(np.broadcast_to(
            np.arange(camera.height, dtype=np.int32)[:, None], (camera.height, camera.width)))
        # Scratch images reused by every frame (fresh megabyte arrays cost page faults, ~0.3 ms each),
        # never returned: render() allocates only the image and depth it returns.
        shape = (camera.height, camera.width)
        self._scratch = {'top': np.empty(shape, np.int32), 'last': np.empty(shape, np.int32),
                         'wall_rows': np.empty(shape, np.uint8), 'wall_depth': np.empty(shape, np.float32),
                         'wall_colour': np.empty(shape + (3,), np.uint8), 'owner': np.empty(shape, np.int16),
                         'in_range': np.empty(shape, np.uint8)}
        self._lock = threading.Lock()
        self._prescale_cache = {}                 # (id(dressed bgr), factor) -> (bgr, enlarged bgr, alpha)
        self._prescale_bytes = 0
        # Camera-centred (forward, left) metres of the floor or ceiling point seen by a coarse
        # grid of pixels, for the lighting (rows at the horizon see neither: no point).
        grid_v = np.arange(LIGHT_GRID_PX // 2, camera.height, LIGHT_GRID_PX)
        grid_u = np.arange(LIGHT_GRID_PX // 2, camera.width, LIGHT_GRID_PX)
        forward = np.nan_to_num(self._plane_depth[grid_v], posinf=1e6)[:, None]
        self._grid_forward = np.broadcast_to(forward, (grid_v.size, grid_u.size))
        self._grid_left = forward * ((camera.cx - grid_u) / camera.fx)[None, :]

    def _rows_image(self, row, out=None):
        """An image of the camera's height whose every row is ``row`` (W values, or W x channels), into out."""
        row = np.asarray(row)
        if row.dtype == np.int64:
            row = row.astype(np.int32)
        return cv2.repeat(np.ascontiguousarray(row[None]), self.camera.height, 1, dst=out)

    @staticmethod
    def _distance_shade(depth_m):
        return 0.55 + 0.45 * np.exp(-np.nan_to_num(depth_m, posinf=1e3) / 12.0)

    def render(self, camera_xy, camera_yaw, people):
        """Return (bgr uint8 HxWx3, depth float32 HxW in metres with NaN outside range, [TruthBox])."""
        with self._lock:                          # the scratch images are one frame's
            return self._render(camera_xy, camera_yaw, people)

    def _render(self, camera_xy, camera_yaw, people):
        cam = self.camera
        sparse_angles = self._angles[self._wall_columns]
        ranges, vertical = self.caster.cast(camera_xy, camera_yaw + sparse_angles, cam.max_wall_range_m)
        strip_depth = ranges * self._cos_angles[self._wall_columns]       # inf where no wall within range
        colours = np.where(vertical[:, None], WALL_X_FACE_BGR, WALL_Y_FACE_BGR)
        colours = (colours * self._distance_shade(strip_depth)[:, None]).astype(np.uint8)
        # Rows [top, bottom) of each strip that show the wall rather than the floor or ceiling.
        top = np.searchsorted(self._upper_depth, strip_depth, side='left')
        bottom = self._horizon + len(self._lower_depth) - np.searchsorted(self._lower_depth, strip_depth,
                                                                          side='left')
        # The walls, whole-image operations of OpenCV on per-column rows (a loop over the strips
        # cost 4 ms of 10): a column shows its wall in rows [top, bottom), where the plane's depth
        # is at least the wall's, so the depth image is the smaller of the two.
        columns = self._wall_repeat
        scratch = self._scratch
        wall_rows = cv2.inRange(self._row_index, self._rows_image(top[columns], scratch['top']),
                                self._rows_image(bottom[columns] - 1, scratch['last']), dst=scratch['wall_rows'])
        wall_depth = strip_depth[columns].astype(np.float32)
        depth = cv2.min(self._background_depth, self._rows_image(wall_depth, scratch['wall_depth']))
        image = self._background.copy()
        cv2.copyTo(self._rows_image(colours[columns], scratch['wall_colour']), wall_rows, image)
        light = None
        if self.lighting:
            light = self._plane_light(camera_xy, camera_yaw)
            reach = np.minimum(ranges, cam.max_wall_range_m) - WALL_LIGHT_INSET_M
            headings = camera_yaw + sparse_angles
            wall_light = light_level(lighting_gain(self.lighting, camera_xy[0] + reach * np.cos(headings),
                                                   camera_xy[1] + reach * np.sin(headings)))
            cv2.copyTo(self._rows_image(np.repeat(wall_light[columns][:, None], 3, axis=1)), wall_rows, light)

        # Which person each pixel shows, so that a box counts only what is left after
        # nearer people drawn later have covered it.
        owner = scratch['owner']
        owner.fill(-1)
        drawn = []
        draw = self._draw_block_person if self.sprites is None else self._draw_sprite_person
        for index, person in self._far_to_near(camera_xy, people):
            extent = draw(image, depth, wall_depth, owner, index, camera_xy, camera_yaw, person)
            if extent is not None:
                drawn.append((index, person) + extent)
        drawn.sort(key=lambda item: item[0])
        if light is not None:
            for index, person, (u0, u1, v0, v1), _, _ in drawn:
                level = light_level(lighting_gain(self.lighting, person.position[0], person.position[1]))
                mine = owner[v0:v1 + 1, u0:u1 + 1] == index
                np.copyto(light[v0:v1 + 1, u0:u1 + 1], level, where=mine[:, :, None])
            cv2.multiply(image, light, dst=image, scale=1.0 / LIGHT_STEPS)
        boxes = []
        for index, person, (u0, u1, v0, v1), total_pixels, distance_m in drawn:
            mine = owner[v0:v1 + 1, u0:u1 + 1] == index
            count = int(mine.sum())
            if count < self.min_box_pixels:
                continue
            rows_any = np.flatnonzero(mine.any(axis=1))
            cols_any = np.flatnonzero(mine.any(axis=0))
            boxes.append(TruthBox(
                person_id=person.person_id,
                u_min=u0 + int(cols_any[0]), v_min=v0 + int(rows_any[0]),
                u_max=u0 + int(cols_any[-1]), v_max=v0 + int(rows_any[-1]),
                visible_fraction=float(min(1.0, count / max(total_pixels, 1.0))),
                is_target=person.is_target,
                position=tuple(person.position),
                distance_m=distance_m,
            ))

        in_range = cv2.inRange(depth, cam.min_depth_m, cam.max_depth_m, dst=scratch['in_range'])
        np.copyto(depth, np.float32(np.nan), where=in_range == 0)
        return image, depth, boxes

    def _plane_light(self, camera_xy, camera_yaw):
        """HxWx3 quantised gains of the floor and ceiling points the camera sees."""
        c, s = math.cos(camera_yaw), math.sin(camera_yaw)
        x = camera_xy[0] + c * self._grid_forward - s * self._grid_left
        y = camera_xy[1] + s * self._grid_forward + c * self._grid_left
        coarse = light_level(lighting_gain(self.lighting, x, y))
        coarse = np.ascontiguousarray(np.repeat(coarse[:, :, None], 3, axis=2))
        return cv2.resize(coarse, (self.camera.width, self.camera.height), interpolation=cv2.INTER_NEAREST)

    @staticmethod
    def _far_to_near(camera_xy, people):
        def distance(item):
            return -math.dist(item[1].position, camera_xy)
        return sorted(enumerate(people), key=distance)

    def _draw_sprite_person(self, image, depth, wall_depth, owner, index, camera_xy, camera_yaw, person):
        """Z-buffer one person's sprite into image/depth/owner; return its extent, pixel count, distance."""
        cam = self.camera
        forward, left = in_camera_frame(person.position, camera_xy, camera_yaw)
        r = person.radius_m
        if forward < r + NEAREST_BEYOND_RADIUS_M:
            return None
        sprite = self.sprites.people[person.appearance % len(self.sprites)]
        bearing = math.atan2(person.position[1] - camera_xy[1], person.position[0] - camera_xy[0])
        view = sprite.view_for(person.heading_rad - bearing)
        moving = person.speed_mps > MOVING_MPS
        k = sprite.frame_index(view, person.walked_m, moving, STRIDE_PER_HEIGHT * person.height_m)
        clothes = (person.shirt_bgr, person.trouser_bgr) if self.recolour_clothes else (None, None)
        frame, bgr, alpha_u8 = self.sprites.dressed(person.appearance % len(self.sprites), view, k, *clothes,
                                                    texture_contrast=self.texture_contrast)

        # Sprite pixel (su, sv) -> image (u, v): the body axis column on the person's bearing, the
        # feet's lower edge on the floor line, the head's upper edge at the person's height.
        scale = person.height_m * cam.fy / forward / frame.body_height_px
        scale_u = scale * SPRITE_WIDTH_FACTOR
        u_axis = cam.cx - cam.fx * left / forward
        v_floor = cam.cy + cam.fy * cam.height_m / forward
        u_of_su0 = u_axis - frame.axis_u * scale_u
        v_of_sv0 = v_floor - (frame.bottom + 0.5) * scale
        h_px, w_px = frame.alpha.shape
        u_lo = int(math.floor(u_of_su0 - 0.5 * scale_u))
        u_hi = int(math.ceil(u_of_su0 + (w_px - 0.5) * scale_u))
        v_lo = int(math.floor(v_of_sv0 - 0.5 * scale))
        v_hi = int(math.ceil(v_of_sv0 + (h_px - 0.5) * scale))
        u0, u1 = max(u_lo, 0), min(u_hi, cam.width - 1)
        v0, v1 = max(v_lo, 0), min(v_hi, cam.height - 1)
        total_pixels = frame.opaque_px * scale * scale_u
        if u0 > u1 or v0 > v1 or wall_depth[u0:u1 + 1].max() < forward - r:   # off-image or behind walls
            return None

        bgr, alpha_u8 = self._prescaled(bgr, alpha_u8, prescale_factor(min(scale, scale_u)))
        m = sprite_warp(scale_u, scale, u_of_su0 - u0, v_of_sv0 - v0, frame.alpha.shape, alpha_u8.shape)
        size = (u1 - u0 + 1, v1 - v0 + 1)
        warped = cv2.warpAffine(bgr, m, size, flags=SPRITE_INTERPOLATION, borderMode=cv2.BORDER_CONSTANT,
                                borderValue=(0, 0, 0))
        alpha = cv2.warpAffine(alpha_u8, m, size, flags=SPRITE_INTERPOLATION, borderMode=cv2.BORDER_CONSTANT,
                               borderValue=0)
        lateral = (np.arange(u0, u1 + 1, dtype=np.float32) - u_axis) * (forward / cam.fx)
        roundness = np.sqrt(np.clip(1.0 - (lateral / r) ** 2, 0.0, 1.0))
        surface = (forward - r * roundness).astype(np.float32)               # an upright cylinder's front
        sub_depth = depth[v0:v1 + 1, u0:u1 + 1]
        sub_image = image[v0:v1 + 1, u0:u1 + 1]
        sub_owner = owner[v0:v1 + 1, u0:u1 + 1]
        nearer = surface[None, :] < sub_depth                                  # the z-buffer test
        weight = alpha * (nearer * np.float32(1.0 / 255.0))
        cv2.blendLinear(warped, sub_image, weight, 1.0 - weight, dst=sub_image)     # in place, in the ROI
        opaque = nearer & (alpha >= int(OPAQUE * 255))
        np.copyto(sub_depth, np.broadcast_to(surface[None, :], opaque.shape), where=opaque)
        np.copyto(sub_owner, np.int16(index), where=opaque)
        return (u0, u1, v0, v1), total_pixels, math.hypot(forward, left)

    def _prescaled(self, bgr, alpha_u8, factor):
        """(bgr, alpha) of a dressed sprite enlarged ``factor`` times (``prescaled``), kept while the
        cache holds at most PRESCALE_CACHE_BYTES (the dressed pictures live as long as the library)."""
        if factor == 1.0:
            return bgr, alpha_u8
        key = (id(bgr), factor)
        cached = self._prescale_cache.pop(key, None)
        if cached is None:
            cached = (bgr, prescaled(bgr, factor), prescaled(alpha_u8, factor))
            self._prescale_bytes += cached[1].nbytes + cached[2].nbytes
            while self._prescale_bytes > PRESCALE_CACHE_BYTES and self._prescale_cache:
                _, old_bgr, old_alpha = self._prescale_cache.pop(next(iter(self._prescale_cache)))
                self._prescale_bytes -= old_bgr.nbytes + old_alpha.nbytes
        self._prescale_cache[key] = cached                 # the newest last
        return cached[1], cached[2]

    def _draw_block_person(self, image, depth, wall_depth, owner, index, camera_xy, camera_yaw, person):
        """Z-buffer one person into image/depth/owner; return its extent, unclipped pixel count, distance."""
        cam = self.camera
        forward, left = in_camera_frame(person.position, camera_xy, camera_yaw)
        if forward < person.radius_m + NEAREST_BEYOND_RADIUS_M:
            return None
        right = -left
        r = person.radius_m
        u_lo = int(math.floor(cam.cx + cam.fx * (right - r) / forward))
        u_hi = int(math.ceil(cam.cx + cam.fx * (right + r) / forward))
        v_lo = int(math.floor(cam.cy + cam.fy * (cam.height_m - person.height_m) / forward))
        v_hi = int(math.ceil(cam.cy + cam.fy * cam.height_m / forward))
        u0, u1 = max(u_lo, 0), min(u_hi, cam.width - 1)
        v0, v1 = max(v_lo, 0), min(v_hi, cam.height - 1)

        total_pixels = 0.0
        for bottom, top, half in (LEGS, TORSO, HEAD):
            total_pixels += (2 * half * r * cam.fx / forward) * ((top - bottom) * person.height_m * cam.fy / forward)
        if u0 > u1 or v0 > v1 or wall_depth[u0:u1 + 1].max() < forward - r:   # off-image or behind walls
            return None

        u = np.arange(u0, u1 + 1, dtype=float)
        v = np.arange(v0, v1 + 1, dtype=float)
        lateral = (u - cam.cx) * forward / cam.fx - right            # offset from the body axis, m
        height = cam.height_m - forward * (v - cam.cy) / cam.fy       # height above the floor, m
        sub_depth = depth[v0:v1 + 1, u0:u1 + 1]
        sub_image = image[v0:v1 + 1, u0:u1 + 1]
        sub_owner = owner[v0:v1 + 1, u0:u1 + 1]
        for (bottom, top, half), colour in ((LEGS, person.trouser_bgr), (TORSO, person.shirt_bgr),
                                            (HEAD, person.skin_bgr)):
            # Each band is a block: contiguous rows (heights) by contiguous columns (|lateral| < half).
            half_m = half * r
            cols = np.flatnonzero(np.abs(lateral) < half_m)
            rows = np.flatnonzero((height >= bottom * person.height_m) & (height < top * person.height_m))
            if cols.size == 0 or rows.size == 0:
                continue
            c0, c1, r0, r1 = cols[0], cols[-1] + 1, rows[0], rows[-1] + 1
            roundness = np.sqrt(np.clip(1.0 - (lateral[c0:c1] / half_m) ** 2, 0.0, 1.0))
            surface = (forward - half_m * roundness).astype(np.float32)   # depth of the cylinder's front
            block_depth = sub_depth[r0:r1, c0:c1]
            nearer = surface[None, :] < block_depth                      # the z-buffer test
            np.copyto(block_depth, np.broadcast_to(surface[None, :], nearer.shape), where=nearer)
            shaded = (np.asarray(colour, dtype=float)[None, :] * (0.7 + 0.3 * roundness)[:, None]).astype(np.uint8)
            np.copyto(sub_image[r0:r1, c0:c1], np.broadcast_to(shaded[None, :, :], nearer.shape + (3,)),
                      where=nearer[:, :, None])
            np.copyto(sub_owner[r0:r1, c0:c1], np.int16(index), where=nearer)

        return (u0, u1, v0, v1), total_pixels, math.hypot(forward, left)
