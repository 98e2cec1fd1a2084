"""Person detectors behind one small interface (paper Section 3.1).

``DetectorBackend.detect(image_bgr) -> [Detection]``; the backend is chosen by name
with ``make_detector(name, **options)``:

- ``ssd``: SSDLite-MobileNetV2 trained on people (TF Object Detection API export,
  one class), run by OpenCV dnn with the text graph of ``ssd_graph``;
- ``caffe``: the paper's MobileNet-SSD (PASCAL VOC, person = class 15), Caffe files
  supplied by the user;
- ``hog``: OpenCV's built-in HOG + linear SVM people detector (no files);
- ``ground_truth``: the simulator's boxes with a configurable miss rate, jitter and
  false positives, for testing everything downstream of the detector.

Boxes are integer pixels, inclusive corners, clipped to the image.
"""
import abc
import os
from dataclasses import dataclass

import cv2
import numpy as np

from person_follower.geometry import iou

FETCH_HINT = 'run `make setup` (or `make models`) to fetch it'


class ModelFileMissing(FileNotFoundError):
    """A model file named by the configuration does not exist."""


@dataclass
class Detection:
    u_min: int
    v_min: int
    u_max: int
    v_max: int
    confidence: float
    track_id: int = -1

    @property
    def center(self):
        """(c_u, c_v) of the paper: the box centre in pixels."""
        return 0.5 * (self.u_min + self.u_max), 0.5 * (self.v_min + self.v_max)

    @property
    def width_px(self):
        return self.u_max - self.u_min + 1

    @property
    def height_px(self):
        return self.v_max - self.v_min + 1

    @property
    def area_px(self):
        return self.width_px * self.height_px

    def as_array(self):
        return np.array([self.u_min, self.v_min, self.u_max, self.v_max], dtype=float)


def clip_box(u_min, v_min, u_max, v_max, width, height):
    """Round and clip a box to the image; None when nothing of it is left."""
    u0 = int(round(max(0.0, min(float(u_min), width - 1))))
    v0 = int(round(max(0.0, min(float(v_min), height - 1))))
    u1 = int(round(max(0.0, min(float(u_max), width - 1))))
    v1 = int(round(max(0.0, min(float(v_max), height - 1))))
    if u1 <= u0 or v1 <= v0:
        return None
    return u0, v0, u1, v1


def _check_image(image_bgr):
    if image_bgr is None or image_bgr.ndim != 3 or image_bgr.shape[2] != 3 or image_bgr.size == 0:
        raise ValueError('expected a non-empty HxWx3 BGR image, got shape %s'
                         % (None if image_bgr is None else image_bgr.shape,))


def _require_file(path, what, hint):
    if not path or not os.path.isfile(path):
        raise ModelFileMissing('%s %r not found: %s' % (what, path, hint))


class DetectorBackend(abc.ABC):
    """A person detector: one BGR image in, the people's boxes out."""

    name = 'abstract'

    @abc.abstractmethod
    def detect(self, image_bgr):
        """Return the list of Detection (track_id -1) found in a HxWx3 uint8 BGR image."""

    def detect_down_to(self, image_bgr, min_score):
        """The detections scored at least ``min_score`` (below the backend's own threshold too, where it has
        scored rows under it: the SSDs); other backends return ``detect``'s."""
        return self.detect(image_bgr)

    def warm_up(self, width=640, height=480):
        """Run once on a blank image: the first dnn forward pass allocates and is slow."""
        self.detect(np.zeros((height, width, 3), np.uint8))


PAD_GREY = 127                    # the value of the rows ``padded`` adds (mid grey: black ones cost a white shirt)


def padded(image_bgr, pad_px):
    """The image with ``pad_px`` rows of PAD_GREY above and below (0: the image itself).

    The SSD squashes a 640x480 frame into its 300x300 input; a person within about 1.5 m is taller than
    the frame, their legs cut by its bottom edge, and scores low (a rendered person at 1.0 m: median 0.16
    in a white shirt). The same frame padded to 640x640 (80 rows each side) shows them 0.75 times as
    tall, and they are found again (0.95; docs/simulation.md, "Session 18"), while a person 7 m away,
    shrunk alike, is lost: so ``DetectionSteps`` runs the padded pass only in addition, and only while
    a tracked person is that near (``ssd_near_pad_px``; off as shipped: it doubles the SSD's time then)."""
    if pad_px <= 0:
        return image_bgr
    return cv2.copyMakeBorder(image_bgr, pad_px, pad_px, 0, 0, cv2.BORDER_CONSTANT, value=(PAD_GREY,) * 3)


