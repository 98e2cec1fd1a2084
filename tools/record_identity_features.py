#!/usr/bin/python3
"""Record what the appearance selector was given in one evaluation episode, for a unit test.

    tools/record_identity_features.py SCENARIO EPISODE OUT.json.gz --model MODEL --patience {natural,waits}
        [--until S] [--seed 1] [--config-dir DIR] [--no-randomise] [--detector ground_truth] [--detector-rate-hz 0]

Runs the episode as tools/evaluate.py does (paper/--model, ground_truth boxes or --detector ssd, the same
perturbation from seed, scenario and episode) with ``identity_model: appearance`` and writes,
up to ``--until`` seconds, INIT's descriptors and every frame's candidates (descriptor,
box-fraction descriptor, map position, box, reliability), the controller's gates, which
candidate the judge's truth says is the target (IoU >= 0.5 with the target's truth box) and
whether the target is in the image at all (``target_in_view``).
test/unit/identity_replay.py replays such a file through a fresh selector built from
config/target_identifier.yaml: features of our own renderer, no image is stored.
"""
import argparse
import gzip
import json
import os
import shutil
import sys
import tempfile

import yaml

from person_follower.evaluation.experiment import EpisodeSpec, run_spec
from person_follower.evaluation.judge import IOU_MATCH
from person_follower.geometry import iou
from person_follower.evaluation.metrics import time_key
from person_follower.perception import appearance

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def part(p):
    if p is None:
        return None
    return {'h': [round(float(x), 6) for x in p.histogram], 'v': [round(float(x), 6) for x in p.log_value],
            'n': int(p.pixels)}


def descriptor(d):
    if d is None:
        return None
    return {'torso': part(d.torso), 'legs': part(d.legs), 'height_m': float(d.height_m),
            'depth_placed': bool(d.depth_placed), 'hidden': list(d.hidden), 'feet_height_m': float(d.feet_height_m)}


def candidate(c):
    by_box = c.describe_by_box() if c.describe_by_box is not None else None
    return {'track_id': int(c.track_id), 'descriptor': descriptor(c.descriptor), 'by_box': descriptor(by_box),
            'xy': None if c.position_xy is None else [float(v) for v in c.position_xy],
            'reliable': bool(c.reliable), 'box': None if c.box is None else [int(v) for v in c.box],
            'width_m': None if c.width_m != c.width_m else round(float(c.width_m), 4)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('scenario')
    ap.add_argument('episode', type=int)
    ap.add_argument('out')
    ap.add_argument('--until', type=float, default=float('inf'))
    ap.add_argument('--seed', type=int, default=1)
    # --model and --patience have no default: a recording of another method or walker than the evaluation's traces
    # another episode (session 22: a lookalike_ahead recording made with the old default paper/lr, not the evaluated
    # paper/cv_map, fixed a choice the closed loop never made).
    ap.add_argument('--patience', choices=('natural', 'waits'), required=True,
                    help='the walkers, as tools/evaluate.py --patience (natural is its default)')
    ap.add_argument('--no-randomise', action='store_true', help='the scenario as written (as the ROS demo runs it)')
    ap.add_argument('--config-dir', default=os.path.join(ROOT, 'config'))
    ap.add_argument('--detector', choices=('ground_truth', 'ssd'), default='ground_truth')
    ap.add_argument('--detector-rate-hz', type=float, default=0.0,
                    help='as tools/evaluate.py: detections per second of sim time (0: every frame, no latency)')
    ap.add_argument('--model', required=True,
                    help='the paper strategy\'s predictor, as in tools/evaluate.py --methods paper/MODEL (cv_map: the '
                         'default method)')
    args = ap.parse_args(argv)
    work = tempfile.mkdtemp(prefix='identity_features_')
    try:
        config_dir = os.path.join(work, 'config')
        shutil.copytree(args.config_dir, config_dir)
        path = os.path.join(config_dir, 'target_identifier.yaml')
        with open(path) as f:
            values = yaml.safe_load(f)
        values['identity_model'] = 'appearance'
        with open(path, 'w') as f:
            yaml.safe_dump(values, f)
        recorded = {'scenario': args.scenario, 'episode': args.episode, 'seed': args.seed, 'init': None,
                    'frames': []}
        initialise, select = appearance.AppearanceSelector.initialise, appearance.AppearanceSelector.select

        def record_initialise(self, descriptors, target, others, time_s, box_descriptors=()):
            recorded['init'] = {'time_s': time_s, 'descriptors': [descriptor(d) for d in descriptors],
                                'box_descriptors': [descriptor(d) for d in box_descriptors],
                                'target': candidate(target), 'others': [candidate(o) for o in others]}
            return initialise(self, descriptors, target, others, time_s, box_descriptors)

        def record_select(self, candidates, time_s, extra_gates=()):
            if time_s <= args.until:
                recorded['frames'].append({'time_s': time_s, 'candidates': [candidate(c) for c in candidates],
                                           'gates': [[float(g.xy[0]), float(g.xy[1]), float(g.radius_m)]
                                                     for g in extra_gates]})
            return select(self, candidates, time_s, extra_gates)
        appearance.AppearanceSelector.initialise = record_initialise
        appearance.AppearanceSelector.select = record_select
        scenario = args.scenario
        if not os.path.exists(scenario):
            scenario = os.path.join(ROOT, 'scenarios', scenario + '.yaml')
        spec = EpisodeSpec(scenario, 'paper', args.model, args.episode, args.seed, randomise=not args.no_randomise,
                           patience=args.patience, config_dir=config_dir, detector=args.detector,
                           detector_rate_hz=args.detector_rate_hz)
        metrics, record = run_spec(spec, keep_record=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for frame in recorded['frames']:
        truth = record.truth_frames.get(time_key(frame['time_s']), [])
        target_boxes = [b.box for b in truth if b.is_target]
        frame['target_in_view'] = bool(target_boxes)     # the judge's truth: the target is in the image
        frame['truth'] = [[b.person_id, [int(v) for v in b.box], bool(b.is_target)] for b in truth]
        for c in frame['candidates']:
            c['is_target'] = bool(c['box'] is not None and target_boxes
                                  and iou(tuple(c['box']), target_boxes[0]) >= IOU_MATCH)
    recorded['episode_metrics'] = {k: metrics[k] for k in ('success', 'wrong_target_frames', 'tracking_rate', 'frames',
                                                           'tracked_frames')}
    with gzip.open(args.out, 'wt') as f:
        json.dump(recorded, f, separators=(',', ':'))
    print('%s: %d frames, episode %s' % (args.out, len(recorded['frames']), recorded['episode_metrics']))
    return 0


if __name__ == '__main__':
    sys.exit(main())
