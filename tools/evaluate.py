#!/usr/bin/python3
"""Many-episode evaluation of recovery strategies and predictor models (make evaluate).

    tools/evaluate.py --episodes 10 --seed 1 --scenarios paper_two_corners,paper_single_corner \
                      --strategies paper,lop_search,predictive --models lr,vblr,map_aware
    tools/evaluate.py --localizer pf --odom-noise 0.05      # as on a robot, beside exact localization

Runs randomised episodes on the lockstep runner with the same cores as the nodes
(deterministic from the seed; each episode perturbed identically for every method),
on all cores, and writes results/eval/summary.json, report.md with Table-1 and
Table-2-style tables, recovery_times.png and example trajectory plots. With --ros it
also runs the paper scenario once through the ROS stack (demo.launch) and reports
both side by side.
"""
import argparse
import json
import math
import multiprocessing
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))

from follower_nav.map_io import load_map  # noqa: E402
from person_follower.evaluation.experiment import EpisodeSpec, run_spec, summarise  # noqa: E402
from person_follower.evaluation.report import PAPER_TABLE_1, PAPER_TABLE_2, plot_trajectory  # noqa: E402
from person_follower.simulation.scenario import load_scenario  # noqa: E402


def progress(done, total, start):
    width = 30
    filled = int(width * done / total) if total else width
    elapsed = time.time() - start
    eta = elapsed / done * (total - done) if done else 0.0
    sys.stderr.write('\r[%s%s] %d/%d episodes, %.0f s elapsed, ~%.0f s left ' % (
        '#' * filled, '.' * (width - filled), done, total, elapsed, eta))
    sys.stderr.flush()


def fmt(mean, std, pattern='{:.2f}'):
    if mean is None:
        return '-'
    return (pattern + ' ± ' + pattern).format(mean, std or 0.0)


