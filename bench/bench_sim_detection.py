#!/usr/bin/python3
"""The SSD on the simulator's rendered frames, against the simulator's true boxes.

Two sets of frames, both deterministic from the seed:
  placements  the robot at random free poses of lab_corridor, one to three people
              at random free positions 1-10 m in front (random heading, gait phase,
              standing or walking, scenario clothes, library person), so every
              distance and occlusion is covered evenly;
  episodes    every shipped scenario with the reference ground-truth follower,
              a frame every 1/3 s, as the stack sees them.
Each detection is matched to at most one true box (IoU >= 0.5, highest confidence
first); a true box is found when a detection is matched to it; an unmatched
detection is a false positive (near nobody when it overlaps no true box with IoU >= 0.1, else
a misplaced box); each missed well-visible person at 1-6 m is put down to a cause (``miss_cause``: a
row on them scored under the threshold, a kept box overlapping them only partly, or nothing). Recall by
distance (1-3, 3-6, 6-10 m) and visible
fraction (< 0.3, 0.3-0.5, 0.5-0.7, >= 0.7), precision, and the render time per
frame of both person models go to results/bench/sim_detection.json with the load
average.
The well-visible people at 1-6 m (the goal's set) are also counted by library person,
view, sprite frame, shirt and trousers. Options: --own-clothes-control (the same placements in the
video's own clothes: what the recolouring costs), --garment-sweep (the shirt's colour
alone, everything else fixed), --per-person (each library person alone), --video-ceiling (the
same SSD on the sprites' own pedestrians in vtest.avi, in place and enlarged to the heights the
simulator draws them at, and each sprite pasted back onto the video's background: what the
rendering should reach).

Goals (issue 10): recall >= 0.95 for visible fraction >= 0.7 within 1-6 m,
precision >= 0.98, sprite rendering <= 8 ms per frame.
"""
import argparse
import json
import math
import os
import sys
import time
from dataclasses import replace

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package
from person_follower.geometry import iou, match_detections  # noqa: E402
from person_follower.perception.detector_config import build_ssd_from_config  # noqa: E402
from person_follower.perception.detector_config import detection_steps_from_params, params_from_config  # noqa: E402
from person_follower.simulation.camera import MOVING_MPS, STRIDE_PER_HEIGHT, PersonView, Renderer  # noqa: E402
from person_follower.simulation.lockstep import LockstepRunner  # noqa: E402
from person_follower.simulation.policies import GroundTruthFollower  # noqa: E402
from person_follower.simulation.scenario import load_scenario  # noqa: E402
from person_follower.simulation.sprites import TROUSERS as TROUSERS_LABEL, SpriteLibrary, garment_labels  # noqa: E402
from person_follower.simulation.world import SimulationConfig, SimulationWorld  # noqa: E402

SCENARIOS = os.path.join(ROOT, 'scenarios')
DISTANCE_BINS = ((1.0, 3.0), (3.0, 6.0), (6.0, 10.0))
VISIBLE_BINS = ((0.0, 0.3), (0.3, 0.5), (0.5, 0.7), (0.7, 1.01))
MATCH_IOU = 0.5
NEAR_IOU = 0.1                    # a false positive overlapping a true box at least this much is a misplaced box
PROBE_SCORE = 0.05                # the placements' rows are scored down to this, to say why a person was missed
SUPPORTED_SCORE = 0.2             # the floor of the rows a track vouches for (ssd_track_score_threshold)


def miss_cause(truth_box, kept, scored, threshold):
    """Why a true box was not found: its best row (scored down to PROBE_SCORE) lies on it (IoU >= MATCH_IOU)
    but under the threshold ('on the person, scored 0.2-threshold': a track would vouch for it; 'on the person,
    scored 0.05-0.2'), or a kept box overlaps it only partly ('a kept box at IoU 0.1-0.5': the box, or the
    truth box from the alpha coverage, is the wrong shape or place), or no row is near ('nothing there')."""
    box = corners(truth_box)
    if any(NEAR_IOU <= iou(corners(d), box) < MATCH_IOU for d in kept):
        return 'a kept box at IoU 0.1-0.5'
    placed = [d.confidence for d in scored if iou(corners(d), box) >= MATCH_IOU and d.confidence < threshold]
    if placed and max(placed) >= SUPPORTED_SCORE:
        return 'on the person, scored %g-%g' % (SUPPORTED_SCORE, threshold)
    if placed:
        return 'on the person, scored %g-%g' % (PROBE_SCORE, SUPPORTED_SCORE)
    return 'nothing there'


