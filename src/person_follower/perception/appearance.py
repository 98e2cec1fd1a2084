"""The target's appearance, learned at INIT and updated online while its identity is certain.

Beyond the paper's HSV range (Section 3.3), in the spirit of its authors' follow-up
(Algabri & Choi, Sensors 2022, 22(21):8422: colour, height, position and box overlap
joined by online boosting). Per person and frame, from the person's own pixels only
(depth within their band, nobody nearer in front; pipeline.PixelOwnership):

- **colour of the torso and of the legs, separately**: a hue x saturation histogram
  (``HUE_BINS`` hues in each of the saturation bands ``SATURATION_EDGES``, soft: a pixel
  shares its weight between the two nearest bands, plus one bin for achromatic pixels:
  white, grey, black) — hue and saturation do not change when the
  light gets brighter or darker — and the 10th / 50th / 90th percentiles of log V;
- **height** (top of the head above the floor, from depth);
- **feet**: where the box's bottom row is in the image, its height above the floor at the person's
  depth (a person's feet are on it: a box that ends above them, a false detection on part of the
  body, is not the whole person).

Where a person has no usable depth (NaN, out of range), the parts cannot be placed at their
depth nor masked to the person's own pixels: they are the box fractions, every pixel of them,
and that descriptor differs from the depth-owned one even for the same person. Like is
compared with like: the selector keeps a second model of the box-fraction descriptor
(``box_model``, with its own cue statistics), learned alongside from the same certain frames,
and a candidate described by box fractions is compared with that one; its depth-based cues
(height, expected position) are then absent, not failed.

A candidate is compared with the target's model (``AppearanceModel``) by *cues*, each a
distance: Hellinger distance of the torso and of the legs histograms, brightness
residual after the one gain (light level) that best explains both parts, that gain
itself, the height difference, the feet's height above the floor, and the distance from
where the target is expected (its map track, constant velocity, a radius growing at walking
speed while unseen).
``CueStats`` learns online how far the target itself strays from its model in each cue
and turns every distance into a one-sided z-score (how unusual for the target; missing
cues, e.g. legs below the image, are 0: no evidence). ``OnlineCombiner`` turns the
z-scores into one probability with a logistic regression whose weights start from a
calibrated prior and are updated by scikit-learn's ``SGDClassifier.partial_fit`` with
the target as the positive and the other people of the same frames as negatives, so a
cue that separates the hard cases (a same-shirted stranger) gains weight. Weights are
kept within bounds: no cue can be switched off or inverted.

``AppearanceSelector`` makes the choice: the best candidate if it is probable enough
(a lower bar for the target's own continuing track), unless a second candidate is within
``ambiguity_margin`` of it in log-odds, or the candidate is better explained by another
person seen with the target (their map tracks are kept too): then nobody is chosen and
the frame is *ambiguous*, which the controller treats as not seen. The model, the cue
statistics and the combiner learn only from *certain* frames: the target chosen with a
high probability, no second candidate near it, its box overlapping nobody else's.
"""
import math
from dataclasses import dataclass, field, replace
from typing import Callable, Optional

import cv2
import numpy as np

from person_follower.geometry import iou
from person_follower.perception.position import median

HUE_BINS = 12
SATURATION_EDGES = (0.05, 0.12, 0.25, 0.45, 0.7)   # saturation bands (S / 255); below the first: achromatic
DARK_VALUE = 30                                     # V below this: achromatic (hue and saturation are noise)
HISTOGRAM_BINS = 1 + len(SATURATION_EDGES) * HUE_BINS
# The bands' lower edges in OpenCV's 8-bit S: the first S value of each band (S / 255 >= edge).
SATURATION_EDGES_U8 = np.ceil(np.asarray(SATURATION_EDGES) * 255.0 - 1e-9).astype(np.uint8)
# Soft saturation bands: a pixel's weight is shared linearly between the two bands whose centres
# (the last band's: halfway to S = 1) enclose its S, so shading that moves a colour across an
# edge (dark trousers: S 0.4 in the shade, 0.5 in the light) moves its weight gradually.
_CENTRES = np.array([0.5 * (a + b) for a, b in zip(SATURATION_EDGES, SATURATION_EDGES[1:] + (1.0,))])
# Per 8-bit S: the lower band (-1: achromatic) and the weight of the band above it.
SATURATION_BAND_U8 = np.searchsorted(SATURATION_EDGES_U8, np.arange(256), side='right') - 1
_POSITION = np.interp(np.arange(256) / 255.0, _CENTRES, np.arange(len(_CENTRES), dtype=float))
SATURATION_LOWER_U8 = np.where(SATURATION_BAND_U8 >= 0, np.floor(_POSITION), -1).astype(np.int64)
SATURATION_UPPER_WEIGHT_U8 = np.where(SATURATION_BAND_U8 >= 0, _POSITION - np.floor(_POSITION), 0.0)
PERCENTILES = (10, 50, 90)
CUES = ('torso_colour', 'legs_colour', 'brightness', 'gain', 'height', 'feet', 'position')
PART_EVIDENCE_CUES = ('legs_colour', 'height')   # cues a frame may lack (legs below the image, no depth)
# Cues a person's turn does not change (another side of the same shirt, the same height, feet on the floor), unlike
# the legs' colour and the brightness percentiles, which a side view shows otherwise (the legs apart, other pixels).
VIEW_INDEPENDENT_CUES = ('torso_colour', 'height', 'feet')
NO_POSITION_FOR_THE_GATES = 'no position to check against the gates'
MIN_VALUE = 8.0                                     # V floor before the log
MIN_MOTION_SIGHTINGS = 3                            # a velocity from fewer sightings is the boxes' jitter


@dataclass
class PartDescriptor:
    """One body part's colour: a normalised histogram and log-V percentiles."""
    histogram: np.ndarray       # (HISTOGRAM_BINS,) sums to 1
    log_value: np.ndarray       # (len(PERCENTILES),) log V
    pixels: int


@dataclass
class Descriptor:
    """What the appearance model compares: torso and legs (None when not seen) and height."""
    torso: Optional[PartDescriptor] = None
    legs: Optional[PartDescriptor] = None
    height_m: float = float('nan')
    depth_placed: bool = True   # parts placed at the person's depth and masked to its pixels; False: box fractions
    # Parts whose region is in the image but showed too few of the person's own pixels (occluded,
    # too far, no valid depth), as opposed to a part cut off by the image's border (legs up close).
    hidden: tuple = ()
    # Height of the box's bottom row above the floor at the person's depth (m; NaN: the bottom is cut off by
    # the image, or no depth). A person's feet are on the floor: a box ending above them is not all of them.
    feet_height_m: float = float('nan')


def describe_part(image_bgr, roi, mask=None, min_pixels=40, stride=1, mask_strided=False):
    """PartDescriptor of the pixels of ``roi`` (u0, v0, u1, v1) where ``mask`` (ROI-sized, non-zero:
    kept; already sampled every ``stride``-th pixel when ``mask_strided``) is set, every
    ``stride``-th in u and v; None with fewer than ``min_pixels`` of them."""
    if roi is None:
        return None
    u0, v0, u1, v1 = roi
    patch = image_bgr[v0:v1 + 1:stride, u0:u1 + 1:stride]
    if patch.size == 0:
        return None
    if mask is not None:
        keep = (mask if mask_strided else mask[::stride, ::stride]) > 0
        if keep.shape != patch.shape[:2]:
            raise ValueError('mask is %s, the ROI %s' % (mask.shape, patch.shape[:2]))
        bgr = patch[keep]
    else:
        bgr = patch.reshape(-1, 3)
    if len(bgr) < min_pixels:
        return None
    # One row of pixels: OpenCV converts it in the calling thread (no thread pool for a few pixels).
    return describe_hsv(cv2.cvtColor(np.ascontiguousarray(bgr).reshape(1, -1, 3), cv2.COLOR_BGR2HSV)[0])


def describe_hsv(pixels):
    """PartDescriptor of an N x 3 array of OpenCV HSV pixels (H [0, 180), S and V [0, 255])."""
    h = pixels[:, 0].astype(np.int32)
    band = SATURATION_LOWER_U8[pixels[:, 1]]
    chromatic = (band >= 0) & (pixels[:, 2] >= DARK_VALUE)
    upper = np.where(chromatic, SATURATION_UPPER_WEIGHT_U8[pixels[:, 1]], 0.0)
    hue = (h * HUE_BINS) // 180
    lower_index = np.where(chromatic, 1 + band * HUE_BINS + hue, 0)
    upper_index = np.where(chromatic, 1 + np.minimum(band + 1, len(SATURATION_EDGES) - 1) * HUE_BINS + hue, 0)
    histogram = (np.bincount(lower_index, 1.0 - upper, minlength=HISTOGRAM_BINS)
                 + np.bincount(upper_index, upper, minlength=HISTOGRAM_BINS))
    histogram /= histogram.sum()
    # Percentiles of V from its 256-bin cumulative histogram (V is uint8): the smallest V at or
    # below which the fraction of pixels is reached.
    cumulative = np.cumsum(np.bincount(pixels[:, 2], minlength=256)) / float(len(pixels))
    value = np.searchsorted(cumulative, np.asarray(PERCENTILES, float) / 100.0 - 1e-9)
    log_value = np.log(np.maximum(value.astype(np.float64), MIN_VALUE))
    return PartDescriptor(histogram, log_value, len(pixels))


def blend(old, new, rate):
    """PartDescriptor ``(1 - rate) old + rate new`` (histogram renormalised)."""
    histogram = (1.0 - rate) * old.histogram + rate * new.histogram
    return PartDescriptor(histogram / histogram.sum(), (1.0 - rate) * old.log_value + rate * new.log_value,
                          new.pixels)


def hellinger(p, q):
    """Hellinger distance of two normalised histograms, [0, 1]: 0 the same, 1 disjoint."""
    return float(math.sqrt(max(0.0, 1.0 - float(np.sum(np.sqrt(p * q))))))


