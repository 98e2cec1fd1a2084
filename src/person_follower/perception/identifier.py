"""Target identification by the colour of the clothes (paper Section 3.3), plus gating.

Per person: a torso ROI inside the detector's box is converted to HSV and thresholded
to the target's range; dilation then erosion (a closing) fills holes and removes
speckle; the external contours of the mask are kept when their area is at least a
minimum; the colour score is the kept area over the ROI area. The target is the best
score above a threshold (``TargetSelector``).

Beyond the paper (its Experiment 8 failed by taking a same-coloured person): the
choice is gated by where the target is expected (its last position, grown by a
walking speed, or the controller's last observed / predicted position) and by its
height from depth, so a same-coloured person elsewhere, or of another height, is
not taken. ``HsvRangeLearner`` learns the range from the person standing centred in
front of the robot at start (the INIT state) instead of a hand-tuned range.
"""
import math
from dataclasses import dataclass, field

import cv2
import numpy as np

HUE_MAX = 180  # OpenCV 8-bit hue is [0, 180)


@dataclass
class HsvRange:
    """An OpenCV HSV box (H in [0, 179], S and V in [0, 255]); lower H > upper H wraps round red."""
    lower: tuple
    upper: tuple

    def __post_init__(self):
        self.lower = tuple(int(x) for x in self.lower)
        self.upper = tuple(int(x) for x in self.upper)
        if len(self.lower) != 3 or len(self.upper) != 3:
            raise ValueError('HSV bounds need 3 values, got %r and %r' % (self.lower, self.upper))
        for bound in (self.lower, self.upper):
            if not (0 <= bound[0] < HUE_MAX and 0 <= bound[1] <= 255 and 0 <= bound[2] <= 255):
                raise ValueError('HSV bound %r out of range (H [0, 179], S and V [0, 255])' % (bound,))
        if self.lower[1] > self.upper[1] or self.lower[2] > self.upper[2]:
            raise ValueError('HSV range %r..%r: lower S/V above upper' % (self.lower, self.upper))

    @property
    def wraps(self):
        return self.lower[0] > self.upper[0]

    def mask(self, hsv):
        """uint8 mask (255 inside the range) of an HSV image."""
        if not self.wraps:
            return cv2.inRange(hsv, np.array(self.lower, np.uint8), np.array(self.upper, np.uint8))
        high = cv2.inRange(hsv, np.array(self.lower, np.uint8),
                           np.array((HUE_MAX - 1, self.upper[1], self.upper[2]), np.uint8))
        low = cv2.inRange(hsv, np.array((0, self.lower[1], self.lower[2]), np.uint8),
                          np.array(self.upper, np.uint8))
        return cv2.bitwise_or(high, low)


@dataclass
class TorsoRoi:
    """Where the torso is inside a person's box.

    Columns are fractions [left, right] of the box width. Rows: with the person's
    depth known and the head inside the image, ``below_top_m`` metres under the box
    top (the torso starts about 0.3 m under the top of an adult's head), converted
    to pixels at that depth; this stays right when the box is cut by the bottom of
    the image, as it is for a person followed at 1-2 m. Otherwise the fractions
    [top, bottom] of the box height.
    """
    top: float = 0.2
    bottom: float = 0.45
    left: float = 0.25
    right: float = 0.75
    below_top_m: tuple = (0.35, 0.65)
    top_margin_px: int = 2          # a box top closer to the image edge than this is cut off

    def __post_init__(self):
        if not (0.0 <= self.top < self.bottom <= 1.0 and 0.0 <= self.left < self.right <= 1.0):
            raise ValueError('torso ROI fractions must satisfy 0 <= top < bottom <= 1 and '
                             '0 <= left < right <= 1, got %r' % (self,))
        if not 0.0 <= self.below_top_m[0] < self.below_top_m[1]:
            raise ValueError('below_top_m must be [near, far] with 0 <= near < far, got %r'
                             % (self.below_top_m,))

    def of_box(self, u_min, v_min, u_max, v_max, depth_m=None, fy_px=None):
        """Inclusive pixel ROI (u0, v0, u1, v1) inside a box; None when it is empty."""
        w = u_max - u_min + 1
        h = v_max - v_min + 1
        u0 = u_min + int(round(self.left * w))
        u1 = u_min + int(round(self.right * w)) - 1
        if depth_m is not None and fy_px and depth_m > 0 and v_min >= self.top_margin_px:
            px_per_m = fy_px / depth_m
            v0 = v_min + int(round(self.below_top_m[0] * px_per_m))
            v1 = min(v_max, v_min + int(round(self.below_top_m[1] * px_per_m)) - 1)
        else:
            v0 = v_min + int(round(self.top * h))
            v1 = v_min + int(round(self.bottom * h)) - 1
        if u1 < u0 or v1 < v0:
            return None
        return u0, v0, u1, v1


