#!/usr/bin/python3
"""Many-episode evaluation of recovery strategies and predictor models (make evaluate).

    tools/evaluate.py --episodes 30 --seed 1 --scenarios all --patience natural,waits \\
                      --methods paper/lr,lop_search/lr,predictive/lr,map_aware/map_aware
    tools/evaluate.py --localizer pf --odom-noise 0.05      # as on a robot, beside exact localization

Runs randomised episodes on the lockstep runner with the same cores as the nodes
(deterministic from the seed; each episode perturbed identically for every method)
and judges each with the one judge (evaluation/judge.py). Scenarios are names in
scenarios/ or paths, ``all`` for every scenarios/*.yaml; every scenario is checked
(fields, map, paths through walls) before any episode runs. Writes to --out:

  summary.json    one cell per patience, method and scenario (docs/evaluation.md lists the keys)
  episodes.json   every episode's measures
  timing.json     every episode's wall and CPU time, frames and the 1-minute load at its start
  report.md       Table 2 (Kaplan-Meier recovery times with bootstrap intervals, the
                  lop_search/paper ratio), per-scenario tables, goal distances
  km_<patience>_<scenario>.png    recovery-time survival curves per method
  grid_<patience>_<scenario>.png  every episode of a scenario, one block per method (--plots grid)
  worst_<patience>_<scenario>_<method>.png  the cell's worst episode (--plots grid or all)
  episodes/<patience>/<scenario>/<method>_<episode>.png  one figure per episode (--plots all)

With --ros it also runs the paper scenario once through the ROS stack (demo.launch)
and reports both side by side.
"""
import argparse
import glob
import json
import multiprocessing
import os
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package

from follower_nav.map_io import MapFileError, load_map  # noqa: E402
from person_follower.evaluation.experiment import (EpisodeSpec, against_best_other, recovery_time_ratios,  # noqa: E402
                                                   run_spec, summarise, worst_episode)
from person_follower.evaluation.report import (PAPER_TABLE_2, episode_trace, plot_episode_grid,  # noqa: E402
                                               plot_survival, plot_trajectory, record_from_trace)
from person_follower.evaluation.statistics import episode_losses, kaplan_meier  # noqa: E402
from person_follower.simulation.people import PATIENCE_MODES  # noqa: E402
from person_follower.simulation.scenario import ScenarioError, load_scenario, resolve_scenario_path  # noqa: E402

SCENARIO_DIR = os.path.join(ROOT, 'scenarios')
DEFAULT_METHODS = 'paper/lr,lop_search/lr,predictive/lr,paper/constant_velocity,map_aware/map_aware,belief/belief'


def progress(done, total, start):
    width = 30
    filled = int(width * done / total) if total else width
    elapsed = time.time() - start
    eta = elapsed / done * (total - done) if done else 0.0
    sys.stderr.write('\r[%s%s] %d/%d episodes, %.0f s elapsed, ~%.0f s left ' % (
        '#' * filled, '.' * (width - filled), done, total, elapsed, eta))
    sys.stderr.flush()


def resolve_scenarios(names):
    """{name: path} from a comma list of names (scenarios/) or paths, 'all' for every scenario;
    and the list of problems (each naming the file and the field), all found before any run."""
    paths, problems = [], []
    for name in (n.strip() for n in names.split(',')):
        if not name:
            continue
        if name == 'all':
            paths += sorted(glob.glob(os.path.join(SCENARIO_DIR, '*.yaml')))
            continue
        path = resolve_scenario_path(name, [SCENARIO_DIR])
        if not os.path.isfile(path):
            problems.append('%s: no such scenario (not a file, nor a name in %s)' % (name, SCENARIO_DIR))
            continue
        paths.append(path)
    scenarios = {}
    for path in paths:
        try:
            scenario = load_scenario(path)          # fields, map, paths through walls
            load_map(scenario.map_path)
        except (ScenarioError, MapFileError) as exc:
            problems.append(str(exc))
            continue
        if scenario.target is None:
            problems.append('%s: field \'target\' is missing: an evaluation needs a target' % path)
            continue
        if scenario.success is None:
            problems.append('%s: field \'success\' is missing: an evaluation needs a destination' % path)
            continue
        if scenario.name in scenarios and scenarios[scenario.name] != path:
            other = scenarios[scenario.name]
            problems.append('%s: field \'name\' %r is also the name of %s' % (path, scenario.name, other))
            continue
        scenarios[scenario.name] = path
    return scenarios, problems


