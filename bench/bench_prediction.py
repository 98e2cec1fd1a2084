#!/usr/bin/python3
"""Figure 5 of the paper, reproduced: trajectory models compared at the paper's two corners.

Trajectories: the target of scenarios/paper_two_corners.yaml walks its path with the
simulator's people walker (person_follower.simulation.people.Walker), one noisy
sample per corner and seed:
- walking speed uniform in [0.45, 0.65] m/s (the scenario's 0.55 m/s +- 0.1);
- the corner is cut by a chamfer of uniform [0.2, 0.8] m on both legs (people do
  not turn on the spot), and every waypoint is moved by N(0, 0.1 m) across the walk;
- positions observed every 0.1 s (the node's default min_sample_interval_s), and
  again at the paper's 24.4 fps, +-10 % jitter, with N(0, 5 cm) noise per axis,
  what the depth-based position estimate gives;
- the robot loses the target uniform [0.5, 2.5] s after it passed the corner (the
  paper lost it 3.4 s and 1.4 s after the turns of Experiment 9); the last 50
  observations before the loss are the history;
- the truth is the noise-free walker at the predicted times (100 points, 10 s).
Corner 1 at (5.7, 0): from +x (lab) to +y (corridor); corner 2 at (5.7, 14.2):
from +y to +x (corridor 2). Map: the scenario's, maps/lab_corridor.yaml.

Per model, over all samples: r2 (1 - sum of squared errors / sum of squares of
the true future about its mean, pooled over samples), ade_m and fde_m (mean and
final displacement error over the horizon, mean over samples), fit_predict_ms
(median wall time of one predict() call: both fits, the 100 points and the goal
check), corridor_hit_rate (fraction of goals, LPP or secondary, inside the
corridor the target took past the corner). "models" runs the paper's pipeline
(eq. 7 constraint on); "models_unconstrained" the plain polynomials of Figure 10f.
"""
import argparse
import copy
import json
import os
import sys
import time
from dataclasses import replace

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package

from follower_nav.map_io import load_map  # noqa: E402
from person_follower.prediction import PREDICTORS, make_predictor  # noqa: E402
from person_follower.simulation.people import Walker  # noqa: E402
from person_follower.simulation.scenario import PersonSpec, load_scenario  # noqa: E402

SCENARIO = os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml')
HISTORY_SIZE = 50
# The node's default (config/trajectory_predictor.yaml min_sample_interval_s) and the
# paper's camera rate (24.4 fps, Table 1): 50 samples are 4.9 s or 2.0 s of walk.
NODE_INTERVAL_S = 0.1
PAPER_INTERVAL_S = 1.0 / 24.4
LOSS_DELAY_S = (0.5, 2.5)
NUM_PREDICTED = 100
NOISE_M = 0.05
# The branch taken past each corner, [x_min, y_min, x_max, y_max]: the corridor beyond the
# junction square in front of the door (corner 1) and beyond the corridor's width (corner 2).
CORNERS = {
    'corner_1': dict(waypoint=1, branch=(4.7, 1.0, 6.7, 15.2)),
    'corner_2': dict(waypoint=2, branch=(6.7, 13.2, 13.5, 15.2)),
}
# Beyond the paper: the geometry its predictor cannot know. Walks along the maps' corridor
# centre lines; the loss is timed from the first turn (into the U-turn's connector, into
# the T's bar); the branch is where the target really went.
GEOMETRIES = {
    'u_turn': dict(map='u_turn.yaml', path=((3.0, 0.0), (13.5, 0.0), (13.5, 5.6), (3.0, 5.6)),
                   branch=(2.2, 4.6, 12.5, 6.6)),           # corridor_b, past the dividing wall's end
    't_junction_left': dict(map='t_junction.yaml', path=((4.0, 0.0), (11.0, 0.0), (11.0, 11.0)),
                            branch=(10.0, 1.0, 12.0, 11.5)),
    't_junction_right': dict(map='t_junction.yaml', path=((4.0, 0.0), (11.0, 0.0), (11.0, -11.0)),
                             branch=(10.0, -11.5, 12.0, -1.0)),
}
GEOMETRY_MODELS = ('lr', 'constant_velocity', 'lr_map', 'map_aware', 'belief')
# Predictors with no eq. 7 constraint to switch off.
NO_CONSTRAINT = ('map_aware', 'belief', 'lr_map')
# Same parameters as config/trajectory_predictor.yaml.
PREDICTOR_PARAMS = dict(num_predicted=NUM_PREDICTED, goal_clearance_m=0.2, min_points=10)


