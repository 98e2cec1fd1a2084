#!/usr/bin/python3
"""Build the simulator's people sprite library from Debian's vtest.avi (package opencv-doc).

The video (768x576, 10 fps, 795 frames, Apache-2.0 / BSD-3-Clause with OpenCV's
samples) shows pedestrians crossing a courtyard. The steps, all deterministic:

1. background: the per-pixel median of every 4th frame;
2. foreground: pixels differing from it by more than FOREGROUND_THRESHOLD in any
   channel, opened and closed, split into connected components; person-sized ones
   (height, aspect, fill, clear of the frame border) are the candidates;
3. tracking: candidates linked frame to frame by the nearest foot point with a
   similar height; tracklets broken by an occlusion or a merge are joined again
   when one starts where and soon after the other ended;
4. per frame of a track: the mask of its largest component, holes filled, kept
   only when its height is within SIZE_TOLERANCE of the track's median and its
   upper body has no gap (a lamp post or another person cutting through it);
5. view from the walking direction in the image (towards the camera: front;
   away: back; across: left or right), from the foot point's motion;
6. gait cycles: in each run of good frames of one view, the stretch of
   CYCLE_FRAMES frames whose last frame leads back to its first best (mask IoU);
   the cycle frame with the legs closest together is the standing frame;
7. distinct people: joined tracks, kept when they overlap in time with every
   person already kept or differ from them in clothes (colour histograms);
8. output: each frame as a BGRA PNG cropped to the person (alpha from the mask,
   one pixel feathered), with its rows (head top, neck, hip, feet) and body axis
   column, listed in manifest.json with each file's sha256 and the manifest's
   own checksum.

Idempotent: nothing is done when the library in --out is complete, its
checksums hold and it was built by this builder's version (``sprites.BUILDER_VERSION``,
bumped with every change to what this script produces; ``--force`` rebuilds). The simulator refuses a missing or corrupt
library (person_follower.simulation.sprites).
"""
import argparse
import json
import os
import shutil
import sys

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package
from person_follower.simulation import sprites  # noqa: E402
from checksums import sha256_of  # noqa: E402  (tools/, this script's folder)

VIDEO = '/usr/share/doc/opencv-doc/examples/data/vtest.avi'
BACKGROUND_STRIDE = 4             # frames between the samples of the median background
FOREGROUND_THRESHOLD = 30         # grey levels, any channel
MIN_HEIGHT_PX, MAX_HEIGHT_PX = 56, 170
MIN_ASPECT, MAX_ASPECT = 0.18, 0.7        # width / height of a walking person's box
MIN_FILL = 0.3                    # mask pixels / box pixels
SPLIT_MIN_ASPECT = 0.45           # a wider component may be two people side by side ...
SPLIT_MAX_COVERAGE = 0.15         # ... split where an upper-body column is this empty
NEIGHBOUR_MIN_HEIGHT_PX = 20      # foreground blobs at least this tall count as something a person meets
ISOLATION_FRAMES = 3              # a sprite frame has no other blob touching the person within +-this many frames
ISOLATION_MARGIN = 0.15           # ... in the person's box grown by this fraction of its height
TORSO_WIDTH_TOLERANCE = 0.25      # a frame's torso width within this fraction of its track's median
MAX_TORSO_WIDTH = 0.42            # one person's torso (arms included) is narrower than this fraction of the height
BORDER_PX = 3                     # a candidate this close to the frame edge is cut off
LINK_RADIUS_HEIGHTS = 0.25        # frame to frame: foot point within this many heights
LINK_HEIGHT_CHANGE = 0.2          # frame to frame: height within this fraction
SAME_CLOTHES_LAB = 18.0           # linked candidates differ by less than this in mean CIELAB (upper body, legs)
JOIN_GAP_FRAMES = 12              # a track starting this soon after another ended ...
JOIN_RADIUS_HEIGHTS = 0.6         # ... this close to its end (+ its speed x gap) continues it
SIZE_TOLERANCE = 0.15             # a frame's height within this fraction of its track's median
UPPER_BODY_COVERAGE = 0.65        # columns of the central torso must be this full
STILL_HEIGHTS_PER_FRAME = 0.01    # foot point slower than this (heights per frame): standing
DIRECTION_FRAMES = 4              # walking direction from the foot point's motion over +-this many frames
FORESHORTENING = 2.0              # image motion along the line of sight is this much shorter than across it
MAX_TURN_RAD = 0.5                # the walking direction varies less than this within a cycle
CYCLE_FRAMES = (7, 15)            # gait cycle length searched, frames (a stride at 10 fps)
MIN_CYCLE_IOU = 0.6               # the cycle's last frame must lead back to its first this well
MASK_GRID = (24, 64)              # masks compared at this (width, height)
NECK_RANGE = (0.13, 0.21)         # the neck: the narrowest row this far below the head top (fractions of height)
MIN_PEOPLE = 8
DIFFERENT_LAB = 30.0              # people apart in time are distinct when a part's mean CIELAB differs more