def fmt(value, pattern='{:.1f}'):
    return '-' if value is None else pattern.format(value)


def fmt_ci(interval, pattern='{:.1f}'):
    if interval is None:
        return '-'
    low, high = interval
    if low is None:
        return 'not reached'
    return '%s–%s' % (pattern.format(low), '∞' if high is None else pattern.format(high))


def fmt_time(value, losses=1):
    """A KM quantile: None means never reached (too many losses never recovered); '-' without losses."""
    if not losses:
        return '- (no loss)'
    return 'not reached' if value is None else '%.1f' % value


def fmt_ratio(value, interval):
    if value is None:
        return '-'
    text = '∞' if value == float('inf') else '%.2f' % value
    return '%s (%s)' % (text, fmt_ci(interval, '{:.2f}'))


def cell_row(method, c):
    recovered = '-' if c['recovery_success_rate'] is None else '%.0f %%' % (100 * c['recovery_success_rate'])
    goals = '-' if c['goal_hit_rate_2m'] is None else '%.0f %% of %d' % (100 * c['goal_hit_rate_2m'], c['goals'])
    row = '| %s | %.0f %% (%s) | %.0f %% | %.0f %% | %d | %s | %s (%s) | %s (%s) | %d | %.1f %% | %s | %d | %s | %d |'
    return row % (
        method, 100 * c['success_rate'], fmt_ci([100 * v for v in c['success_ci95']], '{:.0f}'),
        100 * c['strict_success_rate'], 100 * c['reached_destination_rate'], c['losses'], recovered,
        fmt_time(c['recovery_time_s_median'], c['losses']), fmt_ci(c['recovery_time_s_ci95']),
        fmt_time(c['recovery_time_s_p90'], c['losses']), fmt_ci(c['recovery_time_s_p90_ci95']), c['false_recoveries'],
        100 * c['wrong_target_time_fraction'], unmatched_text(c), c['identity_switches'], goals, c['collisions'])


def unmatched_text(c):
    """Frames whose choice overlapped nobody (a false detection followed), and their share of the time."""
    frames = c.get('unmatched_choice_frames')
    if frames is None:
        return '-'
    return '%d (%.1f %%)' % (frames, 100 * c.get('unmatched_choice_time_fraction', 0.0))


CELL_HEADER = ['| method | success (95 % CI) | strict | reached | losses | recovered | recovery median s (95 % CI) '
               '| p90 s (95 % CI) | false recoveries | wrong-target time | unmatched choices | identity switches '
               '| goals hit ≤ 2 m | collisions |',
               '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |']


def worst_lines(results, scenario, patience, figures):
    """Per method, the scenario's worst episode (experiment.worst_episode), with its figure."""
    lines = []
    for method, cells in sorted(results.items()):
        worst = cells.get(scenario, {}).get('worst_episode')
        if worst is None:
            continue
        lines.append('- worst episode of %s: episode %d (seed %s), %s, longest loss %.1f s (%d of %d losses '
                     'never recovered), tracking %.0f %%: %s' % (
                         method, worst['episode'], worst['episode_seed'], 'a success' if worst['success']
                         else 'a failure', worst['longest_loss_s'], worst['unrecovered_losses'], worst['losses'],
                         100 * worst['tracking_rate'], worst['why']))
        figure = figures.get((patience, scenario, 'worst', method))
        if figure:
            lines.append('  ![worst episode of %s on %s](%s)' % (method, scenario, figure))
    return lines + ([''] if lines else [])


