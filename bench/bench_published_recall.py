#!/usr/bin/python3
"""The person detector's published boxes in lockstep, against the simulator's true boxes, and why each miss.

perception_ssd_sim (make test-ssd) counts the boxes nodes/person_detector publishes: each detection as soon as
it is ready and, between detections, the newest frames with its boxes carried there by optical flow. A
detection is ready ``--latency`` seconds after its frame (0.30-0.45 s in that rostest under load), so every
published box is that much or more older than its frame. This runs the node's own steps
(NewestFrameDetection over DetectionSteps, built from config/person_detector.yaml as the node builds them) on
a scene in lockstep with the robot standing, at a fixed latency: deterministic, whatever the machine's load.
Counted as the rostest counts: people at 1-8 m with at least half of their figure in view, a published box at
IoU >= 0.5.

Each published miss is put down to what the detection it carries saw in its own frame (the key frame,
``published_miss_cause``):
  before the first detection         nothing detected yet;
  carried off the person             the key detection found them; the carried box drifted (IoU < 0.5);
  dropped by the flow                the key detection found them; no carried box near them;
  came into view since               not in the key frame at all;
  behind a nearer person             in the key frame, under half in view and overlapped by a nearer person:
                                     they came out between their frame and the published one;
  cut by the image or a wall         in the key frame under half in view, no nearer person on them;
  outside 1-8 m in the key frame     the distance changed across the counted range;
  missed in its frame, a nearer person on them / missed in its frame
                                     countable in the key frame and missed by the detector there.
Published precision: published boxes matched to a true box (IoU >= 0.5, any visible fraction) over all
published boxes; a box on nobody overlaps every true box by less than 0.1.

The detector's cost: SSD passes per detection (the whole frame, the near pass, second looks) and the wall and
CPU time of DetectionSteps.detect, with the 1-minute load before and after (timings depend on it; the counts
do not).

    bench/bench_published_recall.py [--scene test/ros/scenarios/ssd_walkers.yaml] [--latency 0.30]
        [--duration 40] [--crop-passes K] [--max-weak-steps N] [--out results/bench/published_recall.json]
"""
import argparse
import collections
import json
import os
import sys
import time

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package
from person_follower.geometry import iou, match_detections  # noqa: E402
from person_follower.perception.detector_config import (  # noqa: E402
    detection_steps_from_params, load_config, params_from_config)
from person_follower.perception.detector_flow import NewestFrameDetection  # noqa: E402
from person_follower.simulation.lockstep import LockstepRunner, Policy  # noqa: E402
from person_follower.simulation.scenario import load_scenario  # noqa: E402

MATCH_IOU = 0.5                    # a published box finds a person at this IoU (the rostest's)
NOBODY_IOU = 0.1                   # a box overlapping every true box less than this is on nobody
MIN_VISIBLE = 0.5                  # the rostest's counted people: at least half in view ...
DISTANCE_RANGE_M = (1.0, 8.0)      # ... within 1-8 m
CAMERA_RATE_HZ = 16.667            # perception_ssd_sim.test's camera (50 Hz physics / 3)


def corners(box):
    return (box.u_min, box.v_min, box.u_max, box.v_max)


def countable(truth_box):
    return (truth_box.visible_fraction >= MIN_VISIBLE
            and DISTANCE_RANGE_M[0] <= truth_box.distance_m <= DISTANCE_RANGE_M[1])


def overlaps(a, b):
    """Whether two inclusive pixel boxes share a pixel."""
    return min(a[2], b[2]) >= max(a[0], b[0]) and min(a[3], b[3]) >= max(a[1], b[1])


