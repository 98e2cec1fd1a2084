"""The detector's boxes carried to newer frames by optical flow (detect on one frame, track to the next).

The SSD takes most of a camera frame period several times over (about 80 ms on two shared
cores); by the time its boxes for frame k are ready, frames k+1, k+2, ... have arrived, and a
person published with frame k's boxes is already that old when the rest of the stack gets
them. ``BoxFlow`` moves each box from the frame it was detected in to a newer frame by the
image motion inside it: Shi-Tomasi corners inside the box (its inner part, where the person
is, not the background round them), pyramidal Lucas-Kanade flow to the new frame, a
forward-backward check that keeps only the points that track back to where they started,
and the box moved with the points' median, its size the detection's; fresh corners in the moved
box carry it on to the next frame. A detection that arrives late is carried frame by frame
through the frames since its own (catch-up), not in one step over its latency. A step in which
few of a box's points track (``weak_fraction``: the sprite's gait frame changed, the image blurred)
can move the box by its own image velocity, measured over its last good steps (and taken over from
the carried box of the same track when a new detection starts), for at most ``max_weak_steps``
frames in a row (0, as shipped: off; docs/simulation.md, "Session 22"); otherwise such a box moves
by the median of its few points, and one with fewer than ``min_points`` (the person went behind a
wall) is dropped. Boxes older than ``max_carry_s`` (the detector stalled) are dropped too. So the
flow never keeps a person alive that the detector did not see within ``max_carry_s``; the next
detection replaces every carried box.
``DetectionSteps`` publishes no frame in such a stall at all (an empty frame would say "nobody
in view"), so the people input ages instead.

Images in are single-channel uint8 (grey); boxes are ``Detection`` (inclusive integer pixel
corners), track ids and confidences are kept.
"""
import collections
from dataclasses import replace

import cv2
import numpy as np

from person_follower.geometry import iou
from person_follower.perception.detector import clip_box, suppress_overlaps, window_around

TRACK_SUPPORT_IOU = 0.5     # -: a low-scored box is kept when it overlaps a live track's predicted box this much
_LK_CRITERIA = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 20, 0.03)