def goal_table(episodes):
    """Per method, over all scenarios: the goals the robot drove to and how close to the target."""
    lines = ['| method | goals | hit ≤ 2 m | median distance (m) | LPP | secondary | hypotheses |',
             '| --- | --- | --- | --- | --- | --- | --- |']
    by_method = {}
    for (_, method, _), metrics_list in episodes.items():
        for m in metrics_list:
            by_method.setdefault(method, []).extend(g for loss in m['recoveries'] for g in loss['goals'])
    for method, goals in sorted(by_method.items()):
        if not goals:
            lines.append('| %s | 0 | - | - | - | - | - |' % method)
            continue
        distances = sorted(g['distance_m'] for g in goals if g['distance_m'] is not None)
        median = distances[len(distances) // 2] if distances else None

        def kind(name):
            chosen = [g for g in goals if g['kind'] == name]
            return '-' if not chosen else '%d/%d' % (sum(g['hit'] for g in chosen), len(chosen))
        lines.append('| %s | %d | %.0f %% | %s | %s | %s | %s |' % (
            method, len(goals), 100.0 * sum(g['hit'] for g in goals) / len(goals), fmt(median),
            kind('lpp'), kind('secondary'), kind('hypothesis')))
    return lines


def best_other_lines(comparison, patience):
    """Issue 12's goals: the belief against the best other method, per scenario and over the suite."""
    if not comparison:
        return []
    method = comparison['method']
    lines = ['## %s walkers: %s against the best other method' % (patience.capitalize(), method), '',
             'Per scenario: success against the best other method\'s, and time lost per episode (every loss, '
             'a censored one to the end of its episode) against the least of the others. Over the suite: the '
             'mean recovery time (time lost over losses, censored losses kept); the goal is at most 0.8 times '
             'the best other method\'s.', '',
             '| scenario | %s success | best other success | at least as often | %s time lost (s) '
             '| least other time lost (s) |' % (method, method), '| --- | --- | --- | --- | --- | --- |']
    for scenario, row in comparison['scenarios'].items():
        lines.append('| %s | %.0f %% | %.0f %% (%s) | %s | %.1f | %.1f (%s) |' % (
            scenario, 100 * row['success_rate'], 100 * row['best_other_success_rate'], row['best_other_success'],
            'yes' if row['at_least_as_often'] else '**no**', row['time_lost_s_mean'],
            row['least_other_time_lost_s_mean'], row['least_other_time_lost']))
    means = ', '.join('%s %s s' % (k, fmt(v, '{:.2f}')) for k, v in comparison['mean_recovery_time_s'].items())
    lines += ['', 'Mean recovery time over the %d scenarios: %s; %s / %s = %s (goal <= 0.8).' % (
        len(comparison['scenarios']), means, method, comparison['best_other'],
        fmt(comparison['mean_recovery_time_ratio'], '{:.2f}')), '']
    return lines


def localization_text(summary):
    if summary.get('localizer', 'exact') == 'exact':
        return 'localization exact'
    return ('methods marked @pf: follower_nav\'s particle filter with %.0f %% odometry noise, beside the same '
            'methods with exact localization' % (100 * summary.get('odom_noise', 0.0)))


def report(summary, figures, command):
    lines = ['# Evaluation', '',
             '`%s`' % command, '',
             '%d randomised episodes per cell, seed %d, on the lockstep runner (the same cores as the ROS '
             'nodes; %s), judged by evaluation/judge.py. %d episodes in %.0f s (%.1f per '
             'minute; load average before/after: %s / %s).' % (
                 summary['episodes'], summary['seed'], localization_text(summary), summary['total_episodes'],
                 summary['wall_time_s'], summary['episodes_per_minute'], summary['load_average_start'],
                 summary['load_average_end']), '',
             'Success: the robot reaches the destination following the true target, without collision and '
             'without following a wrong person for 0.5 s or more; strict: and the target never out of view '
             'longer than 10 s. Recovery times are Kaplan-Meier estimates over all losses, a loss never '
             'recovered counting as censored at the end of its episode ("not reached": the curve never '
             'falls that low); intervals are bootstraps over episodes. A recovery counts only onto the true '
             'target; re-entering TRACKING onto someone else is a false recovery.', '']
    if summary.get('pooled_from'):
        lines[4:4] = ['Pooled from %d runs:' % len(summary['pooled_from']), ''] + [
            '- `%s` (%s)' % (run['command'], run['folder']) for run in summary['pooled_from']] + ['']
    for patience, part in summary['by_patience'].items():
        table2 = part['table2']
        lines += ['## Table 2, %s walkers: %s against %s' % (patience, table2['numerator'], table2['denominator']),
                  '',
                  'The paper (one corner, real robot): %.2f s with prediction against %.1f s for the earlier '
                  'LOP + random search, a ratio of %.1f.' % (PAPER_TABLE_2['recovery_time_s'],
                                                             PAPER_TABLE_2['previous_work_recovery_time_s'],
                                                             table2['paper_ratio']), '',
                  '| scenario | %s median (s) | %s median (s) | ratio %s / %s (95 %% CI) | episodes |' % (
                      table2['denominator'], table2['numerator'], table2['numerator'].split('/')[0],
                      table2['denominator'].split('/')[0]),
                  '| --- | --- | --- | --- | --- |']
        for scenario, row in table2['scenarios'].items():
            lines.append('| %s | %s | %s | %s | %d |' % (
                '**all**' if scenario == 'all' else scenario,
                '%s, %d losses' % (fmt_time(row['denominator_median_s'], row['denominator_losses']),
                                   row['denominator_losses']),
                '%s, %d losses' % (fmt_time(row['numerator_median_s'], row['numerator_losses']),
                                   row['numerator_losses']),
                fmt_ratio(row['ratio'], row['ratio_ci95']), row['episodes']))
        if not table2['scenarios']:
            lines.append('| (both methods were not run) | | | | |')
        lines.append('')
        lines += ['## %s walkers, per scenario' % patience.capitalize(), '']
        scenarios = sorted({s for cells in part['results'].values() for s in cells})
        for scenario in scenarios:
            lines += ['### %s' % scenario, ''] + CELL_HEADER
            for method, cells in sorted(part['results'].items()):
                if scenario in cells:
                    lines.append(cell_row(method, cells[scenario]))
            lines.append('')
            located = [(key, cells[scenario]) for key, cells in sorted(part['results'].items())
                       if scenario in cells and cells[scenario].get('localization_error_p95_m_mean') is not None]
            if located:
                lines += ['| method | localization error, 95th percentile (mean of episodes / worst episode) '
                          '| worst error |', '| --- | --- | --- |']
                lines += ['| %s | %.3f / %.3f m | %.3f m |' % (
                    key, c['localization_error_p95_m_mean'], c['localization_error_p95_m_max'],
                    c['localization_error_max_m']) for key, c in located]
                lines.append('')
            lines += worst_lines(part['results'], scenario, patience, figures)
            for key in ('km', 'grid'):
                if (patience, scenario, key) in figures:
                    lines.append('![%s %s](%s)' % (key, scenario, figures[(patience, scenario, key)]))
            lines.append('')
        lines += best_other_lines(part.get('against_best_other'), patience)
        lines += ['## %s walkers: the goals driven to (all scenarios)' % patience.capitalize(), '',
                  'Per loss, each goal the controller sent in LPP, scored by the distance from the goal to the '
                  "target's true position when the robot got within 0.5 m of it (or gave it up).", '']
        lines += goal_table({k: v for k, v in part['episodes'].items()}) + ['']
    ros = summary.get('ros_comparison')
    if ros:
        lines += ['## Lockstep against ROS (paper_two_corners, one episode, no perturbation)', '',
                  '| measure | lockstep | ROS |', '| --- | --- | --- |']
        lockstep, ros_run = ros['lockstep'], ros['ros'] or {}

        def show(value):
            return '%.2f' % value if isinstance(value, float) else str(value)
        for key in ('success', 'travel_time_s', 'robot_distance_m', 'tracking_rate'):
            lines.append('| %s | %s | %s |' % (key, show(lockstep.get(key)), show(ros_run.get(key, '-'))))
        ros_losses = len(ros_run['recoveries']) if ros_run else '-'
        lines.append('| losses | %d | %s |' % (len(lockstep['recoveries']), ros_losses))
        lines.append('')
    return '\n'.join(lines)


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


def load_average():
    try:
        with open('/proc/loadavg') as f:
            return ' '.join(f.read().split()[:3])
    except OSError:
        return '?'


def parse_methods(args, parser):
    if args.methods:
        methods = [tuple(m.strip().split('/')) for m in args.methods.split(',') if m.strip()]
        if any(len(m) != 2 or not all(m) for m in methods):
            parser.error('--methods takes strategy/model pairs, e.g. paper/lr,lop_search/lr')
        return methods
    return [(s.strip(), m.strip()) for s in args.strategies.split(',') for m in args.models.split(',')]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--episodes', type=int, default=30)
    parser.add_argument('--first-episode', type=int, default=0,
                        help='run episodes first .. first + episodes - 1 (each seeded by seed, scenario and '
                             'index only, so runs with disjoint ranges add up to one run of all of them)')
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--scenarios', default='all', help='names in scenarios/ or paths, comma separated; all')
    parser.add_argument('--strategies', default='', help='with --models: their product instead of --methods')
    parser.add_argument('--models', default='lr')
    parser.add_argument('--methods', default='', help='strategy/model pairs (default %s)' % DEFAULT_METHODS)
    parser.add_argument('--patience', default='natural',
                        help='walkers: natural (never wait, 1.0-1.3 m/s), waits (the paper\'s), or both: '
                             'natural,waits (the first fills summary.json\'s "results")')
    parser.add_argument('--profile', default='auto', choices=('auto', 'default', 'natural'),
                        help='robot profile; auto: natural for natural walkers, default for waiting ones')
    parser.add_argument('--plots', default='grid', choices=('none', 'grid', 'all'),
                        help='grid: per-method grid of all episodes of each scenario; all: also one figure '
                             'per episode')
    parser.add_argument('--jobs', type=int, default=os.cpu_count() or 1)
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'eval'))
    parser.add_argument('--no-randomise', action='store_true', help='run the scenarios as written')
    parser.add_argument('--localizer', choices=('exact', 'pf'), default='exact',
                        help="pf: also run every method with follower_nav's particle filter, reported beside exact")
    parser.add_argument('--odom-noise', type=float, default=0.0,
                        help='odometry noise, fraction of the motion (0.05 as on a robot; with --localizer pf)')
    parser.add_argument('--detector', choices=('ground_truth', 'ssd'), default='ground_truth',
                        help='ssd: the SSD on the rendered sprites, as the node runs it (slower)')
    parser.add_argument('--detector-rate-hz', type=float, default=0.0,
                        help='detections per second of sim time, each on the newest frame and ready 1 / rate later, '
                             'the optical flow carrying its boxes in between, as nodes/person_detector (0: each frame, '
                             'no latency)')
    parser.add_argument('--config-dir', default=None,
                        help='a folder of config/*.yaml to run the stack with instead of config/ (e.g. a copy '
                             'with target_identifier.yaml\'s identity_model changed); every person_follower file '
                             'must be there, follower_nav\'s (move_base, localizer, ...) come from follower_nav '
                             'when absent')
    parser.add_argument('--ros', action='store_true', help='also run the paper scenario through ROS and compare')
    parser.add_argument('--pool', default='',
                        help='run nothing: pool the episodes of earlier runs (their --out folders, comma '
                             'separated; the same seed, detector and localization, disjoint episodes or '
                             'scenarios) into one summary.json and report.md in --out')
    args = parser.parse_args()
    if args.pool:
        return pool_runs([d for d in args.pool.split(',') if d], args.out)
    if args.config_dir is not None:
        args.config_dir = os.path.abspath(args.config_dir)
        if not os.path.isdir(args.config_dir):
            parser.error('--config-dir %s is not a folder' % args.config_dir)
    if args.episodes < 1:
        parser.error('--episodes must be >= 1')
    if args.first_episode < 0:
        parser.error('--first-episode must be >= 0')
    if args.strategies:
        args.methods = args.methods or ''
    elif not args.methods:
        args.methods = DEFAULT_METHODS
    patiences = [p.strip() for p in args.patience.split(',') if p.strip()]
    if not patiences or any(p not in PATIENCE_MODES for p in patiences):
        parser.error('--patience takes %s (or a comma list of them)' % ' or '.join(PATIENCE_MODES))
    methods = parse_methods(args, parser)
    scenario_paths, problems = resolve_scenarios(args.scenarios)
    if problems or not scenario_paths:
        for problem in problems:
            print('evaluate: %s' % problem, file=sys.stderr)
        if not scenario_paths and not problems:
            print('evaluate: no scenario to run', file=sys.stderr)
        print('evaluate: no episode was run', file=sys.stderr)
        return 2

    if not 0.0 <= args.odom_noise <= 0.5:
        parser.error('--odom-noise must be in [0, 0.5]')
    # pf: every method also with the particle filter, beside exact localization (which ignores
    # the odometry's drift: map -> odom follows it; both see the same noisy odometry).
    localizers = ('exact', 'pf') if args.localizer == 'pf' else ('exact',)
    specs = [EpisodeSpec(path, strategy, model, episode, args.seed, not args.no_randomise, patience, args.profile,
                         localizer=localizer, odom_noise=args.odom_noise,
                         detector=args.detector, detector_rate_hz=args.detector_rate_hz,
                         config_dir=args.config_dir)
             for patience in patiences for path in scenario_paths.values() for strategy, model in methods
             for localizer in localizers
             for episode in range(args.first_episode, args.first_episode + args.episodes)]
    os.makedirs(args.out, exist_ok=True)
    start, load_start = time.time(), load_average()
    results, traces, timings = {}, {}, []
    progress(0, len(specs), start)
    with multiprocessing.get_context('fork').Pool(max(1, args.jobs)) as pool:
        for done, (spec, metrics, trace, timing) in enumerate(pool.imap_unordered(_run, specs), 1):
            key = (spec.patience, spec.key, metrics['scenario'])
            results.setdefault(key, []).append(metrics)
            traces.setdefault(key, {})[spec.episode] = trace
            timings.append(timing)
            progress(done, len(specs), start)
    sys.stderr.write('\n')
    wall_s = time.time() - start

    summary = {'episodes': args.episodes, 'seed': args.seed, 'patience': patiences[0], 'methods':
               ['%s/%s' % m for m in methods], 'scenarios': sorted(scenario_paths),
               'by_patience': summarise_patiences(results, patiences, args.episodes, args.seed)}
    summary['results'] = summary['by_patience'][patiences[0]]['results']
    summary['table2'] = summary['by_patience'][patiences[0]]['table2']
    summary.update(localizer=args.localizer, odom_noise=args.odom_noise, detector=args.detector,
                   config_dir=args.config_dir,
                   detector_rate_hz=args.detector_rate_hz,
                   total_episodes=len(specs), wall_time_s=round(wall_s, 1),
                   episodes_per_minute=round(60.0 * len(specs) / wall_s, 2), jobs=args.jobs,
                   load_average_start=load_start, load_average_end=load_average(),
                   command=' '.join(['tools/evaluate.py'] + sys.argv[1:]))

    figures = draw_figures(results, traces, scenario_paths, args.plots, args.out)
    if args.ros:
        lockstep = run_spec(EpisodeSpec(os.path.join(SCENARIO_DIR, 'paper_two_corners.yaml'), 'paper', 'lr', 0,
                                        args.seed, randomise=False, patience='waits'))
        summary['ros_comparison'] = {'lockstep': lockstep, 'ros': run_ros_episode(args.out)}
    write_results(summary, results, figures, args.out)
    with open(os.path.join(args.out, 'timing.json'), 'w') as f:
        json.dump(timings, f, indent=1)
    print('%d episodes in %.0f s (%.1f per minute); results in %s' % (len(specs), wall_s,
                                                                      summary['episodes_per_minute'], args.out))
    return 0


