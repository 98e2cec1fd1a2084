#!/usr/bin/python3
"""Planning speed of follower_nav: global plans on growing maps and the local planner cycle.

global: median wall time (and process CPU time) of CostmapPlanner.make_plan (search, traceback, smoothing;
the costmap is built once, outside the timing):
- lab_corridor: maps/lab_corridor.yaml (360 x 584 cells) from the robot's start in
  the lab (-0.5, 0) to the elevator at (11.5, 14.2), through the door and both corners;
- grid_N: N x N cells of 0.05 m with random square obstacles (about 1 per 4000
  cells, 0.1 to N/60 cells wide), from one corner to the opposite one. Grids over
  250 000 cells are searched coarse-to-fine (``hierarchical_min_cells``): the
  "method" field says which search ran, "optimal_cost_ratio" compares its path
  cost with the full-grid Dijkstra (1.0 = optimal) where measured.
local: median wall (and CPU) time of one DWAPlanner.compute_velocity (9 x 21 + 2 x 21 rollouts of 1.6 s)
in the corridor of lab_corridor with a 360-beam scan (a person 1.5 m ahead) and the
costmap's lethal cells, with the config/move_base.yaml parameters.
costmap_update: wall (and CPU) time of one scan into the costmap (scan_in_map, clear_points of the
no-return beams, update_obstacles: ray clearing, marking, re-inflation), median and p90 over a
sequence of 360-beam, 8 m scans in lab_corridor with the config's costmap parameters: the robot
drives 10 m up the corridor with a person 1.5 m ahead weaving side to side (the per-scan work of
move_base and of the lockstep runner).
"""
import argparse
import json
import math
import os
import statistics
import sys
import time

import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package

from follower_nav.config_files import config_path as nav_config_path  # noqa: E402
from follower_nav.costmap import Costmap, CostmapParams  # noqa: E402
from follower_nav.global_planner import CostmapPlanner, GlobalPlannerParams  # noqa: E402
from follower_nav.local_planner import DWAPlanner, LocalPlannerParams  # noqa: E402
from follower_nav.map_io import OccupancyMap, load_map  # noqa: E402
from follower_nav.navigator import path_with_headings, scan_in_map  # noqa: E402
from person_follower.simulation.raycast import GridRayCaster, cast_circles  # noqa: E402


def config():
    with open(nav_config_path('move_base')) as f:
        return yaml.safe_load(f)