def read_frames(video):
    capture = cv2.VideoCapture(video)
    if not capture.isOpened():
        raise RuntimeError('cannot open %s (Debian package opencv-doc)' % video)
    while True:
        ok, frame = capture.read()
        if not ok:
            break
        yield frame
    capture.release()


def median_background(video):
    samples = [frame for i, frame in enumerate(read_frames(video)) if i % BACKGROUND_STRIDE == 0]
    return np.median(np.stack(samples), axis=0).astype(np.uint8)


def foreground_mask(frame, background):
    diff = cv2.absdiff(frame, background).max(axis=2)
    mask = (diff > FOREGROUND_THRESHOLD).astype(np.uint8)
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, 3)))
    return cv2.morphologyEx(mask, cv2.MORPH_CLOSE, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5)))


def person_shaped(w, h, area):
    return MIN_HEIGHT_PX <= h <= MAX_HEIGHT_PX and MIN_ASPECT <= w / h <= MAX_ASPECT and area >= MIN_FILL * w * h


def split_side_by_side(component):
    """Two people walking side by side as one component: split at the emptiest upper-body column.

    Returns the component's column ranges [(c0, c1), ...] (one range when it is not split)."""
    h, w = component.shape
    upper = component[:int(0.55 * h)]
    coverage = upper.mean(axis=0)
    margin = int(MIN_ASPECT * h)
    if w < 2 * margin + 1:
        return [(0, w)]
    inner = coverage[margin:w - margin]
    cut = margin + int(np.argmin(inner))
    if coverage[cut] > SPLIT_MAX_COVERAGE or coverage[:cut].max() < 0.5 or coverage[cut:].max() < 0.5:
        return [(0, w)]
    return [(0, cut), (cut + 1, w)]


def clothes_colour(frame, box, mask):
    """Mean CIELAB colour of the upper body, the legs and the head (three 3-vectors) of a candidate."""
    x, y, w, h = box
    lab = cv2.cvtColor(frame[y:y + h, x:x + w], cv2.COLOR_BGR2LAB).astype(float)
    colours = []
    for lo, hi in ((0.15, 0.5), (0.55, 0.95), (0.0, 0.12)):
        part = mask[int(lo * h):int(hi * h)]
        pixels = lab[int(lo * h):int(hi * h)][part]
        colours.append(pixels.mean(axis=0) if len(pixels) else np.zeros(3))
    return np.array(colours)


def same_clothes(a, b):
    """Upper body and legs of about the same colour (the head changes from face to hair as people turn)."""
    return bool(np.linalg.norm(a['colour'][:2] - b['colour'][:2], axis=1).max() < SAME_CLOTHES_LAB)