def corners(box):
    return (box.u_min, box.v_min, box.u_max, box.v_max)


def match(detections, truth):
    """(found flags per true box, number of false positives)."""
    return match_detections([(d.confidence, corners(d)) for d in detections], [corners(t) for t in truth], MATCH_IOU)


class Tally:
    """True boxes found / seen per (distance bin, visible bin), and detections."""

    def __init__(self, score_threshold=0.0):
        self.score_threshold = score_threshold       # detections below it are not counted (placements)
        self.seen = np.zeros((len(DISTANCE_BINS) + 1, len(VISIBLE_BINS)), int)
        self.found = np.zeros_like(self.seen)
        self.detections = 0
        self.false_positives = 0
        self.near_nobody = 0             # detections overlapping no true box with IoU >= NEAR_IOU (false positives all)
        self.frames = 0
        self.empty_frames = 0
        self.empty_frames_with_box = 0
        self.misses = []                 # (distance, visible fraction) of missed well-visible people
        self.miss_causes = {}            # miss_cause -> number of missed well-visible people at 1-6 m
        self.goal_by = {}                # attribute -> value -> [seen, found] of well-visible people at 1-6 m

    def add(self, truth, detections, attributes=None, scored=None):
        """Count one frame; ``attributes`` (one dict per true box, e.g. {'sprite': 'p02'}) splits
        the well-visible people at 1-6 m (the goal's set) by each attribute's value; ``scored`` (the
        frame's rows down to PROBE_SCORE) says why each of them was missed (``miss_cause``)."""
        found, fp = match(detections, truth)
        self.frames += 1
        self.detections += len(detections)
        self.false_positives += fp
        self.near_nobody += sum(all(iou(corners(d), corners(t)) < NEAR_IOU for t in truth) for d in detections)
        if not truth:
            self.empty_frames += 1
            self.empty_frames_with_box += bool(detections)
        for i, (t, hit) in enumerate(zip(truth, found)):
            d = next((i for i, (lo, hi) in enumerate(DISTANCE_BINS) if lo <= t.distance_m < hi), len(DISTANCE_BINS))
            v = next(i for i, (lo, hi) in enumerate(VISIBLE_BINS) if lo <= t.visible_fraction < hi)
            self.seen[d, v] += 1
            self.found[d, v] += hit
            in_goal = t.visible_fraction >= 0.7 and 1.0 <= t.distance_m < 6.0
            if not hit and in_goal:
                self.misses.append((round(t.distance_m, 2), round(t.visible_fraction, 2)))
                if scored is not None:
                    cause = miss_cause(t, detections, scored, self.score_threshold)
                    self.miss_causes[cause] = self.miss_causes.get(cause, 0) + 1
            if attributes is not None and in_goal:
                for key, value in attributes[i].items():
                    seen_found = self.goal_by.setdefault(key, {}).setdefault(str(value), [0, 0])
                    seen_found[0] += 1
                    seen_found[1] += int(hit)

    def recall(self, distances, min_visible):
        rows = [i for i, (lo, hi) in enumerate(DISTANCE_BINS) if lo >= distances[0] and hi <= distances[1]]
        cols = [i for i, (lo, hi) in enumerate(VISIBLE_BINS) if lo >= min_visible]
        seen = int(self.seen[np.ix_(rows, cols)].sum())
        found = int(self.found[np.ix_(rows, cols)].sum())
        return (found / seen if seen else None), found, seen

    def summary(self):
        table = {}
        for i, (lo, hi) in enumerate(DISTANCE_BINS):
            for j, (vlo, vhi) in enumerate(VISIBLE_BINS):
                key = '%g-%g m, visible %g-%g' % (lo, hi, vlo, min(vhi, 1.0))
                seen, found = int(self.seen[i, j]), int(self.found[i, j])
                table[key] = {'seen': seen, 'found': found, 'recall': round(found / seen, 3) if seen else None}
        matched = self.detections - self.false_positives
        goal_recall, found, seen = self.recall((1.0, 6.0), 0.7)
        half_recall, hfound, hseen = self.recall((1.0, 10.0), 0.5)
        return {
            'frames': self.frames,
            'true_boxes': int(self.seen.sum()),
            'detections': self.detections,
            'false_positives': self.false_positives,
            'false_positives_near_nobody': self.near_nobody,
            'precision': round(matched / self.detections, 4) if self.detections else None,
            'recall_visible_0.7_1_6m': round(goal_recall, 4) if goal_recall is not None else None,
            'recall_visible_0.7_1_6m_counts': [found, seen],
            'recall_visible_0.5_1_10m': round(half_recall, 4) if half_recall is not None else None,
            'recall_visible_0.5_1_10m_counts': [hfound, hseen],
            'by_distance_and_visibility': table,
            'missed_visible_0.7_within_6m': self.misses[:40],
            'missed_visible_0.7_1_6m_causes': dict(sorted(self.miss_causes.items())),
            'recall_visible_0.7_1_6m_by': {key: {value: {'seen': s, 'found': f, 'recall': round(f / s, 3)}
                                                 for value, (s, f) in sorted(values.items())}
                                           for key, values in sorted(self.goal_by.items())},
        }