class AppearanceModel:
    """The target's torso and legs colour and height: learned at INIT, then an exponential
    moving average over the certain frames (``learning_rate`` per frame)."""

    def __init__(self, learning_rate=0.05, height_learning_rate=0.02, min_part_samples=32, second_look_min_frames=4):
        if not (0.0 < learning_rate <= 1.0 and 0.0 < height_learning_rate <= 1.0):
            raise ValueError('learning rates must be in (0, 1]')
        self.learning_rate = float(learning_rate)
        self.height_learning_rate = float(height_learning_rate)
        # A part first seen after INIT (legs below the image up close) is the mean of its first
        # frames, and is no cue until it has this many: one gait cycle (32 frames, 1.28 s at 25 Hz).
        # Formed from 10 (0.4 s) it missed half the stride and rejected the walking target mid-stride
        # (legs colour and brightness residual z 3-4: identity_lookalike_junction ep 2 from 6 s).
        self.min_part_samples = int(min_part_samples)
        self.torso = None
        self.legs = None
        self.height_m = None
        self.samples = {'torso': 0, 'legs': 0}
        # The frames (whole descriptors) a part not yet mature is being learned from: once it is, the
        # cue statistics learn from them how far the target strays in the cues the part joins.
        self.forming = {'torso': [], 'legs': []}
        # A part's second look (the legs apart mid-stride or side-on at a turn, where they show other
        # pixels than together: the sprites' trousers a pale inner leg, median V 170 against 60), learned
        # from the target's frames where every other cue is sure (AppearanceSelector._note_second_look);
        # a cue once it has ``second_look_min_frames``. The part is compared with the nearer of its looks.
        self.second_look_min_frames = int(second_look_min_frames)
        self.second = {'torso': None, 'legs': None}
        self.second_samples = {'torso': 0, 'legs': 0}

    @property
    def ready(self):
        return self.torso is not None

    def learn(self, descriptors):
        """The model from INIT's descriptors of the target (the mean histogram and percentiles,
        the median height); parts never seen stay unknown until they are."""
        for part in ('torso', 'legs'):
            seen = [getattr(d, part) for d in descriptors if getattr(d, part) is not None]
            if seen:
                self.samples[part] = len(seen)
                self.forming[part] = [d for d in descriptors if getattr(d, part) is not None
                                      and not self.mature(part)]
                histogram = np.mean([p.histogram for p in seen], axis=0)
                setattr(self, part, PartDescriptor(histogram / histogram.sum(),
                                                   np.median([p.log_value for p in seen], axis=0),
                                                   int(np.median([p.pixels for p in seen]))))
        heights = [d.height_m for d in descriptors if math.isfinite(d.height_m)]
        if heights:
            self.height_m = float(np.median(heights))

    def update(self, descriptor):
        """One certain frame of the target into the model; returns the parts it made mature (a cue)."""
        matured = []
        for part in ('torso', 'legs'):
            new = getattr(descriptor, part)
            if new is None:
                continue
            old = getattr(self, part)
            was_mature = self.mature(part)
            self.samples[part] += 1
            if not was_mature:
                self.forming[part].append(descriptor)
                if self.mature(part):
                    matured.append(part)
            if old is None:
                setattr(self, part, PartDescriptor(new.histogram.copy(), new.log_value.copy(), new.pixels))
                continue
            if self.look(part, new) is self.second[part]:
                # Nearer the second look: that one learns it (the first would drift towards both).
                self.samples[part] -= 1
                self.learn_second_look(part, new)
                continue
            rate = max(self.learning_rate, 1.0 / self.samples[part])    # the mean of the first frames
            setattr(self, part, blend(old, new, rate))
        if math.isfinite(descriptor.height_m):
            if self.height_m is None:
                self.height_m = float(descriptor.height_m)
            else:
                self.height_m += self.height_learning_rate * (descriptor.height_m - self.height_m)
        return matured

    def learn_second_look(self, part, new):
        """One frame of ``part`` (PartDescriptor) in its second look: the mean of the first frames, then the
        moving average."""
        self.second_samples[part] += 1
        old = self.second[part]
        if old is None:
            self.second[part] = PartDescriptor(new.histogram.copy(), new.log_value.copy(), new.pixels)
            return
        self.second[part] = blend(old, new, max(self.learning_rate, 1.0 / self.second_samples[part]))

    def look(self, part, mine):
        """The model's look of ``part`` nearest ``mine`` (Hellinger distance): the first, or the second once
        it is a cue."""
        first, second = getattr(self, part), self.second[part]
        if second is None or self.second_samples[part] < self.second_look_min_frames or first is None:
            return first
        return second if hellinger(mine.histogram, second.histogram) < hellinger(mine.histogram, first.histogram) \
            else first

    def formed_from(self, part):
        """The frames a part that just became mature was learned from (then forgotten)."""
        frames, self.forming[part] = self.forming[part], []
        return frames

    def mature(self, part):
        """The part's model is a cue: learned from at least min_part_samples frames (the torso at INIT
        always is)."""
        return part == 'torso' or self.samples[part] >= self.min_part_samples

    def to_param(self):
        """The model as plain lists and floats (a ROS parameter), for a restart."""
        out = {'height_m': -1.0 if self.height_m is None else float(self.height_m)}
        for part in ('torso', 'legs'):
            d = getattr(self, part)
            if d is not None:
                out[part] = {'histogram': d.histogram.tolist(), 'log_value': d.log_value.tolist(),
                             'pixels': int(d.pixels), 'samples': int(self.samples[part])}
        return out

    def take_param(self, saved):
        """The model of ``to_param``; ValueError (the model unchanged) when ``saved`` is not one."""
        parts = {}
        for part in ('torso', 'legs'):
            if part not in saved:
                continue
            try:
                histogram = np.asarray(saved[part]['histogram'], dtype=np.float64)
                log_value = np.asarray(saved[part]['log_value'], dtype=np.float64)
                pixels = int(saved[part]['pixels'])
                samples = int(saved[part].get('samples', self.min_part_samples))
            except (KeyError, TypeError, AttributeError) as exc:
                raise ValueError('%s: %s' % (part, exc))
            if (histogram.shape != (HISTOGRAM_BINS,) or log_value.shape != (len(PERCENTILES),)
                    or not (np.all(np.isfinite(histogram)) and np.all(histogram >= 0) and histogram.sum() > 0)
                    or not np.all(np.isfinite(log_value))):
                raise ValueError('%s: not a histogram of %d bins and %d percentiles'
                                 % (part, HISTOGRAM_BINS, len(PERCENTILES)))
            parts[part] = (PartDescriptor(histogram / histogram.sum(), log_value, pixels), samples)
        if 'torso' not in parts:
            raise ValueError('no torso')
        height = saved.get('height_m', -1.0)
        if not isinstance(height, (int, float)) or not math.isfinite(height):
            raise ValueError('height_m %r' % (height,))
        self.torso, self.samples['torso'] = parts['torso']
        self.legs, self.samples['legs'] = parts.get('legs', (None, 0))
        self.second = {'torso': None, 'legs': None}
        self.second_samples = {'torso': 0, 'legs': 0}
        self.height_m = float(height) if height > 0 else None

    def distances(self, descriptor):
        """Cue distances (dict, missing cues absent) of a descriptor from the model, but position."""
        out = {}
        parts = []
        for part in ('torso', 'legs'):
            mine, model = getattr(descriptor, part), getattr(self, part)
            if mine is not None and model is not None and self.mature(part):
                model = self.look(part, mine)
                out[part + '_colour'] = hellinger(mine.histogram, model.histogram)
                parts.append(mine.log_value - model.log_value)
        if parts:
            # One gain for the whole person (the light where they stand): the median shift of
            # log V over the parts' percentiles; what it does not explain is the brightness residual.
            shifts = np.concatenate(parts)
            gain = float(median(shifts))
            out['gain'] = abs(gain)
            out['brightness'] = float(np.mean(np.abs(shifts - gain)))
        if self.height_m is not None and math.isfinite(descriptor.height_m):
            out['height'] = abs(descriptor.height_m - self.height_m)
        if math.isfinite(descriptor.feet_height_m):
            out['feet'] = abs(descriptor.feet_height_m)     # from the floor, where the feet are
        return out


class CueStats:
    """How far the target itself strays from its model, per cue: an exponential moving mean and
    variance over the certain frames; ``z`` is the one-sided z-score of a distance, capped.

    ``floors`` (cue -> distance) bound the standard deviation from below: a flat-coloured
    target that always matches its model to 0.01 must not make 0.05 look impossible.
    """

    def __init__(self, floors, rate=0.05, z_max=8.0):
        self.floors = dict(floors)
        self.rate = float(rate)
        self.z_max = float(z_max)
        self.mean = {cue: 0.0 for cue in self.floors}
        self.var = {cue: self.floors[cue] ** 2 for cue in self.floors}

    def z(self, cue, distance):
        if distance is None:
            return 0.0
        sigma = max(self.floors[cue], math.sqrt(self.var[cue]))
        return min(self.z_max, max(0.0, distance - self.mean[cue]) / sigma)

    def widen(self, samples, cues):
        """A part joined the model: the spread of ``cues`` over the frames it was learned from
        (distance dicts), where larger than what was learned so far; never narrower. Without it a
        new cue (the legs, first seen after INIT) would start at its floor and reject the target
        itself, and nothing is learned from a target that is no longer chosen."""
        for cue in cues:
            values = [d[cue] for d in samples if cue in d]
            if cue not in self.mean or len(values) < 2:
                continue
            self.mean[cue] = max(self.mean[cue], float(np.mean(values)))
            self.var[cue] = max(self.var[cue], float(np.var(values, ddof=1)))

    def update(self, distances):
        for cue, d in distances.items():
            if cue not in self.mean:
                continue
            delta = d - self.mean[cue]
            self.mean[cue] += self.rate * delta
            self.var[cue] = (1.0 - self.rate) * (self.var[cue] + self.rate * delta * delta)


class OnlineCombiner:
    """P(target | cue z-scores) = sigmoid(b - sum_k w_k z_k), learned online.

    Starts from the calibrated prior (``prior_weight`` for every cue, intercept
    ``prior_intercept``: all cues typical gives sigmoid(b)); each certain frame is one
    ``SGDClassifier.partial_fit`` step (log loss) with the target as the positive and the
    others as negatives, each class weighted to half of the step, the rows in that order
    (deterministic: the same frames, the same model). Weights are clipped to
    ``weight_bounds`` after each step.
    """

    def __init__(self, cues=CUES, prior_weight=1.0, prior_intercept=4.0, weight_bounds=(0.5, 4.0),
                 learning_rate=0.02, l2=1e-4):
        from sklearn.linear_model import SGDClassifier
        if not 0.0 < weight_bounds[0] <= prior_weight <= weight_bounds[1]:
            raise ValueError('need 0 < weight_bounds[0] <= prior_weight <= weight_bounds[1]')
        self.cues = tuple(cues)
        self.weight_bounds = (float(weight_bounds[0]), float(weight_bounds[1]))
        self.prior_intercept = float(prior_intercept)
        # No shuffle: SGDClassifier shuffles each step's rows with numpy's global random state, unseeded
        # here, so the same frames gave another model on every run (an evaluation was not reproducible).
        self._clf = SGDClassifier(loss='log_loss', learning_rate='constant', eta0=float(learning_rate),
                                  alpha=float(l2), shuffle=False)
        n = len(self.cues)
        self._clf.partial_fit(np.zeros((2, n)), [0, 1], classes=[0, 1], sample_weight=[0.0, 0.0])
        # The features are -z: a larger distance can only lower the probability.
        self._clf.coef_ = np.full((1, n), float(prior_weight))
        self._clf.intercept_ = np.array([self.prior_intercept])
        self.updates = 0

    @property
    def weights(self):
        return dict(zip(self.cues, self._clf.coef_[0].tolist()))

    @property
    def intercept(self):
        return float(self._clf.intercept_[0])

    def features(self, z):
        return -np.array([z.get(cue, 0.0) for cue in self.cues], dtype=float)

    def log_odds(self, z):
        """Log-odds of the target for a dict of z-scores (missing cues 0)."""
        return float(self._clf.coef_[0] @ self.features(z) + self._clf.intercept_[0])

    def update(self, positive_z, negative_zs):
        rows = [self.features(positive_z)] + [self.features(z) for z in negative_zs]
        labels = [1] + [0] * len(negative_zs)
        weights = [0.5] + [0.5 / len(negative_zs)] * len(negative_zs) if negative_zs else [1.0]
        self._clf.partial_fit(np.array(rows), labels, sample_weight=weights)
        np.clip(self._clf.coef_, *self.weight_bounds, out=self._clf.coef_)
        self.updates += 1