class BoxFlow:
    """Boxes detected in a key frame, carried frame to frame by pyramidal Lucas-Kanade flow."""

    def __init__(self, max_points=40, min_points=5, forward_backward_px=3.0, window_px=21, pyramid_levels=3,
                 inner_fraction=0.7, max_carry_s=0.5, weak_fraction=0.25, max_weak_steps=0):
        if not (max_points >= min_points >= 3):
            raise ValueError('need max_points >= min_points >= 3, got %r, %r' % (max_points, min_points))
        if forward_backward_px <= 0 or window_px < 5 or pyramid_levels < 0:
            raise ValueError('forward_backward_px > 0, window_px >= 5 and pyramid_levels >= 0 needed')
        if not 0.0 < inner_fraction <= 1.0 or max_carry_s <= 0:
            raise ValueError('inner_fraction in (0, 1] and max_carry_s > 0 needed')
        self.max_points, self.min_points = int(max_points), int(min_points)
        self.forward_backward_px = float(forward_backward_px)
        self.window = (int(window_px), int(window_px))
        self.pyramid_levels = int(pyramid_levels)
        self.inner_fraction = float(inner_fraction)
        self.max_carry_s = float(max_carry_s)
        if not 0.0 <= weak_fraction <= 1.0 or max_weak_steps < 0:
            raise ValueError('weak_fraction in [0, 1] and max_weak_steps >= 0 needed, got %r, %r'
                             % (weak_fraction, max_weak_steps))
        self.weak_fraction = float(weak_fraction)
        self.max_weak_steps = int(max_weak_steps)
        self.boxes = []            # [_Carried] in the previous frame
        self.previous = None       # the grey frame the points are in
        self.previous_s = None
        self.key_s = None          # time of the frame the boxes were detected in
        self.recent = collections.deque()   # [(time_s, grey)] of the last max_carry_s, oldest first: for catch-up

    def start(self, grey, time_s, detections):
        """New detections of the frame ``grey`` taken at ``time_s``: they replace every carried box, and are
        carried at once through the frames that came in since ``time_s`` (``remember``, ``carry``: catch-up).

        The detector's boxes arrive a detection's latency after their frame (0.1-0.45 s, more under load)
        while the flow went on carrying the previous detection into newer frames. Carried from their frame
        to the newest in one step, Lucas-Kanade had that whole latency's motion to find at once (a walker
        4 m ahead crosses 30-60 px in 0.3 s while the gait changes the outline): the boxes came out lagging
        or were lost (docs/simulation.md, "Session 20"). Frame by frame, each step is one frame period's
        motion, as between detections."""
        # A box's image velocity is the flow's, not the detection's: the new box of a person already carried
        # (the same track) starts with that box's velocity, for a weak first step of the catch-up.
        velocities = {box.detection.track_id: box.velocity_px_s for box in self.boxes
                      if box.detection.track_id >= 0 and box.velocity_px_s is not None}
        self.previous, self.previous_s, self.key_s = grey, float(time_s), float(time_s)
        self.boxes = []
        for det in detections:
            points = self._corners(grey, det)
            if points is not None:
                self.boxes.append(_Carried(det, points, velocities.get(det.track_id), 0))
        for seen_s, seen in list(self.recent):
            if seen_s > self.previous_s:
                self._step(seen, seen_s)

    def carry(self, grey, time_s):
        """The boxes moved into the newer frame ``grey`` taken at ``time_s`` (the ones that tracked)."""
        if self.previous is None or time_s < self.previous_s:
            return []
        if time_s > self.previous_s:        # (time_s == previous_s: the key frame, or caught up to it)
            self._step(grey, time_s)
            self.remember(grey, time_s)
        return [box.detection for box in self.boxes]

    def remember(self, grey, time_s):
        """A frame that came in (carried into or not: while the detector lags more than ``max_carry_s``
        nothing is carried between detections, and the next one still needs the frames), kept for a later
        detection's catch-up as long as one could use it: a detection of a frame older than ``max_carry_s``
        is never published (DetectionSteps.flow_due). A frame not newer than the newest kept is ignored."""
        if self.recent and time_s <= self.recent[-1][0]:
            return
        self.recent.append((float(time_s), grey))
        while self.recent and self.recent[0][0] < time_s - self.max_carry_s:
            self.recent.popleft()

    def _step(self, grey, time_s):
        """The boxes moved from the previous frame into ``grey`` (taken at ``time_s``, newer); all dropped when
        their detection is more than ``max_carry_s`` older (the detector stalled).

        A box moves by the median motion of its points that tracked both ways, and its velocity is that
        motion over the frame period. When fewer than ``weak_fraction`` of its points (or fewer than
        ``min_points``) tracked, the median is not the person's: on the sprites that is a step where the
        gait frame changes, and the few points left are mostly the background's, so the box stood still
        while its person walked on (fresh22_sim_walkers at 0.30 s: 5 of 40 points, 0.8 px against the 8.9
        px of the steps before and after; or 3 of 40 and the box dropped: docs/simulation.md, "Session
        22"). Such a weak step moves the box by its velocity instead, at most ``max_weak_steps`` in a row."""
        stale = time_s - self.key_s > self.max_carry_s or grey.shape != self.previous.shape
        boxes = [] if stale else self.boxes
        period_s = time_s - self.previous_s
        carried = []
        if boxes:
            starts = np.concatenate([box.points for box in boxes])
            ends, ok, _ = cv2.calcOpticalFlowPyrLK(self.previous, grey, starts, None, winSize=self.window,
                                                   maxLevel=self.pyramid_levels, criteria=_LK_CRITERIA)
            back, ok_back, _ = cv2.calcOpticalFlowPyrLK(grey, self.previous, ends, None, winSize=self.window,
                                                        maxLevel=self.pyramid_levels, criteria=_LK_CRITERIA)
            error = np.linalg.norm((back - starts).reshape(-1, 2), axis=1)
            good = (ok.ravel() == 1) & (ok_back.ravel() == 1) & (error < self.forward_backward_px)
            first = 0
            for box in boxes:
                n = len(box.points)
                keep = good[first:first + n]
                tracked = int(np.count_nonzero(keep))
                median = (np.median((ends[first:first + n][keep] - box.points[keep]).reshape(-1, 2), axis=0)
                          if tracked else None)
                first += n
                velocity, weak_steps = box.velocity_px_s, box.weak_steps
                if tracked >= max(self.min_points, self.weak_fraction * n):
                    shift, velocity, weak_steps = median, median / period_s, 0
                elif velocity is not None and weak_steps < self.max_weak_steps:
                    shift, weak_steps = velocity * period_s, weak_steps + 1
                elif tracked >= self.min_points:
                    shift = median           # no velocity to go on (or weak too long): the few points, as before
                else:
                    shift = None             # too few points to move by, and no velocity or weak too long
                moved = None if shift is None else self._shifted(box.detection, shift, grey.shape)
                points = None if moved is None else self._corners(grey, moved)   # fresh ones in the new box
                if points is not None:
                    carried.append(_Carried(moved, points, velocity, weak_steps))
        self.boxes = carried
        self.previous, self.previous_s = grey, float(time_s)

    def _corners(self, grey, det):
        """Corners in the inner part of the box, in full-image pixels (None: too few to track)."""
        margin_u = 0.5 * (1.0 - self.inner_fraction) * det.width_px
        margin_v = 0.5 * (1.0 - self.inner_fraction) * det.height_px
        u0, v0 = int(round(det.u_min + margin_u)), int(round(det.v_min + margin_v))
        u1, v1 = int(round(det.u_max - margin_u)), int(round(det.v_max - margin_v))
        if u1 - u0 < 4 or v1 - v0 < 4:
            return None
        crop = grey[v0:v1 + 1, u0:u1 + 1]
        distance = max(2.0, 0.25 * np.sqrt(crop.size / self.max_points))
        points = cv2.goodFeaturesToTrack(crop, self.max_points, 0.01, distance)
        if points is None or len(points) < self.min_points:
            return None
        return (points.reshape(-1, 1, 2) + np.array([u0, v0], dtype=np.float32)).astype(np.float32)

    @staticmethod
    def _shifted(det, shift, shape):
        """The box moved by ``shift`` (du, dv px), its size the detection's; None when it left the image.

        The size is not re-estimated from the points: their spread changed with the gait and with which
        points survived the forward-backward check, not with the distance. On ssd_walkers (session 19,
        lockstep, 0.3 s latency) the carried boxes of people whose true height changed by at most 4 % had
        grown 1.2-1.34 times or shrunk to 0.53; a person's image height changes by 1-4 % over 0.3 s for
        a walker 3-6 m away, and the next detection sets the size again."""
        shift_u, shift_v = float(shift[0]), float(shift[1])
        box = clip_box(det.u_min + shift_u, det.v_min + shift_v, det.u_max + shift_u, det.v_max + shift_v,
                       shape[1], shape[0])
        if box is None:
            return None
        return replace(det, u_min=box[0], v_min=box[1], u_max=box[2], v_max=box[3])