def free_points(world, clearance_m):
    grid = world.map
    free = np.argwhere(world._wall_distance_m >= clearance_m)         # (row, col) of cells
    xs = grid.origin_x + (free[:, 1] + 0.5) * grid.resolution
    ys = grid.origin_y + (free[:, 0] + 0.5) * grid.resolution
    return np.column_stack([xs, ys])


# Clothes (RGB): the shipped scenarios' shirts and trousers, and grey, black and jeans.
SHIRTS = [(245, 245, 245), (200, 40, 40), (40, 90, 200), (40, 160, 60), (128, 128, 128), (20, 20, 20)]
TROUSERS = [(30, 35, 60), (60, 60, 60), (90, 70, 50), (120, 100, 70), (40, 40, 40), (60, 80, 130),
            (200, 190, 160)]


def colour_name(rgb):
    return 'rgb(%d,%d,%d)' % tuple(rgb)


def placements(world, detector, frames, seed, tally, render_times, recolour=True, by_threshold=None, max_people=3,
               tracked=None):
    """Random poses and people; people at 1-10 m in the camera's field of view, walls permitting.
    ``recolour`` False: the same frames with the sprites in the video's own clothes (the control
    that says what the recolouring costs). Each true box is counted by its library person, view,
    shirt and trousers (the scenario colours it was given, whether drawn or not).
    ``by_threshold`` ({score threshold: Tally}): the same frames also counted with only the
    detections at or above each threshold (the detector must keep the lowest of them; its
    boxes do not depend on the threshold, which only filters the net's scored rows).
    ``max_people`` 0: the same random poses with nobody in view (false positives alone).
    ``tracked`` (a Tracked): the same frames, each counted with the boxes of the node's steps
    (DetectionSteps.detect: tracker-vouched rows, the near pass, the second look) after a fresh tracker
    has seen the same people ``tracked.history`` frames before, ``tracked.period_s`` apart, walking
    towards where they are (the robot standing): what a sequence adds to one frame."""
    rng = np.random.default_rng(seed)
    cam = world.camera
    robot_points = free_points(world, 0.4)
    person_points = free_points(world, 0.3)
    renderer = world.renderer
    renderer.recolour_clothes = recolour
    for _ in range(frames):
        x, y = robot_points[rng.integers(len(robot_points))]
        yaw = rng.uniform(-math.pi, math.pi)
        cam_xy = (x + cam.x_offset_m * math.cos(yaw), y + cam.x_offset_m * math.sin(yaw))
        rel = person_points - np.array(cam_xy)
        forward = rel[:, 0] * math.cos(yaw) + rel[:, 1] * math.sin(yaw)
        left = -rel[:, 0] * math.sin(yaw) + rel[:, 1] * math.cos(yaw)
        half_fov = math.radians(cam.hfov_deg) / 2.0
        ok = (forward > 0.8) & (np.hypot(forward, left) < 10.0) & (np.abs(np.arctan2(left, forward)) < half_fov + 0.1)
        candidates = person_points[ok]
        people = []
        for k in range(int(rng.integers(1, max_people + 1)) if len(candidates) and max_people else 0):
            px, py = candidates[rng.integers(len(candidates))]
            if any(math.dist((px, py), p.position) < 0.5 for p in people):
                continue
            shirt, trousers = SHIRTS[rng.integers(len(SHIRTS))], TROUSERS[rng.integers(len(TROUSERS))]
            moving = rng.random() < 0.7
            people.append(PersonView('p%d' % k, (float(px), float(py)), 0.22, float(rng.uniform(1.6, 1.9)),
                                     shirt[::-1], trousers[::-1], (130, 160, 200), k == 0,
                                     heading_rad=float(rng.uniform(-math.pi, math.pi)),
                                     walked_m=float(rng.uniform(0, 10)), speed_mps=0.6 if moving else 0.0,
                                     appearance=int(rng.integers(0, 64))))
        if tracked is not None:
            tracked.run_history(renderer, cam_xy, yaw, people)
        start = time.perf_counter()
        image, _, truth = renderer.render(cam_xy, yaw, people)
        render_times.append(time.perf_counter() - start)
        labels = [attributes(renderer.sprites, cam_xy, people, t) for t in truth]
        if tracked is not None:
            tally.add(truth, tracked.detect(image, 0.0), labels)
            continue
        # Scored down to PROBE_SCORE: greedy NMS keeps a row only against higher-scored ones, so the rows at
        # or above a threshold are the ones the detector run at that threshold keeps.
        scored = detector.detect_down_to(image, min(PROBE_SCORE, detector.score_threshold))
        detections = [d for d in scored if d.confidence >= detector.score_threshold]
        tally.add(truth, [d for d in detections if d.confidence >= tally.score_threshold], labels, scored)
        for threshold, other in (by_threshold or {}).items():
            other.add(truth, [d for d in detections if d.confidence >= threshold], labels, scored)
    renderer.recolour_clothes = True


