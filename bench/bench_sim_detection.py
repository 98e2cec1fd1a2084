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
detection is a false positive. Recall by distance (1-3, 3-6, 6-10 m) and visible
fraction (< 0.3, 0.3-0.5, 0.5-0.7, >= 0.7), precision, and the render time per
frame of both person models go to results/bench/sim_detection.json with the load
average.
The well-visible people at 1-6 m (the goal's set) are also counted by library person,
view, shirt and trousers. Options: --own-clothes-control (the same placements in the
video's own clothes: what the recolouring costs), --garment-sweep (the shirt's colour
alone, everything else fixed), --per-person (each library person alone).

Goals (issue 10): recall >= 0.95 for visible fraction >= 0.7 within 1-6 m,
precision >= 0.98, sprite rendering <= 8 ms per frame.
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package
from person_follower.geometry import match_detections  # noqa: E402
from person_follower.perception.detector_config import build_ssd_from_config  # noqa: E402
from person_follower.simulation.camera import STRIDE_PER_HEIGHT, PersonView, Renderer  # noqa: E402
from person_follower.simulation.lockstep import LockstepRunner  # noqa: E402
from person_follower.simulation.policies import GroundTruthFollower  # noqa: E402
from person_follower.simulation.scenario import load_scenario  # noqa: E402
from person_follower.simulation.sprites import TROUSERS as TROUSERS_LABEL, SpriteLibrary, garment_labels  # noqa: E402
from person_follower.simulation.world import SimulationConfig, SimulationWorld  # noqa: E402

SCENARIOS = os.path.join(ROOT, 'scenarios')
DISTANCE_BINS = ((1.0, 3.0), (3.0, 6.0), (6.0, 10.0))
VISIBLE_BINS = ((0.0, 0.3), (0.3, 0.5), (0.5, 0.7), (0.7, 1.01))
MATCH_IOU = 0.5


def corners(box):
    return (box.u_min, box.v_min, box.u_max, box.v_max)


def match(detections, truth):
    """(found flags per true box, number of false positives)."""
    return match_detections([(d.confidence, corners(d)) for d in detections], [corners(t) for t in truth], MATCH_IOU)


class Tally:
    """True boxes found / seen per (distance bin, visible bin), and detections."""

    def __init__(self):
        self.seen = np.zeros((len(DISTANCE_BINS) + 1, len(VISIBLE_BINS)), int)
        self.found = np.zeros_like(self.seen)
        self.detections = 0
        self.false_positives = 0
        self.frames = 0
        self.empty_frames = 0
        self.empty_frames_with_box = 0
        self.misses = []                 # (distance, visible fraction) of missed well-visible people
        self.goal_by = {}                # attribute -> value -> [seen, found] of well-visible people at 1-6 m

    def add(self, truth, detections, attributes=None):
        """Count one frame; ``attributes`` (one dict per true box, e.g. {'sprite': 'p02'}) splits
        the well-visible people at 1-6 m (the goal's set) by each attribute's value."""
        found, fp = match(detections, truth)
        self.frames += 1
        self.detections += len(detections)
        self.false_positives += fp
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
            'precision': round(matched / self.detections, 4) if self.detections else None,
            'recall_visible_0.7_1_6m': round(goal_recall, 4) if goal_recall is not None else None,
            'recall_visible_0.7_1_6m_counts': [found, seen],
            'recall_visible_0.5_1_10m': round(half_recall, 4) if half_recall is not None else None,
            'recall_visible_0.5_1_10m_counts': [hfound, hseen],
            'by_distance_and_visibility': table,
            'missed_visible_0.7_within_6m': self.misses[:40],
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


def placements(world, detector, frames, seed, tally, render_times, recolour=True):
    """Random poses and people; people at 1-10 m in the camera's field of view, walls permitting.
    ``recolour`` False: the same frames with the sprites in the video's own clothes (the control
    that says what the recolouring costs). Each true box is counted by its library person, view,
    shirt and trousers (the scenario colours it was given, whether drawn or not)."""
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
        for k in range(int(rng.integers(1, 4)) if len(candidates) else 0):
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
        start = time.perf_counter()
        image, _, truth = renderer.render(cam_xy, yaw, people)
        render_times.append(time.perf_counter() - start)
        tally.add(truth, detector.detect(image), [attributes(renderer.sprites, cam_xy, people, t) for t in truth])
    renderer.recolour_clothes = True


def attributes(library, camera_xy, people, truth_box):
    """Library person, view, shirt and trousers of a true box's person, as the renderer chose them."""
    person = next(p for p in people if p.person_id == truth_box.person_id)
    sprite = library.people[person.appearance % len(library)]
    bearing = math.atan2(person.position[1] - camera_xy[1], person.position[0] - camera_xy[0])
    return {'sprite': sprite.person_id, 'view': sprite.view_for(person.heading_rad - bearing),
            'shirt': colour_name(person.shirt_bgr[::-1]), 'trousers': colour_name(person.trouser_bgr[::-1])}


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


def episodes(detector, tally, config, every_s=1.0 / 3.0, names=None):
    names = names or sorted(f[:-5] for f in os.listdir(SCENARIOS) if f.endswith('.yaml'))
    for name in names:
        def observe(world, observation, truth_boxes):
            if observation.image is not None:
                tally.add(truth_boxes, detector.detect(observation.image))
        runner = LockstepRunner(load_scenario(os.path.join(SCENARIOS, name + '.yaml')), GroundTruthFollower(),
                                seed=0, config=config, camera_rate_hz=1.0 / every_s, observer=observe)
        runner.run()


def render_ms(person_model, frames=120):
    """Median and 90th percentile time (ms) of one 640x480 RGB-D frame of paper_distractors while the
    reference follower follows (every 5th physics step of 20 ms, i.e. at 10 Hz of sim time)."""
    times = []

    def observe(world, observation, truth_boxes):
        if len(times) < frames and round(world.time_s / 0.02) % 5 == 0:
            start = time.perf_counter()
            world.render_camera()
            times.append(1e3 * (time.perf_counter() - start))

    runner = LockstepRunner(load_scenario(os.path.join(SCENARIOS, 'paper_distractors.yaml')),
                            GroundTruthFollower(), seed=0, config=SimulationConfig(person_model=person_model),
                            render_camera=False, observer=observe)
    runner.run(stop_when=lambda world: len(times) >= frames)
    return float(np.median(times)), float(np.percentile(times, 90))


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
    parser.add_argument('--no-render-time', action='store_true')
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench', 'sim_detection.json'))
    args = parser.parse_args()
    detector = build_ssd_from_config()
    detector.warm_up()
    load_before = open('/proc/loadavg').read().split()[:3]
    world = SimulationWorld(load_scenario(os.path.join(SCENARIOS, 'paper_two_corners.yaml')).with_people([]))
    placed, render_times = Tally(), []
    placements(world, detector, args.placements, args.seed, placed, render_times)
    result = {'detector': 'ssd', 'score_threshold': detector.score_threshold, 'seed': args.seed,
              'placements': placed.summary()}
    if args.own_clothes_control:
        own = Tally()
        placements(world, detector, args.placements, args.seed, own, [], recolour=False)
        result['placements_own_clothes'] = own.summary()
    if args.per_person:
        result['per_person'] = per_person(world, detector)
    if args.garment_sweep:
        result['garment_sweep'] = garment_sweep(world, detector)
    if not args.no_episodes:
        ep = Tally()
        episodes(detector, ep, SimulationConfig())
        result['episodes'] = ep.summary()
    if not args.no_render_time:
        sprites_ms = render_ms('sprites')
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