def summarise_patiences(results, patiences, episodes, seed):
    """summary.json's per-patience part: {patience: {results, table2, against_best_other}}."""
    by_patience = {}
    for patience in patiences:
        part = {(k, s): v for (p, k, s), v in results.items() if p == patience}
        cells = summarise(part, episodes, seed, patience)
        by_patience[patience] = {'results': cells['results'], 'table2': recovery_time_ratios(part),
                                 'against_best_other': against_best_other(cells['results'])}
    return by_patience


def write_results(summary, results, figures, out):
    """summary.json, episodes.json and report.md into ``out``."""
    with open(os.path.join(out, 'summary.json'), 'w') as f:
        json.dump(summary, f, indent=1)
    with open(os.path.join(out, 'episodes.json'), 'w') as f:
        json.dump({'%s|%s|%s' % key: value for key, value in results.items()}, f, indent=1)
    text_summary = dict(summary, by_patience={
        p: dict(part, episodes={k: v for k, v in results.items() if k[0] == p})
        for p, part in summary['by_patience'].items()})
    with open(os.path.join(out, 'report.md'), 'w') as f:
        f.write(report(text_summary, figures, summary['command']))


# What must agree between runs that are pooled.
POOL_KEYS = ('seed', 'localizer', 'odom_noise', 'detector', 'detector_rate_hz', 'config_dir')