def candidates(mask, frame):
    """Person-sized connected components (dicts with the box, foot point and the component's mask),
    and the boxes of every component of at least NEIGHBOUR_MIN_HEIGHT_PX (anything a person may meet)."""
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask)
    height, width = mask.shape
    found, blobs = [], []
    for label in range(1, count):
        x, y, w, h, area = (int(v) for v in stats[label])
        if h >= NEIGHBOUR_MIN_HEIGHT_PX:
            blobs.append((x, y, w, h))
        if not MIN_HEIGHT_PX <= h <= MAX_HEIGHT_PX:
            continue
        component = labels[y:y + h, x:x + w] == label
        parts = [(0, w)]
        if w / h > SPLIT_MIN_ASPECT:
            parts = split_side_by_side(component)
        for c0, c1 in parts:
            part = component[:, c0:c1]
            rows = np.flatnonzero(part.any(axis=1))
            cols = np.flatnonzero(part.any(axis=0))
            if rows.size == 0:
                continue
            part = part[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]
            px, py = x + c0 + int(cols[0]), y + int(rows[0])
            ph, pw = part.shape
            if not person_shaped(pw, ph, int(part.sum())):
                continue
            if px < BORDER_PX or py < BORDER_PX or px + pw > width - BORDER_PX or py + ph > height - BORDER_PX:
                continue
            box = (px, py, pw, ph)
            found.append({'box': box, 'foot': (px + 0.5 * pw, py + ph), 'mask': part, 'blob': (x, y, w, h),
                          'colour': clothes_colour(frame, box, part)})
    return found, blobs


def track(per_frame):
    """Greedy frame-to-frame association; returns tracks as lists of (frame index, candidate)."""
    finished, active = [], []
    for index, found in enumerate(per_frame):
        pairs = []
        for ti, trk in enumerate(active):
            _, last = trk[-1]
            h = last['box'][3]
            for ci, cand in enumerate(found):
                distance = float(np.hypot(cand['foot'][0] - last['foot'][0], cand['foot'][1] - last['foot'][1]))
                if (distance < LINK_RADIUS_HEIGHTS * h and abs(cand['box'][3] - h) < LINK_HEIGHT_CHANGE * h
                        and same_clothes(cand, last)):
                    pairs.append((distance, ti, ci))
        pairs.sort()
        taken_t, taken_c, still = set(), set(), []
        for _, ti, ci in pairs:
            if ti in taken_t or ci in taken_c:
                continue
            taken_t.add(ti)
            taken_c.add(ci)
            active[ti].append((index, found[ci]))
            still.append(active[ti])
        finished.extend(trk for ti, trk in enumerate(active) if ti not in taken_t)
        still.extend([(index, cand)] for ci, cand in enumerate(found) if ci not in taken_c)
        active = still
    return finished + active


def join_tracks(tracks):
    """Chains of tracks where each starts soon after, and near where, the previous one ended."""
    tracks = sorted(tracks, key=lambda t: t[0][0])
    chains = [[t] for t in tracks]
    merged = True
    while merged:
        merged = False
        for a in chains:
            end_index, end = a[-1][-1]
            tail = a[-1][-min(5, len(a[-1])):]
            span = max(1, tail[-1][0] - tail[0][0])
            speed = np.subtract(tail[-1][1]['foot'], tail[0][1]['foot']) / span
            best = None
            for b in chains:
                if b is a:
                    continue
                start_index, start = b[0][0]
                gap = start_index - end_index
                if not 1 <= gap <= JOIN_GAP_FRAMES:
                    continue
                expected = np.add(end['foot'], speed * gap)
                miss = float(np.hypot(*(np.subtract(start['foot'], expected))))
                h = end['box'][3]
                if (miss < JOIN_RADIUS_HEIGHTS * h and abs(start['box'][3] - h) < 2 * LINK_HEIGHT_CHANGE * h
                        and same_clothes(start, end)):
                    if best is None or miss < best[0]:
                        best = (miss, b)
            if best is not None:
                a.extend(best[1])
                chains.remove(best[1])
                merged = True
                break
    return [[item for trk in chain for item in trk] for chain in chains]


def clean_mask(mask):
    """The largest component of a candidate's mask, holes filled."""
    m = mask.astype(np.uint8)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(m)
    if count > 2:
        m = (labels == 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))).astype(np.uint8)
    padded = np.pad(m, 1)
    flood = padded.copy()
    cv2.floodFill(flood, None, (0, 0), 1)
    holes = (flood == 0)[1:-1, 1:-1]
    return (m.astype(bool) | holes)


