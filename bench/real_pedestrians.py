"""The trajectory models on real pedestrian tracks: the ETH/UCY benchmark's train splits.

Data (test/data/eth_ucy/README.md): biwi_eth_train.txt (ETH) and the first part of
crowds_zara01_train.txt (UCY Zara 1), from StanfordASL/Trajectron-plus-plus (MIT).
Each line is frame, pedestrian id, x, y (m); annotations every 10 frames, 2.5 Hz.

Two protocols, every window of a pedestrian's contiguous track (stride one annotation):
- ``standard_8_12``: 8 observed positions (3.2 s), 12 predicted (4.8 s), 0.4 s apart.
- ``paper_25hz``: the paper's setting, m = 50 positions at 25 Hz (1.96 s) and
  n = 100 predicted at 25 Hz (4 s). The 2.5 Hz annotations are resampled to 25 Hz
  for the history by linear interpolation (the only honest resampling: it adds no
  information); the prediction is scored only where there is a real annotation, at
  0.4, 0.8, ..., 4.0 s ahead (10 points), so no interpolated truth is used.
ADE: mean displacement error over the scored points; FDE: at the last one (m), mean
over windows, per scene and pooled over both.

The scenes are open squares and a sidewalk: there is no map of their obstacles. The
models that need a map get an open one (every cell free, 15 m round the tracks);
``belief`` gets none: without walls its particles walk on at the track's velocity
with a diffusing heading, so its mean is a damped constant-velocity prediction.
"""
import os

import numpy as np

from follower_nav.map_io import FREE, OccupancyMap
from person_follower.prediction import make_predictor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, 'test', 'data', 'eth_ucy')
SCENES = {'eth': 'biwi_eth_train.txt', 'zara1': 'crowds_zara01_train.txt'}
FRAME_STEP = 10
ANNOTATION_S = 0.4
PAPER_RATE_S = 0.04
PAPER_HISTORY = 50
PAPER_PREDICTED = 100
OPEN_MAP_MARGIN_M = 15.0
OPEN_MAP_RESOLUTION_M = 0.2

# label: (predictor name, axis_constraint); every regression model as configured (eq. 7 on)
# and without the hold, as the issue asks.
MODELS = {
    'lr': ('lr', True),
    'lr_no_hold': ('lr', False),
    'lr_map': ('lr_map', True),
    'cv_map': ('cv_map', True),
    'constant_velocity': ('constant_velocity', True),
    'constant_velocity_no_hold': ('constant_velocity', False),
    'vblr': ('vblr', True),
    'vblr_no_hold': ('vblr', False),
    'map_aware': ('map_aware', True),
    'belief': ('belief', True),
}


def load_tracks(path):
    """{pedestrian id: [(frames (k,), xy (k, 2)) per contiguous run]} of one file."""
    data = np.loadtxt(path)
    tracks = {}
    for pid in np.unique(data[:, 1]):
        rows = data[data[:, 1] == pid]
        rows = rows[np.argsort(rows[:, 0])]
        breaks = np.nonzero(np.diff(rows[:, 0]) != FRAME_STEP)[0] + 1
        tracks[int(pid)] = [(run[:, 0], run[:, 2:4]) for run in np.split(rows, breaks)]
    return tracks, data


def open_map(points_xy):
    """An OccupancyMap with every cell free, OPEN_MAP_MARGIN_M round the points."""
    low = points_xy.min(axis=0) - OPEN_MAP_MARGIN_M
    high = points_xy.max(axis=0) + OPEN_MAP_MARGIN_M
    shape = np.ceil((high - low) / OPEN_MAP_RESOLUTION_M).astype(int)
    return OccupancyMap(np.full((shape[1], shape[0]), FREE, dtype=np.int8), OPEN_MAP_RESOLUTION_M,
                        (low[0], low[1], 0.0))


def standard_windows(tracks, observed=8, predicted=12):
    """[(history times, history xy, scored future xy, indices of the prediction scored)]."""
    out = []
    for runs in tracks.values():
        for frames, xy in runs:
            for start in range(0, len(frames) - observed - predicted + 1):
                times = frames[start:start + observed] / FRAME_STEP * ANNOTATION_S
                out.append((times, xy[start:start + observed], xy[start + observed:start + observed + predicted],
                            np.arange(predicted)))
    return out