def window_around(box, height_factor, aspect):
    """The window (u_min, v_min, u_max, v_max), float pixels, centred on ``box`` and ``height_factor`` times
    its height (``v_max - v_min``: a tracker's predicted box, edge to edge) tall, ``aspect`` times that wide;
    it may reach past the image (``cut_window``)."""
    u_min, v_min, u_max, v_max = (float(v) for v in box)
    height = height_factor * (v_max - v_min)
    width = aspect * height
    cu, cv = 0.5 * (u_min + u_max), 0.5 * (v_min + v_max)
    return cu - 0.5 * width, cv - 0.5 * height, cu + 0.5 * width, cv + 0.5 * height


def cut_window(image_bgr, window):
    """The pixels of ``window`` (``window_around``; rounded to whole pixels), PAD_GREY where it lies outside
    the image, and the window's rounded top-left corner (u, v) in image pixels."""
    u0, v0 = int(round(window[0])), int(round(window[1]))
    u1, v1 = max(u0 + 1, int(round(window[2]))), max(v0 + 1, int(round(window[3])))
    height, width = image_bgr.shape[:2]
    cut = np.full((v1 - v0, u1 - u0, 3), PAD_GREY, np.uint8)
    iu0, iv0, iu1, iv1 = max(0, u0), max(0, v0), min(width, u1), min(height, v1)
    if iu1 > iu0 and iv1 > iv0:
        cut[iv0 - v0:iv1 - v0, iu0 - u0:iu1 - u0] = image_bgr[iv0:iv1, iu0:iu1]
    return cut, (u0, v0)


def suppress_overlaps(detections, nms_threshold):
    """The Detections left by a greedy NMS on their (clipped, pixel) boxes: highest confidence first, a box
    overlapping a kept one with IoU >= ``nms_threshold`` is dropped (1.0: all kept, in their order). The
    net's own NMS (the model's IoU 0.6, on its unclipped boxes) leaves pairs of boxes on one person at IoU
    0.5-0.6: one person, one box."""
    if nms_threshold >= 1.0 or len(detections) < 2:
        return list(detections)
    kept = []
    for d in sorted(detections, key=lambda d: -d.confidence):
        box = (d.u_min, d.v_min, d.u_max, d.v_max)
        if all(iou(box, (k.u_min, k.v_min, k.u_max, k.v_max)) < nms_threshold for k in kept):
            kept.append(d)
    return kept


class _DnnSsdDetector(DetectorBackend):
    """Common part of the two SSD nets: blob in, rows [batch, class, score, x1, y1, x2, y2] out."""

    def __init__(self, net, person_class_id, score_threshold, input_size_px, scale, mean, swap_rb,
                 num_threads, nms_threshold=1.0):
        if not 0.0 <= score_threshold <= 1.0:
            raise ValueError('score_threshold must be in [0, 1], got %r' % score_threshold)
        if not 0.0 < nms_threshold <= 1.0:
            raise ValueError('nms_threshold must be in (0, 1], got %r' % nms_threshold)
        self._net = net
        self.nms_threshold = float(nms_threshold)
        self._person_class_id = person_class_id
        self.score_threshold = float(score_threshold)
        self._input_size = (int(input_size_px), int(input_size_px))
        self._scale = scale
        self._mean = mean
        self._swap_rb = swap_rb
        if num_threads > 0:
            cv2.setNumThreads(int(num_threads))
        self._net.setPreferableBackend(cv2.dnn.DNN_BACKEND_OPENCV)
        self._net.setPreferableTarget(cv2.dnn.DNN_TARGET_CPU)

    def forward(self, image_bgr, pad_px=0):
        """The raw detection rows (N x 7) of the net for one image, its corners normalised to the image
        with ``pad_px`` rows of PAD_GREY added above and below (``padded``)."""
        blob = cv2.dnn.blobFromImage(padded(image_bgr, pad_px), self._scale, self._input_size, self._mean,
                                     swapRB=self._swap_rb, crop=False)
        self._net.setInput(blob)
        return self._net.forward().reshape(-1, 7)

    def detect(self, image_bgr):
        return self.detect_down_to(image_bgr, self.score_threshold)

    def detect_down_to(self, image_bgr, min_score, pad_px=0):
        """The rows scored at least ``min_score``, one person one box (``suppress_overlaps``); with
        ``pad_px`` of the image padded above and below (``padded``: near people drawn smaller), the boxes
        in the image's own pixels."""
        _check_image(image_bgr)
        height, width = image_bgr.shape[:2]
        rows = self.forward(image_bgr, pad_px)
        keep = (rows[:, 1] == self._person_class_id) & (rows[:, 2] >= min_score)
        detections = []
        full = height + 2 * pad_px
        for _, _, score, x1, y1, x2, y2 in rows[keep]:
            # Normalised corners scaled to the full (padded) image (blobFromImage stretched it).
            box = clip_box(x1 * width, y1 * full - pad_px, x2 * width, y2 * full - pad_px, width, height)
            if box is not None:
                detections.append(Detection(*box, confidence=float(score)))
        return suppress_overlaps(detections, self.nms_threshold)

    def detect_in_window(self, image_bgr, window, min_score):
        """The rows scored at least ``min_score`` of the net run on one window of the image alone
        (``window_around``: e.g. round a tracked person the whole-frame pass missed), its boxes in the image's
        own pixels, clipped to it. The window fills the net's input: a person 200 px tall in a 640x480 frame
        is 125 rows of the 300x300 input there, 190 in a window 1.6 times their height."""
        _check_image(image_bgr)
        height, width = image_bgr.shape[:2]
        cut, (u0, v0) = cut_window(image_bgr, window)
        rows = self.forward(cut)
        keep = (rows[:, 1] == self._person_class_id) & (rows[:, 2] >= min_score)
        cut_h, cut_w = cut.shape[:2]
        detections = []
        for _, _, score, x1, y1, x2, y2 in rows[keep]:
            box = clip_box(u0 + x1 * cut_w, v0 + y1 * cut_h, u0 + x2 * cut_w, v0 + y2 * cut_h, width, height)
            if box is not None:
                detections.append(Detection(*box, confidence=float(score)))
        return suppress_overlaps(detections, self.nms_threshold)