def pool_runs(folders, out):
    """--pool: one summary and report from the episodes of several runs (their --out folders).

    Episodes are seeded by seed, scenario and index only, so runs with the same seed and disjoint
    episode ranges or scenarios add up to one run of all of them. Refuses runs that disagree on
    POOL_KEYS or hold the same episode of a cell twice. The survival curves are redrawn; a
    scenario's grid and worst-episode figures are copied when one run holds all its cells."""
    runs = []
    for folder in folders:
        try:
            with open(os.path.join(folder, 'summary.json')) as f:
                summary = json.load(f)
            with open(os.path.join(folder, 'episodes.json')) as f:
                episodes = json.load(f)
        except (OSError, ValueError) as exc:
            print('evaluate: --pool: %s: %s' % (folder, exc), file=sys.stderr)
            return 2
        runs.append((folder, summary, episodes))
    if not runs:
        print('evaluate: --pool names no folder', file=sys.stderr)
        return 2
    first = runs[0][1]
    results, source = {}, {}
    for folder, summary, episodes in runs:
        differing = [k for k in POOL_KEYS if summary.get(k) != first.get(k)]
        if differing:
            print('evaluate: --pool: %s differs from %s in %s' % (folder, runs[0][0], ', '.join(differing)),
                  file=sys.stderr)
            return 2
        for name, metrics_list in episodes.items():
            key = tuple(name.split('|'))
            have = {m['episode'] for m in results.get(key, [])}
            twice = sorted(have & {m['episode'] for m in metrics_list})
            if twice:
                print('evaluate: --pool: %s holds episodes %s of %s again' % (folder, twice, name), file=sys.stderr)
                return 2
            results.setdefault(key, []).extend(metrics_list)
            source.setdefault((key[0], key[2]), set()).add(folder)
    patiences = [p for p in dict.fromkeys(p for _, s, _ in runs for p in s['by_patience'])]
    methods = list(dict.fromkeys(m for _, s, _ in runs for m in s['methods']))
    episodes = max(len(v) for v in results.values())
    wall_s = sum(s['wall_time_s'] for _, s, _ in runs)
    total = sum(s['total_episodes'] for _, s, _ in runs)
    by_patience = summarise_patiences(results, patiences, episodes, first['seed'])
    summary = {'episodes': episodes, 'seed': first['seed'], 'patience': patiences[0], 'methods': methods,
               'scenarios': sorted({k[2] for k in results}), 'by_patience': by_patience,
               'results': by_patience[patiences[0]]['results'], 'table2': by_patience[patiences[0]]['table2']}
    summary.update({k: first.get(k) for k in POOL_KEYS}, total_episodes=total, wall_time_s=round(wall_s, 1),
                   episodes_per_minute=round(60.0 * total / wall_s, 2) if wall_s else 0.0,
                   jobs=first.get('jobs'), load_average_start=first.get('load_average_start'),
                   load_average_end=runs[-1][1].get('load_average_end'),
                   command='tools/evaluate.py --pool %s --out %s' % (','.join(folders), out),
                   pooled_from=[{'folder': f, 'command': s.get('command')} for f, s, _ in runs])
    os.makedirs(out, exist_ok=True)
    figures = draw_figures(results, None, {s: None for s in summary['scenarios']}, 'none', out)
    for (patience, scenario), folders_of in source.items():
        if len(folders_of) != 1:
            continue
        (folder,) = folders_of
        names = [('grid', 'grid_%s_%s.png' % (patience, scenario))] + [
            (('worst', method), 'worst_%s_%s_%s.png' % (patience, scenario, method.replace('/', '_')))
            for method in methods]
        for key, name in names:
            if os.path.exists(os.path.join(folder, name)):
                shutil.copyfile(os.path.join(folder, name), os.path.join(out, name))
                figures[(patience, scenario) + (key if isinstance(key, tuple) else (key,))] = name
    write_results(summary, results, figures, out)
    print('pooled %d episodes of %d runs; results in %s' % (total, len(runs), out))
    return 0