_Carried = collections.namedtuple('_Carried', 'detection points velocity_px_s weak_steps')
_Carried.__doc__ = """A box carried by BoxFlow: the Detection moved into the previous frame, its points there (Nx1x2
float32), its image velocity (du/dt, dv/dt px/s; None until a step measured it) and how many weak steps
in a row moved it (BoxFlow._step)."""


class FlowSchedule:
    """Which frames the flow carries the boxes into and publishes: a new detection at once (carried
    into the newest frame seen), the newest frames between detections so that ``rate_hz`` frames a
    second are published on average (0: every frame); never a frame older than the detection, nor one
    not newer than the last published (the stack downstream takes each stamp once, in order).

    The rate is kept on a fixed grid of stamps 1 / ``rate_hz`` apart: a frame is published when its
    stamp reaches the next grid point (within ``GRID_SLACK`` of a period: camera stamps jitter), and
    the grid then moves on past it; a detection published before its grid point takes that point, so
    detections and flow frames together are ``rate_hz`` a second (while the detector is slower than
    that). Counting the period from the last published frame instead (the schedule before session
    10) rounded every rate below the camera's to a whole number of frames: with a 30 Hz camera 20 Hz
    became 15, with the simulator's 25 Hz 20 became 12.5 (plus the detections). A stall does not make
    the grid catch up in a burst: the points it missed are skipped."""

    GRID_SLACK = 0.3        # -: stamps up to this fraction of a period before a grid point count as on it

    def __init__(self, rate_hz):
        if rate_hz < 0:
            raise ValueError('rate_hz must be >= 0, got %r' % rate_hz)
        self.period_s = 1.0 / rate_hz if rate_hz > 0 else 0.0
        self.last_s = None
        self.slack_s = max(1e-3, self.GRID_SLACK * self.period_s)
        self.next_s = None      # the next grid point (None: nothing published since the (re)start)

    def restart(self):
        """The clock jumped back: a new order starts."""
        self.last_s = None
        self.next_s = None

    def wanted(self, newest_s, new_detection, detected_s):
        """Whether to publish the newest frame (taken at ``newest_s``) now; ``detected_s``: the time of
        the frame of the boxes being carried (None: nothing detected yet)."""
        if detected_s is None or newest_s < detected_s:
            return False
        if self.last_s is not None and newest_s <= self.last_s:
            return False
        return new_detection or self.next_s is None or newest_s >= self.next_s - self.slack_s

    def published(self, time_s):
        time_s = float(time_s)
        self.last_s = time_s
        if self.period_s <= 0.0:
            return
        if self.next_s is None:
            self.next_s = time_s + self.period_s
        elif time_s < self.next_s - self.slack_s:
            # A detection ahead of its point takes that point; detections coming faster than the rate
            # push the grid at most one period further (the flow frames resume soon after they slow).
            self.next_s = min(self.next_s + self.period_s, time_s + 2.0 * self.period_s)
        else:
            while self.next_s <= time_s + self.slack_s:
                self.next_s += self.period_s