def chamfered(path, corner_index, cut_m):
    """The polyline with its corner replaced by a straight cut cut_m along each leg."""
    path = np.asarray(path, dtype=float)
    corner = path[corner_index]
    into, out_of = path[corner_index - 1] - corner, path[corner_index + 1] - corner
    before = corner + into / np.linalg.norm(into) * cut_m
    after = corner + out_of / np.linalg.norm(out_of) * cut_m
    return np.vstack([path[:corner_index], before, after, path[corner_index + 1:]])


def make_sample(spec, corner_index, interval_s, rng):
    """(history times, noisy history positions, truth at the predicted times, loss delay) for one walk."""
    path = np.asarray(spec.path, dtype=float)
    cut_m = rng.uniform(0.2, 0.8)
    path = chamfered(path, corner_index, cut_m)
    path = path + rng.normal(0.0, 0.1, path.shape)
    # Walked distance to where the cut corner rejoins the next leg.
    exit_arc_m = np.sum(np.linalg.norm(np.diff(path[:corner_index + 2], axis=0), axis=1))
    speed = rng.uniform(0.45, 0.65)
    walker = Walker(replace(spec, path=tuple(map(tuple, path)), speed_mps=speed, segment_speeds_mps=(),
                            dwell_s=(), start_delay_s=0.0, wait_for_robot_m=0.0))
    delay_s = rng.uniform(*LOSS_DELAY_S)
    loss_s = exit_arc_m / speed + delay_s
    times, positions, t = [], [], 0.0
    while t < loss_s:
        dt = interval_s * (1.0 + rng.uniform(-0.1, 0.1))
        walker.step(dt)
        t += dt
        times.append(t)
        positions.append(walker.position)
    times = np.array(times[-HISTORY_SIZE:])
    observed = np.array(positions[-HISTORY_SIZE:]) + rng.normal(0.0, NOISE_M, (HISTORY_SIZE, 2))
    # Truth at the predictor's times: the history's median interval after the last sample.
    interval_s = float(np.median(np.diff(times)))
    truth_walker = copy.deepcopy(walker)
    truth = np.array([truth_walker.step(interval_s) for _ in range(NUM_PREDICTED)])
    return times, observed, truth, delay_s


def in_box(xy, box):
    return box[0] <= xy[0] <= box[2] and box[1] <= xy[1] <= box[3]


def evaluate(name, samples, occupancy_map, axis_constraint, branches=None):
    """Summary of one model over samples [(label, times, observed, truth, delay_s)]."""
    branches = branches or {corner: info['branch'] for corner, info in CORNERS.items()}
    predictor = make_predictor(name, axis_constraint=axis_constraint, **PREDICTOR_PARAMS)
    predictor.predict(samples[0][1], samples[0][2], occupancy_map)   # warm-up: imports, the map's caches
    per_corner = {}
    all_rows = []
    for corner, times, observed, truth, delay_s in samples:
        start = time.perf_counter()
        result = predictor.predict(times, observed, occupancy_map)
        elapsed_ms = (time.perf_counter() - start) * 1e3
        row = dict(corner=corner, ms=elapsed_ms, success=result.success, late=delay_s >= 1.5)
        if result.success:
            errors = np.linalg.norm(result.path_m - truth, axis=1)
            row.update(ade=float(errors.mean()), fde=float(errors[-1]),
                       sse=float(np.sum((result.path_m - truth) ** 2)),
                       sst=float(np.sum((truth - truth.mean(axis=0)) ** 2)),
                       hit=in_box(result.goal, branches[corner]), secondary=result.goal_is_secondary)
            if result.fitted_m is not None:
                row.update(fit_sse=float(np.sum((result.fitted_m - observed) ** 2)),
                           fit_sst=float(np.sum((observed - observed.mean(axis=0)) ** 2)))
        all_rows.append(row)
        per_corner.setdefault(corner, []).append(row)

    def summary(rows):
        good = [r for r in rows if r['success']]
        if not good:
            return dict(samples=len(rows), failures=len(rows))
        return dict(
            r2=round(1.0 - sum(r['sse'] for r in good) / sum(r['sst'] for r in good), 4),
            ade_m=round(float(np.mean([r['ade'] for r in good])), 4),
            fde_m=round(float(np.mean([r['fde'] for r in good])), 4),
            fit_predict_ms=round(float(np.median([r['ms'] for r in rows])), 4),
            corridor_hit_rate=round(sum(r['hit'] for r in good) / len(rows), 4),
            secondary_goal_rate=round(sum(r['secondary'] for r in good) / len(good), 4),
            samples=len(rows), failures=len(rows) - len(good),
            fit_r2=(round(1.0 - sum(r['fit_sse'] for r in good) / sum(r['fit_sst'] for r in good), 4)
                    if all('fit_sse' in r for r in good) else None))
    out = summary(all_rows)
    out['per_corner'] = {corner: summary(rows) for corner, rows in per_corner.items()}
    # The paper's constraint needs the history to reach back before the turn.
    for label, late in (('loss_0.5_to_1.5_s', False), ('loss_1.5_to_2.5_s', True)):
        rows = [r for r in all_rows if r['late'] == late]
        out.setdefault('corridor_hit_rate_by_loss_delay', {})[label] = round(
            sum(r.get('hit', False) for r in rows) / max(len(rows), 1), 4)
    return out


