"""The renderer as it was before the speed-ups of session 4 (a per-strip loop for the walls,
a per-renderer recolouring cache, BGRA warps and contiguous copies for the blend), kept
verbatim as the oracle of test_sim_render_speed.py: the fast renderer must draw the same
pixels."""
import math

import cv2
import numpy as np

from person_follower.simulation.camera import (LIGHT_STEPS, NEAREST_BEYOND_RADIUS_M, SPRITE_INTERPOLATION,
                                               SPRITE_WIDTH_FACTOR, STRIDE_PER_HEIGHT, MOVING_MPS,
                                               WALL_LIGHT_INSET_M, WALL_X_FACE_BGR, WALL_Y_FACE_BGR, Renderer,
                                               TruthBox, in_camera_frame, light_level, lighting_gain,
                                               prescale_factor, prescaled, sprite_warp)
from person_follower.simulation.sprites import OPAQUE, recolour


class ReferenceRenderer(Renderer):
    """Renderer with the session-3 render(), _sprite_frame() and _draw_sprite_person()."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._sprite_cache = {}
        self._strip_starts = self._wall_columns
        self._strip_ends = np.r_[self._wall_columns[1:], self.camera.width]

    def render(self, camera_xy, camera_yaw, people):
        """Return (bgr uint8 HxWx3, depth float32 HxW in metres with NaN outside range, [TruthBox])."""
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
        image = self._background.copy()
        depth = self._background_depth.copy()
        light = None
        if self.lighting:
            light = self._plane_light(camera_xy, camera_yaw)
            reach = np.minimum(ranges, cam.max_wall_range_m) - WALL_LIGHT_INSET_M
            headings = camera_yaw + sparse_angles
            wall_light = light_level(lighting_gain(self.lighting, camera_xy[0] + reach * np.cos(headings),
                                                   camera_xy[1] + reach * np.sin(headings)))
            for u0, u1, v0, v1, level in zip(self._strip_starts, self._strip_ends, top, bottom, wall_light):
                if v1 > v0:
                    light[v0:v1, u0:u1] = level
        for u0, u1, v0, v1, z, colour in zip(self._strip_starts, self._strip_ends, top, bottom, strip_depth,
                                             colours):
            if v1 > v0:
                image[v0:v1, u0:u1] = colour
                depth[v0:v1, u0:u1] = z
        wall_depth = strip_depth[self._wall_repeat].astype(np.float32)

        # Which person each pixel shows, so that a box counts only what is left after
        # nearer people drawn later have covered it.
        owner = np.full(depth.shape, -1, dtype=np.int16)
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

        depth[(depth < cam.min_depth_m) | (depth > cam.max_depth_m)] = np.nan
        return image, depth, boxes

    def _sprite_frame(self, person, view, k):
        """The library frame and its BGRA uint8 picture recoloured to the person's clothes (cached).

        Transparent pixels take the colour of the nearest opaque one, so that the
        interpolation at the sprite's edge mixes the person's colours only."""
        key = (person.appearance % len(self.sprites), view, k, tuple(person.shirt_bgr), tuple(person.trouser_bgr))
        cached = self._sprite_cache.get(key)
        if cached is None:
            frames, _ = self.sprites.people[key[0]].cycle(view)
            frame = frames[k]
            bgr = recolour(frame, person.shirt_bgr, person.trouser_bgr, self.texture_contrast,
                           texture=self.sprites.borrowed_texture(key[0], view, k))   # session 11: flat garments
            bgr = cv2.inpaint(bgr, (frame.alpha < OPAQUE).astype(np.uint8), 2, cv2.INPAINT_TELEA)
            alpha = np.clip(frame.alpha * 255.0 + 0.5, 0, 255).astype(np.uint8)
            cached = (frame, np.ascontiguousarray(np.dstack([bgr, alpha])))
            self._sprite_cache[key] = cached
        return cached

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
        frame, bgra = self._sprite_frame(person, view, k)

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

        bgra = prescaled(bgra, prescale_factor(min(scale, scale_u)))    # session 7: near sprites enlarged first
        m = sprite_warp(scale_u, scale, u_of_su0 - u0, v_of_sv0 - v0, frame.alpha.shape, bgra.shape)
        size = (u1 - u0 + 1, v1 - v0 + 1)
        warped = cv2.warpAffine(bgra, m, size, flags=SPRITE_INTERPOLATION, borderMode=cv2.BORDER_CONSTANT,
                                borderValue=(0, 0, 0, 0))
        alpha = warped[:, :, 3]
        lateral = (np.arange(u0, u1 + 1, dtype=np.float32) - u_axis) * (forward / cam.fx)
        roundness = np.sqrt(np.clip(1.0 - (lateral / r) ** 2, 0.0, 1.0))
        surface = (forward - r * roundness).astype(np.float32)               # an upright cylinder's front
        sub_depth = depth[v0:v1 + 1, u0:u1 + 1]
        sub_image = image[v0:v1 + 1, u0:u1 + 1]
        sub_owner = owner[v0:v1 + 1, u0:u1 + 1]
        nearer = surface[None, :] < sub_depth                                  # the z-buffer test
        weight = alpha * (nearer * np.float32(1.0 / 255.0))
        sub_image[...] = cv2.blendLinear(np.ascontiguousarray(warped[:, :, :3]), np.ascontiguousarray(sub_image),
                                         weight, 1.0 - weight)
        opaque = nearer & (alpha >= int(OPAQUE * 255))
        np.copyto(sub_depth, np.broadcast_to(surface[None, :], opaque.shape), where=opaque)
        np.copyto(sub_owner, np.int16(index), where=opaque)
        return (u0, u1, v0, v1), total_pixels, math.hypot(forward, left)