class DetectionSteps:
    """What nodes/person_detector does with a camera frame, in one place for the node and the lockstep
    runner: ``detect`` (the detector, then the tracker at the frame's time) and, with a ``box_flow``
    (BoxFlow), ``start_flow`` at a finished detection, ``flow_due`` (the FlowSchedule: whether the
    newest frame is to be published now) and ``carry`` (the boxes moved into that frame, which counts as
    published). When the steps run is the caller's: the node calls them from its detector and flow
    threads on the wall clock, NewestFrameDetection on a clock stepped frame by frame. Built from the
    node's parameters by ``detector_config.detection_steps_from_params``; ``new_box_flow`` builds the
    fresh BoxFlow ``restart`` needs (the clock jumped back)."""

    def __init__(self, detector, tracker, box_flow=None, flow_rate_hz=15.0, new_box_flow=None,
                 track_score_threshold=None, near_pad_px=0, near_height_fraction=0.7, crop_passes_max=0,
                 crop_window_heights=1.6, crop_window_aspect=0.75):
        self.detector = detector
        self.tracker = tracker
        # Rows scored from this up to the detector's own threshold are kept where a live track vouches for
        # them (PersonTracker.supported); None (or not under the detector's threshold): off.
        self.track_score_threshold = track_score_threshold
        # While a live track's predicted box is at least near_height_fraction of the image tall, the
        # detector also runs on the frame padded by near_pad_px above and below (``near``), and its boxes
        # at least that tall join the plain pass's (one person, one box: the higher score); 0: never.
        self.near_pad_px = int(near_pad_px)
        self.near_height_fraction = float(near_height_fraction)
        # Up to crop_passes_max live tracks that the whole-frame pass left without a box (none confident, none
        # vouched for) get a second look: the detector on a window round the track's predicted box,
        # crop_window_heights of its height tall and crop_window_aspect of that wide (``look_again``); 0: never.
        if crop_passes_max < 0 or crop_window_heights < 1.0 or crop_window_aspect <= 0.0:
            raise ValueError('need crop_passes_max >= 0, crop_window_heights >= 1 and crop_window_aspect > 0, '
                             'got %r, %r, %r' % (crop_passes_max, crop_window_heights, crop_window_aspect))
        self.crop_passes_max = int(crop_passes_max)
        self.crop_window_heights = float(crop_window_heights)
        self.crop_window_aspect = float(crop_window_aspect)
        self.crop_passes = 0          # windows looked at again so far (the cost: one detector pass each)
        self._previous_detect_s = None    # the frame time of the detection before this one
        self.box_flow = box_flow
        self.schedule = FlowSchedule(flow_rate_hz)
        self._new_box_flow = new_box_flow

    @property
    def flows(self):
        """Whether the boxes are carried by the flow (else each detected frame is passed on as it is)."""
        return self.box_flow is not None

    def detect(self, image, time_s):
        """The tracked boxes (track ids set) of the BGR frame taken at ``time_s``: the detector's, and with a
        ``track_score_threshold`` also its rows scored from there up to its own threshold that overlap a
        live track's predicted box (``TRACK_SUPPORT_IOU``)."""
        low = self.track_score_threshold
        threshold = getattr(self.detector, 'score_threshold', None)
        near = self.near(image.shape[0], time_s)
        if (low is None or threshold is None or low >= threshold) and not near and self.crop_passes_max <= 0:
            return self.tracker.update(self.detector.detect(image), time_s)
        if low is None or threshold is None or low >= threshold:
            low = threshold
        scored = self.detector.detect_down_to(image, low)
        if near:     # the near people's boxes of the padded pass (the others: the plain pass's)
            tall = self.near_height_fraction * image.shape[0]
            scored = suppress_overlaps(scored + [d for d in self.detector.detect_down_to(image, low, self.near_pad_px)
                                                 if d.height_px >= tall], self.detector.nms_threshold)
        confident = [d for d in scored if d.confidence >= threshold]
        vouched = self.tracker.supported([d for d in scored if d.confidence < threshold], confident, time_s,
                                         TRACK_SUPPORT_IOU)
        kept = confident + vouched
        found = self.look_again(image, kept, threshold, time_s)
        self._previous_detect_s = time_s
        return self.tracker.update(kept + found, time_s)

    def look_again(self, image, kept, threshold, time_s):
        """The boxes a second look finds round the live tracks the whole-frame pass left without one.

        The SSD squashes the whole 640x480 frame into its 300x300 input, so a person 200 px tall is 125
        input rows, 0.75 as wide as tall as in the frame, and some people the net scores under
        ``threshold`` there (docs/simulation.md, "Session 21": p05's flat dark coat, p10's red jacket). The
        same person in a window round them, ``crop_window_heights`` of their height tall, fills more of
        the input. A track is looked at again when it had a box in the detection before this one and no box
        of ``kept`` (this frame's confident and vouched boxes) overlaps its predicted box with IoU >=
        TRACK_SUPPORT_IOU: a person the net has just lost, not one gone behind a wall or out of view for a
        while (in lockstep no second look at a track unseen for two or three detections found anyone:
        docs/simulation.md, "Session 21"); the tallest such boxes first (the nearest people), at most
        ``crop_passes_max`` of them (each costs one more pass of the detector).
        From each window at most one box is taken: the best scored at least ``threshold`` (the detector's
        own bar, not the vouched rows' lower one) that overlaps the track's predicted box with IoU >=
        TRACK_SUPPORT_IOU and no box kept so far with IoU >= the detector's NMS threshold. Where nobody
        is tracked, nothing is looked at again: a person the tracker never saw is not found this way."""
        if self.crop_passes_max <= 0 or threshold is None or not hasattr(self.detector, 'detect_in_window'):
            return []
        if self._previous_detect_s is None or time_s <= self._previous_detect_s:
            return []
        kept_boxes = [(d.u_min, d.v_min, d.u_max, d.v_max) for d in kept]
        just_lost = [tuple(track.predicted_box(time_s)) for track in self.tracker.tracks
                     if track.last_time_s >= self._previous_detect_s]
        missed = [box for box in just_lost if all(iou(box, k) < TRACK_SUPPORT_IOU for k in kept_boxes)]
        missed.sort(key=lambda box: box[1] - box[3])          # the tallest first
        found = []
        for box in missed[:self.crop_passes_max]:
            window = window_around(box, self.crop_window_heights, self.crop_window_aspect)
            self.crop_passes += 1
            candidates = [d for d in self.detector.detect_in_window(image, window, threshold)
                          if iou(box, (d.u_min, d.v_min, d.u_max, d.v_max)) >= TRACK_SUPPORT_IOU
                          and all(iou(k, (d.u_min, d.v_min, d.u_max, d.v_max)) < self.detector.nms_threshold
                                  for k in kept_boxes)]
            if candidates:
                best = max(candidates, key=lambda d: d.confidence)
                found.append(best)
                kept_boxes.append((best.u_min, best.v_min, best.u_max, best.v_max))
        return found

    def near(self, image_height_px, time_s):
        """Whether this frame takes the padded pass as well (``detector.padded``; an SSD backend): it is on
        (``near_pad_px``) and a live track's predicted box is at least ``near_height_fraction`` of the
        image tall (a person within about 1.5 m: their legs cut by the image's bottom edge)."""
        if self.near_pad_px <= 0:
            return False
        tall = self.near_height_fraction * image_height_px
        return any(box[3] - box[1] + 1 >= tall for box in self.tracker.live_boxes(time_s))

    def remember(self, grey, time_s):
        """Every grey frame that comes in, published or not: a late detection is carried through them."""
        self.box_flow.remember(grey, time_s)

    def start_flow(self, grey, time_s, detections):
        """A finished detection of the grey frame taken at ``time_s``: the flow carries these boxes now."""
        self.box_flow.start(grey, time_s, detections)

    def flow_due(self, newest_s, new_detection):
        """Whether the newest frame (taken at ``newest_s``) is to be published now with the carried boxes.

        Never while the detector has stalled (its last detection is of a frame more than the flow's
        ``max_carry_s`` older): the flow would drop every box for its age and publish the frame empty,
        which the identifier, the controller and the belief read as a frame in which nobody was seen.
        Nothing is published instead: the people input ages, and the controller's watchdog stops the
        robot, as for a detector that died."""
        flow = self.box_flow
        if flow.key_s is not None and newest_s - flow.key_s > flow.max_carry_s:
            return False
        return self.schedule.wanted(newest_s, new_detection, flow.previous_s)

    def carry(self, grey, time_s):
        """The boxes carried into the grey frame taken at ``time_s``, which is then the last published."""
        detections = self.box_flow.carry(grey, time_s)
        self.schedule.published(time_s)
        return detections

    def restart(self):
        """The clock jumped back: a fresh flow and a new order of frames."""
        if self._new_box_flow is not None:
            self.box_flow = self._new_box_flow()
        self.schedule.restart()
        self._previous_detect_s = None