def draw_figures(results, traces, scenario_paths, plots, out):
    """Survival curves and grids per patience and scenario; per-episode figures with --plots all
    (plots: none, grid or all; none needs no traces and no scenario paths)."""
    figures = {}
    for patience in sorted({k[0] for k in results}):
        for scenario, path in sorted(scenario_paths.items()):
            cells = {method: metrics_list for (p, method, s), metrics_list in results.items()
                     if p == patience and s == scenario}
            if not cells:
                continue
            curves = {}
            for method, metrics_list in cells.items():
                losses = [loss for m in metrics_list for loss in episode_losses(m)]
                horizon = max((d for d, _ in losses), default=0.0)
                curves[method] = (kaplan_meier([d for d, _ in losses], [r for _, r in losses]), horizon)
            name = 'km_%s_%s.png' % (patience, scenario)
            title = '%s (%s walkers): recovery time' % (scenario, patience)
            plot_survival(curves, os.path.join(out, name), title)
            figures[(patience, scenario, 'km')] = name
            if plots == 'none':
                continue
            occupancy = load_map(load_scenario(path, check_paths=False).map_path)
            by_method = {}
            for method, metrics_list in cells.items():
                worst = worst_episode(metrics_list)
                for m in metrics_list:
                    record = record_from_trace(traces[(patience, method, scenario)][m['episode']])
                    by_method.setdefault(method, []).append((record, m))
                    if m['episode'] == worst['episode']:
                        name = 'worst_%s_%s_%s.png' % (patience, scenario, method.replace('/', '_'))
                        plot_trajectory(record, m, occupancy, os.path.join(out, name))
                        figures[(patience, scenario, 'worst', method)] = name
                    if plots == 'all':
                        folder = os.path.join(out, 'episodes', patience, scenario)
                        os.makedirs(folder, exist_ok=True)
                        plot_trajectory(record, m, occupancy, os.path.join(
                            folder, '%s_%03d.png' % (method.replace('/', '_'), m['episode'])))
            name = 'grid_%s_%s.png' % (patience, scenario)
            plot_episode_grid(by_method, occupancy, os.path.join(out, name),
                              '%s, %s walkers: every episode (red title: not a success)' % (scenario, patience))
            figures[(patience, scenario, 'grid')] = name
    return figures


def _run(spec):
    """One episode in a pool worker: its measures, its trace, and its wall time with the 1-minute load at its
    start (timing.json: the lockstep results do not depend on the load, the wall time does)."""
    load_start, start = load_average(), time.time()
    metrics, record = run_spec(spec, keep_record=True)
    timing = {'patience': spec.patience, 'method': spec.key, 'scenario': metrics['scenario'], 'episode': spec.episode,
              'wall_time_s': round(time.time() - start, 1), 'cpu_time_s': round(metrics['cpu_time_s'], 1),
              'frames': metrics['frames'],
              'load_average_start': load_start}
    return spec, metrics, episode_trace(record), timing


if __name__ == '__main__':
    sys.exit(main())