def probability(log_odds):
    if log_odds >= 0:
        return 1.0 / (1.0 + math.exp(-log_odds))
    e = math.exp(log_odds)
    return e / (1.0 + e)


def logit(p):
    return math.log(p / (1.0 - p))


@dataclass
class MapTrack:
    """A person's map position and velocity (alpha-beta filter), for the expected-position cue."""
    xy: np.ndarray
    velocity: np.ndarray
    time_s: float
    followed: bool = False    # a person other than the target: kept up to date on every frame they are seen

    def predict(self, time_s, horizon_s):
        """Where they should be at ``time_s``: constant velocity for at most ``horizon_s``."""
        dt = min(max(0.0, time_s - self.time_s), horizon_s)
        return self.xy + self.velocity * dt

    def correct(self, xy, time_s, alpha, beta, max_speed_mps):
        dt = time_s - self.time_s
        xy = np.asarray(xy, dtype=float)
        if dt <= 1e-6:
            self.xy = xy
            return
        predicted = self.xy + self.velocity * dt
        residual = xy - predicted
        self.xy = predicted + alpha * residual
        self.velocity = self.velocity + (beta / dt) * residual
        speed = float(np.linalg.norm(self.velocity))
        if speed > max_speed_mps:
            self.velocity *= max_speed_mps / speed
        self.time_s = time_s


@dataclass
class AppearanceCandidate:
    """What the appearance selector knows of one person in a frame."""
    track_id: int
    descriptor: Descriptor
    position_xy: Optional[tuple] = None   # map metres, None without valid depth
    reliable: bool = True                 # false when the box's depth is someone else's
    box: Optional[tuple] = None           # (u_min, v_min, u_max, v_max) px
    # () -> the box-fraction Descriptor of the same person, for the box model to learn alongside
    # (called only for a certain frame's target; None: not available).
    describe_by_box: Optional[Callable[[], Descriptor]] = None
    width_m: float = float('nan')         # the box's width at the person's surface depth (NaN without depth)
    # Filled by the selector:
    distances: dict = field(default_factory=dict)
    z: dict = field(default_factory=dict)
    log_odds: float = -math.inf           # with the continuing-track bonus
    appearance_log_odds: float = -math.inf  # without it: what the model alone says
    probability: float = 0.0
    eligible: bool = False
    continuing: bool = False              # the target's continuing track (the continuity bonus, the lower bar)
    why: str = ''
    alike_probability: float = float('nan')   # the appearance alone (no position, no continuity); NaN: not seen
    explained_by: Optional[int] = None    # the tracker id of a person seen with the target who explains it better


@dataclass
class SelectorSettings:
    reid_probability: float = 0.8         # a new track must be at least this probable to be the target
    keep_probability: float = 0.5         # the target's continuing track keeps the flag down to this
    update_probability: float = 0.9       # the model learns from frames at least this certain
    ambiguity_margin: float = 2.0         # log-odds: a second candidate this close makes the frame ambiguous
    continuity_bonus: float = 1.5         # log-odds added to the target's continuing track
    unverified_cue_z: float = 2.0         # re-identification: z of a cue the model has and the candidate lacks
    continuity_box_iou: float = 0.3       # a continuing track without a map position: IoU with the last box
    continuity_radius_m: float = 0.3      # ... with one: this near the map track's prediction (+ walking since)
    gate_radius_m: float = 0.7            # expected-position radius round the target's map track ...
    max_target_speed_mps: float = 1.5     # ... growing this fast while the target is unseen
    max_gate_radius_m: float = 4.0        # own gate dropped beyond this radius
    gate_timeout_s: float = 20.0          # no position gating once unseen this long
    height_tolerance_m: float = 0.15      # hard limit on the height difference (once known)
    track_keep_s: float = 0.5             # the continuing-track bonus lasts this long after the last sighting
    reacquired_gap_s: float = 0.2         # the continuing id back after this long unseen must show the known parts
    drop_id_out_of_reach: bool = True     # the target's id seen where the target cannot be is no longer its
    prediction_horizon_s: float = 1.0     # the map track is extrapolated at most this long
    others_memory_s: float = 3.0          # other people's map tracks are remembered this long unseen
    follow_others_after_loss: bool = True  # ... and, after a loss, kept up to date while seen (``_follow_others``)
    keep_explained_tracks: bool = True    # ... and a new id first better explained by one is them (``_bind_explained``)
    follow_others_by_motion: bool = True  # ... and, within track_keep_s of the target's last choice, while seen moving
    #                                       as they do rather than as the target did (``_moves_like_other``)
    motion_window_s: float = 0.3          # a tracker id's velocity is fitted over its sightings this long back
    motion_margin_mps: float = 0.3        # ... and is theirs when this much nearer their velocity than the target's
    track_alpha: float = 0.5              # map-track alpha-beta gains
    track_beta: float = 0.1
    overlap_margin_px: int = 4            # boxes closer than this count as overlapping (no learning)
    second_look_z: float = 2.0            # a part this unusual on a frame otherwise sure: perhaps its second look
    second_look_confirm_s: float = 1.3    # ... learned once the same track shows the first look within this
    occlusion_iou: float = 0.5            # the best box overlapping a look-alike's this much: nobody chosen
    behind_cover_fraction: float = 0.7    # ... or this share of it inside a nearer look-alike's box (0: off)
    merge_cover_fraction: float = 0.7     # the best box covering this share of a vanished look-alike's last box: nobody
    reid_confirm_frames: int = 3          # after a loss a new track is the target once the choice on this many frames
    lookalike_memory_s: float = 60.0      # the look of a person seen alike to the target, apart from it: kept this long
    max_person_width_m: float = 0.8       # a box wider than this (m) at the person's depth: perhaps two, not the target
    unlocated_when_nobody_alike: bool = True  # a person without a position passes the gates while nobody alike was seen
    view_change_hold_s: float = 1.0       # the continuing track, alone where the target can be, is kept this long after
    view_change_max_z: float = 2.0        # ... its look last matched, while what a turn does not change stays
    #                                       this typical (z; ``_holds_view_change``)
    narrow_gate_rivals: bool = True       # after a loss, the best in no narrow gate is not taken while another is in
    #                                       one, of two ambiguous in narrow gates the one farther inside is the other
    oncoming_refusal_s: float = 10.0      # after a loss, for this long after the target's last sighting, a new track
    oncoming_speed_mps: float = 0.3       # ... walking at least this fast against its last heading is not taken
    #                                       (``_walks_against_the_target``; 0 s: off)


