"""The people sprite library: photo-real walking people cut out of Debian's vtest.avi.

``tools/build_sprites.py`` (run by ``make setup``) writes the library into a
git-ignored folder (``data/sprites/``): per person and view (``back``, ``front``,
``left``, ``right``: which way the person walks relative to the camera) one gait
cycle of BGRA PNG frames, each with the rows of the head top, neck, hip and feet
and the column of the body axis, listed in ``manifest.json`` with each file's
sha256 and the manifest's own checksum.

``SpriteLibrary.load(folder)`` checks all of it and raises SpriteLibraryError,
naming ``make setup``, when anything is missing or does not match: the simulator
never falls back to something else silently.

``recolour`` gives a frame the scenario's shirt and trouser colours: hue and
saturation from the scenario, value from the scenario's colour modulated by the
sprite's own luminance around its mean (texture and shading kept); a garment
clipped black in the video borrows a lighter person's cloth texture
(``SpriteLibrary.borrowed_texture``).
"""
import hashlib
import json
import math
import os
from dataclasses import dataclass, field
from typing import Dict, Tuple

import cv2
import numpy as np

from follower_nav.geometry import wrap_angle

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
DEFAULT_DIR = os.path.join(ROOT, 'data', 'sprites')
MANIFEST = 'manifest.json'
FORMAT_VERSION = 1
# The version of what tools/build_sprites.py produces (its steps and constants, not only the file
# format). A library of another version is refused like a corrupt one, so `make setup` (which
# rebuilds whenever `SpriteLibrary.load` refuses) rebuilds it and a changed builder never leaves an
# existing data/sprites stale while its checksums still hold. Bump it with every change to the
# builder's output. Version 1 manifests carry no 'builder_version' (they predate the field), so
# the libraries built so far keep their manifest checksum (and `NOT_DRAWN` its key).
BUILDER_VERSION = 1
SETUP_HINT = 'run `make setup` to build it from vtest.avi (Debian package opencv-doc)'

HIP_FROM_TOP = 0.52               # the hip (top of the trousers) as a fraction of the height from the head top
VIEWS = ('back', 'front', 'left', 'right')
# Walking direction relative to the line of sight from the camera to the person (rad, left positive).
VIEW_ANGLES = {'back': 0.0, 'left': 0.5 * math.pi, 'front': math.pi, 'right': -0.5 * math.pi}
MIRRORED = {'left': 'right', 'right': 'left'}
OPAQUE = 0.5                      # alpha at or above this is the person's surface (depth, boxes)


# Library people the simulator does not draw, per library (its manifest checksum; the build is
# deterministic): the SSD finds them in too few renders even in the video's own clothes, so a
# missed detection of them says nothing about the stack. Measured with
# `bench/bench_sim_detection.py --per-person` (each person alone 2-6 m ahead, four walking
# directions, gait phases): the share of frames with a detection, in the video's own clothes;
# below 70 % a person is not drawn (the others: 75-100 %).
# A library built otherwise (another checksum) draws everyone, and test_sim_sprites fails until
# its selection is measured and entered here.
NOT_DRAWN = {
    '96ddb0ba7dfdcd4465ac50cc53bbf4daea93a19c37b8f675de97f9dc8acdb206': {
        'p01': 'found in 67 % of own-clothes renders (41 % recoloured)',
        'p09': 'found in 14 % of own-clothes renders (7 % recoloured; a white hood, side view only)',
    },
}


class SpriteLibraryError(RuntimeError):
    """The sprite library is missing or corrupt; the message says how to rebuild it."""


@dataclass(frozen=True, eq=False)
class SpriteFrame:
    """One picture of a person: colour, alpha and where the body parts are (rows, px)."""
    bgr: np.ndarray                  # h x w x 3 uint8
    alpha: np.ndarray                # h x w float32 in [0, 1]
    top: int                         # first row of the head
    neck: int                        # first row of the torso
    hip: int                         # first row of the legs
    bottom: int                      # last row of the feet
    axis_u: float                    # column of the body axis
    opaque_px: int                   # pixels with alpha >= OPAQUE

    @property
    def body_height_px(self):
        return self.bottom - self.top + 1

    def mirrored(self):
        return SpriteFrame(np.ascontiguousarray(self.bgr[:, ::-1]), np.ascontiguousarray(self.alpha[:, ::-1]),
                           self.top, self.neck, self.hip, self.bottom, self.bgr.shape[1] - 1 - self.axis_u,
                           self.opaque_px)