@dataclass
class ColourMatch:
    score: float                               # matching area / ROI area, [0, 1]
    roi: tuple = None                          # (u0, v0, u1, v1) image px, None if empty
    blobs: list = field(default_factory=list)  # bounding rects (u0, v0, u1, v1) of the kept contours


class ColourIdentifier:
    """Colour score of a person's torso for one HSV range."""

    def __init__(self, hsv_range, roi=None, kernel_size_px=3, dilate_iterations=1, erode_iterations=1,
                 min_blob_area_fraction=0.05):
        if kernel_size_px < 1 or dilate_iterations < 0 or erode_iterations < 0:
            raise ValueError('kernel_size_px must be >= 1 and the iterations >= 0')
        if not 0.0 <= min_blob_area_fraction <= 1.0:
            raise ValueError('min_blob_area_fraction must be in [0, 1], got %r' % min_blob_area_fraction)
        self.hsv_range = hsv_range
        self.roi = roi or TorsoRoi()
        self._kernel = cv2.getStructuringElement(cv2.MORPH_RECT, (int(kernel_size_px), int(kernel_size_px)))
        self._dilate_iterations = int(dilate_iterations)
        self._erode_iterations = int(erode_iterations)
        self.min_blob_area_fraction = float(min_blob_area_fraction)

    def match(self, image_bgr, box, roi_px=None, person_mask=None):
        """ColourMatch of the person in ``box`` (u_min, v_min, u_max, v_max), image coordinates.

        ``roi_px`` overrides the torso ROI (e.g. the depth-scaled one of the position
        estimate). ``person_mask`` (uint8, ROI-sized, 255 = this person's pixel, e.g. from
        depth) leaves out the ROI pixels of someone in front or behind: only the person's
        own pixels are scored, and the score is over their count.
        """
        roi = roi_px if roi_px is not None else self.roi.of_box(*box)
        if roi is None:
            return ColourMatch(0.0)
        u0, v0, u1, v1 = roi
        patch = image_bgr[v0:v1 + 1, u0:u1 + 1]
        if patch.size == 0:
            return ColourMatch(0.0, roi)
        if person_mask is not None and person_mask.shape != patch.shape[:2]:
            raise ValueError('person_mask is %s, the ROI %s' % (person_mask.shape, patch.shape[:2]))
        mask = self.hsv_range.mask(cv2.cvtColor(patch, cv2.COLOR_BGR2HSV))
        if person_mask is not None:
            mask = cv2.bitwise_and(mask, person_mask)
        if self._dilate_iterations:
            mask = cv2.dilate(mask, self._kernel, iterations=self._dilate_iterations)
        if self._erode_iterations:
            mask = cv2.erode(mask, self._kernel, iterations=self._erode_iterations)
        if person_mask is not None:
            mask = cv2.bitwise_and(mask, person_mask)   # the dilation must not grow into others
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        if person_mask is None:
            roi_area = float(patch.shape[0] * patch.shape[1])
        else:
            roi_area = float(cv2.countNonZero(person_mask))
        if roi_area == 0:
            return ColourMatch(0.0, roi)
        min_area = self.min_blob_area_fraction * roi_area
        kept = np.zeros_like(mask)
        blobs = []
        for contour in contours:
            # Cheap upper bound on the blob's pixel count first (most speckles stop here).
            if cv2.contourArea(contour) + cv2.arcLength(contour, True) + 1.0 < min_area:
                continue
            # The pixel count of the filled contour (contourArea misses the boundary pixels).
            single = np.zeros_like(mask)
            cv2.drawContours(single, [contour], -1, 255, thickness=cv2.FILLED)
            if cv2.countNonZero(cv2.bitwise_and(single, mask)) < max(1.0, min_area):
                continue
            kept = cv2.bitwise_or(kept, cv2.bitwise_and(single, mask))
            x, y, w, h = cv2.boundingRect(contour)
            blobs.append((u0 + x, v0 + y, u0 + x + w - 1, v0 + y + h - 1))
        return ColourMatch(cv2.countNonZero(kept) / roi_area, roi, blobs)


