#!/usr/bin/python3
"""Identification benchmark: the target identifier's core per frame, 1, 3 and 5 people in view.

The frames are the simulator's (lab_corridor, the robot at the start looking along
the lab, up to five people walking 1.5-5 m in front of it, two of them in the target's white
shirt; ``--people 1,3,5``: the target alone, then with the white twin and the red shirt, then
all five, each its own rendered frames); the detections are the simulator's boxes through the ground_truth backend
(2 px jitter) and the tracker. Timed: ``TargetIdentification.process`` — everyone's
depth position and height, the pixel ownership, the appearance descriptors and the
choice (what nodes/target_identifier runs per frame) — for the appearance model (after
its INIT) and for the paper's HSV model. Rendering, detection and tracking are not
timed. Each model is timed over ``--repeats`` passes; the least disturbed pass (lowest
median) is reported with every pass's median, the CPU time per frame and the load
average before and after (/proc/loadavg: the machine is shared).
Writes results/bench/identification.json (``by_people``: each count's figures; ``models``: the
largest count's, as before). Goal (issue 13): <= 5 ms per frame for 5 people.
"""
import argparse
import json
import math
import os
import platform
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package
from person_follower.evaluation.closed_loop import load_config  # noqa: E402
from person_follower.perception.detector import GroundTruthDetector  # noqa: E402
from person_follower.perception.identification_config import identification_from_config  # noqa: E402
from person_follower.perception.position import CameraIntrinsics, optical_frame_in_map  # noqa: E402
from person_follower.perception.tracker import PersonTracker  # noqa: E402
from person_follower.simulation.scenario import load_scenario  # noqa: E402
from person_follower.simulation.world import SimulationWorld  # noqa: E402

SCENE = '''name: bench_identification
map: %s
duration_s: 20.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
people:
%s'''
PEOPLE = ['''  - id: target
    path: [[1.2, 0.0], [4.2, 0.0]]
    speed_mps: 0.4
    start_delay_s: 1.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
''', '''  - id: white_twin
    path: [[3.0, -1.2], [3.0, 1.2], [3.0, -1.2]]
    speed_mps: 0.5
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [120, 100, 70]
    height_m: 1.68
''', '''  - id: red
    path: [[2.4, 1.0], [4.2, 1.0]]
    speed_mps: 0.3
    shirt_rgb: [200, 40, 40]
''', '''  - id: blue
    path: [[4.2, -1.0]]
    shirt_rgb: [40, 90, 200]
''', '''  - id: green
    path: [[4.2, 0.9], [3.6, -0.8]]
    speed_mps: 0.3
    shirt_rgb: [40, 160, 60]
''']


def loadavg():
    with open('/proc/loadavg') as f:
        return f.read().split()[:3]