def random_grid(n, seed=0, resolution=0.05):
    rng = np.random.default_rng(seed)
    data = np.zeros((n, n), dtype=np.int8)
    count = max(1, n * n // 4000)
    xs, ys = rng.integers(0, n, count), rng.integers(0, n, count)
    sizes = rng.integers(2, max(3, n // 60), count)
    for x, y, s in zip(xs, ys, sizes):
        data[max(y - s, 0):y + s, max(x - s, 0):x + s] = 100
    data[:20, :20] = 0
    data[-20:, -20:] = 0
    return OccupancyMap(data, resolution)


def time_calls(fn, repeats, warmup=1):
    """(wall ms, process CPU ms) per call after ``warmup`` calls. The CPU time shows the
    cost without the other processes sharing the cores (the machine has two)."""
    for _ in range(warmup):
        fn()
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append((time.perf_counter() - t0) * 1000.0)
        cpu.append((time.process_time() - c0) * 1000.0)
    return wall, cpu


def timing(times):
    wall, cpu = times
    return {'median_ms': statistics.median(wall), 'median_cpu_ms': statistics.median(cpu), 'runs': len(wall)}


def bench_global(cfg, repeats):
    results = {}
    costmap_params = CostmapParams(**cfg['costmap'])
    planner_params = GlobalPlannerParams(**cfg['global_planner'])
    lab = load_map(os.path.join(ROOT, 'maps', 'lab_corridor.yaml'))
    planner = CostmapPlanner(Costmap(lab, costmap_params), planner_params)
    times = time_calls(lambda: planner.make_plan((-0.5, 0.0), (11.5, 14.2)), repeats)
    path = planner.make_plan((-0.5, 0.0), (11.5, 14.2))
    results['lab_corridor'] = dict(
        timing(times), cells=lab.data.size, path_length_m=float(np.sum(np.hypot(*np.diff(path, axis=0).T))),
        method='full' if lab.data.size <= planner_params.hierarchical_min_cells else 'coarse_to_fine')
    for n in (200, 1000, 2000):
        grid = random_grid(n)
        costmap = Costmap(grid, CostmapParams(robot_radius_m=0.1, inflation_radius_m=0.3))
        planner = CostmapPlanner(costmap, planner_params)
        start, goal = (0.3, 0.3), (n * 0.05 - 0.3, n * 0.05 - 0.3)
        times = time_calls(lambda: planner.make_plan(start, goal), max(3, repeats // 2))
        entry = dict(timing(times), cells=n * n,
                     method='full' if n * n <= planner_params.hierarchical_min_cells else 'coarse_to_fine')
        if entry['method'] == 'coarse_to_fine' and n <= 1000:
            cost = planner.last_cost
            full = CostmapPlanner(costmap, GlobalPlannerParams(**dict(cfg['global_planner'],
                                                                      hierarchical_min_cells=10 ** 9)))
            full.make_plan(start, goal)
            entry['optimal_cost_ratio'] = cost / full.last_cost
        results['grid_%d' % n] = entry
        print('global grid_%d: %.1f ms wall, %.1f ms CPU (%s)'
              % (n, entry['median_ms'], entry['median_cpu_ms'], entry['method']), flush=True)
    return results


def bench_local(cfg, repeats):
    lab = load_map(os.path.join(ROOT, 'maps', 'lab_corridor.yaml'))
    costmap = Costmap(lab, CostmapParams(**cfg['costmap']))
    planner = DWAPlanner(LocalPlannerParams(**cfg['local_planner']), costmap)
    caster = GridRayCaster(lab.occupied_mask(), lab.resolution, (lab.origin_x, lab.origin_y))
    pose = (5.7, -5.0, math.pi / 2)
    angles = pose[2] - math.pi + np.arange(360) * (2 * math.pi / 360)
    walls, _ = caster.cast(pose[:2], angles, 8.0)
    person, _ = cast_circles(pose[:2], angles, [(5.6, -3.5)], [0.22])
    ranges = np.minimum(walls, person)
    ok = np.isfinite(ranges)
    points = np.stack([pose[0] + ranges[ok] * np.cos(angles[ok]),
                       pose[1] + ranges[ok] * np.sin(angles[ok])], -1)
    costmap.update_obstacles(points, pose[:2])
    plan = path_with_headings(np.stack([np.full(200, 5.7), np.linspace(-5.0, 5.0, 200)], -1), math.pi / 2)
    times = time_calls(lambda: planner.compute_velocity(pose, (0.4, 0.0), plan, points, 0.1), repeats * 10)
    return dict(timing(times), rollouts=planner.last_rollouts,
                obstacle_points=int(len(points)))


def corridor_scans(lab, count):
    """``count`` (pose, ranges) of a 360-beam, 8 m LiDAR driven up lab_corridor's corridor."""
    caster = GridRayCaster(lab.occupied_mask(), lab.resolution, (lab.origin_x, lab.origin_y))
    scans = []
    for k in range(count):
        y = -5.0 + 10.0 * k / count
        pose = (5.7, y, math.pi / 2)
        angles = pose[2] - math.pi + np.arange(360) * (2 * math.pi / 360)
        walls, _ = caster.cast(pose[:2], angles, 8.0)
        person, _ = cast_circles(pose[:2], angles, [(5.6 + 0.3 * math.sin(k / 10.0), y + 1.5)], [0.22])
        scans.append((pose, np.minimum(walls, person)))
    return scans


def bench_costmap_update(cfg, scans_count):
    lab = load_map(os.path.join(ROOT, 'maps', 'lab_corridor.yaml'))
    costmap = Costmap(lab, CostmapParams(**cfg['costmap']))
    scans = corridor_scans(lab, scans_count)
    wall, cpu = [], []
    for pose, ranges in scans:
        t0, c0 = time.perf_counter(), time.process_time()
        points, free = scan_in_map(pose, ranges, -math.pi, 2 * math.pi / 360, 0.05, 8.0,
                                   costmap.params.raytrace_range_m)
        if len(free):
            costmap.clear_points(free, pose[:2], update=False)
        costmap.update_obstacles(points, pose[:2])
        wall.append((time.perf_counter() - t0) * 1000.0)
        cpu.append((time.process_time() - c0) * 1000.0)

    def p90(values):
        return float(np.percentile(values, 90))
    return {'median_ms': statistics.median(wall), 'p90_ms': p90(wall), 'median_cpu_ms': statistics.median(cpu),
            'p90_cpu_ms': p90(cpu), 'scans': len(wall), 'cells': lab.data.size,
            'marked_cells_at_end': int(costmap.obstacles.sum())}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench', 'planning.json'))
    parser.add_argument('--repeats', type=int, default=10)
    parser.add_argument('--scans', type=int, default=300, help='scans of the costmap_update benchmark')
    parser.add_argument('--only', choices=('global', 'local', 'costmap_update'), action='append',
                        help='run only these parts (repeatable; default: all)')
    args = parser.parse_args()
    cfg = config()
    parts = {'global': lambda: bench_global(cfg, args.repeats), 'local': lambda: bench_local(cfg, args.repeats),
             'costmap_update': lambda: bench_costmap_update(cfg, args.scans)}
    results = {}
    for name, run in parts.items():
        if not args.only or name in args.only:
            results['load_average_1min_before_%s' % name] = os.getloadavg()[0]
            results[name] = run()
    results['goals'] = {'global_grid_2000_ms': 200.0, 'local_ms': 20.0}
    results['load_average_1min'] = os.getloadavg()[0]      # other processes on the 2 cores
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(results, f, indent=2)
    print(json.dumps(results, indent=2))


if __name__ == '__main__':
    main()
