"""One frame of the paper's Node 1 after detection: colour score, position, target choice.

``TargetIdentification.process`` takes the tracked detections of a frame, the colour
and depth images, the intrinsics and the camera -> map transform, and returns one
``PersonObservation`` per detection plus the index of the target (-1 when not seen;
``ambiguous`` then says whether two candidates were too alike to choose).

People are handled nearest first (``front_to_back``): the pixels a nearer person's
depth explains are theirs (``PixelOwnership``), so a person behind them gets neither
their depth (position, height) nor their shirt (colour).

Two identity models (``identity_model``): ``hsv``, the paper's HSV range (fixed, or
learned at INIT) with the position and height gates of ``identifier.TargetSelector``;
``appearance``, the online appearance model of ``appearance.py``. Until INIT is done
(the range or the model learned from the person standing centred in front of the robot
within ``init_max_distance_m`` for ``init_frames`` frames) no target is reported.

Frames come in time order: one not newer than the newest frame processed (a duplicate, or a
camera driver or bag replaying old images) raises ``StaleFrame`` and changes nothing; the node
skips it, as tf2 ignores repeated and old data (``forget_timeline`` after the clock jumped back
starts a new order).
"""
import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from .appearance import AppearanceCandidate, Descriptor, describe_part
from .identifier import Candidate, ColourMatch, HsvRangeLearner
from .position import transform_points

TARGET_BGR = (0, 200, 0)      # Figures 2 and 9: green target box,
OTHER_BGR = (0, 0, 230)       # red boxes for the others,
ROI_BGR = (230, 0, 0)         # a blue torso ROI,
BLOB_BGR = (255, 255, 255)    # white rectangles on the colour blobs.
IDENTITY_MODELS = ('hsv', 'appearance')


class StaleFrame(ValueError):
    """A frame not newer than the newest one processed: a duplicate, or the past; not used."""


@dataclass
class PersonObservation:
    detection: object                       # detector.Detection (with track_id)
    colour: ColourMatch
    estimate: object = None                 # position.PositionEstimate or None
    position_map: np.ndarray = None         # (x, y, z) body-axis point in map, None without depth/tf
    height_m: float = float('nan')          # top of the head above the map's floor (z = 0)
    feet_height_m: float = float('nan')     # the box's bottom row above the floor at the person's depth (NaN: cut)
    is_target: bool = False
    depth_mismatch: bool = False            # the box's feet are off the floor at the measured depth
    descriptor: Descriptor = None           # appearance model: torso, legs and height (None in hsv mode)
    identity_probability: float = float('nan')   # appearance model: P(target), NaN when not scored
    rejected_because: str = ''              # appearance model: why the person could not be the target
    cue_z: dict = field(default_factory=dict)   # appearance model: each cue's z-score (how unusual for the target)

    @property
    def has_position(self):
        return self.position_map is not None


@dataclass
class InitSettings:
    frames: int = 10                 # frames to sample before the range is fixed
    max_distance_m: float = 2.0      # the person must stand closer than this
    center_tolerance: float = 0.15   # |c_u - width/2| / width must be under this


def front_to_back(detections, image_height_px, feet_margin_px, rough_depths=None):
    """Indices of the detections, nearest person first.

    People stand on the floor, so the nearer of two has its feet lower in the image: a
    box cut by the image bottom (feet below it) is nearer than any box whose feet are
    seen, those are ordered by their bottom row, and the cut ones by their rough depth
    (then by box area). A box whose lower part is hidden by someone nearer ends higher
    and so comes later, as it should.
    """
    cut_row = image_height_px - 1 - feet_margin_px

    def key(i):
        det = detections[i]
        if det.v_max >= cut_row:
            rough = rough_depths[i] if rough_depths is not None and rough_depths[i] is not None else math.inf
            return (0, rough, -det.area_px)
        return (1, -det.v_max, -det.area_px)
    return sorted(range(len(detections)), key=key)