def body_rows(mask):
    """(top, neck, hip, bottom) rows of a person's mask, relative to the mask."""
    rows = np.flatnonzero(mask.any(axis=1))
    top, bottom = int(rows[0]), int(rows[-1])
    h = bottom - top + 1
    widths = mask.sum(axis=1)
    lo, hi = top + int(NECK_RANGE[0] * h), top + int(NECK_RANGE[1] * h)
    neck = lo + int(np.argmin(widths[lo:hi + 1]))
    hip = top + int(round(sprites.HIP_FROM_TOP * h))
    return top, neck, hip, bottom


def upper_body_whole(mask, rows):
    """No gap through the torso: its central columns are mostly covered."""
    _, neck, hip, _ = rows
    torso = mask[neck:hip]
    if torso.size == 0:
        return False
    cols = np.flatnonzero(torso.any(axis=0))
    centre = 0.5 * (cols[0] + cols[-1])
    half = max(1, int(0.2 * (cols[-1] - cols[0] + 1)))
    central = torso[:, int(centre) - half:int(centre) + half + 1]
    return bool(central.mean(axis=0).min() >= UPPER_BODY_COVERAGE)


def axis_column(mask, rows):
    _, neck, hip, _ = rows
    cols = np.nonzero(mask[neck:hip])[1]
    return float(np.mean(cols)) if cols.size else 0.5 * mask.shape[1]


def normalised(mask, rows, axis_u):
    """The mask resampled to MASK_GRID, bottom-aligned, centred on the body axis, scaled by height."""
    top, _, _, bottom = rows
    h = bottom - top + 1
    grid_w, grid_h = MASK_GRID
    scale = grid_h / h
    m = np.array([[scale, 0.0, grid_w / 2.0 - scale * axis_u], [0.0, scale, -scale * top]])
    return cv2.warpAffine(mask.astype(np.uint8), m, (grid_w, grid_h), flags=cv2.INTER_NEAREST).astype(bool)


def iou(a, b):
    union = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / union) if union else 0.0


def walking_direction(track_items, k):
    """Walking direction around item k relative to the video camera's line of sight (rad, 0: away,
    pi/2: to the camera's left, as sprites.VIEW_ANGLES), or None when standing."""
    lo, hi = max(0, k - DIRECTION_FRAMES), min(len(track_items) - 1, k + DIRECTION_FRAMES)
    (i0, c0), (i1, c1) = track_items[lo], track_items[hi]
    if i1 == i0:
        return None
    du, dv = np.subtract(c1['foot'], c0['foot']) / float(i1 - i0)
    if np.hypot(du, dv) < STILL_HEIGHTS_PER_FRAME * c0['box'][3]:
        return None
    # The courtyard is seen from above at roughly 30 degrees: motion along the line of sight is
    # foreshortened about 2x in the image (up the image is away from the camera).
    return float(np.arctan2(-du, -FORESHORTENING * dv))


def nearest_view(direction):
    def gap(view):
        d = direction - sprites.VIEW_ANGLES[view]
        return abs(np.arctan2(np.sin(d), np.cos(d)))
    return min(sprites.VIEWS, key=gap)


def boxes_touch(a, b, margin):
    ax, ay, aw, ah = a
    bx, by, bw, bh = b
    return ax - margin < bx + bw and bx < ax + aw + margin and ay - margin < by + bh and by < ay + ah + margin


def isolated(index, cand, own_blobs, blobs_per_frame):
    """No other foreground blob near the person's box in the frames around: no merge, split or passer-by.

    ``own_blobs`` maps frame index -> the blob of this person's track in that frame; a
    frame where the track has no blob counts every blob near the box as another's."""
    margin = ISOLATION_MARGIN * cand['box'][3]
    for j in range(max(0, index - ISOLATION_FRAMES), min(len(blobs_per_frame), index + ISOLATION_FRAMES + 1)):
        for blob in blobs_per_frame[j]:
            if blob != own_blobs.get(j) and boxes_touch(cand['box'], blob, margin):
                return False
    return True


