"""One frame of the paper's Node 1 after detection: colour score, position, target choice.

``TargetIdentification.process`` takes the tracked detections of a frame, the colour
and depth images, the intrinsics and the camera -> map transform, and returns one
``PersonObservation`` per detection plus the index of the target (-1 when not seen).
While the HSV range is still to be learned (INIT), the person standing centred in
front of the robot within ``init_max_distance_m`` is sampled for ``init_frames``
frames; no target is reported until then.
"""
import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from .identifier import Candidate, ColourMatch, HsvRangeLearner
from .position import transform_points

TARGET_BGR = (0, 200, 0)      # Figures 2 and 9: green target box,
OTHER_BGR = (0, 0, 230)       # red boxes for the others,
ROI_BGR = (230, 0, 0)         # a blue torso ROI,
BLOB_BGR = (255, 255, 255)    # white rectangles on the colour blobs.


@dataclass
class PersonObservation:
    detection: object                       # detector.Detection (with track_id)
    colour: ColourMatch
    estimate: object = None                 # position.PositionEstimate or None
    position_map: np.ndarray = None         # (x, y, z) body-axis point in map, None without depth/tf
    height_m: float = float('nan')          # top of the head above the map's floor (z = 0)
    is_target: bool = False
    depth_mismatch: bool = False            # the box's feet are off the floor at the measured depth

    @property
    def has_position(self):
        return self.position_map is not None


@dataclass
class InitSettings:
    frames: int = 10                 # frames to sample before the range is fixed
    max_distance_m: float = 2.0      # the person must stand closer than this
    center_tolerance: float = 0.15   # |c_u - width/2| / width must be under this


@dataclass
class TargetIdentification:
    identifier: object               # identifier.ColourIdentifier (hsv_range None until learned)
    estimator: object                # position.DepthPositionEstimator
    selector: object                 # identifier.TargetSelector
    learner: HsvRangeLearner = None  # set to learn the range at start (INIT)
    init: InitSettings = field(default_factory=InitSettings)
    max_feet_height_m: float = 0.3   # |height of the box bottom| above this: depth and box disagree
    _init_heights: list = field(default_factory=list, init=False, repr=False)

    @property
    def learning(self):
        return self.identifier.hsv_range is None

    def process(self, image_bgr, depth_m, detections, intrinsics, camera_to_map, time_s, extra_gates=()):
        """Observations of all detections and the target's index.

        ``camera_to_map`` is (translation xyz, quaternion xyzw) of the camera frame in
        map, or None (then no map positions, and no target choice by position).
        """
        observations = []
        for det in detections:
            box = (det.u_min, det.v_min, det.u_max, det.v_max)
            estimate = self.estimator.estimate(depth_m, box, intrinsics) if depth_m is not None else None
            # The colour ROI is the depth-scaled torso ROI when depth is known (box fractions
            # otherwise), and only the person's own pixels in it count (not an occluder's).
            roi = estimate.roi if estimate is not None else None
            person_mask = self.estimator.person_mask(depth_m, estimate) if estimate is not None else None
            if self.learning:
                colour = ColourMatch(0.0, roi if roi is not None else self.identifier.roi.of_box(*box))
            else:
                colour = self.identifier.match(image_bgr, box, roi, person_mask)
            obs = PersonObservation(det, colour, estimate)
            if obs.estimate is not None and camera_to_map is not None:
                self._locate(obs, camera_to_map)
            observations.append(obs)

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

    def _locate(self, obs, camera_to_map):
        """Map position and height; flag a box whose depth is someone else's.

        With its bottom in the image, a person's box ends at the feet: at the depth
        measured in the torso ROI they must be on the floor. When they are not, the ROI
        saw a nearer person in front (or a farther one behind) through this box: its
        depth, and its colour, are not this person's.
        """
        estimate = obs.estimate
        points = [estimate.point]
        for extra in (estimate.top_point, estimate.bottom_point):
            if extra is not None:
                points.append(extra)
        in_map = transform_points(np.array(points), *camera_to_map)
        index = 1
        if estimate.top_point is not None:
            obs.height_m = float(in_map[index][2])
            index += 1
        if estimate.bottom_point is not None and abs(in_map[index][2]) > self.max_feet_height_m:
            obs.depth_mismatch = True
            obs.height_m = float('nan')
            return
        obs.position_map = in_map[0]

    def _learn(self, image_bgr, observations, width_px):
        """INIT: sample the centred near person; fix the HSV range (and height) once done."""
        centred = [o for o in observations if o.estimate is not None and not o.depth_mismatch
                   and o.estimate.distance_m < self.init.max_distance_m
                   and abs(o.detection.center[0] - 0.5 * width_px) / width_px < self.init.center_tolerance]
        if not centred:
            return
        person = min(centred, key=lambda o: o.estimate.distance_m)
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
        if obs.estimate is not None:
            label += ' %.1fm' % obs.estimate.distance_m
        cv2.putText(out, label, (det.u_min, max(12, det.v_min - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.45, colour,
                    1, cv2.LINE_AA)
    return out