class Tracked:
    """The node's detection steps (DetectionSteps, built from config/person_detector.yaml with
    ``overrides`` as the node builds them) over a short history of each placement: a fresh tracker, the
    same people ``history`` frames of ``period_s`` earlier (moved back along their heading by their speed,
    their gait phase with them), then the counted frame. Counts the detector passes and their time."""

    def __init__(self, detector, history, period_s=0.1, **overrides):
        self.detector = detector
        self.params = params_from_config(backend='ssd', **overrides)
        self.history, self.period_s = int(history), float(period_s)
        self.steps = None
        self.frames = 0
        self.crop_passes = 0
        self.detect_s = []           # wall time of each DetectionSteps.detect

    def run_history(self, renderer, camera_xy, yaw, people):
        self.steps = detection_steps_from_params(self.params, detector=self.detector)
        for k in range(self.history, 0, -1):
            back_m = [p.speed_mps * k * self.period_s for p in people]
            earlier = [replace(p, position=(p.position[0] - b * math.cos(p.heading_rad),
                                            p.position[1] - b * math.sin(p.heading_rad)),
                               walked_m=p.walked_m - b) for p, b in zip(people, back_m)]
            image, _, _ = renderer.render(camera_xy, yaw, earlier)
            self.detect(image, -k * self.period_s)

    def detect(self, image, time_s):
        start = time.perf_counter()
        detections = self.steps.detect(image, time_s)
        self.detect_s.append(time.perf_counter() - start)
        self.frames += 1
        self.crop_passes += self.steps.crop_passes
        self.steps.crop_passes = 0
        return detections

    def summary(self):
        return {'history_frames': self.history, 'period_s': self.period_s,
                'ssd_crop_passes_max': self.params.ssd_crop_passes_max,
                'frames_detected': self.frames, 'crop_passes': self.crop_passes,
                'crop_passes_per_frame': round(self.crop_passes / max(1, self.frames), 3),
                'detect_ms_median': round(1e3 * float(np.median(self.detect_s)), 1),
                'detect_ms_mean': round(1e3 * float(np.mean(self.detect_s)), 1)}


HEIGHT_BINS_PX = (0, 160, 240, 320, 480)


def attributes(library, camera_xy, people, truth_box, width=640, height=480):
    """Library person, view, shirt and trousers of a true box's person, as the renderer chose them, and
    the sprite frame drawn (person/view/frame index, ``standing`` marks the standing frame); where
    the image cuts the box (bottom: a person nearer than about 3.4 m, whose feet are below the image;
    side; none) and its height in pixels (HEIGHT_BINS_PX)."""
    person = next(p for p in people if p.person_id == truth_box.person_id)
    sprite = library.people[person.appearance % len(library)]
    bearing = math.atan2(person.position[1] - camera_xy[1], person.position[0] - camera_xy[0])
    view = sprite.view_for(person.heading_rad - bearing)
    moving = person.speed_mps > MOVING_MPS
    frame = sprite.frame_index(view, person.walked_m, moving, STRIDE_PER_HEIGHT * person.height_m)
    cut = 'side' if truth_box.u_min <= 0 or truth_box.u_max >= width - 1 else (
        'bottom' if truth_box.v_max >= height - 1 else 'none')
    h = truth_box.v_max - truth_box.v_min + 1
    k = max(i for i, lo in enumerate(HEIGHT_BINS_PX[:-1]) if h >= lo)
    return {'sprite': sprite.person_id, 'view': view,
            'sprite frame': '%s/%s/%d%s' % (sprite.person_id, view, frame, '' if moving else ' standing'),
            'shirt': colour_name(person.shirt_bgr[::-1]), 'trousers': colour_name(person.trouser_bgr[::-1]),
            'cut by the image': cut, 'height px': '%d-%d' % (HEIGHT_BINS_PX[k], HEIGHT_BINS_PX[k + 1])}