class SsdDetector(_DnnSsdDetector):
    """SSDLite-MobileNetV2 person model (TF frozen graph + generated OpenCV text graph)."""

    name = 'ssd'
    PERSON_CLASS_ID = 1

    def __init__(self, model_path, graph_path, score_threshold=0.5, input_size_px=300, num_threads=2,
                 nms_threshold=1.0):
        _require_file(model_path, 'SSD model file', FETCH_HINT)
        _require_file(graph_path, 'SSD text graph', FETCH_HINT)
        net = cv2.dnn.readNetFromTensorflow(model_path, graph_path)
        # The graph normalises by itself (x * 2/255 - 1): feed raw 0..255 RGB.
        super().__init__(net, self.PERSON_CLASS_ID, score_threshold, input_size_px,
                         scale=1.0, mean=(0, 0, 0), swap_rb=True, num_threads=num_threads,
                         nms_threshold=nms_threshold)


class CaffeSsdDetector(_DnnSsdDetector):
    """The paper's MobileNet-SSD (Caffe, PASCAL VOC classes; person is 15)."""

    name = 'caffe'
    PERSON_CLASS_ID = 15

    def __init__(self, prototxt_path, caffemodel_path, score_threshold=0.5, input_size_px=300, num_threads=2):
        hint = ('set ~caffe_prototxt and ~caffe_model to the MobileNet-SSD files '
                '(they are not fetched by make)')
        _require_file(prototxt_path, 'Caffe prototxt', hint)
        _require_file(caffemodel_path, 'Caffe model', hint)
        net = cv2.dnn.readNetFromCaffe(prototxt_path, caffemodel_path)
        # MobileNet-SSD's training normalisation: (x - 127.5) / 127.5 on BGR.
        super().__init__(net, self.PERSON_CLASS_ID, score_threshold, input_size_px,
                         scale=1.0 / 127.5, mean=(127.5, 127.5, 127.5), swap_rb=False,
                         num_threads=num_threads)


