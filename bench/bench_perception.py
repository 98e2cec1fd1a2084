#!/usr/bin/python3
"""Perception benchmark: detector backends, HSV identification, depth position, whole pipeline.

Input: frames of vtest.avi (Debian's opencv-doc) resized to 640x480. vtest has no
depth, so each frame gets a synthetic registered depth image: every SSD box a person
surface at the depth a 1.7 m person of that box height would have (pinhole, 60 deg
HFoV; clipped to 7.5 m as vtest's walkers are far), in front of a wall at 8.5 m, with
2 cm noise and 5 % NaN holes; it exercises the same code at a realistic pixel count.
Times are wall-clock per frame on this machine (2 cores shared with whatever else
runs): each section is timed over ``--repeats`` passes and the least disturbed pass
(lowest median) is reported, with every pass's median and the load average.
``cpu_ms_median`` is the CPU time of all threads per frame: the cost of a frame,
which other load does not inflate as it does the wall-clock times.
Writes results/bench/perception.json.
"""
import argparse
import json
import math
import os
import platform
import sys
import time

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package
from person_follower.perception.detector import make_detector  # noqa: E402
from person_follower.perception.identifier import (ColourIdentifier, HsvRange, TargetSelector,  # noqa: E402
                                                   TorsoRoi)
from person_follower.perception.pipeline import TargetIdentification  # noqa: E402
from person_follower.perception.position import (CameraIntrinsics, DepthPositionEstimator,  # noqa: E402
                                                 optical_frame_in_map, transform_points)
from person_follower.perception.tracker import PersonTracker  # noqa: E402

VTEST = '/usr/share/doc/opencv-doc/examples/data/vtest.avi'
MODEL_DIR = os.path.join(ROOT, 'models', 'ssdlite_person')
FX = 320.0 / math.tan(math.radians(30.0))
CAMERA = CameraIntrinsics(FX, FX, 320.0, 240.0, width=640, height=480)
RED = HsvRange((170, 80, 50), (10, 255, 255))   # the red jackets of vtest