class AppearanceSelector:
    """The target among a frame's candidates from the appearance model, the expected
    position and the people seen with it; or nobody (and why: not seen or ambiguous)."""

    def __init__(self, model, stats, combiner, settings=None, box_model=None, box_stats=None):
        self.model = model
        self.stats = stats
        # The model of the box-fraction descriptor (people without usable depth) and its statistics:
        # by default alike to the depth model's, learned alongside it.
        self.box_model = box_model or AppearanceModel(model.learning_rate, model.height_learning_rate,
                                                      model.min_part_samples)
        self.box_stats = box_stats or CueStats(stats.floors, stats.rate, stats.z_max)
        self.combiner = combiner
        self.s = settings or SelectorSettings()
        self.reset_tracks()

    def model_for(self, descriptor):
        """(model, cue statistics) that describe like ``descriptor``: depth-placed or box fractions."""
        if descriptor is None or descriptor.depth_placed:
            return self.model, self.stats
        return self.box_model, self.box_stats

    def reset_tracks(self):
        self.target_track = None          # MapTrack of the target
        self.target_id = None             # tracker id of the target's last sighting
        self.last_box = None              # and its box
        self.last_seen_s = None           # the target's last sighting with a map position
        self.last_chosen_s = None         # its last sighting, with or without one
        self.last_matched_s = None        # the last frame its look chose it (not only its track: a hold)
        self.target_apart = False         # on the last frame it was chosen, its box touched nobody else's
        # Its tracker id in every frame since it was last chosen, never refused by its look there (eligible, not chosen)
        self.target_unbroken = False
        self.held = False                 # this frame's choice is a view-change hold (nothing learned)
        self.others = {}                  # tracker id -> MapTrack of people seen with the target
        self._time_s = None               # the frame being scored
        self._last_candidate_s = {}       # tracker id -> the last frame before this one it was a candidate on
        self._frame = ()                  # its candidates
        self._gates = []                  # and its position gates, (centre, radius)
        self.alike = {}                   # tracker id -> last time a person other than the target looked like it
        self.alike_boxes = {}             # tracker id -> (box, time) of that sighting (or a box they may hide in)
        self.ambiguous = False
        self.merge_box = None             # the last box a look-alike may have been hidden in
        self.merge_s = None               # and when
        self.reid_pending = None          # (track id, frames) of a re-identification after a loss not yet confirmed
        # (track id, time, part, PartDescriptor): the continuing track's part in perhaps its second look
        self.pending_looks = []
        # tracker id -> ({cue: z of its last measurement}, last time the track was a candidate): what a part
        # showed the last time this track showed it (a part missing from a frame is not forgotten)
        self.part_evidence = {}
        # tracker id -> (AppearanceModel, last time learned) of people alike to the target seen apart from it on a
        # certain frame: with nothing but the look to tell (no gate), a candidate as alike to one is ambiguous
        self.lookalikes = {}
        # tracker id -> (first, last) time it was a candidate in its current stint (forgotten ``others_memory_s``
        # after the last)
        self.track_times = {}
        # tracker id -> [(time, map xy)] of its located, reliable sightings within ``motion_window_s``, since its last
        # gap longer than ``reacquired_gap_s`` (a track id back after a gap may be someone else's): how it moves
        self.sightings = {}

    # -- INIT ------------------------------------------------------------------------------
    def initialise(self, descriptors, target, others, time_s, box_descriptors=()):
        """INIT done: the model from the target's descriptors (and the box model from the same frames'
        box-fraction descriptors); ``target`` and ``others`` are the last INIT frame's
        AppearanceCandidates (the others as the first negatives)."""
        for model, stats, seen in ((self.model, self.stats, descriptors),
                                   (self.box_model, self.box_stats, list(box_descriptors))):
            if not seen:
                continue
            model.learn(seen)
            for d in seen:
                stats.update(model.distances(d))
        self._remember(target, time_s)
        for other in others:
            self._remember_other(other, time_s)
            other.alike_probability = self._alike_probability(other)
            # Touching boxes too: at INIT each person's pixels are their own (nearest first), and the look-alike
            # beside the target may never be seen apart from it again (identity_fresh_side_by_side, SSD, ep 1).
            self._learn_lookalike(other, time_s)

    # -- the choice ------------------------------------------------------------------------
    def gate_radius(self, time_s):
        if self.last_seen_s is None:
            return None
        return self.s.gate_radius_m + self.s.max_target_speed_mps * max(0.0, time_s - self.last_seen_s)

    def expected_position(self, time_s):
        if self.target_track is None:
            return None
        return self.target_track.predict(time_s, self.s.prediction_horizon_s)

    def select(self, candidates, time_s, extra_gates=()):
        """Index of the target among ``candidates`` (AppearanceCandidate), or -1; sets ``ambiguous``."""
        if self.target_id not in {c.track_id for c in candidates}:
            self.target_unbroken = False
        chosen = self._select(candidates, time_s, extra_gates)
        if chosen >= 0:
            self.target_unbroken = True
        elif any(c.continuing and c.eligible for c in candidates):
            self.target_unbroken = False      # its look refused it: the track alone no longer vouches for the id
        return chosen

    def _select(self, candidates, time_s, extra_gates):
        self.ambiguous = False
        self.held = False
        pending, self.reid_pending = self.reid_pending, None
        self._last_candidate_s = {k: last_s for k, (_, last_s) in self.track_times.items()}
        self._follow_others(candidates, time_s)
        self._forget_others(time_s)
        unseen_s = math.inf if self.last_seen_s is None else time_s - self.last_seen_s
        radius = self.gate_radius(time_s)
        own_gate = (radius is not None and radius <= self.s.max_gate_radius_m and self.target_track is not None
                    and unseen_s <= self.s.gate_timeout_s)
        gates = []
        if unseen_s <= self.s.gate_timeout_s:
            if own_gate:
                gates.append((self.expected_position(time_s), radius))
            gates += [(np.asarray(g.xy, float), g.radius_m) for g in extra_gates]
        # The track's continuity counts any sighting, with a position or without (depth unusable).
        unchosen_s = math.inf if self.last_chosen_s is None else time_s - self.last_chosen_s
        continuing_id = self.target_id if unchosen_s <= self.s.track_keep_s else None
        self._time_s, self._frame, self._gates = time_s, candidates, gates
        for c in candidates:
            self._score(c, time_s, gates, own_gate, radius, continuing_id)
            c.alike_probability = self._alike_probability(c)
        unlocated = [c for c in candidates if c.why == NO_POSITION_FOR_THE_GATES]
        if unlocated and self.s.unlocated_when_nobody_alike and self._nobody_alike_seen(candidates):
            # No position is no evidence against identity when nobody who looks like the target was seen: the person
            # beyond the depth's range (identity_lookalike_junction seed 15 ep 4: the target whole in the image at
            # 10.4-11.6 m) is judged by its look, as a new track must be (reid_probability, unverified height,
            # reid_confirm_frames). With a look-alike about, where they are is the only tell: still refused.
            for c in unlocated:
                self._score(c, time_s, (), own_gate, radius, continuing_id)
                c.alike_probability = self._alike_probability(c)
        if unchosen_s > self.s.track_keep_s:
            self._bind_explained(candidates, time_s)
        self._note_part_evidence(candidates, time_s)
        self.pending_looks = [p for p in self.pending_looks if time_s - p[1] <= self.s.second_look_confirm_s]
        merged = self._merged_alike(candidates, time_s)
        self._note_alike_boxes(candidates, time_s)
        self._note_second_look(candidates, time_s)
        eligible = [i for i, c in enumerate(candidates) if c.eligible]
        if any(c.why == 'wide enough for two people' and c.alike_probability >= self.s.keep_probability
               for c in candidates):
            # The target may be in the wide box with someone alike to it: whoever else is chosen, the frame says less.
            self.ambiguous = not eligible
        if not eligible:
            return -1
        ranked = sorted(eligible, key=lambda i: -candidates[i].log_odds)
        best = candidates[ranked[0]]
        self._note_alike(candidates, best, time_s)
        if not best.continuing and self._walks_against_the_target(best, time_s):
            # Not taken, but still a rival: it may be the target turned round (and another candidate as alike to it
            # stays ambiguous: identity_lighting seed 1 ep 1, the off-white shirt walking towards the robot at 13.0 s
            # kept the grey shirt standing in the bright light from being taken).
            best.why = 'walking against the target\'s last heading'
            return -1
        bar = self.s.keep_probability if best.continuing else self.s.reid_probability
        if best.probability < bar:
            if not self._holds_view_change(best, candidates, eligible, merged, time_s):
                return -1
            self.held = True
            best.why = 'its look changing, alone where the target is'
        hidden_alike = [c for c in candidates if c is not best and (self._overlapping_alike(best, c, time_s)
                                                                    or self._behind_nearer_alike(best, c))]
        if hidden_alike:
            # Two people one behind the other, one of them a look-alike: the boxes, the depth and the
            # tracker's ids cannot say which is which (identity_fresh_side_by_side: the look-alike
            # stepped in front of the target, took its track id and its place in the map track).
            # Nobody is chosen, nothing learned, the map track not moved, and the track id not trusted
            # afterwards: once apart, the target is re-identified against where it was heading.
            self.ambiguous = True
            self.pending_looks = []
            best.why = 'overlapping a look-alike'
            for c in hidden_alike + [best]:
                c.why = c.why or 'overlapping a look-alike'
                self.alike[c.track_id] = time_s     # either may be the target, until apart
            self.target_id = None
            return -1
        merged = [track_id for track_id, box in merged.items()
                  if best.box is not None and cover_fraction(best.box, box) >= self.s.merge_cover_fraction
                  and self._may_be_at(track_id, best, time_s)]
        if merged:
            # A look-alike seen a moment ago is no longer seen, and the best box covers where it was, with a
            # position it may have: one of the two is hidden behind the other in one box, and the tracker's id
            # may be either's (identity_twins_crossing seed 1 ep 5: the target's double crossing in front of
            # it, the target not detected, its id on the double's box 0.08 m from where the target was
            # expected, then followed). Nobody chosen, nothing learned, the id not trusted; the vanished one is
            # remembered in this box until it is seen again (or ``track_keep_s`` after its last sighting).
            self.ambiguous = True
            self.pending_looks = []
            best.why = 'a look-alike may be hidden in its box'
            self.alike[best.track_id] = time_s
            for track_id in merged:
                self.alike_boxes[track_id] = (best.box, self.alike_boxes[track_id][1])
            self.target_id = None
            self.merge_box, self.merge_s = best.box, time_s
            return -1
        if self._unresolved_after_merge(best, candidates, time_s):
            self.ambiguous = True
            self.pending_looks = []
            best.why = 'just out of a look-alike\'s box, not yet told apart'
            return -1
        rivals = [candidates[i] for i in ranked[1:]
                  if candidates[i].probability >= min(self.s.keep_probability, self.s.reid_probability)]
        if rivals and best.log_odds - rivals[0].log_odds < self.s.ambiguity_margin:
            self.ambiguous = True
            self.pending_looks = []
            best.why = rivals[0].why = 'ambiguous'
            self._remember_farther_as_other(best, rivals[0], time_s)
            return -1
        if (unchosen_s > self.s.track_keep_s and not best.continuing and self.s.narrow_gate_rivals
                and not self._in_a_narrow_gate(best, gates)
                and any(c is not best and c.eligible and self._in_a_narrow_gate(c, gates) for c in candidates)):
            # A wide gate alone does not make a unique match: another person who may be the target (eligible: inside a
            # gate, its height and torso the target's) is where the target is expected, closer than the best is
            # (identity_fresh_lookalike_ahead seed 20 ep 3: in LPP at 21.60 s the look-alike walking towards the
            # T-junction, inside only the LOP's 9 m gate, P 0.83-0.93; the target, a sliver at the image's left edge,
            # P 0.09-0.65, inside the LPP's 1.5 m gate; the look-alike taken at 21.68 s and followed).
            self.ambiguous = True
            self.pending_looks = []
            best.why = 'in a wide gate only, another candidate in a narrow one'
            return -1
        if (unchosen_s > self.s.track_keep_s and not best.continuing
                and not self._in_a_narrow_gate(best, gates) and self._as_alike_to_a_lookalike(best, time_s)):
            # Nothing but the look tells (not in a gate narrower than max_gate_radius_m), and a person seen apart from
            # the target on a certain frame looks as much like the candidate (identity_fresh_side_by_side, SSD,
            # seed 1 ep 0: the target lost at 9.4 s and too far for the detector; at 19.5 s the look-alike standing
            # in the corridor, the same shirt, 2 cm shorter, its trousers not yet a cue, taken at P 0.97 and
            # followed for 5 s).
            self.ambiguous = True
            self.pending_looks = []
            best.why = 'as alike to a person seen apart from the target'
            return -1
        if unchosen_s > self.s.track_keep_s:
            # After a loss a guess is harder to make than while tracking: the same track must be the one chosen,
            # unambiguous, on ``reid_confirm_frames`` consecutive frames (identity_fresh_side_by_side seed 2 ep 6:
            # 10 s after the loss, the look-alike stepping into the image beside the target, a 31 px sliver at
            # its border, taken at P 0.88 on its first frame; a frame later the two were ambiguous).
            frames = pending[1] + 1 if pending is not None and pending[0] == best.track_id else 1
            if frames < self.s.reid_confirm_frames:
                self.reid_pending = (best.track_id, frames)
                best.why = 'a re-identification not yet confirmed'
                return -1
        if not self.held:
            # A hold is vouched for by the track alone: the model must not learn the look it did not recognise.
            self._learn(best, candidates, time_s)
            self.last_matched_s = time_s
        self._remember_alike_beside(best, candidates, time_s)
        self._remember(best, time_s)
        self.target_apart = best.box is not None and not any(
            c is not best and c.box is not None and boxes_touch(best.box, c.box, self.s.overlap_margin_px)
            for c in candidates)
        return ranked[0]

    def _nobody_alike_seen(self, candidates):
        """No person but the target looked like it: none remembered (``alike`` within others_memory_s, ``lookalikes``
        within lookalike_memory_s) and none in this frame (alike_probability at least keep_probability)."""
        return not self.alike and not self.lookalikes and not any(
            c.alike_probability >= self.s.keep_probability for c in candidates if c.why != NO_POSITION_FOR_THE_GATES)

    def _holds_view_change(self, best, candidates, eligible, merged, time_s):
        """The target's continuing track, too unlike its model to keep, stays the target while its look changes and
        nobody else can be it. All of:
        - its look chose it within ``view_change_hold_s``, and since then its tracker id was on every frame and never
          refused there by its look (no gap: a track id back after one is the tracker's guess, never held);
        - located within the continuity reach of its map track's prediction (``continuing``);
        - what a turn does not change still typical (``VIEW_INDEPENDENT_CUES``: the shirt's colour, the height, the
          feet on the floor; z at most ``view_change_max_z``), and no cue at its cap (as unlike as is measured:
          another person's trousers, not another side of the target's);
        - apart from everyone (its box touching nobody's, now and when last chosen), the only eligible candidate,
          every other one located and refused by where it is or its height, no look-alike just vanished into a box.

        A person turning shows another side, and the model knows one: identity_lookalike_junction seed 15 ep 0, the
        target turning north at the first corner 4 m ahead, the renderer switching it from its back view to its side
        view at 14.56 s; from 14.72 s brightness z 1.4-4.6 and legs colour z 0.3-3.0 at once, position z 0.8-1.9 (the
        turn leaves the straight-on prediction), P 0.01-0.37 while whole in the image for 0.6 s, the look-alike 2.5 m
        behind outside the gate: refused until the wall hid it, and 13 of the 30 episodes never recovered. Not held:
        identity_lookalike_at_lop seed 16 eps 1 and 27 (the target hidden, its id back on the look-alike at the LOP:
        a gap); a false detection on part of the target's body under its id (identity_fresh_lookalike_ahead ep 0 at
        56.32 s: feet z 5.4, height z 3.2)."""
        s = self.s
        if (s.view_change_hold_s <= 0.0 or not best.continuing or self.last_matched_s is None
                or time_s - self.last_matched_s > s.view_change_hold_s or not self.target_unbroken
                or best.position_xy is None or best.box is None or not self.target_apart
                or 'torso_colour' not in best.z
                or any(best.z.get(cue, 0.0) > s.view_change_max_z for cue in VIEW_INDEPENDENT_CUES)
                or any(z >= self.stats.z_max for z in best.z.values())
                or len(eligible) != 1 or merged
                or (self.merge_s is not None and time_s - self.merge_s <= s.track_keep_s)):
            return False
        for c in candidates:
            if c is best:
                continue
            if c.box is not None and boxes_touch(best.box, c.box, s.overlap_margin_px):
                return False
            if c.position_xy is None or c.why not in ('outside the expected position', 'height',
                                                      'another person seen with the target'):
                return False
        return True

    def _score(self, c, time_s, gates, own_gate, radius, continuing_id):
        c.z, c.eligible, c.why, c.continuing, c.explained_by = {}, False, '', False, None
        c.log_odds, c.appearance_log_odds, c.probability = -math.inf, -math.inf, 0.0
        model, stats = self.model_for(c.descriptor)
        c.distances = model.distances(c.descriptor) if model.ready else {}
        if not c.reliable:
            c.why = 'depth of someone else'
            return
        if c.width_m > self.s.max_person_width_m:
            # Two people side by side in one box (the SSD's, identity_fresh_side_by_side seed 1 ep 0 at 7.68 and 7.80 s:
            # 0.86 and 0.87 m wide at the target's depth, the target's own box 0.42-0.63 m, the widest sprite 0.73 m):
            # its colours and its depth are of both, or of the gap between them. Not the target, nothing learned.
            c.why = 'wide enough for two people'
            return
        continuing = c.continuing = self._continues(c, continuing_id)
        if (self.s.drop_id_out_of_reach and not continuing and continuing_id is not None
                and c.track_id == continuing_id):
            # The target's id where the target cannot be: the tracker handed it to someone else, and the id says
            # nothing more about who it is on later frames (identity_lookalike_at_lop seed 15 ep 25: at 17.44 s the
            # target's id jumps 0.8 m onto the look-alike standing at the LOP, out of reach; at 17.60 s, the reach
            # grown, it was the continuing track again, taken at P 0.80 on 17.64 s).
            self.target_id = continuing_id = None
        if gates:
            if c.position_xy is None:
                if not continuing:
                    c.why = NO_POSITION_FOR_THE_GATES
                    return
            elif not any(math.dist(c.position_xy, g) <= r for g, r in gates):
                c.why = 'outside the expected position'
                return
        if c.position_xy is not None:
            c.explained_by = self._better_explained_by_other(c, time_s)
            if c.explained_by is not None:
                c.why = 'another person seen with the target'
                return
        distances = c.distances
        if 'height' in distances and distances['height'] > self.s.height_tolerance_m:
            c.why = 'height'
            return
        if c.descriptor.torso is None:
            c.why = 'no torso pixels of its own'
            return
        if not model.ready:
            c.why = 'no depth, and no model of the box-fraction descriptor'
            return
        z = {cue: stats.z(cue, d) for cue, d in distances.items()}
        if continuing:
            # Counted from the id's last frame as the target (INIT's sighting too), not its last sighting: a sighting
            # that was not chosen did not vouch for who wears the id (identity_lookalike_at_lop seed 16 ep 27: the
            # target hidden from 16.92 s, its id on the look-alike at the LOP at 17.24 s, back after the gap and
            # refused (its brown legs, P 0.05); at 17.28 s, its legs below the image and 0.04 s after that refused
            # sighting, no longer "back after a gap": P 0.80, taken on 4 frames. Ep 1: the id last chosen at 17.08 s,
            # seen at 17.20 s at P 0.01, on the look-alike at 17.36 s 0.16 s later: taken on 2 frames.)
            # A view-change hold does not count: the track alone vouched for it.
            last_s = self.last_chosen_s if self.last_matched_s is None else self.last_matched_s
        else:
            last_s = self._last_candidate_s.get(c.track_id, -math.inf)
        reacquired = time_s - last_s > self.s.reacquired_gap_s
        if not continuing or reacquired:
            # A new track must show what the model knows: a part it cannot show (legs below the
            # image, the head cut off, no depth for the height) counts as mildly unusual, not as a match.
            # So must the continuing track back after a gap: the tracker matched the id across frames it did not
            # see, by where it guessed the box would be, and cannot vouch for it (identity_lookalike_at_lop seed 15
            # ep 19: the target hidden at the corner for 0.4 s, its id then on the look-alike standing behind it at
            # the LOP, 0.67 m from the prediction, inside the reach; its legs not seen, no cue: P 0.84-0.95, taken
            # on 5 frames until its brown legs showed, z 8).
            for cue, known in (('legs_colour', model.legs is not None and model.mature('legs')),
                               ('height', self.model.height_m is not None)):
                if known and cue not in z:
                    if cue == 'legs_colour' and 'legs' in c.descriptor.hidden:
                        # In the image but hidden (too far, occluded): the torso alone does not
                        # re-identify (a grey shirt in bright light is as white as the target's).
                        c.why = 'legs in view but not seen: nothing to check them against'
                        return
                    # Not seen on this frame (legs below the image, no depth): mildly unusual, or what the
                    # same track showed the last time it showed it, if worse (identity_lighting seed 6 ep 3:
                    # the grey shirt standing in the bright light, its box on the image's bottom edge, its
                    # legs in view on one frame (z 5-6) and below the image on the next (unverified, z 2):
                    # P 0.02 and 0.87, taken on the latter 21.7 s after the loss).
                    z[cue] = max(self.s.unverified_cue_z, self._last_evidence(c.track_id, cue))
        if own_gate and c.position_xy is not None:
            # The gate is 3 sigma of the expected position.
            z['position'] = min(self.stats.z_max,
                                3.0 * math.dist(c.position_xy, self.expected_position(time_s)) / radius)
        c.z = z
        c.appearance_log_odds = self.combiner.log_odds(z)
        c.log_odds = c.appearance_log_odds + (self.s.continuity_bonus if continuing else 0.0)
        c.probability = probability(c.log_odds)
        c.eligible = True

    def _walks_against_the_target(self, c, time_s):
        """After a loss (unchosen longer than ``track_keep_s``) and within ``oncoming_refusal_s`` of the target's last
        sighting, ``c``'s tracker id moves against the target's last heading: its velocity fitted over its sightings
        (``fitted_velocity``) at least ``oncoming_speed_mps`` against the unit vector of the target's track velocity,
        itself at least that fast. To be the target it would have turned round unseen and come back: possible (the
        u_turn scenarios), but in the first seconds far less likely than a person coming the other way, and a gate,
        however narrow, cannot tell them apart: the target's own gate is where it was heading, which the other person
        walks through. fresh21_ident_oncoming_late seed 20: ep 0, the target walking north at 0.9 m/s out of view at
        8.3 s; at 11.84 s a look-alike (its shirt and trousers, 3 cm taller) steps into the image alone, walking south
        at 0.5 m/s, inside only the LOP's 6.9 m gate; torso z 0, height z 0.2, legs unseen (unverified): P 0.85 on
        three frames, re-identified at 11.96 s and followed to the end (2539 wrong-target frames). Ep 4, the two meet
        head-on in view at 9.8 s, the target's tracker id passes to the look-alike, which walks on south at 0.8 m/s
        through the target's own 2.6 m gate: re-identified at 10.44 s (2683 wrong-target frames)."""
        s = self.s
        if (s.oncoming_refusal_s <= 0.0 or self.target_track is None or self.last_seen_s is None
                or self.last_chosen_s is None or time_s - self.last_chosen_s <= s.track_keep_s
                or time_s - self.last_seen_s > s.oncoming_refusal_s):
            return False
        heading = self.target_track.velocity
        speed = float(np.linalg.norm(heading))
        seen = self.sightings.get(c.track_id, [])
        if speed < s.oncoming_speed_mps or len(seen) < MIN_MOTION_SIGHTINGS:
            return False
        velocity = fitted_velocity([t for t, _ in seen], [xy for _, xy in seen])
        if np.linalg.norm(velocity) > s.max_target_speed_mps:
            return False    # nobody walks this fast: the tracker moved the id onto someone else without a gap
        return float(velocity @ heading) / speed <= -s.oncoming_speed_mps

    def _depth_in_narrow_gates(self, c):
        """``c``'s least distance from the centre of a narrow gate it is in (radius at most ``max_gate_radius_m``), as a
        fraction of that gate's radius ([0, 1]; inf: in none, or not located)."""
        if c.position_xy is None:
            return math.inf
        return min((math.dist(c.position_xy, g) / r for g, r in self._gates
                    if r <= self.s.max_gate_radius_m and math.dist(c.position_xy, g) <= r), default=math.inf)

    def _in_a_narrow_gate(self, c, gates):
        """``c`` is located inside a gate of radius at most ``max_gate_radius_m``: where it is says something."""
        return c.position_xy is not None and any(r <= self.s.max_gate_radius_m and math.dist(c.position_xy, g) <= r
                                                 for g, r in gates)

    def _learn_lookalike(self, c, time_s):
        """``c``, a located person other than the target (a certain frame's), into its look-alike model if it looks
        like the target (``alike_probability`` at least ``keep_probability``)."""
        if (self.s.lookalike_memory_s <= 0.0 or c.position_xy is None or not c.reliable or c.descriptor is None
                or not c.descriptor.depth_placed or c.descriptor.torso is None
                or not c.alike_probability >= self.s.keep_probability):
            return
        entry = self.lookalikes.get(c.track_id)
        if entry is None:
            model = AppearanceModel(self.model.learning_rate, self.model.height_learning_rate, min_part_samples=1)
            model.learn([c.descriptor])
        else:
            model = entry[0]
            model.update(c.descriptor)
        self.lookalikes[c.track_id] = (model, time_s)

    def _as_alike_to_a_lookalike(self, c, time_s):
        """A remembered look-alike's model explains ``c`` within ``ambiguity_margin`` of the target's (the same cue
        statistics and combiner; a part it knows and ``c`` cannot show counts as unverified)."""
        for track_id in [k for k, (_, t) in self.lookalikes.items() if time_s - t > self.s.lookalike_memory_s]:
            del self.lookalikes[track_id]
        if not c.descriptor.depth_placed or math.isinf(c.appearance_log_odds):
            return False
        if self.model.legs is not None and self.model.mature('legs'):
            # Only while the target's model is its torso alone (legs never a cue: below the image up close, or too
            # few certain frames). With both parts learned, the look tells what it can: a look-alike whose legs
            # were never seen could not weigh them (identity_fresh_lookalike_ahead ep 0: the target, legs z 0,
            # held ambiguous for 4.7 s), and the target's exact double (identity_twins_crossing seed 1 ep 0: the
            # target refused at 30.24 s, never recovered) is left to position, as before.
            return False
        # On the evidence the target's own score had: the torso (and height, feet), not the legs. A look-alike's legs,
        # learned from a frame or two and scored with the target's statistics of a part that is no cue for it, made the
        # person unlike itself (identity_lighting seed 1 ep 1: the grey shirt, learned at 17.08 s as a look-alike and
        # back in view under a new tracker id at 35.32 s after the search's turn, legs colour z 2.4-4.8 against its own
        # model, its legs in the brightness residual too: log-odds -3.9 to -0.6 against the target's 2.3-3.1 with the
        # torso alone; taken at 35.44 s, P 0.96, and followed).
        seen = replace(c.descriptor, legs=None)
        for model, _ in self.lookalikes.values():
            z = {cue: self.stats.z(cue, d) for cue, d in model.distances(seen).items()}
            if model.torso is not None and 'torso_colour' not in z:
                z['torso_colour'] = self.s.unverified_cue_z
            if self.combiner.log_odds(z) > c.appearance_log_odds - self.s.ambiguity_margin:
                return True
        return False

    def _last_evidence(self, track_id, cue):
        return self.part_evidence.get(track_id, ({}, None))[0].get(cue, -math.inf)

    def _note_part_evidence(self, candidates, time_s):
        """Each candidate's measured part cues into ``part_evidence`` (a track unseen for ``others_memory_s``
        is forgotten: its id may be reused)."""
        for c in candidates:
            evidence = self.part_evidence.setdefault(c.track_id, ({}, time_s))[0]
            self.part_evidence[c.track_id] = (evidence, time_s)
            if not c.reliable or not c.distances:
                continue
            _, stats = self.model_for(c.descriptor)
            for cue in PART_EVIDENCE_CUES:
                if cue in c.distances:
                    evidence[cue] = stats.z(cue, c.distances[cue])
        for track_id in [k for k, (_, seen_s) in self.part_evidence.items()
                         if time_s - seen_s > self.s.others_memory_s]:
            del self.part_evidence[track_id]

    def _alike_probability(self, c):
        """P(target) from the appearance alone (no position, no continuity), NaN without a torso to compare."""
        model, stats = self.model_for(c.descriptor)
        if not model.ready or c.descriptor is None or c.descriptor.torso is None:
            return float('nan')
        distances = c.distances or model.distances(c.descriptor)
        z = {cue: stats.z(cue, d) for cue, d in distances.items() if cue != 'position'}
        return probability(self.combiner.log_odds(z))

    def _note_alike(self, candidates, best, time_s):
        """Remember which of the others look like the target (for ``occlusion_iou``)."""
        for track_id in [k for k, t in self.alike.items() if time_s - t > self.s.others_memory_s]:
            del self.alike[track_id]
        for c in candidates:
            if c is not best and c.alike_probability >= self.s.keep_probability:
                self.alike[c.track_id] = time_s

    def _note_alike_boxes(self, candidates, time_s):
        """Remember the boxes of people alike to the model (the target too) whose box touches another's: where
        one of them may be hidden in the other's box a frame later (for ``merge_cover_fraction``)."""
        for track_id in [k for k, (_, t) in self.alike_boxes.items() if time_s - t > self.s.track_keep_s]:
            del self.alike_boxes[track_id]
        alike = [c for c in candidates if c.box is not None and c.alike_probability >= self.s.keep_probability]
        for c in alike:
            if any(boxes_touch(c.box, o.box, self.s.overlap_margin_px) for o in alike if o is not c):
                self.alike_boxes[c.track_id] = (c.box, time_s)
        # A look-alike already remembered beside another and now going behind them is still detected for a few
        # frames, but its pixels are the other's and its depth the wall's behind: it no longer looks alike, and
        # its box is the one it will vanish into (identity_twins_crossing seed 6 eps 1 and 3: the double's box
        # last remembered 0.2 s before it vanished, 0.64 of it covered by the target's box, the double taken
        # as the target's continuing track). Such a box keeps being its box; not the target's own track id's (a
        # false detection on the target's body under its id, the target under a new one: nobody is behind).
        for c in candidates:
            if (c.box is not None and c.track_id in self.alike_boxes and c not in alike
                    and c.track_id != self.target_id
                    and self._too_hidden_to_tell(c, time_s)
                    and any(boxes_touch(c.box, o.box, self.s.overlap_margin_px) for o in alike)):
                self.alike_boxes[c.track_id] = (c.box, time_s)

    def _too_hidden_to_tell(self, c, time_s):
        """``c``'s sighting says nothing of who it is: no position, someone else's depth, no torso of its own, or
        located where the target cannot be (beyond the gate round where it is expected: a covered box's depth is
        the wall's behind it)."""
        if c.position_xy is None or not c.reliable or math.isnan(c.alike_probability):
            return True
        if self.target_track is None:
            return False
        radius = self.gate_radius(time_s)
        return radius is not None and math.dist(c.position_xy, self.expected_position(time_s)) > radius

    def _overlapping_alike(self, best, c, time_s):
        """``c``'s box overlaps the best's by ``occlusion_iou`` and ``c`` may be the target: it looks like it,
        or, too hidden to tell, it carries the target's track id or the id of someone who looked like it."""
        if best.box is None or c.box is None or iou(best.box, c.box) < self.s.occlusion_iou:
            return False
        if c.alike_probability >= self.s.keep_probability:
            return True
        if math.isnan(c.alike_probability) or c.position_xy is None:
            return c.track_id == self.target_id or c.track_id in self.alike
        return False

    def _behind_nearer_alike(self, best, c):
        """The best box lies ``behind_cover_fraction`` inside the box of ``c``, a look-alike nearer the camera: the best
        is passing behind it (or its box is drifting onto it), and what the box shows is mostly ``c``.

        The IoU of ``occlusion_iou`` misses this when the nearer person's box is much the larger
        (identity_twins_crossing seed 20 ep 3, SSD at 10 Hz, 5.68-5.72 s: the target 4.4 m away going behind its double
        at 3.3 m; the target's box, carried by the tracker, 0.75-0.91 inside the double's box at IoU 0.43-0.50, its
        own torso pixels down from 1200 to 305 and 98: chosen at P 0.99, and by the box the judge's double).
        Nearer: fewer metres per pixel (``width_m`` over the box's width, proportional to the depth: the camera's
        focal length cancels); a person in front of a farther look-alike whose box holds theirs is not refused."""
        if (self.s.behind_cover_fraction <= 0.0 or best.box is None or c.box is None
                or not c.alike_probability >= self.s.keep_probability
                or cover_fraction(c.box, best.box) < self.s.behind_cover_fraction):
            return False
        return metres_per_pixel(c) < metres_per_pixel(best)

    def _merged_alike(self, candidates, time_s):
        """Track id -> last box of the people alike to the model seen beside another within ``track_keep_s`` and
        not in this frame: a person who may be hidden in a box that covers where they were."""
        here = {c.track_id for c in candidates}
        return {track_id: box for track_id, (box, seen_s) in self.alike_boxes.items()
                if track_id not in here and time_s - seen_s <= self.s.track_keep_s}

    def _may_be_at(self, track_id, c, time_s):
        """``c``'s position is in the gate of ``track_id``'s map track (true without either)."""
        other = self.others.get(track_id)
        if c.position_xy is None or other is None:
            return True
        other_radius = self.s.gate_radius_m + self.s.max_target_speed_mps * max(0.0, time_s - other.time_s)
        return math.dist(c.position_xy, other.predict(time_s, self.s.prediction_horizon_s)) <= other_radius

    def _unresolved_after_merge(self, best, candidates, time_s):
        """Within ``track_keep_s`` of a frame where a look-alike may have been hidden in the best box, the two
        come out of it under ids that may be swapped, and the map tracks of people seen with the target are
        no help (a track id reused on another person, a velocity not yet learned: identity_twins_crossing seed 1
        ep 5, the target taken for the southbound twin and the twin chosen). The best is taken only when it is
        located and every other candidate who may be the hidden one is located ``continuity_radius_m``
        farther from where the target is expected; one who may be it: alike to the model, or too hidden to
        tell (no position, no torso) with a box touching the box they were in."""
        if self.merge_s is None or time_s - self.merge_s > self.s.track_keep_s:
            return False
        if best.position_xy is None or self.target_track is None:
            return True
        expected = self.expected_position(time_s)
        reach = math.dist(best.position_xy, expected) + self.s.continuity_radius_m
        for c in candidates:
            if c is best:
                continue
            if self._too_hidden_to_tell(c, time_s):
                # Too hidden to tell, or located where the target cannot be (a covered box's depth is the
                # wall's behind it): whoever it is came out of that box, if it touches it.
                if c.box is not None and boxes_touch(c.box, self.merge_box, self.s.overlap_margin_px):
                    return True
            elif c.alike_probability >= self.s.keep_probability and math.dist(c.position_xy, expected) < reach:
                # The one farther from where the target is expected is followed as a person seen with it:
                # if it is the one chosen next, it is that.
                self._remember_farther_as_other(best, c, time_s)
                return True
        return False

    def _remember_alike_beside(self, best, candidates, time_s):
        """A look-alike seen apart from the chosen target (located, boxes not overlapping by
        ``occlusion_iou``) is a person seen with it: a frame later, when the target is missed or the
        tracker swapped their ids, its sighting is better explained by it (identity_fresh_side_by_side
        seed 3 ep 9: the look-alike beside the target, P 0.78-0.83, taken at P 0.80 as a new track the one
        frame the detector missed the target, 0.5 m from where the target was expected)."""
        if best.position_xy is None or best.box is None:
            return
        for c in candidates:
            if (c is best or c.position_xy is None or not c.reliable or c.box is None
                    or not c.alike_probability >= self.s.keep_probability
                    or iou(best.box, c.box) >= self.s.occlusion_iou):
                continue
            self._remember_other(c, time_s)

    def _remember_farther_as_other(self, a, b, time_s):
        """Two people alike to the model: the one farther from where the target is expected is remembered as
        a person seen with the target (its later sightings are better explained by it), and its track id,
        if it was the target's, is no longer the target's continuing track: the tracker hands ids over
        between people walking side by side.

        Where the target is expected: inside a narrow gate (radius at most ``max_gate_radius_m``: the own gate round
        its map track, the controller's LPP) when only one of the two is, else near the map track's prediction. The
        gate first: a map track unseen for long is where the target was, not where it is (identity_lookalike_junction
        seed 15 ep 15, session 19: the target 6.4 s unseen, its track's prediction (13.6, 2.2) 1.0 m from the
        look-alike walking north behind it and 7.2 m from the target at (13.7, 9.3), which was 0.6 m from the LPP;
        the target remembered as the other, refused as "another person seen with the target", and the look-alike
        re-identified at 21.36 s and followed for 65 s)."""
        if self.target_track is None or a.position_xy is None or b.position_xy is None:
            return
        in_narrow = [c for c in (a, b) if self._in_a_narrow_gate(c, self._gates)]
        if len(in_narrow) == 1:
            farther = b if in_narrow[0] is a else a
        elif in_narrow and self.s.narrow_gate_rivals:
            # Both inside a narrow gate: the one farther inside it, as a fraction of its radius, is the other
            # (identity_fresh_lookalike_ahead seed 20 ep 3: in LPP at 21.88 s the target at 0.71 of the LPP's 1.5 m
            # gate, the look-alike at 0.99 of it; by the map track's prediction, 9.5 s stale at the LOP 5-6 m south,
            # the target was the farther, remembered as the other, and the look-alike re-identified at 22.00 s).
            farther = max((a, b), key=self._depth_in_narrow_gates)
        else:
            expected = self.expected_position(time_s)
            farther = max((a, b), key=lambda c: math.dist(c.position_xy, expected))
        # A guess (either may be the target): not followed once the target is no longer chosen.
        self._remember_other(farther, time_s, followed=False)
        if farther.track_id == self.target_id:
            self.target_id = None

    def _continues(self, c, continuing_id):
        """The candidate is the target's continuing track: the tracker's id, and where the target can be:
        with a map position, within ``continuity_radius_m`` (plus walking since the last sighting) of the
        map track's prediction; without one, a box that overlaps the target's last one. The tracker hands a
        missed target's id to a box nearby: a person behind it, a false detection inside it, a look-alike
        stepping into the image 0.6 m away (identity_fresh_side_by_side seed 2 ep 4: taken at P 0.76 with
        the bonus, then followed for 105 s)."""
        if continuing_id is None or c.track_id != continuing_id:
            return False
        if c.position_xy is not None:
            if self.target_track is None or self.last_seen_s is None:
                return True
            time_s = self._time_s
            reach = self.s.continuity_radius_m + self.s.max_target_speed_mps * max(0.0, time_s - self.last_seen_s)
            return math.dist(c.position_xy, self.expected_position(time_s)) <= reach
        if self.last_box is None or c.box is None:
            return True
        return iou(c.box, self.last_box) >= self.s.continuity_box_iou

    def _better_explained_by_other(self, c, time_s):
        """The tracker id of a person seen with the target, inside whose gate the candidate is, nearer (in metres) to
        where they are expected than to where the target is, and the frame's located candidate nearest to where they
        are expected; or None.

        In metres, not in gate units: a person unseen for a while has a gate grown round where they were, and in its
        units everything near looks close to them (identity_lookalike_junction seed 15 eps 2 and 20: the look-alike
        standing beside the target at INIT and not seen since, its gate 4.7 m at 3.08 s; the target starting to walk,
        0.08 m from where it was expected and 0.51 m from the look-alike, was 0.108 of the look-alike's gate against
        0.10 of its own and refused from 3.08 s, lost; ep 2 then re-identified the look-alike at 4.32 s and followed
        it for 98 s). One person is one candidate: a person seen with the target explains only the candidate nearest
        to them (identity_fresh_side_by_side seed 2 ep 6 at 19.04 s: the target back in view 11.4 s after the loss,
        5.1 m from its own stale prediction and 0.62 m from the look-alike's, who was in the frame 0.09 m from it)."""
        if self.target_track is None:
            return None
        to_target = math.dist(c.position_xy, self.expected_position(time_s))
        for track_id, other in self.others.items():
            other_radius = self.s.gate_radius_m + self.s.max_target_speed_mps * max(0.0, time_s - other.time_s)
            expected = other.predict(time_s, self.s.prediction_horizon_s)
            to_other = math.dist(c.position_xy, expected)
            if not (to_other < other_radius and to_other < to_target):
                continue
            if any(o is not c and o.position_xy is not None and math.dist(o.position_xy, expected) < to_other
                   for o in self._frame):
                continue
            return track_id
        return None

    def _bind_explained(self, candidates, time_s):
        """After a loss, a new tracker id first seen better explained by a followed person seen with the target
        (``_better_explained_by_other``) takes over that person's map track: while the tracker keeps the id it is
        that person, and their track follows its sightings (``_follow_others``). Decided on each frame anew, the
        comparison of the two gates flips as both grow with the time unseen and the person walks on where the
        target may be (identity_lookalike_junction seed 15 ep 1: the look-alike, id 0, out of view round the first
        corner from 16.6 s, back under id 13 at 18.68 s, 0.76 m from where its track predicted it, 1.9 m from the
        target's; "another person seen with the target" until 19.16 s, then, walking north as the target had, nearer
        the target's growing gate: re-identified at 19.40 s and followed for 53 s). The first sighting is where the
        evidence is best: the gap since either was seen is shortest. Only a located, reliable candidate alone in the
        frame explained by that person, who is not in the frame under their own id."""
        if not self.s.keep_explained_tracks:
            return
        by_other = {}
        for c in candidates:
            if c.explained_by is not None:
                by_other.setdefault(c.explained_by, []).append(c)
        ids = {c.track_id for c in candidates}
        for other_id, explained in by_other.items():
            track = self.others.get(other_id)
            if len(explained) != 1 or other_id in ids or track is None or not track.followed:
                continue
            c = explained[0]
            if (c.track_id in self.others or c.track_id == self.target_id or not c.reliable or c.box is None
                    or any(o is not c and o.box is not None and iou(c.box, o.box) >= self.s.occlusion_iou
                           for o in candidates)):
                continue
            # Started afresh where the new id is (no velocity from the gap), as the target's track is after a loss.
            del self.others[other_id]
            self.others[c.track_id] = MapTrack(np.asarray(c.position_xy, float), np.zeros(2), time_s, followed=True)

    # -- learning --------------------------------------------------------------------------
    def _certain(self, best, candidates, without=None):
        # The model alone (not the track's continuity) must be sure: a wrong track kept by its
        # continuity must not teach the model its look. ``without``: sure on the other cues alone
        # (one cue, or a tuple of them).
        if without is None:
            appearance_log_odds = best.appearance_log_odds
        else:
            left_out = (without,) if isinstance(without, str) else tuple(without)
            appearance_log_odds = self.combiner.log_odds({k: v for k, v in best.z.items() if k not in left_out})
        if (probability(appearance_log_odds) < self.s.update_probability or best.box is None
                or best.position_xy is None):
            return False
        if best.descriptor.torso is None:
            return False
        for c in candidates:
            if c is best or c.box is None:
                continue
            if boxes_touch(best.box, c.box, self.s.overlap_margin_px):
                return False
            if c.eligible and best.log_odds - c.log_odds < 2.0 * self.s.ambiguity_margin:
                return False
        return True

    def _learn(self, best, candidates, time_s):
        if not self._certain(best, candidates):
            # One cue may look unusual while the others are sure (the legs mid-stride, a shirt in a
            # shadow): its spread is learned from such frames too. Learned only from frames where it
            # looked typical, a cue's spread would stay as narrow as those frames and reject the
            # target at every step of its gait (the once-a-second losses in plain view).
            spread = {cue: d for cue, d in best.distances.items()
                      if best.z.get(cue, 0.0) > 0.0 and self._certain(best, candidates, without=cue)}
            if spread:
                self.stats.update(spread)
            return
        negatives = [c for c in candidates if c is not best and c.box is not None
                     and not boxes_touch(best.box, c.box, self.s.overlap_margin_px)]
        negative_zs = []
        for c in negatives:
            stats = self.model_for(c.descriptor)[1]
            z = c.z or {cue: stats.z(cue, d) for cue, d in c.distances.items()}
            if c.position_xy is not None and self.target_track is not None and 'position' not in z:
                radius = self.gate_radius(time_s)
                z['position'] = min(self.stats.z_max, 3.0 * math.dist(c.position_xy,
                                                                      self.expected_position(time_s)) / radius)
            negative_zs.append(z)
            if c.position_xy is not None and c.reliable:
                self._remember_other(c, time_s)
                if not any(boxes_touch(c.box, o.box, self.s.overlap_margin_px)
                           for o in candidates if o is not c and o.box is not None):
                    self._learn_lookalike(c, time_s)
        if negative_zs:
            self.combiner.update(best.z, negative_zs)
        self.stats.update(best.distances)
        if best.descriptor.depth_placed:
            self._confirm_second_look(best, time_s)
        self._update_model(self.model, self.stats, best.descriptor)
        if best.describe_by_box is not None:
            # The same frame described by box fractions, into the box model (used without depth).
            by_box = best.describe_by_box()
            if by_box is not None and by_box.torso is not None:
                if self.box_model.ready:
                    self.box_stats.update(self.box_model.distances(by_box))
                self._update_model(self.box_model, self.box_stats, by_box)

    def _note_second_look(self, candidates, time_s):
        """The target's continuing track showing one body part unusual (its colour at least
        ``second_look_z``) while every other cue is sure and nobody is near: that part is perhaps in its other
        look (the legs apart mid-stride, side-on at a turn: the sprites' pale inner leg moves the legs colour
        z 3 and the brightness residual z 3.3 at once, so the target was refused once a step and at every
        turn). Kept pending; learned as the part's second look only if the same track shows the first look
        again, certain, within ``second_look_confirm_s`` (``_confirm_second_look``): a person who took the
        target's track id (a look-alike in other trousers) never does."""
        now = [c for c in candidates if c.continuing and c.eligible]
        if not now:
            return
        c = now[0]
        model = self.model_for(c.descriptor)[0]
        if model is not self.model:
            return
        for part in ('legs',):
            mine = getattr(c.descriptor, part)
            if mine is None or not model.mature(part):
                continue
            near_second = model.second[part] is not None and model.look(part, mine) is model.second[part]
            unusual = c.z.get(part + '_colour', 0.0) >= self.s.second_look_z
            if not (near_second or unusual):
                continue
            if self._certain(c, candidates, without=(part + '_colour', 'brightness', 'gain')):
                self.pending_looks.append((c.track_id, time_s, part, mine))

    def _confirm_second_look(self, best, time_s):
        """A certain frame of the target in its first look: the pending frames of the same track within
        ``second_look_confirm_s`` go into their part's second look; the others are dropped."""
        for track_id, seen_s, part, mine in self.pending_looks:
            if track_id == best.track_id and time_s - seen_s <= self.s.second_look_confirm_s:
                self.model.learn_second_look(part, mine)
        self.pending_looks = []

    @staticmethod
    def _update_model(model, stats, descriptor):
        """A certain frame into a model; a part it makes mature brings its frames' spread into the
        statistics of the cues it joins (its colour, and the light gain and brightness residual,
        which are then computed over it too)."""
        for part in model.update(descriptor):
            frames = model.formed_from(part)
            stats.widen([model.distances(d) for d in frames], (part + '_colour', 'gain', 'brightness'))

    def _remember(self, c, time_s):
        self.target_id = c.track_id
        self.last_box = c.box
        self.last_chosen_s = time_s
        self.others.pop(c.track_id, None)
        if c.position_xy is not None:
            s = self.s
            if (self.target_track is None or self.last_seen_s is None
                    or time_s - self.last_seen_s > s.track_keep_s):
                # A new sighting after a loss starts the track afresh (no velocity from the gap).
                self.target_track = MapTrack(np.asarray(c.position_xy, float), np.zeros(2), time_s)
            else:
                self.target_track.correct(c.position_xy, time_s, s.track_alpha, s.track_beta,
                                          s.max_target_speed_mps)
            self.last_seen_s = time_s

    def _follow_others(self, candidates, time_s):
        """People seen with the target stay remembered while they are seen after the target is lost: a located
        sighting of a remembered track id where its map track can be (``continuity_radius_m`` plus walking since)
        and apart from everyone else's box (IoU below ``occlusion_iou``) moves its track (while the target is chosen,
        within ``track_keep_s``, its frames do). Without this they were forgotten ``others_memory_s`` after the last
        frame the target was chosen on, though still in view
        (identity_lighting seed 1 ep 1: the grey shirt standing at the same spot in the bright light, remembered
        beside the target until 17.40 s, then the target lost in the dark stretch; from 20.4 s a stranger again,
        taken for the target at 22.24 s and followed for the rest of the episode, 1990 wrong frames). Not the one
        of two look-alikes remembered as the other by a guess (``_remember_farther_as_other``): it may be the target."""
        for track_id in [k for k, (_, last_s) in self.track_times.items() if time_s - last_s > self.s.others_memory_s]:
            del self.track_times[track_id]
        for c in candidates:
            first_s, last_s = self.track_times.get(c.track_id, (time_s, time_s))
            # A stint starts afresh after ``track_keep_s`` unseen.
            self.track_times[c.track_id] = (first_s if time_s - last_s <= self.s.track_keep_s else time_s, time_s)
        self._note_sightings(candidates, time_s)
        if not self.s.follow_others_after_loss:
            return
        if self.last_chosen_s is not None and time_s - self.last_chosen_s <= self.s.track_keep_s:
            # While the target is chosen, its frames keep them (``_remember_other``); in the moments after its last one,
            # only a sighting that moves as they do does (``_moves_like_other``).
            if self.last_chosen_s != self._time_s:
                self._follow_others_by_motion(candidates, time_s)
            return

        def apart(c):
            # One box over another: whose position it is cannot be told.
            return c.position_xy is not None and c.reliable and not (
                c.box is not None and any(o is not c and o.box is not None and iou(c.box, o.box) >= self.s.occlusion_iou
                                          for o in candidates))

        def within_reach(c, track):
            reach = self.s.continuity_radius_m + self.s.max_target_speed_mps * max(0.0, time_s - track.time_s)
            return math.dist(c.position_xy, track.predict(time_s, self.s.prediction_horizon_s)) <= reach

        moved = set()
        for c in candidates:
            track = self.others.get(c.track_id)
            # Somebody else under that id now (swapped or reused) is not this person.
            if track is None or not track.followed or not apart(c) or not within_reach(c, track):
                continue
            track.correct(c.position_xy, time_s, self.s.track_alpha, self.s.track_beta, self.s.max_target_speed_mps)
            moved.add(c.track_id)
        # The tracker gives a person a new id now and then (a false detection on them took theirs: the grey shirt,
        # id 6 -> 11 at 24.88 s, standing where it stood): a new id (seen for ``track_keep_s`` at most), the only person
        # located where a followed person unseen under their own id for less than that can be, continues their track.
        ids = {c.track_id for c in candidates}
        for track_id, track in list(self.others.items()):
            if (not track.followed or track_id in moved or track_id in ids
                    or time_s - track.time_s > self.s.track_keep_s):
                continue
            there = [c for c in candidates if c.position_xy is not None and within_reach(c, track)]
            if (len(there) == 1 and there[0].track_id not in self.others and there[0].track_id != self.target_id
                    and time_s - self.track_times[there[0].track_id][0] <= self.s.track_keep_s
                    and apart(there[0])):
                track.correct(there[0].position_xy, time_s, self.s.track_alpha, self.s.track_beta,
                              self.s.max_target_speed_mps)
                del self.others[track_id]
                self.others[there[0].track_id] = track

    def _note_sightings(self, candidates, time_s):
        """Each located, reliable candidate's position into its tracker id's ``sightings`` (restarted after a gap longer
        than ``reacquired_gap_s``, kept ``motion_window_s``); the ids not in this frame are forgotten after the gap."""
        here = set()
        for c in candidates:
            if c.position_xy is None or not c.reliable:
                continue
            here.add(c.track_id)
            seen = self.sightings.get(c.track_id, [])
            if seen and time_s - seen[-1][0] > self.s.reacquired_gap_s:
                seen = []
            seen.append((time_s, np.asarray(c.position_xy, float)))
            self.sightings[c.track_id] = [(t, xy) for t, xy in seen if time_s - t <= self.s.motion_window_s]
        for track_id in [k for k, seen in self.sightings.items()
                         if k not in here and time_s - seen[-1][0] > self.s.reacquired_gap_s]:
            del self.sightings[track_id]

    def _moves_like_other(self, c, other):
        """``c``'s tracker id has moved, over its sightings since its last gap (at least ``MIN_MOTION_SIGHTINGS`` within
        ``motion_window_s``), as ``other`` (the MapTrack of a person seen with the target) moves: its velocity a
        walker's and ``motion_margin_mps`` nearer theirs than the target's. Two people alike come out of one box under
        tracker ids that may be swapped, and how each moves since says who is who. identity_fresh_oncoming_twin seed 20
        ep 21: the twin's id back at 7.52 s after vanishing behind the target, moving south at 0.6-0.8 m/s (the twin's
        track 0.7-1.2 m/s south, the target's 1.1 m/s east): it is the twin. identity_twins_crossing seed 1 ep 5: the
        target out of the double's box at 6.04 s under the double's id, moving east as the target did (the double
        north): not the double."""
        seen = self.sightings.get(c.track_id, [])
        if self.target_track is None or len(seen) < MIN_MOTION_SIGHTINGS:
            return False
        velocity = fitted_velocity([t for t, _ in seen], [xy for _, xy in seen])
        if np.linalg.norm(velocity) > self.s.max_target_speed_mps:
            return False    # nobody walks this fast: the tracker moved the id onto someone else without a gap
        return (np.linalg.norm(velocity - self.target_track.velocity)
                >= np.linalg.norm(velocity - other.velocity) + self.s.motion_margin_mps)

    def _follow_others_by_motion(self, candidates, time_s):
        """In the moments after the target's last choice (``track_keep_s``), a followed person seen with the target
        keeps moving with the sightings of their tracker id that move as they do (``_moves_like_other``), where their
        track can be and apart from everyone's box. Without it their track stood where the target's last frame left it,
        and the target's, extrapolated straight on past the corner the target turned, came nearer them than their own:
        identity_fresh_oncoming_twin seed 20 ep 21, the twin's track left at (6.29, 0.36) at 7.20 s, the target's last
        choice at 7.32 s; at 7.76 s the twin at (6.29, -0.24), 0.22 m from its stale track's prediction and 0.21 m from
        the target's (east at 1.1 m/s), no longer "another person seen with the target": taken on that one frame at P
        0.94 (the target, turned north, P 0.02) and followed for the rest of the episode (2756 wrong-target frames; ep 0
        the same at 7.64 s)."""
        if not self.s.follow_others_by_motion:
            return
        for c in candidates:
            track = self.others.get(c.track_id)
            if (track is None or not track.followed or track.time_s >= time_s or c.position_xy is None or not c.reliable
                    or any(o is not c and o.box is not None and c.box is not None
                           and iou(c.box, o.box) >= self.s.occlusion_iou for o in candidates)):
                continue
            reach = self.s.continuity_radius_m + self.s.max_target_speed_mps * max(0.0, time_s - track.time_s)
            if (math.dist(c.position_xy, track.predict(time_s, self.s.prediction_horizon_s)) <= reach
                    and self._moves_like_other(c, track)):
                track.correct(c.position_xy, time_s, self.s.track_alpha, self.s.track_beta, self.s.max_target_speed_mps)

    def _forget_others(self, time_s):
        for track_id in [k for k, o in self.others.items() if time_s - o.time_s > self.s.others_memory_s]:
            del self.others[track_id]

    def _remember_other(self, c, time_s, followed=True):
        """``c``'s sighting into its map track; a track id seen farther from its track's prediction than
        ``continuity_radius_m`` plus walking since is somebody else's now (the tracker reuses and swaps ids:
        identity_twins_crossing seed 1 ep 5, the double's id on the twin 0.6 m away, its track then moving
        with the twin at 1.5 m/s as the target does) and starts afresh."""
        track = self.others.get(c.track_id)
        if track is not None:
            reach = self.s.continuity_radius_m + self.s.max_target_speed_mps * max(0.0, time_s - track.time_s)
            if math.dist(c.position_xy, track.predict(time_s, self.s.prediction_horizon_s)) > reach:
                track = None
        if track is None or time_s - track.time_s > self.s.others_memory_s:
            self.others[c.track_id] = MapTrack(np.asarray(c.position_xy, float), np.zeros(2), time_s, followed)
        else:
            track.correct(c.position_xy, time_s, self.s.track_alpha, self.s.track_beta, self.s.max_target_speed_mps)
            track.followed = followed