def torso_width(cand):
    _, neck, hip, _ = cand['rows']
    return float(np.median(cand['clean'][neck:hip].sum(axis=1)))


def analyse(video):
    background = median_background(video)
    found = [candidates(foreground_mask(frame, background), frame) for frame in read_frames(video)]
    per_frame = [f for f, _ in found]
    blobs_per_frame = [b for _, b in found]
    chains = join_tracks(track(per_frame))
    chains = [c for c in chains if len(c) >= CYCLE_FRAMES[0] * 2]
    people = []
    for chain in chains:
        own_blobs = {index: cand['blob'] for index, cand in chain}
        for k, (index, cand) in enumerate(chain):
            cand['direction'] = walking_direction(chain, k)
            m = clean_mask(cand['mask'])
            cand['clean'] = m
            cand['rows'] = body_rows(m)
            cand['axis_u'] = axis_column(m, cand['rows'])
            cand['grid'] = normalised(m, cand['rows'], cand['axis_u'])
        heights = np.array([c['rows'][3] - c['rows'][0] + 1 for _, c in chain], dtype=float)
        widths = np.array([torso_width(c) for _, c in chain])
        for k, (index, cand) in enumerate(chain):
            window = slice(max(0, k - 10), k + 11)
            height, width = np.median(heights[window]), np.median(widths[window])
            cand['good'] = (cand['direction'] is not None
                            and abs(heights[k] - height) <= SIZE_TOLERANCE * height
                            and abs(widths[k] - width) <= TORSO_WIDTH_TOLERANCE * width
                            and widths[k] <= MAX_TORSO_WIDTH * heights[k]
                            and upper_body_whole(cand['clean'], cand['rows'])
                            and isolated(index, cand, own_blobs, blobs_per_frame))
        cycles = find_cycles(chain)
        if cycles:
            people.append({'chain': chain, 'cycles': cycles})
    return background, people


def find_cycles(chain):
    """Per view, the best gait cycle in the chain: (loop iou, [items]).

    A cycle is CYCLE_FRAMES consecutive good frames of a person walking straight on
    (direction within MAX_TURN_RAD), whose frame after the last looks like the first;
    its view is that of its mean walking direction."""
    best = {}
    runs, run = [], []
    for index, cand in chain:
        if run and (not cand['good'] or index != run[-1][0] + 1):
            runs.append(run)
            run = []
        if cand['good']:
            run.append((index, cand))
    if run:
        runs.append(run)
    for run in runs:
        for length in range(CYCLE_FRAMES[0], CYCLE_FRAMES[1] + 1):
            for s in range(0, len(run) - length):
                directions = np.array([c['direction'] for _, c in run[s:s + length + 1]])
                mean = float(np.arctan2(np.sin(directions).mean(), np.cos(directions).mean()))
                turn = np.abs(np.arctan2(np.sin(directions - mean), np.cos(directions - mean))).max()
                if turn > MAX_TURN_RAD:
                    continue
                view = nearest_view(mean)
                score = iou(run[s][1]['grid'], run[s + length][1]['grid'])
                if score >= MIN_CYCLE_IOU and (view not in best or score > best[view][0]):
                    best[view] = (score, run[s:s + length])
    return best


def person_colour(person):
    """Median head, upper-body and leg colours over a person's cycle frames."""
    return np.median(np.array([c['colour'] for _, items in person['cycles'].values() for _, c in items]), axis=0)