class PixelOwnership:
    """Which depth pixels already belong to a nearer person of the frame.

    Boxes are processed nearest first; each located person *claims* the pixels of its
    box whose depth is from ``depth_band_m`` in front of its own surface depth to
    ``claim_behind_m`` behind it (a body is no deeper than that), where the box overlaps a box
    still to come. A farther box then sees those pixels as having no depth
    (``free_depth``), and its colour mask leaves them out: an occluder's depth and shirt
    cannot become the occluded person's. A person standing right behind the occluder keeps
    their own pixels: claimed over the whole band (0.4 m behind), the target 0.3 m behind a
    look-alike lost them all and took the wall's depth behind both (identity_fresh_side_by_side,
    test_perception_occlusion). Nothing is copied until a first claim.
    """

    def __init__(self, depth_m, depth_band_m, claim_behind_m=None):
        self.depth_m = depth_m
        self.free_depth = depth_m
        self.claimed = None
        self.depth_band_m = float(depth_band_m)
        self.claim_behind_m = self.depth_band_m if claim_behind_m is None else float(claim_behind_m)

    def rough_depths(self, estimator, detections, image_height_px, feet_margin_px):
        """Rough depths for ordering: only boxes cut by the image bottom need one (None for the rest)."""
        cut_row = image_height_px - 1 - feet_margin_px
        cut = [d.v_max >= cut_row for d in detections]
        if sum(cut) < 2:
            return None
        return [estimator.rough_depth_m(self.depth_m, (d.u_min, d.v_min, d.u_max, d.v_max)) if c else None
                for d, c in zip(detections, cut)]

    def _region(self, u0, v0, u1, v1):
        height, width = self.depth_m.shape[:2]
        return slice(max(0, v0), min(height, v1 + 1)), slice(max(0, u0), min(width, u1 + 1))

    def own_mask(self, roi, surface_depth_m=None, stride=1, keep_no_depth=True):
        """Bool mask of a person's pixels in ``roi`` (every ``stride``-th in u and v): not claimed by a
        nearer person and, with ``surface_depth_m``, within the depth band of it (a pixel without depth:
        kept with ``keep_no_depth``, else not the person's)."""
        rows, cols = self._region(*roi)
        rows, cols = slice(rows.start, rows.stop, stride), slice(cols.start, cols.stop, stride)
        if surface_depth_m is not None:
            with np.errstate(invalid='ignore'):
                offset = np.abs(self.depth_m[rows, cols] - surface_depth_m)
                mask = ~(offset > self.depth_band_m) if keep_no_depth else offset <= self.depth_band_m
        else:
            mask = np.ones(self.depth_m[rows, cols].shape, dtype=bool)
        if self.claimed is not None:
            mask &= ~self.claimed[rows, cols]
        return mask

    def covers(self, roi):
        """A nearer person claimed pixels in ``roi``."""
        if self.claimed is None:
            return False
        rows, cols = self._region(*roi)
        return bool(self.claimed[rows, cols].any())

    def claim(self, box, surface_depth_m, later_boxes):
        """This person's pixels where their box overlaps any of ``later_boxes`` (farther people's)."""
        for other in later_boxes:
            overlap = (max(box[0], other[0]), max(box[1], other[1]), min(box[2], other[2]), min(box[3], other[3]))
            if overlap[0] > overlap[2] or overlap[1] > overlap[3]:
                continue
            if self.claimed is None:
                self.free_depth = np.array(self.depth_m, dtype=np.float32, copy=True)
                self.claimed = np.zeros(self.depth_m.shape[:2], dtype=bool)
            rows, cols = self._region(*overlap)
            patch = self.free_depth[rows, cols]
            with np.errstate(invalid='ignore'):
                offset = patch - surface_depth_m
                mine = (offset >= -self.depth_band_m) & (offset <= self.claim_behind_m)
            self.claimed[rows, cols] |= mine
            patch[mine] = np.nan