PROBE_DISTANCES_M = (2.0, 3.0, 4.5, 6.0)
PROBE_VIEWS = {'back': 0.0, 'front': math.pi, 'left': 0.5 * math.pi, 'right': -0.5 * math.pi}
PROBE_CLOTHES = (((200, 40, 40), (60, 60, 60)), ((245, 245, 245), (30, 35, 60)), ((40, 90, 200), (120, 100, 70)))


def per_person(world, detector, phases=4, own_clothes=True):
    """Each library person alone, 2-6 m straight ahead down the lab corridor, walking away, towards,
    to the left and to the right (the view the renderer picks), at `phases` gait phases, in three
    sets of scenario clothes and in the video's own (recolouring off): the share of frames in
    which the SSD finds them (IoU >= 0.5). Says which library people the SSD cannot see."""
    drawn = world.renderer.sprites
    library = SpriteLibrary(drawn.all_people, drawn.folder, drawn.source)        # every person, drawn or not
    renderer = Renderer(world.camera, world.wall_caster, world.config.wall_height_m, sprites=library,
                        texture_contrast=world.config.sprite_texture_contrast)
    cam_xy, yaw = (-0.5 + world.camera.x_offset_m, 0.0), 0.0
    table = {}
    for index, sprite in enumerate(library.people):
        row = {'views': sprite.views(), 'drawn': sprite in drawn.people}
        modes = (('recoloured', PROBE_CLOTHES), ('own clothes', (None,)))
        for clothes_name, clothes in modes if own_clothes else modes[:1]:
            by = {}
            for distance in PROBE_DISTANCES_M:
                for view, angle in PROBE_VIEWS.items():
                    for k, colours in enumerate(clothes):
                        for phase in range(phases):
                            stride = 0.7 * 1.75
                            person = PersonView('p', (cam_xy[0] + distance, cam_xy[1]), 0.22, 1.75,
                                                (0, 0, 0), (0, 0, 0), (130, 160, 200), True, heading_rad=angle,
                                                walked_m=stride * (phase + 0.5) / phases, speed_mps=0.8,
                                                appearance=index)
                            renderer.recolour_clothes = colours is not None
                            if colours is not None:
                                person.shirt_bgr, person.trouser_bgr = colours[0][::-1], colours[1][::-1]
                            image, _, truth = renderer.render(cam_xy, yaw, [person])
                            found, _ = match(detector.detect(image), truth)
                            for key in ('%g m' % distance, view, 'all'):
                                seen_found = by.setdefault(key, [0, 0])
                                seen_found[0] += len(truth)
                                seen_found[1] += int(sum(found))
            row[clothes_name] = {key: round(f / s, 2) if s else None for key, (s, f) in by.items()}
        table[sprite.person_id] = row
    return table


def grey_of_lightness(lightness):
    """The sRGB grey level (0-255) of a CIELAB lightness L (0-100)."""
    linear = ((lightness + 16.0) / 116.0) ** 3 if lightness > 8.0 else lightness / 903.3
    srgb = 12.92 * linear if linear <= 0.0031308 else 1.055 * linear ** (1.0 / 2.4) - 0.055
    return int(round(255.0 * srgb))


SWEEP_SHIRTS = dict([('grey L%d' % lightness, (grey_of_lightness(lightness),) * 3)
                     for lightness in (10, 30, 50, 70, 90)]
                    + [('black', (20, 20, 20)), ('white', (245, 245, 245)), ('red', (200, 40, 40)),
                       ('blue', (40, 90, 200)), ('navy', (20, 40, 90)), ('green', (40, 160, 60))])