def choose_people(people):
    """The largest set of pairwise distinct people, best covered first.

    Two chains are distinct when they overlap in time (two people at once) or look
    clearly different (head, upper body or legs differing by more than DIFFERENT_LAB
    in mean CIELAB); chains that may be one person seen at two times are never both
    taken. Among the largest such sets the best covered is taken (both a front and a
    back cycle, then either, then the number of views, then the loop closure), and
    its people are ordered the same way."""
    usable = [p for p in people if p['cycles']]
    for p in usable:
        p['span'] = (p['chain'][0][0], p['chain'][-1][0])
        p['colour'] = person_colour(p)
        views = set(p['cycles'])
        p['rank'] = (int({'front', 'back'} <= views), int(bool({'front', 'back'} & views)), len(views),
                     round(sum(s for s, _ in p['cycles'].values()), 6))
    usable.sort(key=lambda p: (p['rank'], -p['span'][0]), reverse=True)

    def distinct(p, q):
        overlap = p['span'][0] <= q['span'][1] and q['span'][0] <= p['span'][1]
        return overlap or np.linalg.norm(p['colour'] - q['colour'], axis=1).max() > DIFFERENT_LAB
    n = len(usable)
    compatible = [{j for j in range(n) if j != i and distinct(usable[i], usable[j])} for i in range(n)]

    def value(members):
        return (len(members), tuple(sum(usable[i]['rank'][k] for i in members) for k in range(4)))
    best = []

    def grow(members, candidates):          # Bron-Kerbosch without pivoting: n is about 20
        nonlocal best
        if not candidates:
            if value(members) > value(best):
                best = list(members)
            return
        if len(members) + len(candidates) < len(best):
            return
        for i in sorted(candidates):
            grow(members + [i], {j for j in candidates if j > i} & compatible[i])
            candidates = candidates - {i}
    grow([], set(range(n)))
    return [usable[i] for i in sorted(best)]


def sprite_image(frame, cand):
    """BGRA crop of a candidate: alpha from its cleaned mask, eroded by one pixel and feathered."""
    x, y, w, h = cand['box']
    mask = cand['clean'].astype(np.uint8) * 255
    pad = 2
    bgr = cv2.copyMakeBorder(frame[y:y + h, x:x + w], pad, pad, pad, pad, cv2.BORDER_REPLICATE)
    mask = cv2.copyMakeBorder(mask, pad, pad, pad, pad, cv2.BORDER_CONSTANT, value=0)
    core = cv2.erode(mask, np.ones((3, 3), np.uint8))
    alpha = cv2.GaussianBlur(core, (3, 3), 0)
    alpha = np.maximum(alpha, core)
    bgra = np.dstack([bgr, alpha])
    top, neck, hip, bottom = (r + pad for r in cand['rows'])
    return bgra, {'top': top, 'neck': neck, 'hip': hip, 'bottom': bottom,
                  'axis_u': round(cand['axis_u'] + pad, 2)}


def leg_spread(cand):
    top, _, _, bottom = cand['rows']
    h = bottom - top + 1
    feet = cand['clean'][bottom - int(0.2 * h):bottom + 1]
    cols = np.flatnonzero(feet.any(axis=0))
    return (cols[-1] - cols[0] + 1) / h if cols.size else 0.0


def write_library(out_dir, video, chosen, frames_by_index):
    tmp = out_dir + '.part'
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    people = []
    for number, person in enumerate(chosen):
        person_id = 'p%02d' % number
        views = {}
        for view in sorted(person['cycles']):
            score, items = person['cycles'][view]
            frames = []
            for k, (index, cand) in enumerate(items):
                bgra, meta = sprite_image(frames_by_index[index], cand)
                name = '%s_%s_%02d.png' % (person_id, view, k)
                path = os.path.join(tmp, name)
                if not cv2.imwrite(path, bgra, [cv2.IMWRITE_PNG_COMPRESSION, 9]):
                    raise RuntimeError('cannot write %s' % path)
                meta.update(file=name, sha256=sha256_of(path), source_frame=index)
                frames.append(meta)
            standing = int(np.argmin([leg_spread(c) for _, c in items]))
            views[view] = {'frames': frames, 'standing': standing, 'loop_iou': round(score, 3)}
        people.append({'id': person_id, 'source_frames': list(person['span']), 'views': views})
    manifest = {
        'format_version': sprites.FORMAT_VERSION,
        'source': {'video': os.path.basename(video), 'sha256': sha256_of(video),
                   'package': 'opencv-doc (Debian), Apache-2.0 / BSD-3-Clause'},
        'builder': 'tools/build_sprites.py',
        'people': people,
    }
    if sprites.BUILDER_VERSION != 1:          # version 1 manifests carry none (sprites.BUILDER_VERSION)
        manifest['builder_version'] = sprites.BUILDER_VERSION
    manifest['checksum'] = sprites.manifest_checksum(manifest)
    with open(os.path.join(tmp, sprites.MANIFEST), 'w') as f:
        json.dump(manifest, f, indent=1, sort_keys=True)
    shutil.rmtree(out_dir, ignore_errors=True)
    os.replace(tmp, out_dir)
    return manifest