def report(summary, args, ros_comparison):
    localization = ('localization exact' if summary.get('localizer', 'exact') == 'exact' else
                    'methods marked @pf: follower_nav\'s particle filter with %.0f %% odometry noise, beside the '
                    'same methods with exact localization' % (100 * summary.get('odom_noise', 0.0)))
    lines = ['# Evaluation', '',
             '%d randomised episodes per scenario and method, seed %d, on the lockstep runner (the same cores as '
             'the ROS nodes; %s). Success rates with 95 %% Wilson intervals; times mean ± std.'
             % (summary['episodes'], summary['seed'], localization), '']
    scenarios = sorted({s for cells in summary['results'].values() for s in cells})
    for scenario in scenarios:
        lines += ['## %s' % scenario, '',
                  '| method | success | 95 % CI | losses | recovered | recovery time (s) | recovery distance (m) '
                  '| tracking rate | travel time (s) | collisions | wrong-target frames |',
                  '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |']
        for key, cells in sorted(summary['results'].items()):
            if scenario not in cells:
                continue
            c = cells[scenario]
            recovered = '-' if c['recovery_success_rate'] is None else '%.0f %%' % (100 * c['recovery_success_rate'])
            lines.append('| %s | %.0f %% | %.0f–%.0f %% | %d | %s | %s | %s | %s | %s | %d | %d |' % (
                key, 100 * c['success_rate'], 100 * c['success_ci95'][0], 100 * c['success_ci95'][1], c['losses'],
                recovered, fmt(c['recovery_time_s_mean'], c['recovery_time_s_std']),
                fmt(c['recovery_distance_m_mean'], c['recovery_distance_m_std']),
                fmt(c['tracking_rate_mean'], c['tracking_rate_std']),
                fmt(c['travel_time_s_mean'], c['travel_time_s_std'], '{:.1f}'), c['collisions'],
                c['wrong_target_frames']))
        lines.append('')
        located = [(key, cells[scenario]) for key, cells in sorted(summary['results'].items())
                   if scenario in cells and cells[scenario].get('localization_error_p95_m_mean') is not None]
        if located:
            lines += ['| method | localization error, 95th percentile (mean of episodes / worst episode) '
                      '| worst error |', '| --- | --- | --- |']
            lines += ['| %s | %.3f / %.3f m | %.3f m |' % (
                key, c['localization_error_p95_m_mean'], c['localization_error_p95_m_max'],
                c['localization_error_max_m']) for key, c in located]
            lines.append('')
    lines += ['## Against the paper', '',
              'Table 1 (two corners, real robot, 10 runs): success 90 %%, recovery time %.2f s (corner 1) and '
              '%.2f s (corner 2), tracking rate %.2f.' % (PAPER_TABLE_1['corners'][0]['recovery_time_s'],
                                                          PAPER_TABLE_1['corners'][1]['recovery_time_s'],
                                                          PAPER_TABLE_1['tracking_rate']),
              'Table 2 (one corner): recovery %.2f s with prediction against %.1f s for the earlier LOP + random '
              'search (3.7 times faster).' % (PAPER_TABLE_2['recovery_time_s'],
                                              PAPER_TABLE_2['previous_work_recovery_time_s']), '']
    single = {key: cells.get('paper_single_corner') for key, cells in summary['results'].items()}
    paper = next((c for k, c in single.items() if k.startswith('paper/') and c), None)
    previous = next((c for k, c in single.items() if k.startswith('lop_search/') and c), None)
    if paper and previous and paper['recovery_time_s_mean'] and previous['recovery_time_s_mean']:
        lines.append('Measured here on paper_single_corner: %s s (paper) against %s s (lop_search): %.1f times '
                     'faster.' % (fmt(paper['recovery_time_s_mean'], paper['recovery_time_s_std']),
                                  fmt(previous['recovery_time_s_mean'], previous['recovery_time_s_std']),
                                  previous['recovery_time_s_mean'] / paper['recovery_time_s_mean']))
        lines.append('')
    if ros_comparison:
        lines += ['## Lockstep against ROS (paper_two_corners, one episode, no perturbation)', '',
                  '| measure | lockstep | ROS |', '| --- | --- | --- |']
        lockstep, ros = ros_comparison['lockstep'], ros_comparison['ros'] or {}

        def show(value):
            return '%.2f' % value if isinstance(value, float) else str(value)
        for key in ('success', 'travel_time_s', 'robot_distance_m', 'tracking_rate'):
            lines.append('| %s | %s | %s |' % (key, show(lockstep.get(key)), show(ros.get(key, '-'))))
        ros_losses = len(ros['recoveries']) if ros else '-'
        lines.append('| losses | %d | %s |' % (len(lockstep['recoveries']), ros_losses))
        lines.append('')
    lines += ['Figures: `recovery_times.png` (recovery-time distribution per method), `trajectory_<method>.png` '
              '(first episode of the first scenario, with the predicted trajectories).', '']
    return '\n'.join(lines)


