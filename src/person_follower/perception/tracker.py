"""Multi-person tracking by detection: track ids that stay with a person across frames.

Each track carries a constant-velocity alpha-beta filter on its box centre (plus a
smoothed box size). Every frame, tracks are predicted to the frame time and matched to
the detections by the Hungarian method (scipy's ``linear_sum_assignment``) on a cost
mixing the overlap (1 - IoU) and the centre distance in units of box height (scale
invariant: a far, small person moves few pixels). Pairs failing both gates are not
matched; unmatched detections start new tracks; a track unseen for longer than
``max_unseen_s`` is dropped.
"""
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from person_follower.geometry import iou

_INFEASIBLE = 1e6


@dataclass
class Track:
    track_id: int
    center: np.ndarray          # (c_u, c_v) px, filtered
    velocity: np.ndarray        # px/s
    size: np.ndarray            # (width, height) px, smoothed
    last_time_s: float
    hits: int = 1

    def predicted_box(self, time_s):
        dt = max(0.0, time_s - self.last_time_s)
        c = self.center + self.velocity * dt
        half = 0.5 * self.size
        return np.array([c[0] - half[0], c[1] - half[1], c[0] + half[0], c[1] + half[1]])


class PersonTracker:
    """Assigns persistent ``track_id`` to detections (objects with u/v corners)."""

    def __init__(self, iou_weight=0.5, min_iou=0.1, max_center_distance_heights=0.6,
                 alpha=0.6, beta=0.2, size_smoothing=0.5, max_unseen_s=1.0, max_speed_px_s=2000.0):
        if not 0.0 <= iou_weight <= 1.0:
            raise ValueError('iou_weight must be in [0, 1], got %r' % iou_weight)
        if not (0.0 < alpha <= 1.0 and 0.0 <= beta <= 1.0 and 0.0 <= size_smoothing < 1.0):
            raise ValueError('filter gains: alpha in (0, 1], beta in [0, 1], size_smoothing in [0, 1)')
        if max_center_distance_heights <= 0 or max_unseen_s <= 0:
            raise ValueError('max_center_distance_heights and max_unseen_s must be > 0')
        self.iou_weight = float(iou_weight)
        self.min_iou = float(min_iou)
        self.max_center_distance_heights = float(max_center_distance_heights)
        self.alpha = float(alpha)
        self.beta = float(beta)
        self.size_smoothing = float(size_smoothing)
        self.max_unseen_s = float(max_unseen_s)
        self.max_speed_px_s = float(max_speed_px_s)
        self.tracks = []
        self._next_id = 0
        self._last_time_s = None

    def reset(self):
        self.tracks = []
        self._last_time_s = None

    def _cost(self, track, box, time_s):
        predicted = track.predicted_box(time_s)
        overlap = iou(predicted, box)
        center = np.array([0.5 * (box[0] + box[2]), 0.5 * (box[1] + box[3])])
        predicted_center = 0.5 * (predicted[:2] + predicted[2:])
        scale_px = max(1.0, 0.5 * (track.size[1] + (box[3] - box[1] + 1)))
        distance = float(np.linalg.norm(center - predicted_center)) / scale_px
        if overlap < self.min_iou and distance > self.max_center_distance_heights:
            return _INFEASIBLE
        normalised_distance = min(1.0, distance / self.max_center_distance_heights)
        return self.iou_weight * (1.0 - overlap) + (1.0 - self.iou_weight) * normalised_distance

    def live_boxes(self, time_s):
        """The predicted boxes (u_min, v_min, u_max, v_max) at ``time_s`` of the tracks seen within
        ``max_unseen_s`` before it. Does not update the tracks."""
        if time_s is None:
            return []
        return [t.predicted_box(time_s) for t in self.tracks if 0.0 <= time_s - t.last_time_s <= self.max_unseen_s]

    def supported(self, candidates, detections, time_s, min_iou=0.5):
        """The ``candidates`` (low-scored detections) that a live track vouches for: each overlapping the
        predicted box of a track seen within ``max_unseen_s`` with IoU >= ``min_iou``, a track that no
        detection of ``detections`` (the confident ones of the same frame) overlaps so, at most one
        candidate per track (highest confidence first). A person the tracker follows whose score dips
        under the threshold for a frame keeps their box; where nobody was tracked nothing changes (the
        second threshold of ByteTrack, Zhang et al. 2022, as a gate). Does not update the tracks."""
        if time_s is None or not candidates:
            return []
        predicted = self.live_boxes(time_s)
        confident = [(d.u_min, d.v_min, d.u_max, d.v_max) for d in detections]
        free = [box for box in predicted if all(iou(box, c) < min_iou for c in confident)]
        kept = []
        for candidate in sorted(candidates, key=lambda d: -d.confidence):
            if not free:
                break
            box = (candidate.u_min, candidate.v_min, candidate.u_max, candidate.v_max)
            overlaps = [iou(track_box, box) for track_box in free]
            best = int(np.argmax(overlaps))
            if overlaps[best] >= min_iou:
                kept.append(candidate)
                free.pop(best)
        return kept

    def update(self, detections, time_s):
        """Set ``track_id`` on every detection (in place) and return them.

        ``time_s`` is the frame time; a frame older than the previous one (time
        jumped back, e.g. a rosbag restarted) resets the tracker.
        """
        if self._last_time_s is not None and time_s < self._last_time_s:
            self.reset()
        self._last_time_s = time_s
        self.tracks = [t for t in self.tracks if time_s - t.last_time_s <= self.max_unseen_s]
        boxes = [np.array([d.u_min, d.v_min, d.u_max, d.v_max], dtype=float) for d in detections]

        matched_tracks, matched_dets = set(), set()
        if self.tracks and boxes:
            cost = np.array([[self._cost(t, b, time_s) for b in boxes] for t in self.tracks])
            for ti, di in zip(*linear_sum_assignment(cost)):
                if cost[ti, di] >= _INFEASIBLE:
                    continue
                self._correct(self.tracks[ti], boxes[di], time_s)
                detections[di].track_id = self.tracks[ti].track_id
                matched_tracks.add(ti)
                matched_dets.add(di)

        for di, box in enumerate(boxes):
            if di in matched_dets:
                continue
            track = Track(track_id=self._next_id,
                          center=np.array([0.5 * (box[0] + box[2]), 0.5 * (box[1] + box[3])]),
                          velocity=np.zeros(2), size=np.array([box[2] - box[0] + 1, box[3] - box[1] + 1]),
                          last_time_s=time_s)
            self._next_id += 1
            self.tracks.append(track)
            detections[di].track_id = track.track_id
        return detections

    def _correct(self, track, box, time_s):
        """Alpha-beta (constant-velocity) correction with the measured box centre."""
        dt = max(1e-6, time_s - track.last_time_s)
        predicted = track.center + track.velocity * dt
        measured = np.array([0.5 * (box[0] + box[2]), 0.5 * (box[1] + box[3])])
        residual = measured - predicted
        track.center = predicted + self.alpha * residual
        track.velocity = track.velocity + (self.beta / dt) * residual
        speed = float(np.linalg.norm(track.velocity))
        if speed > self.max_speed_px_s:  # one bad match must not fling the prediction away
            track.velocity *= self.max_speed_px_s / speed
        size = np.array([box[2] - box[0] + 1, box[3] - box[1] + 1])
        track.size = self.size_smoothing * track.size + (1.0 - self.size_smoothing) * size
        track.last_time_s = time_s
        track.hits += 1