def paper_windows(tracks, future=10):
    """Windows of the paper's setting: 50 positions at 25 Hz resampled from the last 2 s of
    annotations, scored at the next `future` annotations (0.4 s ... 4.0 s ahead)."""
    span = int(round((PAPER_HISTORY - 1) * PAPER_RATE_S / ANNOTATION_S + 0.4999))   # annotations spanned (5)
    out = []
    scored = np.round(np.arange(1, future + 1) * ANNOTATION_S / PAPER_RATE_S).astype(int) - 1   # 9, 19, ..., 99
    for runs in tracks.values():
        for frames, xy in runs:
            annotated_s = frames / FRAME_STEP * ANNOTATION_S
            for last in range(span, len(frames) - future):
                t_last = annotated_s[last]
                times = t_last - PAPER_RATE_S * np.arange(PAPER_HISTORY)[::-1]
                seg = slice(last - span, last + 1)
                history = np.column_stack([np.interp(times, annotated_s[seg], xy[seg, 0]),
                                           np.interp(times, annotated_s[seg], xy[seg, 1])])
                out.append((times, history, xy[last + 1:last + 1 + future], scored))
    return out


def predict_path(label, predictor, times, history, occupancy_map):
    name = MODELS[label][0]
    if name == 'belief':
        result = predictor.extrapolate(times, history)
    elif name == 'map_aware':
        result = predictor.predict(times, history, occupancy_map)
    elif name in ('lr_map', 'cv_map'):
        result = predictor.extrapolate(times, history, occupancy_map)
    else:
        result = predictor.extrapolate(times, history)
    return result.path_m if result.success else None


def evaluate(windows, num_predicted, occupancy_map, labels=None):
    """{label: {ade_m, fde_m, windows, failures}} over the windows."""
    out = {}
    for label in labels or MODELS:
        name, axis_constraint = MODELS[label]
        predictor = make_predictor(name, axis_constraint=axis_constraint, num_predicted=num_predicted,
                                   min_points=3, goal_clearance_m=0.0)
        ade, fde, failures = [], [], 0
        for times, history, future, scored in windows:
            path = predict_path(label, predictor, times, history, occupancy_map)
            if path is None:
                failures += 1
                continue
            errors = np.hypot(*(path[scored] - future).T)
            ade.append(errors.mean())
            fde.append(errors[-1])
        out[label] = dict(ade_m=round(float(np.mean(ade)), 4) if ade else None,
                          fde_m=round(float(np.mean(fde)), 4) if fde else None,
                          windows=len(windows), failures=failures)
    return out


def run(labels=None, verbose=True):
    """The report: per protocol, per scene and pooled."""
    report = dict(description=__doc__.strip().split('\n\n')[0].replace('\n', ' '),
                  source='StanfordASL/Trajectron-plus-plus@40dec06e9cfef9e0d5f5ec69da2c4058a556bba9, '
                         'experiments/pedestrians/raw/{hotel/train/biwi_eth_train.txt, '
                         'eth/train/crowds_zara01_train.txt (first 47998 characters)}; MIT licence; see '
                         'test/data/eth_ucy/README.md')
    for protocol, make_windows, num_predicted in (('standard_8_12', standard_windows, 12),
                                                  ('paper_25hz', paper_windows, PAPER_PREDICTED)):
        block = {}
        pooled = {}
        for scene, filename in SCENES.items():
            tracks, data = load_tracks(os.path.join(DATA, filename))
            windows = make_windows(tracks)
            block[scene] = evaluate(windows, num_predicted, open_map(data[:, 2:4]), labels)
            for label, row in block[scene].items():
                acc = pooled.setdefault(label, [0.0, 0.0, 0, 0])
                n = row['windows'] - row['failures']
                if n:
                    acc[0] += row['ade_m'] * n
                    acc[1] += row['fde_m'] * n
                acc[2] += n
                acc[3] += row['failures']
            if verbose:
                print('  %s %s: %d windows' % (protocol, scene, len(windows)), flush=True)
        block['pooled'] = {label: dict(ade_m=round(a / n, 4) if n else None, fde_m=round(f / n, 4) if n else None,
                                       windows=n + fails, failures=fails)
                           for label, (a, f, n, fails) in pooled.items()}
        if verbose:
            for label, row in block['pooled'].items():
                print('  %-14s %-26s ADE %.3f m  FDE %.3f m  (%d windows, %d failed)'
                      % (protocol, label, row['ade_m'], row['fde_m'], row['windows'], row['failures']), flush=True)
        report[protocol] = block
    return report