class HsvRangeLearner:
    """Learns the target's HSV range from torso pixels collected over a few frames.

    Chromatic clothes: the dominant hue (circular histogram peak), the band of hues
    around it whose count stays above ``hue_peak_fraction`` of the peak's, plus a
    margin, and S/V from their low percentile minus a margin up to 255. Achromatic clothes
    (fewer than ``min_chromatic_fraction`` saturated pixels: black, grey, white):
    any hue, S up to its high percentile, V between its percentiles (margins added).
    """

    def __init__(self, roi=None, min_saturation=60, min_value=40, min_chromatic_fraction=0.4,
                 hue_peak_fraction=0.1, hue_margin=6, sv_margin=30, max_pixels=20000):
        self.roi = roi or TorsoRoi()
        self.min_saturation = int(min_saturation)
        self.min_value = int(min_value)
        self.min_chromatic_fraction = float(min_chromatic_fraction)
        self.hue_peak_fraction = float(hue_peak_fraction)
        self.hue_margin = int(hue_margin)
        self.sv_margin = int(sv_margin)
        self.max_pixels = int(max_pixels)
        self.samples = 0
        self._pixels = []

    def add(self, image_bgr, box, roi_px=None):
        roi = roi_px if roi_px is not None else self.roi.of_box(*box)
        if roi is None:
            return False
        u0, v0, u1, v1 = roi
        patch = image_bgr[v0:v1 + 1, u0:u1 + 1]
        if patch.size == 0:
            return False
        pixels = cv2.cvtColor(patch, cv2.COLOR_BGR2HSV).reshape(-1, 3)
        step = max(1, len(pixels) // max(1, self.max_pixels // 10))
        self._pixels.append(pixels[::step])
        self.samples += 1
        return True

    def result(self):
        if not self._pixels:
            raise ValueError('no torso pixels collected')
        return learn_hsv_range(np.concatenate(self._pixels), self.min_saturation, self.min_value,
                               self.min_chromatic_fraction, self.hue_peak_fraction, self.hue_margin,
                               self.sv_margin)


def learn_hsv_range(hsv_pixels, min_saturation=60, min_value=40, min_chromatic_fraction=0.4,
                    hue_peak_fraction=0.1, hue_margin=6, sv_margin=30):
    """HsvRange covering most of an N x 3 array of OpenCV HSV pixels (see HsvRangeLearner)."""
    hsv = np.asarray(hsv_pixels, dtype=int).reshape(-1, 3)
    h, s, v = hsv[:, 0], hsv[:, 1], hsv[:, 2]
    chromatic = (s >= min_saturation) & (v >= min_value)
    if not chromatic.any() or chromatic.mean() < min_chromatic_fraction:
        s_high = min(255, int(np.percentile(s, 95)) + sv_margin)
        v_low = max(0, int(np.percentile(v, 5)) - sv_margin)
        v_high = min(255, int(np.percentile(v, 95)) + sv_margin)
        return HsvRange((0, 0, v_low), (HUE_MAX - 1, s_high, v_high))
    hue = h[chromatic]
    histogram = np.bincount(hue, minlength=HUE_MAX).astype(float)
    # Circular smoothing over +-3 bins so that a peak split across 179/0 is found.
    smooth = sum(np.roll(histogram, k) for k in range(-3, 4))
    peak = int(np.argmax(smooth))
    # The band is the peak's hill: walk out while the histogram stays above a fraction of
    # the peak, so a second colour in the ROI (a bag, a jacket) does not widen it.
    floor = hue_peak_fraction * smooth[peak]
    low_offset = high_offset = 0
    while low_offset > -HUE_MAX // 4 and smooth[(peak + low_offset - 1) % HUE_MAX] >= floor:
        low_offset -= 1
    while high_offset < HUE_MAX // 4 and smooth[(peak + high_offset + 1) % HUE_MAX] >= floor:
        high_offset += 1
    # The smoothing spread the hill by 3 bins on each side; the margin is added on top.
    low_offset = min(0, low_offset + 3) - hue_margin
    high_offset = max(0, high_offset - 3) + hue_margin
    h_low, h_high = (peak + low_offset) % HUE_MAX, (peak + high_offset) % HUE_MAX
    offset = (hue - peak + HUE_MAX // 2) % HUE_MAX - HUE_MAX // 2  # signed distance to the peak
    in_band = (offset >= low_offset) & (offset <= high_offset)
    s_low = max(min_saturation, int(np.percentile(s[chromatic][in_band], 5)) - sv_margin)
    v_low = max(min_value, int(np.percentile(v[chromatic][in_band], 5)) - sv_margin)
    return HsvRange((h_low, s_low, v_low), (h_high, 255, 255))


@dataclass
class Candidate:
    """What the selector knows of one person in a frame."""
    track_id: int
    colour_score: float
    position_xy: tuple = None      # map metres, None without valid depth
    height_m: float = float('nan')
    reliable: bool = True          # false when the box's depth belongs to someone else (occlusion)


@dataclass
class ExpectedPosition:
    """Where the target should be: a point in map and a radius (m)."""
    xy: tuple
    radius_m: float


def controller_gates(last_observed_xy, last_predicted_xy, time_lost_s, radius_m, max_target_speed_mps):
    """Gates from the controller while it has lost the target (either point may be None).

    Round the last observed position (LOP) the radius grows at walking speed with the
    time lost: the target cannot be farther from it. Round the last predicted
    position (LPP) it stays ``radius_m``.
    """
    gates = []
    if last_observed_xy is not None:
        walked_m = max_target_speed_mps * max(0.0, time_lost_s)
        gates.append(ExpectedPosition(tuple(last_observed_xy), radius_m + walked_m))
    if last_predicted_xy is not None:
        gates.append(ExpectedPosition(tuple(last_predicted_xy), radius_m))
    return gates


class TargetSelector:
    """Picks the target among the candidates of a frame (index, or -1).

    A candidate is eligible when it is reliable (its box and depth agree), its
    colour score reaches ``score_threshold``, it lies inside one of the
    expected-position gates when any is active (a candidate without a position then
    only when it is the previous target's track), and its height is within
    ``height_tolerance_m`` of the target's (once known). Among the eligible, the
    previous target's track wins (continuity), otherwise the best colour score.

    The own gate is centred on the last identified position with radius
    ``gate_radius_m + max_target_speed_mps * time_unseen``; it is dropped once it
    exceeds ``max_gate_radius_m``. Extra gates (the controller's last observed /
    predicted position) are passed to ``select``. All position gating stops after
    the target has been unseen for ``gate_timeout_s``, so that a target that
    reappears somewhere unexpected is still recovered by colour and height.
    """

    def __init__(self, score_threshold=0.3, gate_radius_m=0.7, max_target_speed_mps=1.5,
                 max_gate_radius_m=4.0, gate_timeout_s=20.0, height_tolerance_m=0.15,
                 height_learning_frames=10):
        if not 0.0 <= score_threshold <= 1.0:
            raise ValueError('score_threshold must be in [0, 1], got %r' % score_threshold)
        for key, value in (('gate_radius_m', gate_radius_m), ('max_gate_radius_m', max_gate_radius_m),
                           ('gate_timeout_s', gate_timeout_s), ('height_tolerance_m', height_tolerance_m)):
            if value <= 0:
                raise ValueError('%s must be > 0, got %r' % (key, value))
        self.score_threshold = float(score_threshold)
        self.gate_radius_m = float(gate_radius_m)
        self.max_target_speed_mps = float(max_target_speed_mps)
        self.max_gate_radius_m = float(max_gate_radius_m)
        self.gate_timeout_s = float(gate_timeout_s)
        self.height_tolerance_m = float(height_tolerance_m)
        self.height_learning_frames = int(height_learning_frames)
        self.reset()

    def reset(self):
        self.last_track_id = None
        self.last_position_xy = None
        self.last_seen_s = None
        self.target_height_m = None
        self._heights = []

    def set_target_height(self, height_m):
        """Fix the target's height (e.g. measured at INIT): no further learning."""
        self.target_height_m = float(height_m)
        self._heights = [self.target_height_m] * self.height_learning_frames

    def own_gate(self, time_s):
        if self.last_position_xy is None or self.last_seen_s is None:
            return None
        radius = self.gate_radius_m + self.max_target_speed_mps * max(0.0, time_s - self.last_seen_s)
        if radius > self.max_gate_radius_m:
            return None
        return ExpectedPosition(self.last_position_xy, radius)

    def select(self, candidates, time_s, extra_gates=()):
        gates = []
        if self.last_seen_s is None or time_s - self.last_seen_s <= self.gate_timeout_s:
            own = self.own_gate(time_s)
            gates = ([own] if own else []) + list(extra_gates)
        eligible = [i for i, c in enumerate(candidates) if self._eligible(c, gates)]
        if not eligible:
            return -1
        continuing = [i for i in eligible if candidates[i].track_id == self.last_track_id
                      and self.last_track_id is not None and self.last_track_id >= 0]
        best = continuing[0] if continuing else max(eligible, key=lambda i: candidates[i].colour_score)
        self._remember(candidates[best], time_s)
        return best

    def _eligible(self, candidate, gates):
        if not candidate.reliable or candidate.colour_score < self.score_threshold:
            return False
        if gates:
            if candidate.position_xy is None:
                # Cannot be checked against the gates: only the target's own track is trusted.
                return self.last_track_id is not None and candidate.track_id == self.last_track_id >= 0
            if not any(math.dist(candidate.position_xy, g.xy) <= g.radius_m for g in gates):
                return False
        if (self.target_height_m is not None and math.isfinite(candidate.height_m)
                and abs(candidate.height_m - self.target_height_m) > self.height_tolerance_m):
            return False
        return True

    def _remember(self, candidate, time_s):
        self.last_track_id = candidate.track_id
        if candidate.position_xy is not None:
            self.last_position_xy = tuple(candidate.position_xy)
            self.last_seen_s = time_s
        if len(self._heights) < self.height_learning_frames and math.isfinite(candidate.height_m):
            # The height is learned from the first confident frames, then frozen: a later
            # wrong pick cannot drag it towards a distractor's height.
            self._heights.append(candidate.height_m)
            if len(self._heights) >= self.height_learning_frames:
                self.target_height_m = float(np.median(self._heights))