def render_frames(count, rng, people=len(PEOPLE)):
    """(time, image, depth, detections, camera_to_map) of ``count`` frames at 25 Hz, the first ``people``
    of PEOPLE in the scene."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, 'scene.yaml')
        with open(path, 'w') as f:
            f.write(SCENE % (os.path.join(ROOT, 'maps', 'lab_corridor.yaml'), ''.join(PEOPLE[:people])))
        world = SimulationWorld(load_scenario(path))
    detector = GroundTruthDetector(jitter_px=2.0, seed=int(rng.integers(1 << 30)))
    tracker = PersonTracker()
    frames = []
    for k in range(count):
        t = k / 25.0
        # The robot turns slowly left and right (+-5 deg), as while tracking.
        w = 0.1 * math.sin(2.0 * math.pi * t / 6.0)
        world.step(0.04, 0.0, w)
        image, depth, truth = world.render_camera()
        detector.set_ground_truth(truth)
        detections = tracker.update(detector.detect(image), t)
        (x, y), yaw = world.camera_pose()
        camera = optical_frame_in_map((x, y), world.camera.height_m, yaw)
        frames.append((t, image, depth, detections, camera))
    cam = world.camera
    return frames, CameraIntrinsics(cam.fx, cam.fy, cam.cx, cam.cy, width=cam.width, height=cam.height)


def time_model(model, frames, intrinsics, repeats):
    passes = []
    for _ in range(repeats):
        config = load_config('target_identifier')
        config.update(surface_to_axis_m=0.2, identity_model=model, learn_colour_at_start=True)
        _, core = identification_from_config(config)
        # The depth positions (position.py, as before this model) are timed apart too.
        estimate, spent = core.estimator.estimate, []

        def timed_estimate(*args, **kwargs):
            start = time.perf_counter()
            result = estimate(*args, **kwargs)
            spent.append(time.perf_counter() - start)
            return result
        core.estimator.estimate = timed_estimate
        wall, cpu, people, chosen, positions = [], [], [], 0, []
        for t, image, depth, detections, camera in frames:
            learning = core.learning
            spent.clear()
            start, start_cpu = time.perf_counter(), time.process_time()
            _, target = core.process(image, depth, detections, intrinsics, camera, t)
            if not learning:
                wall.append(1e3 * (time.perf_counter() - start))
                positions.append(1e3 * sum(spent))
                cpu.append(1e3 * (time.process_time() - start_cpu))
                people.append(len(detections))
                chosen += target >= 0
        identify = np.array(wall) - np.array(positions)
        passes.append({'median_ms': float(np.median(wall)), 'p90_ms': float(np.percentile(wall, 90)),
                       'without_positions_median_ms': float(np.median(identify)),
                       'without_positions_p90_ms': float(np.percentile(identify, 90)),
                       'positions_median_ms': float(np.median(positions)),
                       'max_ms': float(np.max(wall)), 'cpu_ms_median': float(np.median(cpu)),
                       'frames': len(wall), 'people_median': float(np.median(people)),
                       'people_max': int(np.max(people)), 'target_chosen_frames': chosen})
    best = min(passes, key=lambda p: p['median_ms'])
    return dict(best, pass_medians_ms=[p['median_ms'] for p in passes])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--frames', type=int, default=200)
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--people', default='1,3,5', help='people counts in the scene, comma-separated (1-%d)'
                        % len(PEOPLE))
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench', 'identification.json'))
    args = parser.parse_args()
    counts = sorted({int(n) for n in args.people.split(',')})
    if not counts or counts[0] < 1 or counts[-1] > len(PEOPLE):
        parser.error('--people: counts from 1 to %d' % len(PEOPLE))
    result = {'machine': platform.node(), 'python': platform.python_version(), 'frames': args.frames,
              'loadavg_before': loadavg(), 'by_people': {}}
    for count in counts:
        frames, intrinsics = render_frames(args.frames, np.random.default_rng(args.seed), count)
        result['by_people'][str(count)] = {model: time_model(model, frames, intrinsics, args.repeats)
                                           for model in ('appearance', 'hsv')}
    result['models'] = result['by_people'][str(counts[-1])]
    result['loadavg_after'] = loadavg()
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(result, f, indent=2)
    for count in counts:
        for model, r in result['by_people'][str(count)].items():
            print('%d people, %-10s median %.2f ms, p90 %.2f, max %.2f, cpu %.2f ms (positions %.2f ms, the rest '
                  '%.2f / p90 %.2f); %d frames, %.0f detected (max %d); passes %s'
                  % (count, model, r['median_ms'], r['p90_ms'], r['max_ms'], r['cpu_ms_median'],
                     r['positions_median_ms'], r['without_positions_median_ms'], r['without_positions_p90_ms'],
                     r['frames'], r['people_median'], r['people_max'], ['%.2f' % m for m in r['pass_medians_ms']]))
    print('load average before %s, after %s -> %s' % (' '.join(result['loadavg_before']),
                                                      ' '.join(result['loadavg_after']), args.out))


if __name__ == '__main__':
    main()