class HogDetector(DetectorBackend):
    """OpenCV's default HOG people detector (Dalal-Triggs 64x128 window)."""

    name = 'hog'

    def __init__(self, score_threshold=0.5, resize_width_px=640, win_stride_px=8, scale_step=1.05,
                 nms_threshold=0.4):
        if resize_width_px < 64:
            raise ValueError('resize_width_px must be >= 64 (the HOG window), got %r' % resize_width_px)
        self.score_threshold = float(score_threshold)
        self._resize_width = int(resize_width_px)
        self._stride = (int(win_stride_px), int(win_stride_px))
        self._scale_step = float(scale_step)
        self._nms_threshold = float(nms_threshold)
        self._hog = cv2.HOGDescriptor()
        self._hog.setSVMDetector(cv2.HOGDescriptor_getDefaultPeopleDetector())

    @staticmethod
    def svm_to_confidence(margin):
        """Map the SVM margin to (0, 1) with a logistic: 0.5 at the decision boundary."""
        return 1.0 / (1.0 + np.exp(-np.asarray(margin, dtype=float)))

    def detect(self, image_bgr):
        _check_image(image_bgr)
        height, width = image_bgr.shape[:2]
        factor = min(1.0, self._resize_width / float(width))
        small = image_bgr if factor == 1.0 else cv2.resize(image_bgr, None, fx=factor, fy=factor,
                                                           interpolation=cv2.INTER_AREA)
        rects, margins = self._hog.detectMultiScale(small, winStride=self._stride, padding=(8, 8),
                                                    scale=self._scale_step)
        if len(rects) == 0:
            return []
        scores = self.svm_to_confidence(np.asarray(margins).reshape(-1))
        keep = cv2.dnn.NMSBoxes([list(map(int, r)) for r in rects], scores.tolist(),
                                self.score_threshold, self._nms_threshold)
        detections = []
        for i in np.asarray(keep).reshape(-1):
            x, y, w, h = np.asarray(rects[i], dtype=float) / factor
            box = clip_box(x, y, x + w - 1, y + h - 1, width, height)
            if box is not None:
                detections.append(Detection(*box, confidence=float(scores[i])))
        return detections


@dataclass
class GroundTruthBoxInput:
    """The fields of a simulator ground-truth box that the detector uses."""
    u_min: int
    v_min: int
    u_max: int
    v_max: int
    visible_fraction: float = 1.0


class GroundTruthDetector(DetectorBackend):
    """The simulator's true boxes, degraded like a real detector would be.

    Call ``set_ground_truth(boxes)`` with the boxes of the frame, then ``detect``.
    Each box is dropped with probability ``miss_rate``, its edges jittered by a
    normal noise of ``jitter_px``; ``false_positive_rate`` is the expected number of
    random boxes per frame (Poisson). Boxes less visible than
    ``min_visible_fraction`` are not reported (a detector does not see them either).
    """

    name = 'ground_truth'

    def __init__(self, miss_rate=0.0, jitter_px=0.0, false_positive_rate=0.0, min_visible_fraction=0.3,
                 confidence=0.9, seed=0):
        for key, value in (('miss_rate', miss_rate), ('min_visible_fraction', min_visible_fraction),
                           ('confidence', confidence)):
            if not 0.0 <= value <= 1.0:
                raise ValueError('%s must be in [0, 1], got %r' % (key, value))
        if jitter_px < 0 or false_positive_rate < 0:
            raise ValueError('jitter_px and false_positive_rate must be >= 0')
        self._miss_rate = float(miss_rate)
        self._jitter_px = float(jitter_px)
        self._false_positive_rate = float(false_positive_rate)
        self._min_visible = float(min_visible_fraction)
        self._confidence = float(confidence)
        self._rng = np.random.default_rng(seed)
        self._boxes = []

    def set_ground_truth(self, boxes):
        self._boxes = list(boxes)

    def detect(self, image_bgr):
        _check_image(image_bgr)
        height, width = image_bgr.shape[:2]
        detections = []
        for gt in self._boxes:
            if gt.visible_fraction < self._min_visible or self._rng.random() < self._miss_rate:
                continue
            corners = np.array([gt.u_min, gt.v_min, gt.u_max, gt.v_max], dtype=float)
            if self._jitter_px > 0:
                corners += self._rng.normal(0.0, self._jitter_px, 4)
            box = clip_box(*corners, width, height)
            if box is not None:
                detections.append(Detection(*box, confidence=self._confidence))
        for _ in range(self._rng.poisson(self._false_positive_rate)):
            # A person-shaped box (about 1:2.5) somewhere in the image.
            box_h = self._rng.uniform(0.2, 0.8) * height
            box_w = box_h / 2.5
            u0 = self._rng.uniform(0, max(1.0, width - box_w))
            v0 = self._rng.uniform(0, max(1.0, height - box_h))
            box = clip_box(u0, v0, u0 + box_w, v0 + box_h, width, height)
            if box is not None:
                detections.append(Detection(*box, confidence=float(self._rng.uniform(0.5, 0.7))))
        return detections


BACKENDS = {cls.name: cls for cls in (SsdDetector, CaffeSsdDetector, HogDetector, GroundTruthDetector)}


def make_detector(backend, **options):
    """Build a backend by name; options are its constructor's keyword arguments."""
    if backend not in BACKENDS:
        raise ValueError('unknown detector backend %r, expected one of %s' % (backend, sorted(BACKENDS)))
    return BACKENDS[backend](**options)