def published_miss_cause(person_id, key_truth, key_found_ids, best_published_iou):
    """Why a countable person missed in a published frame was missed, from the key frame (the frame of the
    detection whose boxes were published): ``key_truth`` its true boxes (None: nothing detected yet),
    ``key_found_ids`` the people its detection found (IoU >= MATCH_IOU), ``best_published_iou`` the best
    overlap of a published box with the person now. The causes are listed in the module's docstring."""
    if key_truth is None:
        return 'before the first detection'
    if person_id in key_found_ids:
        return 'carried off the person' if best_published_iou >= NOBODY_IOU else 'dropped by the flow'
    then = [b for b in key_truth if b.person_id == person_id]
    if not then:
        return 'came into view since'
    then = then[0]
    nearer_on_them = any(b.person_id != person_id and b.distance_m < then.distance_m
                         and overlaps(corners(b), corners(then)) for b in key_truth)
    if then.visible_fraction < MIN_VISIBLE:
        return 'behind a nearer person' if nearer_on_them else 'cut by the image or a wall'
    if not countable(then):
        return 'outside 1-8 m in the key frame'
    return 'missed in its frame, a nearer person on them' if nearer_on_them else 'missed in its frame'


class PassCounter:
    """Counts the detector's network passes (``forward`` calls: the whole frame, the near pass, each second
    look) and their wall time, by wrapping the detector's ``forward``."""

    def __init__(self, detector):
        self.passes = 0
        self.forward_s = 0.0
        inner = detector.forward

        def counted(*args, **kwargs):
            start = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                self.passes += 1
                self.forward_s += time.perf_counter() - start
        detector.forward = counted


class StandingDetector(Policy):
    """The robot standing; every camera frame through the node's steps at a fixed detection latency. Keeps
    each published frame with the key frame of its boxes, and each detection's own boxes."""

    def __init__(self, latency_s, crop_passes=None, max_weak_steps=None):
        if latency_s <= 0:
            raise ValueError('latency_s must be > 0 (the published boxes are the flow\'s), got %r' % latency_s)
        self.latency_s = float(latency_s)
        self.overrides = {} if crop_passes is None else {'ssd_crop_passes_max': int(crop_passes)}
        if max_weak_steps is not None:
            self.overrides['flow'] = dict(load_config()['flow'], max_weak_steps=int(max_weak_steps))

    def reset(self, setup):
        self.steps = detection_steps_from_params(params_from_config(backend='ssd', **self.overrides))
        self.stage = NewestFrameDetection.of(self.steps, self.latency_s)
        self.passes = PassCounter(self.steps.detector)
        self._detect, self.steps.detect = self.steps.detect, self._timed_detect
        self.published = []          # (frame time s, key frame time s, [box corners])
        self.detected = {}           # key frame time s -> [box corners] of its detection
        self.detect_wall_s, self.detect_cpu_s = [], []
        cv2.setNumThreads(1)         # lockstep: the counts, not the speed, are the result here

    def act(self, observation):
        if observation.image is not None:
            for frame_s, detections in self.stage.step(observation.time_s, observation.image, observation.time_s):
                self.published.append((frame_s, self.stage.box_flow.key_s, [corners(d) for d in detections]))
        return 0.0, 0.0

    def _timed_detect(self, image, time_s):
        """DetectionSteps.detect, timed, its boxes kept as the key frame's detection."""
        wall, cpu = time.perf_counter(), time.process_time()
        detections = self._detect(image, time_s)
        self.detect_wall_s.append(time.perf_counter() - wall)
        self.detect_cpu_s.append(time.process_time() - cpu)
        self.detected[round(time_s, 4)] = [corners(d) for d in detections]
        return detections