@dataclass
class SpritePerson:
    """One person of the library: a gait cycle per view and its standing frame."""
    person_id: str
    cycles: Dict[str, Tuple[SpriteFrame, ...]]
    standing: Dict[str, int]
    _mirrors: dict = field(default_factory=dict, repr=False)

    def views(self):
        return sorted(self.cycles)

    def view_for(self, relative_heading_rad):
        """The view to draw a person walking at this angle to the line of sight (0: away, pi/2: to the left).

        The nearest of back, left, front, right; a missing side view is the other
        side mirrored; a missing back or front view is the other one (the gait along
        the line of sight looks alike), and only then a side; a missing side view
        with no other side is the back (else the front) view."""
        def gap(view):
            d = relative_heading_rad - VIEW_ANGLES[view]
            return abs(wrap_angle(d))
        wanted = min(VIEWS, key=gap)
        have = set(self.cycles) | {MIRRORED[v] for v in self.cycles if v in MIRRORED}
        if wanted in have:
            return wanted
        along, across = ('back', 'front'), ('left', 'right')
        order = ([v for v in along if v != wanted] + sorted(across, key=gap) if wanted in along
                 else list(along))
        return next(v for v in order if v in have)

    def cycle(self, view):
        """The frames of a view; a missing side view is the other side mirrored."""
        if view in self.cycles:
            return self.cycles[view], self.standing[view]
        if view not in self._mirrors:
            source = MIRRORED[view]
            self._mirrors[view] = tuple(f.mirrored() for f in self.cycles[source])
        return self._mirrors[view], self.standing[MIRRORED[view]]

    def frame_index(self, view, walked_m, moving, stride_m):
        """Index into the view's cycle: the gait phase from the distance walked, or the standing frame."""
        frames, standing = self.cycle(view)
        if not moving:
            return standing
        phase = (walked_m / stride_m) % 1.0
        return min(int(phase * len(frames)), len(frames) - 1)


def manifest_checksum(manifest):
    """sha256 of the manifest's canonical JSON without its 'checksum' field."""
    body = {k: v for k, v in manifest.items() if k != 'checksum'}
    return hashlib.sha256(json.dumps(body, sort_keys=True, separators=(',', ':')).encode()).hexdigest()


def decode_frame(data, meta):
    """A SpriteFrame from PNG bytes (BGRA) and its manifest entry."""
    image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED)
    if image is None or image.ndim != 3 or image.shape[2] != 4:
        raise ValueError('not a BGRA PNG')
    alpha = image[:, :, 3].astype(np.float32) / 255.0
    return SpriteFrame(np.ascontiguousarray(image[:, :, :3]), alpha, int(meta['top']), int(meta['neck']),
                       int(meta['hip']), int(meta['bottom']), float(meta['axis_u']),
                       int(np.count_nonzero(alpha >= OPAQUE)))