def load_frames(count):
    capture = cv2.VideoCapture(VTEST)
    total = int(capture.get(cv2.CAP_PROP_FRAME_COUNT)) or 795
    step = max(1, total // count)
    frames, index = [], 0
    while len(frames) < count:
        ok, frame = capture.read()
        if not ok:
            break
        if index % step == 0:
            frames.append(cv2.resize(frame, (640, 480)))
        index += 1
    return frames


def synthetic_depth(detections, rng):
    depth = np.full((480, 640), 8.5, np.float32)
    for d in sorted(detections, key=lambda d: d.height_px):   # taller (nearer) drawn last
        # vtest's walkers are 9-15 m away by this rule: clip into the sensor's range.
        depth[d.v_min:d.v_max + 1, d.u_min:d.u_max + 1] = min(7.5, FX * 1.7 / d.height_px)
    depth += rng.normal(0.0, 0.02, depth.shape).astype(np.float32)
    depth[rng.random(depth.shape) < 0.05] = np.nan
    return depth


def stats_ms(samples_s):
    ms = np.asarray(samples_s) * 1e3
    median = float(np.median(ms))
    return {'median_ms': round(median, 3), 'p90_ms': round(float(np.percentile(ms, 90)), 3),
            'fps': round(1e3 / median, 1) if median > 0 else None}


def best_pass(passes):
    """The pass with the lowest median (the least disturbed by other work on the machine)."""
    return min(passes, key=np.median)


def time_detector(detector, frames, repeats):
    passes, counts, cpu_s = [], [], []
    for _ in range(repeats):
        times = []
        for frame in frames:
            start, start_cpu = time.perf_counter(), time.process_time()
            found = detector.detect(frame)
            times.append(time.perf_counter() - start)
            cpu_s.append(time.process_time() - start_cpu)
            counts.append(len(found))
        passes.append(times)
    result = stats_ms(best_pass(passes))
    result['cpu_ms_median'] = round(float(np.median(cpu_s)) * 1e3, 3)
    result['persons_per_frame_median'] = float(np.median(counts))
    result['pass_medians_ms'] = [round(float(np.median(p)) * 1e3, 3) for p in passes]
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--frames', type=int, default=200)
    parser.add_argument('--threads', type=int, default=2)
    parser.add_argument('--repeats', type=int, default=2,
                        help='timed passes over the frames; the least disturbed one is reported')
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench', 'perception.json'))
    args = parser.parse_args()
    cv2.setNumThreads(args.threads)
    frames = load_frames(args.frames)
    rng = np.random.default_rng(0)

    ssd = make_detector('ssd', model_path=os.path.join(MODEL_DIR, 'frozen_inference_graph.pb'),
                        graph_path=os.path.join(MODEL_DIR, 'ssdlite_person.pbtxt'), num_threads=args.threads)
    start = time.perf_counter()
    ssd.warm_up()
    warm_up_ms = (time.perf_counter() - start) * 1e3
    hog = make_detector('hog')
    results = {'frames': len(frames), 'threads': args.threads, 'image': '640x480 (vtest.avi resized)',
               'load_average_1min_before': round(os.getloadavg()[0], 2),
               'repeats': args.repeats,
               'detector': {'ssd': time_detector(ssd, frames, args.repeats),
                            'hog': time_detector(hog, frames, args.repeats)}}
    results['detector']['ssd']['warm_up_ms'] = round(warm_up_ms, 1)

    roi = TorsoRoi()
    identifier = ColourIdentifier(RED, roi)
    estimator = DepthPositionEstimator(roi)
    camera_to_map = optical_frame_in_map((0.0, 0.0), 1.47, 0.0)
    # vtest was not filmed by a level camera 1.47 m up, so the feet check would (rightly)
    # find the synthetic depth inconsistent and drop every position; it costs the same
    # either way, so it is switched off here to time the whole locate path.
    core = TargetIdentification(identifier, estimator, TargetSelector(), max_feet_height_m=float('inf'),
                                identity_model='hsv')
    tracker = PersonTracker()
    identify_passes, locate_passes, pipeline_passes, people, pipeline_cpu_s = [], [], [], [], []
    for _ in range(args.repeats):
        identify_s, locate_s, pipeline_s = [], [], []
        tracker.reset()
        core.selector.reset()
        for k, frame in enumerate(frames):
            detections = ssd.detect(frame)
            depth = synthetic_depth(detections, rng)
            boxes = [(d.u_min, d.v_min, d.u_max, d.v_max) for d in detections]

            start = time.perf_counter()
            estimates = [estimator.estimate(depth, box, CAMERA) for box in boxes]
            points = [e.point for e in estimates if e is not None]
            if points:
                transform_points(np.array(points), *camera_to_map)
            locate_s.append(time.perf_counter() - start)

            start = time.perf_counter()
            for box, estimate in zip(boxes, estimates):
                identifier.match(frame, box, estimate.roi if estimate is not None else None)
            identify_s.append(time.perf_counter() - start)

            # The whole Node 1 chain on the frame, as the two nodes run it.
            start, start_cpu = time.perf_counter(), time.process_time()
            tracked = tracker.update(ssd.detect(frame), k / 30.0)
            observations, _ = core.process(frame, depth, tracked, CAMERA, camera_to_map, k / 30.0)
            pipeline_s.append(time.perf_counter() - start)
            pipeline_cpu_s.append(time.process_time() - start_cpu)
            people.append(sum(o.has_position for o in observations))
        identify_passes.append(identify_s)
        locate_passes.append(locate_s)
        pipeline_passes.append(pipeline_s)
    identify_s, locate_s = best_pass(identify_passes), best_pass(locate_passes)
    pipeline_s = best_pass(pipeline_passes)

    results['identifier'] = {k: v for k, v in stats_ms(identify_s).items() if k != 'fps'}
    results['position'] = {k: v for k, v in stats_ms(locate_s).items() if k != 'fps'}
    results['position']['located_per_frame_median'] = float(np.median(people))
    pipeline = stats_ms(pipeline_s)
    results['pipeline'] = {'median_ms': pipeline['median_ms'], 'p90_ms': pipeline['p90_ms'],
                           'fps': pipeline['fps'],
                           'goal_fps': 30.0, 'meets_goal': bool(pipeline['fps'] and pipeline['fps'] >= 30.0),
                           'pass_medians_ms': [round(float(np.median(p)) * 1e3, 3) for p in pipeline_passes],
                           # CPU time of all threads: what a frame costs, whatever else runs.
                           'cpu_ms_median': round(float(np.median(pipeline_cpu_s)) * 1e3, 3)}
    results['load_average_1min_after'] = round(os.getloadavg()[0], 2)
    results['machine'] = {'cpus': os.cpu_count(), 'processor': platform.processor() or platform.machine(),
                          'opencv': cv2.__version__}
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(results, f, indent=2)
    print(json.dumps(results, indent=2))
    return 0


if __name__ == '__main__':
    sys.exit(main())