def count(published, detected, truth_at):
    """Published recall and precision, the SSD's recall on its own frames, boxes on nobody and the
    misses by cause (``published_miss_cause``) and by person; ``truth_at`` maps a frame time (rounded to
    0.1 ms) to its true boxes."""
    seen = found = boxes = matched = on_nobody = 0
    causes, by_person, ages = collections.Counter(), collections.defaultdict(lambda: [0, 0]), []
    key_found = {}
    for key_s, key_boxes in detected.items():
        truth = truth_at[key_s]
        flags, _ = match_detections([(1.0, b) for b in key_boxes], [corners(b) for b in truth], MATCH_IOU)
        key_found[key_s] = {b.person_id for b, hit in zip(truth, flags) if hit}
    own_seen = sum(countable(b) for key_s in detected for b in truth_at[key_s])
    own_found = sum(countable(b) for key_s in detected for b in truth_at[key_s] if b.person_id in key_found[key_s])
    for frame_s, key_s, published_boxes in published:
        truth = truth_at[round(frame_s, 4)]
        key = None if key_s is None else round(key_s, 4)
        flags, _ = match_detections([(1.0, b) for b in published_boxes], [corners(b) for b in truth], MATCH_IOU)
        boxes += len(published_boxes)
        matched += sum(flags)
        on_nobody += sum(all(iou(p, corners(b)) < NOBODY_IOU for b in truth) for p in published_boxes)
        if key is not None:
            ages.append(frame_s - key_s)
        for b, hit in zip(truth, flags):
            if not countable(b):
                continue
            seen += 1
            found += hit
            by_person[b.person_id][0] += 1
            by_person[b.person_id][1] += hit
            if not hit:
                best = max([iou(p, corners(b)) for p in published_boxes], default=0.0)
                causes[published_miss_cause(b.person_id, None if key is None else truth_at[key],
                                            key_found.get(key, set()), best)] += 1
    return {'published_recall': round(found / max(1, seen), 4), 'published_counts': [found, seen],
            'own_frames_recall': round(own_found / max(1, own_seen), 4), 'own_frames_counts': [own_found, own_seen],
            'published_precision': round(matched / max(1, boxes), 4), 'published_boxes': boxes,
            'boxes_on_nobody': on_nobody,
            'published_age_s_median': round(float(np.median(ages)), 3) if ages else None,
            'misses_by_cause': dict(causes.most_common()),
            'by_person': {p: {'seen': s, 'found': f} for p, (s, f) in sorted(by_person.items())}}


def run(scene, latency_s, duration_s, crop_passes=None, max_weak_steps=None):
    truth_at = {}

    def observe(world, observation, truth_boxes):
        if truth_boxes is not None:
            truth_at[round(observation.time_s, 4)] = truth_boxes

    policy = StandingDetector(latency_s, crop_passes, max_weak_steps)
    load_before = os.getloadavg()[0]
    LockstepRunner(load_scenario(scene), policy, seed=0, camera_rate_hz=CAMERA_RATE_HZ,
                   observer=observe).run(duration_s=duration_s, stop_when_successful=False)
    result = {'scene': os.path.relpath(os.path.abspath(scene), ROOT), 'latency_s': latency_s,
              'duration_s': duration_s, 'ssd_crop_passes_max': policy.steps.crop_passes_max,
              'flow_max_weak_steps': policy.steps.box_flow.max_weak_steps}
    result.update(count(policy.published, policy.detected, truth_at))
    detections = max(1, len(policy.detect_wall_s))
    result['cost'] = {
        'detections': len(policy.detect_wall_s), 'ssd_passes': policy.passes.passes,
        'ssd_passes_per_detection': round(policy.passes.passes / detections, 3),
        'second_looks': policy.steps.crop_passes,
        'ssd_pass_ms_mean': round(1e3 * policy.passes.forward_s / max(1, policy.passes.passes), 1),
        'detect_wall_ms_median': round(1e3 * float(np.median(policy.detect_wall_s)), 1),
        'detect_cpu_ms_median': round(1e3 * float(np.median(policy.detect_cpu_s)), 1),
        'opencv_threads': 1, 'load_1min_before': load_before, 'load_1min_after': os.getloadavg()[0]}
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--scene', default=os.path.join(ROOT, 'test', 'ros', 'scenarios', 'ssd_walkers.yaml'))
    parser.add_argument('--latency', type=float, default=0.30, help='s from a frame to its detection')
    parser.add_argument('--duration', type=float, default=40.0, help='simulated s (the rostest: 40)')
    parser.add_argument('--crop-passes', type=int, help='ssd_crop_passes_max (default: the YAML\'s)')
    parser.add_argument('--max-weak-steps', type=int, help='flow/max_weak_steps (default: the YAML\'s; 0: the flow '
                        'before session 22)')
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench', 'published_recall.json'))
    args = parser.parse_args()
    result = run(args.scene, args.latency, args.duration, args.crop_passes, args.max_weak_steps)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, 'w') as stream:
        json.dump(result, stream, indent=1)
    print(json.dumps(result, indent=1))


if __name__ == '__main__':
    main()