def fitted_velocity(times_s, xys):
    """The least-squares velocity (m/s, 2-vector) of positions ``xys`` at ``times_s`` (at least two distinct times)."""
    t = np.asarray(times_s, float)
    xy = np.asarray(xys, float)
    dt = t - t.mean()
    return (dt[:, None] * (xy - xy.mean(axis=0))).sum(axis=0) / float((dt * dt).sum())


def cover_fraction(outer, inner):
    """The share of inclusive pixel box ``inner``'s area inside box ``outer``."""
    width = min(outer[2], inner[2]) - max(outer[0], inner[0]) + 1
    height = min(outer[3], inner[3]) - max(outer[1], inner[1]) + 1
    if width <= 0 or height <= 0:
        return 0.0
    return width * height / float((inner[2] - inner[0] + 1) * (inner[3] - inner[1] + 1))


def metres_per_pixel(c):
    """``c``'s box width at its depth over its width in pixels: its depth over the focal length (NaN without depth,
    and every comparison with NaN is false)."""
    if c.box is None:
        return float('nan')
    return c.width_m / float(c.box[2] - c.box[0] + 1)


def boxes_touch(a, b, margin_px=0):
    """True when two inclusive pixel boxes overlap or come within ``margin_px`` of each other."""
    return not (a[2] + margin_px < b[0] or b[2] + margin_px < a[0]
                or a[3] + margin_px < b[1] or b[3] + margin_px < a[1])