@dataclass
class TargetIdentification:
    identifier: object               # identifier.ColourIdentifier (hsv_range None until learned); its ROI
    estimator: object                # position.DepthPositionEstimator
    selector: object                 # identifier.TargetSelector (hsv) or appearance.AppearanceSelector
    learner: HsvRangeLearner = None  # hsv: set to learn the range at start (INIT)
    init: InitSettings = field(default_factory=InitSettings)
    max_feet_height_m: float = 0.3   # |height of the box bottom| above this: depth and box disagree
    # A box ending this close to the image bottom is cut there when, at the person's depth, the floor lies below the
    # image (the feet cannot be in it): a detector's box of a person cut by the image's edge may end short of it.
    cut_slack_px: int = 30
    legs_roi: object = None          # appearance: identifier.TorsoRoi placed on the legs
    min_part_pixels: int = 40        # appearance: fewer own pixels in a part: the part is not seen
    pixel_stride: int = 2            # appearance: every n-th pixel of a part is described
    claim_behind_m: float = None     # a nearer person claims pixels this far behind their surface (None: the band)
    # 'hsv' (TargetSelector) or 'appearance' (AppearanceSelector); no default here: the one default is
    # the identifier's parameter (identification_config.SPECS, config/target_identifier.yaml).
    identity_model: str = field(kw_only=True)
    newest_time_s: float = field(default=None, init=False)   # stamp of the newest frame processed
    _init_heights: list = field(default_factory=list, init=False, repr=False)
    _init_descriptors: list = field(default_factory=list, init=False, repr=False)
    _init_box_descriptors: list = field(default_factory=list, init=False, repr=False)

    def __post_init__(self):
        if self.identity_model not in IDENTITY_MODELS:
            raise ValueError('identity_model must be one of %s, got %r' % (', '.join(IDENTITY_MODELS),
                                                                           self.identity_model))
        if self.identity_model == 'appearance' and self.legs_roi is None:
            raise ValueError('the appearance model needs a legs ROI')

    @property
    def appearance(self):
        return self.identity_model == 'appearance'

    @property
    def learning(self):
        if self.appearance:
            return not self.selector.model.ready
        return self.identifier.hsv_range is None

    @property
    def ambiguous(self):
        """The last frame had two candidates too alike to choose (appearance model)."""
        return bool(getattr(self.selector, 'ambiguous', False))

    def process(self, image_bgr, depth_m, detections, intrinsics, camera_to_map, time_s, extra_gates=()):
        """Observations of all detections and the target's index.

        ``camera_to_map`` is (translation xyz, quaternion xyzw) of the camera frame in
        map, or None (then no map positions, and no target choice by position).
        """
        if self.stale(time_s):
            raise StaleFrame('a frame %.3f s older than the newest processed' % (self.newest_time_s - time_s)
                             if time_s < self.newest_time_s else 'the newest frame processed again')
        self.newest_time_s = time_s
        observations = [None] * len(detections)
        pixels = (PixelOwnership(depth_m, self.estimator.depth_band_m, self.claim_behind_m)
                  if depth_m is not None else None)
        height_px, margin_px = image_bgr.shape[0], self.estimator.feet_margin_px
        order = front_to_back(detections, height_px, margin_px,
                              pixels.rough_depths(self.estimator, detections, height_px, margin_px)
                              if pixels else None)
        for rank, index in enumerate(order):
            det = detections[index]
            box = (det.u_min, det.v_min, det.u_max, det.v_max)
            # Nearer people's pixels are theirs: this box's depth and colour come from what is left.
            estimate = self.estimator.estimate(pixels.free_depth, box, intrinsics) if pixels else None
            occluded = estimate is not None and pixels.covers(estimate.roi)
            if occluded and self.estimator.is_background(pixels.free_depth, box, estimate):
                # A nearer person covers this box and what is left of it is the wall behind both
                # (identity_fresh_side_by_side: the target behind a look-alike placed 1.7 m behind
                # itself): no position rather than the wall's.
                estimate = None
            surface = estimate.surface_depth_m if estimate is not None else None
            # The colour ROI is the depth-scaled torso ROI when depth is known (box fractions
            # otherwise), and only the person's own pixels in it count (not an occluder's).
            roi = estimate.roi if estimate is not None else self.identifier.roi.of_box(*box)
            if self.learning or self.appearance:
                colour = ColourMatch(0.0, roi)
            else:
                person_mask = None
                if pixels is not None and roi is not None:
                    person_mask = np.where(pixels.own_mask(roi, surface), 255, 0).astype(np.uint8)
                colour = self.identifier.match(image_bgr, box, roi, person_mask)
            obs = PersonObservation(det, colour, estimate)
            if obs.estimate is not None and camera_to_map is not None:
                self._locate(obs, camera_to_map, intrinsics, height_px)
            if self.appearance:
                obs.descriptor = self._describe(image_bgr, pixels, box, roi, estimate, surface,
                                                intrinsics, obs.height_m, obs.feet_height_m)
            if estimate is not None and not obs.depth_mismatch:
                later = [detections[i] for i in order[rank + 1:]]
                pixels.claim(box, surface, [(d.u_min, d.v_min, d.u_max, d.v_max) for d in later])
            observations[index] = obs

        if self.appearance:
            return self._choose_by_appearance(observations, image_bgr, time_s, extra_gates, intrinsics)
        if self.learning:
            self._learn(image_bgr, observations, image_bgr.shape[1])
            return observations, -1
        candidates = [Candidate(o.detection.track_id, o.colour.score,
                                None if o.position_map is None else (float(o.position_map[0]),
                                                                     float(o.position_map[1])),
                                o.height_m, reliable=not o.depth_mismatch) for o in observations]
        target = self.selector.select(candidates, time_s, extra_gates)
        if target >= 0:
            observations[target].is_target = True
        return observations, target

    def stale(self, time_s):
        """The frame at ``time_s`` is not newer than the newest one processed (``process`` refuses it)."""
        return self.newest_time_s is not None and time_s <= self.newest_time_s

    def forget_timeline(self):
        """The clock jumped back: the frame order and the target's last sightings start again
        (the learned colour or appearance and the height stay)."""
        self.newest_time_s = None
        if self.appearance:
            self.selector.reset_tracks()
            return
        height_m = self.selector.target_height_m
        self.selector.reset()
        if height_m is not None:
            self.selector.set_target_height(height_m)

    # -- the appearance model ------------------------------------------------------------------
    def _describe_by_box(self, image_bgr, pixels, box):
        """The box-fraction descriptor (no depth: parts at fractions of the box, every pixel of them
        but a nearer person's; no height), what a person without usable depth is described by."""
        stride = self.pixel_stride
        parts = (self.identifier.roi.of_box(*box), self.legs_roi.of_box(*box))
        torso, legs = (None if roi is None else
                       describe_part(image_bgr, roi, pixels.own_mask(roi, None, stride) if pixels else None,
                                     self.min_part_pixels, stride, mask_strided=True)
                       for roi in parts)
        return Descriptor(torso, legs, float('nan'), depth_placed=False,
                          hidden=self._hidden(image_bgr, box, parts, (torso, legs)))

    def _hidden(self, image_bgr, box, rois, described):
        """The parts in view but not described (too few own pixels); none for a box cut off at the
        image's bottom, whose legs region may lie partly below the image."""
        if box[3] >= image_bgr.shape[0] - 1 - self.estimator.feet_margin_px:
            return ()
        return tuple(name for name, roi, d in zip(('torso', 'legs'), rois, described) if roi is not None and d is None)

    def _describe(self, image_bgr, pixels, box, torso_roi, estimate, surface, intrinsics, height_m,
                  feet_height_m=float('nan')):
        if estimate is None:
            return self._describe_by_box(image_bgr, pixels, box)
        stride = self.pixel_stride
        # Rows below the box top scale with the depth of the person's front (the head top is on it).
        parts = [torso_roi, self.legs_roi.of_box(*box, depth_m=surface, fy_px=intrinsics.fy)]
        # Placed at a depth, a pixel without one is not the person's: it is what lies beyond the depth
        # camera's range behind them (identity_fresh_side_by_side seed 3 ep 4: the target walking up a 14 m
        # corridor, the grey-brown far end beside its shoulders in its torso ROI, 6-12 % of it; the model had
        # learned the pure white of the shirt in front of near walls, and the look-alike beside the near wall
        # matched it to 0.00 while the target scored torso z 1.5-3: the look-alike was taken).
        torso, legs = (None if roi is None else
                       describe_part(image_bgr, roi,
                                     pixels.own_mask(roi, surface, stride, keep_no_depth=False) if pixels else None,
                                     self.min_part_pixels, stride, mask_strided=True)
                       for roi in parts)
        return Descriptor(torso, legs, height_m, hidden=self._hidden(image_bgr, box, parts, (torso, legs)),
                          feet_height_m=feet_height_m)

    def _candidate(self, obs, image_bgr, intrinsics=None):
        det = obs.detection
        xy = None if obs.position_map is None else (float(obs.position_map[0]), float(obs.position_map[1]))
        box = (det.u_min, det.v_min, det.u_max, det.v_max)
        by_box = None
        if obs.descriptor.depth_placed:
            # For learning (a certain frame: nobody overlaps, so every box pixel is the person's).
            def by_box():
                return self._describe_by_box(image_bgr, None, box)
        width_m = float('nan')
        if obs.estimate is not None and intrinsics is not None:
            width_m = (det.u_max - det.u_min + 1) * obs.estimate.surface_depth_m / intrinsics.fx
        return AppearanceCandidate(det.track_id, obs.descriptor, xy, reliable=not obs.depth_mismatch,
                                   box=box, describe_by_box=by_box, width_m=width_m)

    def _choose_by_appearance(self, observations, image_bgr, time_s, extra_gates, intrinsics=None):
        width_px = image_bgr.shape[1]
        candidates = [self._candidate(o, image_bgr, intrinsics) for o in observations]
        if self.learning:
            self._learn_appearance(observations, candidates, width_px, time_s)
            return observations, -1
        target = self.selector.select(candidates, time_s, extra_gates)
        for obs, c in zip(observations, candidates):
            obs.identity_probability = c.probability if c.eligible else float('nan')
            obs.rejected_because = c.why
            obs.cue_z = c.z
            # The colour score of an appearance frame: the torso histogram's similarity to the model.
            distance = c.distances.get('torso_colour')
            obs.colour.score = 1.0 - distance if distance is not None else 0.0
        if target >= 0:
            observations[target].is_target = True
        return observations, target

    def _centred_near(self, observations, width_px):
        centred = [i for i, o in enumerate(observations) if o.estimate is not None and not o.depth_mismatch
                   and o.estimate.distance_m < self.init.max_distance_m
                   and abs(o.detection.center[0] - 0.5 * width_px) / width_px < self.init.center_tolerance]
        return min(centred, key=lambda i: observations[i].estimate.distance_m) if centred else None

    def _learn_appearance(self, observations, candidates, width_px, time_s):
        """INIT: sample the centred near person's descriptors; build the model once done."""
        index = self._centred_near(observations, width_px)
        if index is None or observations[index].descriptor.torso is None:
            return
        self._init_descriptors.append(observations[index].descriptor)
        by_box = candidates[index].describe_by_box()
        if by_box.torso is not None:
            self._init_box_descriptors.append(by_box)
        if len(self._init_descriptors) >= self.init.frames:
            others = [c for i, c in enumerate(candidates) if i != index and c.position_xy is not None
                      and c.reliable]
            self.selector.initialise(self._init_descriptors, candidates[index], others, time_s,
                                     self._init_box_descriptors)

    def _locate(self, obs, camera_to_map, intrinsics=None, image_height_px=None):
        """Map position and height; flag a box whose depth is someone else's.

        With its bottom in the image, a person's box ends at the feet: at the depth
        measured in the torso ROI they must be on the floor. When they are not, the ROI
        saw a nearer person in front (or a farther one behind) through this box: its
        depth, and its colour, are not this person's. Unless the box is cut: it ends within
        ``cut_slack_px`` of the image bottom and, at that depth, the image's bottom row is above
        the floor (the feet are below the image; make demo with the SSD: the target walking
        2.0-2.9 m ahead, its feet below the image, the SSD's box ending 11-25 px above the image
        bottom, its bottom row 0.4-0.6 m above the floor: no position, the target not seen for
        up to 0.5 s, two of the run's losses in the first corridor).
        """
        estimate = obs.estimate
        points = [estimate.point]
        bottom_row = None
        if estimate.bottom_point is not None and intrinsics is not None and image_height_px:
            if obs.detection.v_max >= image_height_px - 1 - self.cut_slack_px:
                # The image's bottom row at the body's depth: above the floor, the feet cannot be in view.
                axis = estimate.point
                bottom_row = np.array([axis[0], (image_height_px - 1 - intrinsics.cy) * axis[2] / intrinsics.fy,
                                       axis[2]])
        for extra in (estimate.top_point, estimate.bottom_point, bottom_row):
            if extra is not None:
                points.append(extra)
        in_map = transform_points(np.array(points), *camera_to_map)
        index = 1
        if estimate.top_point is not None:
            obs.height_m = float(in_map[index][2])
            index += 1
        if bottom_row is not None and in_map[index + 1][2] > 0.0:
            # Cut by the image's bottom: the box's bottom row is not the feet (no feet check, no feet cue).
            obs.position_map = in_map[0]
            return
        if estimate.bottom_point is not None:
            obs.feet_height_m = float(in_map[index][2])
        if estimate.bottom_point is not None and abs(in_map[index][2]) > self.max_feet_height_m:
            obs.depth_mismatch = True
            obs.height_m = float('nan')
            return
        obs.position_map = in_map[0]

    def _learn(self, image_bgr, observations, width_px):
        """INIT: sample the centred near person; fix the HSV range (and height) once done."""
        index = self._centred_near(observations, width_px)
        if index is None:
            return
        person = observations[index]
        det = person.detection
        if self.learner.add(image_bgr, (det.u_min, det.v_min, det.u_max, det.v_max), person.estimate.roi) \
                and math.isfinite(person.height_m):
            self._init_heights.append(person.height_m)
        if self.learner.samples >= self.init.frames:
            self.identifier.hsv_range = self.learner.result()
            if self._init_heights:
                self.selector.set_target_height(float(np.median(self._init_heights)))


def draw_debug(image_bgr, observations):
    """The debug image of Figures 2 and 9 (a copy): boxes, torso ROI, colour blobs, ids and scores."""
    out = image_bgr.copy()
    for obs in observations:
        det = obs.detection
        colour = TARGET_BGR if obs.is_target else OTHER_BGR
        cv2.rectangle(out, (det.u_min, det.v_min), (det.u_max, det.v_max), colour, 2)
        if obs.colour.roi is not None:
            u0, v0, u1, v1 = obs.colour.roi
            cv2.rectangle(out, (u0, v0), (u1, v1), ROI_BGR, 1)
        for u0, v0, u1, v1 in obs.colour.blobs:
            cv2.rectangle(out, (u0, v0), (u1, v1), BLOB_BGR, 1)
        label = 'id %d %.2f' % (det.track_id, obs.colour.score)
        if math.isfinite(obs.identity_probability):
            label += ' p%.2f' % obs.identity_probability
        if obs.estimate is not None:
            label += ' %.1fm' % obs.estimate.distance_m
        cv2.putText(out, label, (det.u_min, max(12, det.v_min - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.45, colour,
                    1, cv2.LINE_AA)
    return out