def garment_sweep(world, detector, phases=3):
    """The shirt's colour alone: each drawn library person alone at 2.5 and 4 m straight ahead down
    the lab corridor, walking away and to the left, at ``phases`` gait phases, the shirt recoloured
    to each of SWEEP_SHIRTS and the trousers to their own median colour (so only the shirt
    changes), and once in the video's own clothes: the share of frames found (IoU >= 0.5)."""
    renderer = world.renderer
    library = renderer.sprites
    cam_xy, yaw = (-0.5 + world.camera.x_offset_m, 0.0), 0.0
    stride = STRIDE_PER_HEIGHT * 1.75
    table = {}
    for name, shirt in [('own clothes', None)] + list(SWEEP_SHIRTS.items()):
        seen = found = 0
        for index, sprite in enumerate(library.people):
            for distance in (2.5, 4.0):
                for heading in (0.0, 0.5 * math.pi):
                    for phase in range(phases):
                        walked = stride * (phase + 0.5) / phases
                        person = PersonView('p', (cam_xy[0] + distance, cam_xy[1]), 0.22, 1.75, (0, 0, 0), (0, 0, 0),
                                            (130, 160, 200), True, heading_rad=heading, walked_m=walked,
                                            speed_mps=0.8, appearance=index)
                        renderer.recolour_clothes = shirt is not None
                        if shirt is not None:
                            view = sprite.view_for(heading)
                            frames, _ = sprite.cycle(view)
                            frame = frames[sprite.frame_index(view, walked, True, stride)]
                            person.shirt_bgr = shirt[::-1]
                            person.trouser_bgr = median_colour(frame, garment_labels(frame), TROUSERS_LABEL)
                        image, _, truth = renderer.render(cam_xy, yaw, [person])
                        hits, _ = match(detector.detect(image), truth)
                        seen += len(truth)
                        found += int(sum(hits))
        table[name if shirt is None else '%s %s' % (name, colour_name(shirt))] = {
            'seen': seen, 'found': found, 'recall': round(found / seen, 3) if seen else None}
    renderer.recolour_clothes = True
    return table


def median_colour(frame, labels, label):
    """BGR median of a garment's pixels in the video (black when the frame has none)."""
    region = labels == label
    return tuple(int(c) for c in np.median(frame.bgr[region], axis=0)) if region.any() else (0, 0, 0)


def episodes(detector, tally, config, every_s=0.34, names=None, by_threshold=None):  # 17 physics ticks, ~3 a second
    names = names or sorted(f[:-5] for f in os.listdir(SCENARIOS) if f.endswith('.yaml'))
    for name in names:
        def observe(world, observation, truth_boxes):
            if observation.image is not None:
                detections = detector.detect(observation.image)
                tally.add(truth_boxes, [d for d in detections if d.confidence >= tally.score_threshold])
                for threshold, other in (by_threshold or {}).items():
                    other.add(truth_boxes, [d for d in detections if d.confidence >= threshold])
        runner = LockstepRunner(load_scenario(os.path.join(SCENARIOS, name + '.yaml')), GroundTruthFollower(),
                                seed=0, config=config, camera_rate_hz=1.0 / every_s, observer=observe)
        runner.run()


def render_ms(person_model, frames=120, sprite_dir=None):
    """Median and 90th percentile time (ms) of one 640x480 RGB-D frame of paper_distractors while the
    reference follower follows (every 5th physics step of 20 ms, i.e. at 10 Hz of sim time)."""
    times = []

    def observe(world, observation, truth_boxes):
        if len(times) < frames and round(world.time_s / 0.02) % 5 == 0:
            start = time.perf_counter()
            world.render_camera()
            times.append(1e3 * (time.perf_counter() - start))

    runner = LockstepRunner(load_scenario(os.path.join(SCENARIOS, 'paper_distractors.yaml')),
                            GroundTruthFollower(), seed=0,
                            config=SimulationConfig(person_model=person_model, sprite_dir=sprite_dir),
                            render_camera=False, observer=observe)
    runner.run(stop_when=lambda world: len(times) >= frames)
    return float(np.median(times)), float(np.percentile(times, 90))


CEILING_HEIGHTS_PX = (None, 160, 240, 320)   # None: in place (64-131 px); the simulator's 6, 4 and 3 m


