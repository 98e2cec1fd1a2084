"""Replay of recorded appearance-selector inputs (tools/record_identity_features.py).

An evaluation episode's features (INIT's descriptors, then every frame's candidates and the
controller's gates, with the judge's truth of which candidate is the target) through a fresh
selector built from config/target_identifier.yaml, as the pipeline builds it. Our own
renderer's features: no image is stored.
"""
import gzip
import json
import os
from types import SimpleNamespace

import numpy as np

from follower_nav.ros_params import read_config
from person_follower.evaluation.closed_loop import load_config
from person_follower.perception.appearance import AppearanceCandidate, Descriptor, PartDescriptor
from person_follower.perception.identification_config import TargetIdentifierParams, appearance_selector_from_params

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data', 'identity')


def load(name):
    with gzip.open(os.path.join(DATA, name), 'rt') as f:
        return json.load(f)


def part(p):
    if p is None:
        return None
    return PartDescriptor(np.asarray(p['h'], float), np.asarray(p['v'], float), int(p['n']))


def descriptor(d):
    if d is None:
        return None
    # Files recorded before the feet cue have no feet height: the cue is then absent (no evidence).
    return Descriptor(part(d['torso']), part(d['legs']), float(d['height_m']), bool(d['depth_placed']),
                      tuple(d.get('hidden', ())), float(d.get('feet_height_m', float('nan'))))


def candidate(c):
    by_box = descriptor(c['by_box'])
    return AppearanceCandidate(c['track_id'], descriptor(c['descriptor']),
                               None if c['xy'] is None else tuple(c['xy']), reliable=c['reliable'],
                               box=None if c['box'] is None else tuple(c['box']),
                               describe_by_box=(lambda: by_box) if by_box is not None else None,
                               width_m=float('nan') if c.get('width_m') is None else float(c['width_m']))


def selector(overrides=None):
    config = dict(load_config('target_identifier'), **(overrides or {}))
    return appearance_selector_from_params(read_config(TargetIdentifierParams, config))


def replay(recorded, sel=None):
    """Per frame (time_s, chosen index or -1, ambiguous, is_target flags, candidates) through ``sel``."""
    sel = sel or selector()
    init = recorded['init']
    sel.initialise([descriptor(d) for d in init['descriptors']], candidate(init['target']),
                   [candidate(o) for o in init['others']], init['time_s'],
                   [descriptor(d) for d in init['box_descriptors']])
    out = []
    for frame in recorded['frames']:
        candidates = [candidate(c) for c in frame['candidates']]
        gates = [SimpleNamespace(xy=(g[0], g[1]), radius_m=g[2]) for g in frame['gates']]
        chosen = sel.select(candidates, frame['time_s'], gates)
        out.append(SimpleNamespace(time_s=frame['time_s'], chosen=chosen, ambiguous=sel.ambiguous,
                                   is_target=[c['is_target'] for c in frame['candidates']], candidates=candidates))
    return out
