#!/usr/bin/python3
"""Run `make demo` several times and summarise the runs (make demo-repeat).

    tools/repeat_demo.py --runs 10 -- LOCALIZER=true ODOM_NOISE=0.05 DETECTOR=ground_truth

An intermittent failure is a failure: one green demo says little about the next. Each run
is a fresh `make demo` (its own roscore, launch and recorder) with the variables after
``--``; its metrics.json and its console log are kept under ``--out``/run_NN/, and
``--out``/repeat.json gathers, over the runs: successes with their Wilson 95 % interval,
the tracking rate (min, median, max), recoveries, collisions, wrong-target frames, the
localization error when the localizer ran, and every console line that names a tf
extrapolation (issue 16: a demo run has none). A run that wrote no metrics.json counts as
a failure with its exit status kept.

Exit status 0 only when every run succeeded.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))
sys.path.insert(0, os.path.join(HERE, '..', 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package

from person_follower.evaluation.statistics import wilson_interval  # noqa: E402

# A console line counts as a tf extrapolation warning when it contains this (tf2's own
# "Lookup would require extrapolation ..." and our nodes' messages that quote it).
EXTRAPOLATION_MARK = 'extrapolat'


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--runs', type=int, default=10, help='how many demo runs (>= 1)')
    parser.add_argument('--out', default='results/demo/repeat', help='folder for run_NN/ and repeat.json')
    parser.add_argument('make_vars', nargs='*', help='variables for make demo, e.g. LOCALIZER=true')
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error('--runs must be at least 1 (got %d)' % args.runs)
    for item in args.make_vars:
        if '=' not in item or item.startswith('='):
            parser.error('make variable %r is not NAME=value' % item)
    return args


def extrapolation_lines(log_text):
    return [line.strip() for line in log_text.splitlines() if EXTRAPOLATION_MARK in line.lower()]


def summarise(runs):
    """The repeat.json summary of a list of per-run records (pure; unit-tested)."""
    n = len(runs)
    successes = sum(1 for r in runs if r['success'])
    low, high = wilson_interval(successes, n)
    rates = [r['tracking_rate'] for r in runs if r.get('tracking_rate') is not None]
    loc_p95 = [r['localization_error_p95_m'] for r in runs if r.get('localization_error_p95_m') is not None]
    summary = {
        'runs': n,
        'successes': successes,
        'success_rate': successes / n if n else None,
        'success_ci95': [low, high],
        'tracking_rate': ({'min': min(rates), 'median': statistics.median(rates), 'max': max(rates)}
                          if rates else None),
        'losses': sum(r.get('losses') or 0 for r in runs),
        'losses_recovered': sum(r.get('losses_recovered') or 0 for r in runs),
        'collisions': sum(r.get('collisions') or 0 for r in runs),
        'wrong_target_frames': sum(r.get('wrong_target_frames') or 0 for r in runs),
        'unmatched_choice_frames': sum(r.get('unmatched_choice_frames') or 0 for r in runs),
        'runs_without_metrics': [r['run'] for r in runs if not r['has_metrics']],
        'extrapolation_warnings': sum(len(r['extrapolation_warnings']) for r in runs),
        'localization_error_p95_m_max': max(loc_p95) if loc_p95 else None,
        'per_run': runs,
    }
    return summary


def run_record(index, metrics, exit_status, log_text, wall_s):
    record = {'run': index, 'exit_status': exit_status, 'wall_s': round(wall_s, 1),
              'has_metrics': metrics is not None, 'success': bool(metrics and metrics.get('success')),
              'extrapolation_warnings': extrapolation_lines(log_text)}
    if metrics:
        for key in ('tracking_rate', 'collisions', 'wrong_target_frames', 'unmatched_choice_frames', 'travel_time_s',
                    'fps', 'detector', 'false_recoveries', 'longest_out_of_view_s'):
            record[key] = metrics.get(key)
        losses = metrics.get('recoveries') or []
        record['losses'] = len(losses)
        record['losses_recovered'] = sum(1 for loss in losses if loss.get('recovered'))
        loc = metrics.get('localization_error') or {}
        record['localization_error_p95_m'] = loc.get('p95_m')
    return record


def main(argv):
    args = parse_args(argv)
    root = os.path.abspath(os.path.join(HERE, '..'))
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    metrics_path = os.path.join(root, 'results', 'demo', 'metrics.json')
    runs = []
    for index in range(args.runs):
        run_dir = os.path.join(out, 'run_%02d' % index)
        os.makedirs(run_dir, exist_ok=True)
        started = time.monotonic()
        proc = subprocess.run(['make', '--no-print-directory', 'demo'] + args.make_vars, cwd=root,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors='replace')
        wall = time.monotonic() - started
        with open(os.path.join(run_dir, 'log.txt'), 'w') as f:
            f.write(proc.stdout)
        metrics = None
        if os.path.exists(metrics_path):
            with open(metrics_path) as f:
                metrics = json.load(f)
            shutil.copy(metrics_path, os.path.join(run_dir, 'metrics.json'))
            for name in ('report.md', 'trajectory.png'):
                src = os.path.join(root, 'results', 'demo', name)
                if os.path.exists(src):
                    shutil.copy(src, os.path.join(run_dir, name))
        record = run_record(index, metrics, proc.returncode, proc.stdout, wall)
        runs.append(record)
        print('run %d: %s, tracking rate %s, %d extrapolation warning(s), %.0f s'
              % (index, 'success' if record['success'] else 'FAILED', record.get('tracking_rate'),
                 len(record['extrapolation_warnings']), wall), flush=True)
    summary = summarise(runs)
    summary['make_vars'] = args.make_vars
    with open(os.path.join(out, 'repeat.json'), 'w') as f:
        json.dump(summary, f, indent=2)
    print('%d of %d runs succeeded (95 %% CI %.2f-%.2f); %d extrapolation warning(s); %s'
          % (summary['successes'], summary['runs'], summary['success_ci95'][0], summary['success_ci95'][1],
             summary['extrapolation_warnings'], os.path.join(out, 'repeat.json')))
    return 0 if summary['successes'] == summary['runs'] else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