def sklearn_linear_regression_ms(samples):
    """Median time of the same two quadratic fits and 100 predictions with scikit-learn's LinearRegression."""
    from sklearn.linear_model import LinearRegression
    timings = []
    for _, times, observed, _, _ in samples:
        start = time.perf_counter()
        tau = times - times[-1]
        features = np.column_stack([tau, tau * tau])
        ahead = np.arange(1, NUM_PREDICTED + 1) * float(np.median(np.diff(times)))
        ahead_features = np.column_stack([ahead, ahead * ahead])
        for axis in range(2):
            LinearRegression().fit(features, observed[:, axis]).predict(ahead_features)
        timings.append((time.perf_counter() - start) * 1e3)
    return round(float(np.median(timings)), 4)


def plot(report, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    blocks = [('models', 'models_unconstrained', 'every 0.1 s (node default)'),
              ('models_paper_fps', 'models_paper_fps_unconstrained', 'at 24.4 fps (paper)')]
    panels = [('fit_r2', 'R$^2$ of the fit (Fig. 5)'), ('ade_m', 'ADE over the horizon (m)'),
              ('fit_predict_ms', 'predict() median (ms)'), ('corridor_hit_rate', 'goal in the branch taken')]
    names = list(report['models'])
    x = np.arange(len(names))
    fig, axes = plt.subplots(len(blocks), len(panels), figsize=(17, 8.5))
    for row, (constrained_key, free_key, label) in enumerate(blocks):
        for ax, (key, title) in zip(axes[row], panels):
            paper = [report[constrained_key][n].get(key) for n in names]
            plain = [report[free_key][n].get(key) if n in report[free_key] else None for n in names]
            paper, plain = (np.array([np.nan if v is None else v for v in values], dtype=float)
                            for values in (paper, plain))
            ax.bar(x - 0.2, paper, 0.4, label='with eq. 7 constraint',
                   color='black' if key == 'fit_predict_ms' else 'tab:blue')
            ax.bar(x + 0.2, plain, 0.4, label='unconstrained', color='tab:gray', hatch='//')
            ax.set_xticks(x)
            ax.set_xticklabels(names, rotation=30, ha='right', fontsize=8)
            ax.set_title('%s, observed %s' % (title, label), fontsize=9)
            if key == 'fit_predict_ms':
                ax.set_yscale('log')
            if key == 'fit_r2':
                ax.set_ylim(min(0.0, np.nanmin(np.r_[paper, plain])), 1.0)
        axes[row][0].legend(fontsize=8)
    fig.suptitle('Trajectory models at the two corners of %s (%d noisy walks per corner)'
                 % (os.path.basename(SCENARIO), report['samples_per_corner']))
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def run_block(spec, occupancy_map, interval_s, samples_per_corner, seed, verbose):
    """(models, models_unconstrained, samples) for one observation rate."""
    rng = np.random.default_rng(seed)
    samples = [(corner, *make_sample(spec, info['waypoint'], interval_s, rng))
               for corner, info in CORNERS.items() for _ in range(samples_per_corner)]
    models, unconstrained = {}, {}
    for name in PREDICTORS:
        models[name] = evaluate(name, samples, occupancy_map, axis_constraint=True)
        if name not in NO_CONSTRAINT:
            unconstrained[name] = evaluate(name, samples, occupancy_map, axis_constraint=False)
        if verbose:
            m = models[name]
            print('  %-18s r2 %7.3f  fit_r2 %6s  ade %.2f m  fde %.2f m  %8.3f ms  hit %.2f  secondary %.2f'
                  % (name, m['r2'], m['fit_r2'], m['ade_m'], m['fde_m'], m['fit_predict_ms'],
                     m['corridor_hit_rate'], m['secondary_goal_rate']), flush=True)
    return models, unconstrained, samples


def run_geometries(samples_per_geometry, seed):
    """{geometry: {model: summary}} on the U-turn and T-junction maps."""
    rng = np.random.default_rng(seed + 1)
    out = {}
    for label, geometry in GEOMETRIES.items():
        occupancy_map = load_map(os.path.join(ROOT, 'maps', geometry['map']))
        spec = PersonSpec(person_id='target', path=geometry['path'], is_target=True)
        samples = [(label, *make_sample(spec, 1, NODE_INTERVAL_S, rng)) for _ in range(samples_per_geometry)]
        out[label] = {}
        for name in GEOMETRY_MODELS:
            summary = evaluate(name, samples, occupancy_map, True, {label: geometry['branch']})
            summary.pop('per_corner', None)
            out[label][name] = summary
            print('  %-17s %-18s ade %.2f m  fde %.2f m  hit %.2f  secondary %.2f'
                  % (label, name, summary['ade_m'], summary['fde_m'], summary['corridor_hit_rate'],
                     summary['secondary_goal_rate']), flush=True)
    return out


def loadavg():
    with open('/proc/loadavg') as f:
        return f.read().split()[:3]


def belief_timing(repeats=200):
    """Wall time of the belief's per-frame update (2000 particles) and of one online prediction.

    A target lost 1 s after corner 1 of maps/lab_corridor.yaml; the camera looks from 2 m
    behind the LOP down the first corridor. The frame's view is what the camera would see
    there: each of 160 columns' depth of the first wall (ray cast in the map). Per frame
    (25 Hz): walk 0.04 s on and thin what the view saw (observe_unseen, resampling
    included when it is due); then one online_result: the forecast (400 particles, 10 s)
    and the viewpoint choice. Wall time and this process's CPU time (what the other work
    on the shared cores does not inflate) are both reported.
    """
    from person_follower.prediction.belief import BeliefParams, BeliefPredictor, CameraView
    from person_follower.simulation.raycast import GridRayCaster
    occupancy_map = load_map(os.path.join(ROOT, 'maps', 'lab_corridor.yaml'))
    params = BeliefParams()
    predictor = BeliefPredictor(num_predicted=NUM_PREDICTED, belief=params)
    predictor.prepare(occupancy_map)
    times = np.arange(50) * NODE_INTERVAL_S
    walk = np.column_stack([np.full(50, 5.7), 0.6 * times - 0.6 * times[-1] + 1.2])     # up corridor 1
    walk[:25, 1] = 0.0
    walk[:25, 0] = 5.7 - 0.6 * (times[24] - times[:25])
    caster = GridRayCaster(occupancy_map.occupied_mask(), occupancy_map.resolution,
                           (occupancy_map.origin_x, occupancy_map.origin_y), 12.0)
    bearings = np.linspace(-0.5, 0.5, 160)
    origin, yaw = (3.7, 0.0), 0.0
    ranges, _ = caster.cast(origin, yaw + bearings, 12.0)
    depths = ranges * np.cos(bearings)
    frame_ms, result_ms, view_ms, frame_cpu_ms, result_cpu_ms = [], [], [], [], []
    load_before = loadavg()
    for trial in range(max(1, repeats // 50)):
        predictor.start(times, walk, occupancy_map)
        t = times[-1]
        for frame in range(50):
            t += 0.04
            start = time.perf_counter()
            view = CameraView(t, origin, yaw, bearings, depths)
            view_ms.append((time.perf_counter() - start) * 1e3)
            start, cpu = time.perf_counter(), time.process_time()
            predictor.observe_unseen(view)
            frame_ms.append((time.perf_counter() - start) * 1e3)
            frame_cpu_ms.append((time.process_time() - cpu) * 1e3)
        start, cpu = time.perf_counter(), time.process_time()
        predictor.online_result(t)
        result_ms.append((time.perf_counter() - start) * 1e3)
        result_cpu_ms.append((time.process_time() - cpu) * 1e3)
    out = dict(particles=params.num_particles, frames=len(frame_ms),
               frame_update_ms_median=round(float(np.median(frame_ms)), 3),
               frame_update_ms_p90=round(float(np.percentile(frame_ms, 90)), 3),
               frame_update_ms_max=round(float(np.max(frame_ms)), 3),
               frame_update_cpu_ms_median=round(float(np.median(frame_cpu_ms)), 3),
               frame_update_cpu_ms_p90=round(float(np.percentile(frame_cpu_ms, 90)), 3),
               frame_update_cpu_ms_max=round(float(np.max(frame_cpu_ms)), 3),
               online_result_ms_median=round(float(np.median(result_ms)), 2),
               online_result_ms_max=round(float(np.max(result_ms)), 2),
               online_result_cpu_ms_median=round(float(np.median(result_cpu_ms)), 2),
               loadavg_before=load_before, loadavg_after=loadavg(),
               note='2 shared cores; re-measure on a quiet machine')
    print('  belief: %d particles, frame update median %.2f ms (p90 %.2f, max %.2f; CPU time p90 %.2f, max %.2f); '
          'online_result median %.1f ms (CPU %.1f); load %s -> %s'
          % (out['particles'], out['frame_update_ms_median'], out['frame_update_ms_p90'], out['frame_update_ms_max'],
             out['frame_update_cpu_ms_p90'], out['frame_update_cpu_ms_max'], out['online_result_ms_median'],
             out['online_result_cpu_ms_median'], ' '.join(load_before), ' '.join(out['loadavg_after'])), flush=True)
    return out


PARTS = ('synthetic', 'eth_ucy', 'belief_timing')


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench', 'prediction.json'))
    parser.add_argument('--samples', type=int, default=100, help='noisy walks per corner')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--only', default=','.join(PARTS),
                        help='comma-separated parts to run (%s); the others are kept from --out' % ', '.join(PARTS))
    args = parser.parse_args()
    parts = [part for part in args.only.split(',') if part]
    unknown = sorted(set(parts) - set(PARTS))
    if unknown:
        parser.error('unknown part(s): %s' % ', '.join(unknown))
    report = {}
    if os.path.exists(args.out) and set(parts) != set(PARTS):
        with open(args.out) as f:
            report = json.load(f)
    if 'eth_ucy' in parts:
        import real_pedestrians
        print('real pedestrian tracks (ETH/UCY train splits):')
        report['eth_ucy'] = real_pedestrians.run()
    if 'belief_timing' in parts:
        print('belief update timing:')
        report['belief_timing'] = belief_timing()
    if 'synthetic' in parts:
        report.update(synthetic(args))
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(report, f, indent=2)
    print('wrote %s' % args.out)
    if 'synthetic' in parts:
        chart = os.path.splitext(args.out)[0] + '.png'
        plot(report, chart)
        print('wrote %s' % chart)


def synthetic(args):
    """The paper's Figure 5 and the beyond-the-paper geometries, on the simulator walker."""
    scenario = load_scenario(SCENARIO)
    occupancy_map = load_map(scenario.map_path)
    report = dict(
        description=('paper Figure 5 reproduced on %s; trajectories from the simulator walker with '
                     'speed U[0.45, 0.65] m/s, corner cut U[0.2, 0.8] m, waypoint jitter 0.1 m, '
                     '%.0f cm position noise, loss U[%.1f, %.1f] s after the corner, history %d, '
                     '%d predicted '
                     'points. "models": observations every %.3f s (the node default); "models_paper_fps": '
                     'every %.3f s (the paper\'s 24.4 fps)'
                     % (os.path.relpath(SCENARIO, ROOT), NOISE_M * 100, LOSS_DELAY_S[0], LOSS_DELAY_S[1],
                        HISTORY_SIZE, NUM_PREDICTED, NODE_INTERVAL_S, PAPER_INTERVAL_S)),
        samples_per_corner=args.samples, seed=args.seed)
    print('observations every %.3f s (node default):' % NODE_INTERVAL_S)
    report['models'], report['models_unconstrained'], samples = run_block(
        scenario.target, occupancy_map, NODE_INTERVAL_S, args.samples, args.seed, True)
    report['sklearn_linear_regression_fit_predict_ms'] = sklearn_linear_regression_ms(samples)
    print('beyond the paper (every %.3f s):' % NODE_INTERVAL_S)
    report['beyond_paper'] = run_geometries(args.samples, args.seed)
    print('observations every %.3f s (paper fps):' % PAPER_INTERVAL_S)
    report['models_paper_fps'], report['models_paper_fps_unconstrained'], _ = run_block(
        scenario.target, occupancy_map, PAPER_INTERVAL_S, args.samples, args.seed, True)
    return report


if __name__ == '__main__':
    main()