class NewestFrameDetection:
    """nodes/person_detector's composition for a clock stepped frame by frame (the lockstep runner),
    without threads, over the node's own steps (DetectionSteps): the detector takes the newest frame
    whenever it is free and is then busy for ``detection_s`` of that clock (the frames arriving meanwhile
    are not detected); its boxes, tracked at their frame's time, are ready at the first frame at least
    ``detection_s`` later. With a box flow they are carried into that newest frame and published at once,
    and the newest frames between detections get the carried boxes at most ``flow_rate_hz`` a second
    (FlowSchedule), as the node's flow thread does; without one, a detection is passed on with the frame
    it was detected in. ``detection_s`` 0: every frame is detected and its boxes are ready with it (no
    latency). ``NewestFrameDetection.of(steps, detection_s)`` runs given steps (the lockstep runner's, from
    ``detection_steps_from_params`` as the node's); the constructor builds them from their parts.

    ``step(frame, image, time_s)`` takes one camera frame (``frame`` is the caller's record of it,
    handed back with its boxes; ``image`` BGR uint8) and returns [(frame, detections)] to pass on now,
    oldest first (at most two: a late detection without flow, then the newest frame's boxes)."""

    def __init__(self, detector, tracker, box_flow=None, flow_rate_hz=15.0, detection_s=0.0):
        self._begin(DetectionSteps(detector, tracker, box_flow, flow_rate_hz), detection_s)

    @classmethod
    def of(cls, steps, detection_s=0.0):
        stage = cls.__new__(cls)
        stage._begin(steps, detection_s)
        return stage

    def _begin(self, steps, detection_s):
        if detection_s < 0:
            raise ValueError('detection_s must be >= 0, got %r' % detection_s)
        self.steps = steps
        self.detection_s = float(detection_s)
        self.pending = None         # (frame, grey or None, time_s, detections, ready_s) being detected
        self.detected = 0           # frames through the detector

    detector = property(lambda self: self.steps.detector)
    tracker = property(lambda self: self.steps.tracker)
    box_flow = property(lambda self: self.steps.box_flow)
    schedule = property(lambda self: self.steps.schedule)

    def step(self, frame, image, time_s):
        out = []
        new_detection = False
        steps = self.steps
        grey = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY) if steps.flows else None
        if steps.flows:
            steps.remember(grey, time_s)
        if self.pending is not None and time_s >= self.pending[4] - 1e-9:
            new_detection = self._ready(self.pending, out)
            self.pending = None
        if self.pending is None:
            detections = steps.detect(image, time_s)
            self.detected += 1
            self.pending = (frame, grey, float(time_s), detections, time_s + self.detection_s)
            if self.detection_s <= 0.0:
                new_detection = self._ready(self.pending, out) or new_detection
                self.pending = None
        if steps.flows and steps.flow_due(time_s, new_detection):
            out.append((frame, steps.carry(grey, time_s)))
        return out

    def _ready(self, pending, out):
        """A finished detection: to the flow (True), or passed on with its own frame (False)."""
        frame, grey, detected_s, detections, _ = pending
        if not self.steps.flows:
            out.append((frame, detections))
            return False
        self.steps.start_flow(grey, detected_s, detections)
        return True