def video_ceiling(detector, library):
    """The same SSD on the library's own pedestrians in vtest.avi (each sprite frame's source frame,
    where the sprite is found again by masked template matching): the share of sprite frames with a
    detection (score threshold as configured, IoU >= 0.5 with the sprite's opaque box), per library
    person, in place and with the frame enlarged (bilinear) so the body is CEILING_HEIGHTS_PX tall
    (a 640x480 window round the person), both in the video ('video') and with the sprite's alpha
    pasted onto the video's median background ('pasted': what the cut-out and its edge cost)."""
    sys.path.insert(0, os.path.join(ROOT, 'tools'))
    import build_sprites
    with open(os.path.join(library.folder, 'manifest.json')) as f:
        manifest = json.load(f)
    source = {(p['id'], view, k): meta['source_frame'] for p in manifest['people']
              for view, cycle in p['views'].items() for k, meta in enumerate(cycle['frames'])}
    frames = list(build_sprites.read_frames(build_sprites.VIDEO))
    background = build_sprites.median_background(build_sprites.VIDEO).astype(np.float32)
    found = {}
    for person in library.all_people:
        for view, cycle in person.cycles.items():
            for k, frame in enumerate(cycle):
                video = frames[source[(person.person_id, view, k)]]
                mask = (frame.alpha >= 0.5).astype(np.uint8) * 255
                match_map = cv2.matchTemplate(video, frame.bgr, cv2.TM_SQDIFF, mask=cv2.merge([mask] * 3))
                x0, y0 = cv2.minMaxLoc(match_map)[2]
                rows, cols = np.nonzero(mask)
                box = (x0 + cols.min(), y0 + rows.min(), x0 + cols.max(), y0 + rows.max())
                h, w = frame.alpha.shape
                alpha = np.zeros(video.shape[:2], np.float32)
                alpha[y0:y0 + h, x0:x0 + w] = frame.alpha
                person_bgr = background.copy()
                person_bgr[y0:y0 + h, x0:x0 + w] = frame.bgr
                pasted = (background * (1.0 - alpha[:, :, None]) + person_bgr * alpha[:, :, None]).astype(np.uint8)
                for mode, image in (('video', video), ('pasted', pasted)):
                    for height_px in CEILING_HEIGHTS_PX:
                        window, window_box = ceiling_window(image, box, None if height_px is None
                                                            else height_px / frame.body_height_px)
                        hits, _ = match(detector.detect(window), [BoxCorners(*window_box)])
                        key = (person.person_id in {p.person_id for p in library.people}, person.person_id, mode,
                               'in place' if height_px is None else '%d px' % height_px)
                        seen_found = found.setdefault(key, [0, 0])
                        seen_found[0] += 1
                        seen_found[1] += int(hits[0])
    table = {}
    for (drawn, pid, mode, size), (seen, hit) in sorted(found.items()):
        table.setdefault(pid, {'drawn': drawn})['%s, %s' % (mode, size)] = round(hit / seen, 2)
        total = table.setdefault('drawn people' if drawn else 'not drawn', {})
        pair = total.setdefault('%s, %s' % (mode, size), [0, 0])
        pair[0] += seen
        pair[1] += hit
    for name in ('drawn people', 'not drawn'):
        table[name] = {key: {'seen': s, 'found': f, 'recall': round(f / s, 3)} for key, (s, f) in table[name].items()}
    return table


class BoxCorners:
    """A box with the TruthBox corner names (for ``match``)."""

    def __init__(self, u_min, v_min, u_max, v_max):
        self.u_min, self.v_min, self.u_max, self.v_max = u_min, v_min, u_max, v_max