def contact_sheet(library, path):
    """All frames of all people, one row per person and view, for looking at."""
    rows = []
    for person in library.people:
        for view in person.views():
            frames, standing = person.cycle(view)
            tiles = []
            for k, f in enumerate(frames):
                tile = np.full((180, 80, 3), 255, np.uint8)
                scale = min(170.0 / f.bgr.shape[0], 78.0 / f.bgr.shape[1])
                img = cv2.resize((f.bgr * f.alpha[:, :, None] + 255 * (1 - f.alpha[:, :, None])).astype(np.uint8),
                                 None, fx=scale, fy=scale)
                tile[:img.shape[0], :img.shape[1]] = img
                if k == standing:
                    cv2.rectangle(tile, (0, 0), (79, 179), (0, 0, 255), 1)
                tiles.append(tile)
            row = np.hstack(tiles)
            cv2.putText(row, '%s %s' % (person.person_id, view), (2, 176), cv2.FONT_HERSHEY_PLAIN, 0.8, (255, 0, 0))
            rows.append(row)
    width = max(r.shape[1] for r in rows)
    sheet = np.vstack([np.pad(r, ((0, 0), (0, width - r.shape[1]), (0, 0)), constant_values=255) for r in rows])
    cv2.imwrite(path, sheet)


def build(video, out_dir):
    background, people = analyse(video)
    needed = {index for p in people for _, items in p['cycles'].values() for index, _ in items}
    frames_by_index = {i: f for i, f in enumerate(read_frames(video)) if i in needed}
    chosen = choose_people(people)
    views = {view for p in chosen for view in p['cycles']}
    if len(chosen) < MIN_PEOPLE or not {'front', 'back'} <= views:
        raise RuntimeError('found %d distinct people with gait cycles (views %s) in %s, need %d with '
                           'front and back views among them' % (len(chosen), sorted(views), video, MIN_PEOPLE))
    return write_library(out_dir, video, chosen, frames_by_index)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--video', default=VIDEO)
    parser.add_argument('--out', default=sprites.DEFAULT_DIR)
    parser.add_argument('--force', action='store_true', help='rebuild even when the library is complete')
    parser.add_argument('--sheet', help='also write a contact sheet of every frame to this PNG')
    args = parser.parse_args()
    where = os.path.relpath(args.out, ROOT)
    if not args.force:
        try:
            library = sprites.SpriteLibrary.load(args.out)
            print('sprites: %s complete, %d people, checksums ok' % (where, len(library)))
            if args.sheet:
                contact_sheet(library, args.sheet)
            return 0
        except sprites.SpriteLibraryError as exc:
            if os.path.exists(args.out):
                print('sprites: rebuilding: %s' % exc)
    if not os.path.isfile(args.video):
        print('sprites: %s not found: install the Debian package opencv-doc (make setup does)' % args.video)
        return 1
    manifest = build(args.video, args.out)
    library = sprites.SpriteLibrary.load(args.out)
    frames = sum(len(v['frames']) for p in manifest['people'] for v in p['views'].values())
    print('sprites: built %s from %s: %d people, %d frames'
          % (where, os.path.basename(args.video), len(library), frames))
    if args.sheet:
        contact_sheet(library, args.sheet)
    return 0


if __name__ == '__main__':
    sys.exit(main())