class SpriteLibrary:
    """The people of a built library, checked against its manifest."""

    def __init__(self, people, folder=None, source=None, checksum=None):
        if not people:
            raise SpriteLibraryError('sprite library %s holds no people; %s' % (folder, SETUP_HINT))
        self.all_people = list(people)
        self.checksum = checksum
        self.selection_measured = checksum in NOT_DRAWN
        not_drawn = NOT_DRAWN.get(checksum, {})
        self.people = [p for p in self.all_people if p.person_id not in not_drawn]   # what scenarios show
        self.folder = folder
        self.source = source or {}
        self._dressed = {}               # (person, view, frame, clothes, contrast) -> dressed()
        self._labels = {}                # id(SpriteFrame) -> garment_labels (frames live as long as the library)
        self._texture_sources = None     # (garment, view) -> [TextureSource], built on first use

    def __len__(self):
        return len(self.people)

    def dressed(self, index, view, k, shirt_bgr, trouser_bgr, texture_contrast=1.0):
        """(SpriteFrame, bgr uint8, alpha uint8) of frame k of person index's view in these clothes
        (``shirt_bgr`` None: in the video's own).

        Recoloured (``recolour``) once per process and kept: the library is shared by
        every world of a process (``load_library``), so an evaluation's episodes and a
        renderer's frames reuse it. Transparent pixels take the colour of the nearest
        opaque one, so that the interpolation at the sprite's edge mixes the person's
        colours only."""
        clothes = None if shirt_bgr is None else (tuple(shirt_bgr), tuple(trouser_bgr))   # None: the video's own
        key = (index, view, k, clothes, float(texture_contrast))
        cached = self._dressed.get(key)
        if cached is None:
            frames, _ = self.people[index].cycle(view)
            frame = frames[k]
            labels = self._labels.get(id(frame))
            if labels is None:
                labels = self._labels[id(frame)] = garment_labels(frame)
            bgr = frame.bgr if clothes is None else recolour(
                frame, shirt_bgr, trouser_bgr, texture_contrast, labels=labels,
                texture=self.borrowed_texture(index, view, k, labels))
            bgr = cv2.inpaint(bgr, (frame.alpha < OPAQUE).astype(np.uint8), 2, cv2.INPAINT_TELEA)
            alpha = np.clip(frame.alpha * 255.0 + 0.5, 0, 255).astype(np.uint8)
            cached = self._dressed[key] = (frame, np.ascontiguousarray(bgr), alpha)
        return cached

    def borrowed_texture(self, index, view, k, labels=None):
        """{garment: lightness deviation (CIELAB L, NaN where none)} for the garments of frame k of
        person index's view that have no texture of their own: clipped black in the video (median
        lightness below FLAT_GARMENT_L: a black coat at L 0 has none, its recolouring would be flat).
        Each takes the lightness deviation from its median of the same garment of a lighter-dressed
        library person (median at least TEXTURE_SOURCE_L: real cloth at a lightness where folds
        and seams show; drawn or not, never the person themself), in the same view if any has one
        (else the nearest: back and front for each other, a side for the other side): one lender
        per person and garment (``_texture_source``), its frame at the same gait phase, its
        garment's box stretched onto this one's."""
        person = self.people[index]
        frames, _ = person.cycle(view)
        frame = frames[k]
        labels = garment_labels(frame) if labels is None else labels
        lightness = _lightness(frame)
        texture = {}
        for garment in (SHIRT, TROUSERS):
            region = labels == garment
            if not region.any() or float(np.median(lightness[region])) >= FLAT_GARMENT_L:
                continue
            source = self._texture_source(garment, view, index, k, len(frames))
            if source is not None:
                texture[garment] = source.stretched_onto(region)
        return texture

    def _texture_source(self, garment, view, index, k, frames):
        """One lender per person and garment (the same in every frame and view that has one: the
        index-th of the lenders in library order, modulo their number), its frame at the same gait
        phase (frame k of ``frames``)."""
        if self._texture_sources is None:
            self._texture_sources = texture_sources(self.all_people)
        person_id = self.people[index].person_id
        for candidate_view in (view,) + NEAREST_VIEWS[view]:
            candidates = [c for c in self._texture_sources.get((garment, candidate_view), ())
                          if c.person_id != person_id]
            lenders = sorted({c.person_id for c in candidates}, key=[p.person_id for p in self.all_people].index)
            if lenders:
                lent = [c for c in candidates if c.person_id == lenders[index % len(lenders)]]
                return lent[k * len(lent) // frames]
        return None

    @classmethod
    def load(cls, folder=None):
        folder = folder or DEFAULT_DIR
        path = os.path.join(folder, MANIFEST)

        def fail(problem):
            raise SpriteLibraryError('people sprite library %s: %s; %s' % (folder, problem, SETUP_HINT))
        if not os.path.isfile(path):
            fail('no %s' % MANIFEST)
        try:
            with open(path) as f:
                manifest = json.load(f)
        except (OSError, ValueError) as exc:
            fail('unreadable %s (%s)' % (MANIFEST, exc))
        if not isinstance(manifest, dict) or manifest.get('format_version') != FORMAT_VERSION:
            fail('%s is not format version %d' % (MANIFEST, FORMAT_VERSION))
        if manifest.get('checksum') != manifest_checksum(manifest):
            fail('%s does not match its checksum' % MANIFEST)
        if manifest.get('builder_version', 1) != BUILDER_VERSION:
            fail('built by tools/build_sprites.py version %r, this checkout builds version %d'
                 % (manifest.get('builder_version', 1), BUILDER_VERSION))
        people = []
        try:
            for entry in manifest['people']:
                cycles, standing = {}, {}
                for view, cycle in entry['views'].items():
                    if view not in VIEWS:
                        fail('unknown view %r of %s' % (view, entry['id']))
                    frames = []
                    for meta in cycle['frames']:
                        file_path = os.path.join(folder, meta['file'])
                        try:
                            with open(file_path, 'rb') as f:
                                data = f.read()
                        except OSError:
                            fail('missing %s' % meta['file'])
                        if hashlib.sha256(data).hexdigest() != meta['sha256']:
                            fail('%s does not match its sha256' % meta['file'])
                        try:
                            frames.append(decode_frame(data, meta))
                        except ValueError as exc:
                            fail('%s: %s' % (meta['file'], exc))
                    cycles[view] = tuple(frames)
                    standing[view] = int(cycle['standing'])
                    if not frames or not 0 <= standing[view] < len(frames):
                        fail('view %s of %s has no frames or a bad standing frame' % (view, entry['id']))
                if not cycles:
                    fail('%s has no views' % entry['id'])
                people.append(SpritePerson(str(entry['id']), cycles, standing))
        except (KeyError, TypeError) as exc:
            fail('malformed %s (%r)' % (MANIFEST, exc))
        return cls(people, folder, manifest.get('source'), manifest['checksum'])


SHOE_ROWS = 0.05                  # the lowest rows of the body (this fraction of its height) are shoes, kept
HEM_ROWS = 0.25                   # a coat may reach this fraction of the height below the hip
GARMENT_LAB = 30.0                # a pixel belongs to a garment within this CIELAB distance of its median colour
GARMENT_MARGIN = 8.0              # ... and this much closer to it than to the other garment's colour
KEEP, SHIRT, TROUSERS = 0, 1, 2


def garment_labels(frame):
    """Per pixel KEEP (head, shoes, background), SHIRT or TROUSERS.

    Rows from the neck to the hip are the shirt. Below the hip the sprite's own
    colours decide: a pixel is the shirt's (a coat reaching below the hip, at most
    HEM_ROWS) when its CIELAB colour is within GARMENT_LAB of the shirt's median and
    nearer to it than to the legs' median by GARMENT_MARGIN, else the trousers'.
    The lowest SHOE_ROWS rows are kept (shoes). When shirt and trousers are of one colour (a suit) the rows alone
    decide."""
    opaque = frame.alpha >= OPAQUE
    h = frame.body_height_px
    rows = np.arange(frame.alpha.shape[0])[:, None]
    shoes_from = frame.bottom + 1 - max(1, int(round(SHOE_ROWS * h)))
    upper = opaque & (rows >= frame.neck) & (rows < frame.hip)
    lower = opaque & (rows >= frame.hip) & (rows < shoes_from)
    labels = np.zeros(frame.alpha.shape, np.uint8)
    labels[upper] = SHIRT
    core_legs = lower & (rows >= frame.hip + int(0.1 * h))
    if not upper.any() or not core_legs.any():
        labels[lower] = TROUSERS
        return labels
    lab = cv2.cvtColor(frame.bgr, cv2.COLOR_BGR2LAB).astype(np.float32)
    shirt_colour, trousers_colour = np.median(lab[upper], axis=0), np.median(lab[core_legs], axis=0)
    if np.linalg.norm(shirt_colour - trousers_colour) < GARMENT_LAB:    # alike (a suit): the rows decide
        labels[lower] = TROUSERS
        return labels
    d_shirt = np.linalg.norm(lab - shirt_colour, axis=2)
    d_trousers = np.linalg.norm(lab - trousers_colour, axis=2)
    hem = lower & (rows < frame.hip + int(HEM_ROWS * h)) & (d_shirt < d_trousers - GARMENT_MARGIN) & \
        (d_shirt < GARMENT_LAB)
    labels[lower & ~hem] = TROUSERS
    labels[hem] = SHIRT
    return labels


def recolour(frame, shirt_bgr, trouser_bgr, texture_contrast=1.0, labels=None, texture=None):
    """The frame's colours with its shirt and trousers (``garment_labels``) in the given colours.

    In CIELAB, each garment takes the chroma (a, b: hue and saturation) of the given
    colour and its lightness L plus the sprite's own lightness deviation from the
    garment's median (times ``texture_contrast``), so folds, seams, shading and the
    arms' outlines stay as they were in the video whatever the new colour (a white
    shirt shows its folds darker, saturating where the video was brighter).
    ``texture`` ({SHIRT or TROUSERS: deviation}, ``SpriteLibrary.borrowed_texture``) replaces
    a garment's own deviation where it is not NaN (a garment clipped black in the video), times
    BORROWED_TEXTURE_GAIN (real cloth: its amplitude is not raised as a black coat's noise is).
    Everything else keeps its own colour.
    """
    labels = garment_labels(frame) if labels is None else labels
    texture = texture or {}
    lab = cv2.cvtColor(frame.bgr.astype(np.float32) / 255.0, cv2.COLOR_BGR2LAB)   # L [0, 100], a, b
    out = lab.copy()
    for label, colour in ((SHIRT, shirt_bgr), (TROUSERS, trouser_bgr)):
        region = labels == label
        if not region.any():
            continue
        target = cv2.cvtColor(np.array([[colour]], dtype=np.float32) / 255.0, cv2.COLOR_BGR2LAB)[0, 0]
        deviation = texture_contrast * (lab[:, :, 0] - float(np.median(lab[:, :, 0][region])))
        if label in texture:
            deviation = np.where(np.isnan(texture[label]), deviation,
                                 BORROWED_TEXTURE_GAIN * np.nan_to_num(texture[label]))
        lightness = target[0] + deviation
        out[:, :, 0] = np.where(region, np.clip(lightness, 0.0, 100.0), out[:, :, 0])
        out[:, :, 1] = np.where(region, target[1], out[:, :, 1])
        out[:, :, 2] = np.where(region, target[2], out[:, :, 2])
    return np.clip(cv2.cvtColor(out, cv2.COLOR_LAB2BGR) * 255.0 + 0.5, 0, 255).astype(np.uint8)


FLAT_GARMENT_L = 3.0              # CIELAB L: a garment darker than this (median) in the video has no texture of its own
TEXTURE_SOURCE_L = 30.0           # CIELAB L: a garment at least this light (median) in the video lends its texture
TEXTURE_SOURCE_MIN_PX = 50        # ... when it has at least this many pixels
BORROWED_TEXTURE_GAIN = 1.0       # x the borrowed lightness deviation: real cloth at its own amplitude
# The views to borrow a texture from when none of the same view has one, nearest first.
NEAREST_VIEWS = {'back': ('front', 'left', 'right'), 'front': ('back', 'left', 'right'),
                 'left': ('right', 'front', 'back'), 'right': ('left', 'front', 'back')}


def _lightness(frame):
    return cv2.cvtColor(frame.bgr.astype(np.float32) / 255.0, cv2.COLOR_BGR2LAB)[:, :, 0]


def _box(region):
    rows, cols = np.nonzero(region)
    return rows.min(), rows.max() + 1, cols.min(), cols.max() + 1


@dataclass(frozen=True, eq=False)
class TextureSource:
    """One garment of one library frame lending its lightness texture (``SpriteLibrary.borrowed_texture``)."""
    person_id: str
    region: np.ndarray               # h x w bool: the garment's pixels
    deviation: np.ndarray            # h x w float32: lightness minus the garment's median (CIELAB L)

    def stretched_onto(self, region):
        """The deviation with its garment's box stretched (bilinear) onto ``region``'s box: an array of
        ``region``'s shape, NaN outside that box and where the stretched garment covers less than half."""
        r0, r1, c0, c1 = _box(region)
        s0, s1, t0, t1 = _box(self.region)
        size = (int(c1 - c0), int(r1 - r0))
        inside = self.region[s0:s1, t0:t1].astype(np.float32)
        deviation = cv2.resize((self.deviation[s0:s1, t0:t1] * inside).astype(np.float32), size,
                               interpolation=cv2.INTER_LINEAR)
        cover = cv2.resize(inside, size, interpolation=cv2.INTER_LINEAR)
        out = np.full(region.shape, np.nan, np.float32)
        out[r0:r1, c0:c1] = np.where(cover > 0.5, deviation / np.maximum(cover, 1e-3), np.nan)
        return out


def texture_sources(people):
    """{(garment, view): [TextureSource]} of every garment at least TEXTURE_SOURCE_L light, in the
    order of the people and their frames (a side view includes the other side mirrored)."""
    sources = {}
    for person in people:
        for view in VIEWS:
            if view not in person.cycles and MIRRORED.get(view) not in person.cycles:
                continue
            frames, _ = person.cycle(view)
            for frame in frames:
                labels = garment_labels(frame)
                lightness = _lightness(frame)
                for garment in (SHIRT, TROUSERS):
                    region = labels == garment
                    if region.sum() < TEXTURE_SOURCE_MIN_PX:
                        continue
                    median = float(np.median(lightness[region]))
                    if median >= TEXTURE_SOURCE_L:
                        sources.setdefault((garment, view), []).append(
                            TextureSource(person.person_id, region, (lightness - median).astype(np.float32)))
    return sources


_LOADED = {}


def load_library(folder=None):
    """SpriteLibrary.load, once per folder and process (the lockstep runner builds many worlds)."""
    folder = os.path.abspath(folder or DEFAULT_DIR)
    if folder not in _LOADED:
        _LOADED[folder] = SpriteLibrary.load(folder)
    return _LOADED[folder]