def ceiling_window(image, box, scale, width=640, height=480):
    """(image, box) enlarged ``scale`` times (None: as it is) and cut to a width x height window with
    the person's head 120 px below its top, centred on them where the frame allows."""
    if scale is None:
        return image, box
    big = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_LINEAR)
    b = [int(round(v * scale)) for v in box]
    u0 = min(max(0, (b[0] + b[2]) // 2 - width // 2), big.shape[1] - width)
    v0 = min(max(0, b[1] - 120), max(0, big.shape[0] - height))
    window = np.zeros((height, width, 3), np.uint8)
    part = big[v0:v0 + height, u0:u0 + width]
    window[:part.shape[0], :part.shape[1]] = part
    return window, (b[0] - u0, b[1] - v0, min(b[2] - u0, width - 1), min(b[3] - v0, height - 1))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--placements', type=int, default=1500, help='random placement frames')
    parser.add_argument('--no-episodes', action='store_true')
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--per-person', action='store_true', help='also the per library person probe (per_person)')
    parser.add_argument('--own-clothes-control', action='store_true',
                        help='also the same placements in the video\'s own clothes (what the recolouring costs)')
    parser.add_argument('--garment-sweep', action='store_true',
                        help='also the recall by shirt colour, everything else fixed (garment_sweep)')
    parser.add_argument('--video-ceiling', action='store_true',
                        help='also the SSD on the sprites\' own pedestrians in vtest.avi (video_ceiling)')
    parser.add_argument('--no-render-time', action='store_true')
    parser.add_argument('--empty-frames', type=int, default=0,
                        help='also this many random poses with nobody in view: frames with a box (per --pr-table '
                        'threshold too)')
    parser.add_argument('--pr-table', help='also the placements\' recall and precision at these score thresholds '
                        '(comma-separated, e.g. 0.3,0.4,0.5,0.6): the detector\'s operating point')
    parser.add_argument('--tracked-history', type=int, default=0,
                        help='also the placements counted with the node\'s detection steps after this many earlier '
                        'frames of the same people (a fresh tracker each; 0: not run)')
    parser.add_argument('--crop-passes', type=int,
                        help='ssd_crop_passes_max for --tracked-history (default: config/person_detector.yaml\'s)')
    parser.add_argument('--sprites', help='the sprite library folder (default: data/sprites), e.g. a candidate library')
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench', 'sim_detection.json'))
    args = parser.parse_args()
    detector = build_ssd_from_config()
    detector.warm_up()
    load_before = open('/proc/loadavg').read().split()[:3]
    world = SimulationWorld(load_scenario(os.path.join(SCENARIOS, 'paper_two_corners.yaml')).with_people([]),
                            config=SimulationConfig(sprite_dir=args.sprites))
    placed, render_times = Tally(detector.score_threshold), []
    thresholds = sorted(float(t) for t in args.pr_table.split(',')) if args.pr_table else []
    by_threshold = {t: Tally(t) for t in thresholds}
    configured = detector.score_threshold
    detector.score_threshold = min([configured] + thresholds)
    placements(world, detector, args.placements, args.seed, placed, render_times, by_threshold=by_threshold)
    empty = {t: Tally(t) for t in sorted(set(thresholds) | {configured})}
    if args.empty_frames:
        placements(world, detector, args.empty_frames, args.seed, Tally(configured), [], by_threshold=empty,
                   max_people=0)
    episode_tallies = {t: Tally(t) for t in thresholds}
    if not args.no_episodes:
        ep = Tally(configured)
        episodes(detector, ep, SimulationConfig(sprite_dir=args.sprites), by_threshold=episode_tallies)
    detector.score_threshold = configured
    library = world.renderer.sprites
    result = {'detector': 'ssd', 'score_threshold': detector.score_threshold,
              'nms_threshold': detector.nms_threshold, 'seed': args.seed,
              'sprites': {'folder': library.folder, 'checksum': library.checksum,
                          'drawn': [p.person_id for p in library.people]},
              'placements': placed.summary()}
    pr_keys = ('recall_visible_0.7_1_6m', 'recall_visible_0.7_1_6m_counts', 'recall_visible_0.5_1_10m',
               'recall_visible_0.5_1_10m_counts', 'precision', 'detections', 'false_positives',
               'false_positives_near_nobody')
    if thresholds:
        result['pr_table'] = {'%g' % t: {key: tally.summary()[key] for key in pr_keys}
                              for t, tally in by_threshold.items()}
    if thresholds and not args.no_episodes:
        result['pr_table_episodes'] = {'%g' % t: {key: tally.summary()[key] for key in pr_keys}
                                       for t, tally in episode_tallies.items()}
    if args.tracked_history > 0:
        overrides = {} if args.crop_passes is None else {'ssd_crop_passes_max': args.crop_passes}
        tracked = Tracked(detector, args.tracked_history, **overrides)
        tracked_tally = Tally(detector.score_threshold)
        placements(world, detector, args.placements, args.seed, tracked_tally, [], tracked=tracked)
        result['placements_tracked'] = dict(tracked_tally.summary(), **tracked.summary())
    if args.own_clothes_control:
        own = Tally(detector.score_threshold)
        placements(world, detector, args.placements, args.seed, own, [], recolour=False)
        result['placements_own_clothes'] = own.summary()
    if args.per_person:
        result['per_person'] = per_person(world, detector)
    if args.garment_sweep:
        result['garment_sweep'] = garment_sweep(world, detector)
    if args.video_ceiling:
        result['video_ceiling'] = video_ceiling(detector, world.renderer.sprites)
    if not args.no_episodes:
        result['episodes'] = ep.summary()
    if args.empty_frames:
        result['empty_frames'] = {'%g' % t: {'frames': e.frames, 'frames_with_a_box': e.empty_frames_with_box,
                                             'boxes': e.detections} for t, e in empty.items()}
    if not args.no_render_time:
        sprites_ms = render_ms('sprites', sprite_dir=args.sprites)
        blocks_ms = render_ms('blocks')
        result['render_ms'] = {'sprites_median': round(sprites_ms[0], 2), 'sprites_p90': round(sprites_ms[1], 2),
                               'blocks_median': round(blocks_ms[0], 2), 'blocks_p90': round(blocks_ms[1], 2)}
    result['loadavg'] = {'before': load_before, 'after': open('/proc/loadavg').read().split()[:3]}
    result['goals'] = {'recall_visible_0.7_1_6m': '>= 0.95', 'precision': '>= 0.98', 'sprites_median': '<= 8 ms'}
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result, indent=2))


if __name__ == '__main__':
    main()