def plot_recovery_times(summary, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    labels, data = [], []
    for key, cells in sorted(summary['results'].items()):
        for scenario, cell in sorted(cells.items()):
            labels.append('%s\n%s' % (key, scenario))
            data.append(cell['recovery_times_s'] or [math.nan])
    fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(labels)), 4.5))
    ax.boxplot(data, labels=labels, showmeans=True)
    ax.set_ylabel('recovery time (s)')
    ax.set_title('Recovery time per method and scenario')
    plt.setp(ax.get_xticklabels(), rotation=30, ha='right', fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run_ros_episode(out_dir):
    """The paper scenario once through the ROS stack; its metrics, or None when it cannot run."""
    if '.ws' not in os.environ.get('ROS_PACKAGE_PATH', ''):
        print('--ros: the workspace is not sourced; skipping the ROS run', file=sys.stderr)
        return None
    ros_dir = os.path.join(out_dir, 'ros_paper_two_corners')
    port = 11400 + os.getpid() % 500
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    subprocess.call(['roslaunch', '-p', str(port), 'person_follower', 'demo.launch',
                     'scenario:=paper_two_corners', 'output_dir:=%s' % ros_dir], env=env,
                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=600)
    try:
        with open(os.path.join(ros_dir, 'metrics.json')) as f:
            return json.load(f)
    except OSError:
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--episodes', type=int, default=10)
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--scenarios', default='paper_two_corners,paper_single_corner')
    parser.add_argument('--strategies', default='paper,lop_search,predictive')
    parser.add_argument('--models', default='lr')
    parser.add_argument('--methods', default='',
                        help='strategy/model pairs instead of the strategies x models product, '
                             'e.g. paper/lr,map_aware/map_aware')
    parser.add_argument('--jobs', type=int, default=os.cpu_count() or 1)
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'eval'))
    parser.add_argument('--no-randomise', action='store_true', help='run the scenarios as written')
    parser.add_argument('--localizer', choices=('exact', 'pf'), default='exact',
                        help="pf: also run every method with follower_nav's particle filter, reported beside exact")
    parser.add_argument('--odom-noise', type=float, default=0.0,
                        help='odometry noise, fraction of the motion (0.05 as on a robot; with --localizer pf)')
    parser.add_argument('--ros', action='store_true', help='also run the paper scenario through ROS and compare')
    args = parser.parse_args()
    if args.episodes < 1:
        parser.error('--episodes must be >= 1')
    scenario_paths = {}
    for name in args.scenarios.split(','):
        path = os.path.join(ROOT, 'scenarios', name.strip() + '.yaml')
        if not os.path.isfile(path):
            parser.error('no scenario %r (expected %s)' % (name, path))
        scenario_paths[name.strip()] = path
    if args.methods:
        methods = [tuple(m.strip().split('/')) for m in args.methods.split(',')]
        if any(len(m) != 2 for m in methods):
            parser.error('--methods takes strategy/model pairs')
    else:
        methods = [(s.strip(), m.strip()) for s in args.strategies.split(',') for m in args.models.split(',')]
    if not 0.0 <= args.odom_noise <= 0.5:
        parser.error('--odom-noise must be in [0, 0.5]')
    localizers = ('exact', 'pf') if args.localizer == 'pf' else ('exact',)
    # Exact localization ignores the odometry's drift (map -> odom follows it), so the noise only
    # matters to the particle filter; both see the same noisy odometry all the same.
    specs = [EpisodeSpec(path, strategy, model, episode, args.seed, not args.no_randomise, localizer=localizer,
                         odom_noise=args.odom_noise)
             for path in scenario_paths.values() for strategy, model in methods for localizer in localizers
             for episode in range(args.episodes)]
    os.makedirs(args.out, exist_ok=True)
    start = time.time()
    results = {}
    progress(0, len(specs), start)
    with multiprocessing.get_context('fork').Pool(max(1, args.jobs)) as pool:
        for done, (spec, metrics) in enumerate(pool.imap_unordered(_run, specs), 1):
            results.setdefault((spec.key, metrics['scenario']), []).append(metrics)
            progress(done, len(specs), start)
    sys.stderr.write('\n')
    wall_s = time.time() - start
    summary = summarise(results, args.episodes, args.seed)
    summary['localizer'], summary['odom_noise'] = args.localizer, args.odom_noise
    summary['wall_time_s'] = round(wall_s, 1)
    summary['episodes_per_minute'] = round(60.0 * len(specs) / wall_s, 2)
    with open(os.path.join(args.out, 'summary.json'), 'w') as f:
        json.dump(summary, f, indent=2)
    with open(os.path.join(args.out, 'episodes.json'), 'w') as f:
        json.dump({'%s|%s' % key: value for key, value in results.items()}, f, indent=1)

    plot_recovery_times(summary, os.path.join(args.out, 'recovery_times.png'))
    first = next(iter(scenario_paths.values()))
    occupancy = load_map(load_scenario(first).map_path)
    for spec in specs:
        if spec.scenario_path == first and spec.episode == 0:
            metrics, record = run_spec(spec, keep_record=True)
            plot_trajectory(record, metrics, occupancy,
                            os.path.join(args.out, 'trajectory_%s_%s.png' % (spec.strategy, spec.model)))
    ros_comparison = None
    if args.ros:
        lockstep = run_spec(EpisodeSpec(os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml'), 'paper', 'lr',
                                        0, args.seed, randomise=False))
        ros_comparison = {'lockstep': lockstep, 'ros': run_ros_episode(args.out)}
        summary['ros_comparison'] = ros_comparison
        with open(os.path.join(args.out, 'summary.json'), 'w') as f:
            json.dump(summary, f, indent=2)
    with open(os.path.join(args.out, 'report.md'), 'w') as f:
        f.write(report(summary, args, ros_comparison))
    print('%d episodes in %.0f s (%.1f per minute); results in %s' % (len(specs), wall_s,
                                                                      summary['episodes_per_minute'], args.out))


def _run(spec):
    return spec, run_spec(spec)


if __name__ == '__main__':
    main()
