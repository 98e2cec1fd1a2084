#!/usr/bin/python3
"""Run rostests several times in a row, optionally beside busy processes (make rostest-repeat).

    tools/repeat_rostests.py --times 5 --busy 2                        # every test/ros/*.test
    tools/repeat_rostests.py --times 10 test/ros_episodes/follow_belief_door.test

A flaky test is a failing test, and one green run says little about the next: CI runs on
two cores that may be shared. Each run is tools/run_tests.py's own rostest run (its own
master, its JUnit results counted the same way); ``--busy K`` keeps K processes spinning
on the CPU for the whole repetition, as a loaded machine would (issue 14, item 7: every
rostest passes 5 times in a row with two busy processes beside it). The load average is
recorded with every run. A failed run's console log is kept as
``--out``/<test>_<run>.log; ``--out``/repeat.json gathers, per test: runs, passes, the
longest streak of passes, the failures with their reasons and the wall times; a failed run's
report folder (results/tests/<test>/, written by tests such as follow_belief_door) is kept as
``--out``/<test>_<run>/, and its JUnit files (what the test printed) as ``--out``/<test>_<run>_junit/.

Exit status 0 only when every run of every test passed.
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import run_tests  # noqa: E402  (tools/run_tests.py: one way to run and count a rostest)

BUSY_LOOP = 'while True:\n    pass\n'


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--times', type=int, default=5, help='runs of each test, in a row (>= 1)')
    parser.add_argument('--busy', type=int, default=0, help='busy processes spinning beside the tests (>= 0)')
    parser.add_argument('--out', default=os.path.join(run_tests.RESULTS, 'repeat'),
                        help='folder for repeat.json and the failed runs\' logs')
    parser.add_argument('rostests', nargs='*', help='.test files (default: every test/ros/*.test)')
    args = parser.parse_args(argv)
    if args.times < 1:
        parser.error('--times must be at least 1 (got %d)' % args.times)
    if args.busy < 0:
        parser.error('--busy must be at least 0 (got %d)' % args.busy)
    for path in args.rostests:
        if not os.path.isfile(path):
            parser.error('no such rostest file: %s' % path)
    return args


def longest_streak(passed_flags):
    best = run = 0
    for ok in passed_flags:
        run = run + 1 if ok else 0
        best = max(best, run)
    return best


def summarise(runs_by_test, times, busy):
    """The repeat.json summary of {test name: [per-run record]} (pure; unit-tested)."""
    tests = {}
    for name, runs in runs_by_test.items():
        flags = [r['passed'] for r in runs]
        tests[name] = dict(
            runs=len(runs), passed=sum(flags), longest_pass_streak=longest_streak(flags),
            wall_s=[r['wall_s'] for r in runs],
            failures=[{k: r[k] for k in ('run', 'reasons', 'loadavg', 'log', 'report', 'junit') if k in r} for r in runs
                      if not r['passed']])
    total_runs = sum(t['runs'] for t in tests.values())
    total_passed = sum(t['passed'] for t in tests.values())
    return dict(times=times, busy_processes=busy, tests=tests, runs=total_runs, passed=total_passed,
                all_passed=total_runs > 0 and total_passed == total_runs,
                flaky=sorted(n for n, t in tests.items() if 0 < t['passed'] < t['runs']),
                failing=sorted(n for n, t in tests.items() if t['passed'] == 0))


def loadavg():
    try:
        with open('/proc/loadavg') as f:
            return f.read().split()[:3]
    except OSError:
        return []


def start_busy(count):
    return [subprocess.Popen([sys.executable, '-c', BUSY_LOOP], stdin=subprocess.DEVNULL,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for _ in range(count)]


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    if not run_tests.workspace_is_this_clone():
        print('repeat_rostests: this clone\'s workspace is not sourced: run `make rostest-repeat`, or '
              '`source .ws/devel/setup.bash` first', file=sys.stderr)
        return 2
    files = [os.path.abspath(p) for p in args.rostests] or \
        sorted(glob.glob(os.path.join(run_tests.ROOT, 'test', 'ros', '*.test')))
    # run_tests.run_rostest writes its console log into results/tests/, which a fresh clone lacks
    # (run_tests.main creates it; this is another way in).
    os.makedirs(run_tests.RESULTS, exist_ok=True)
    os.makedirs(args.out, exist_ok=True)
    busy = start_busy(args.busy)
    runs_by_test = {}
    try:
        for test_file in files:
            name = os.path.splitext(os.path.basename(test_file))[0]
            runs = runs_by_test.setdefault(name, [])
            for k in range(1, args.times + 1):
                start = time.time()
                passed, failed, _, reasons = run_tests.run_rostest(test_file)
                record = dict(run=k, passed=failed == 0 and passed > 0, wall_s=round(time.time() - start, 1),
                              loadavg=loadavg(), reasons=reasons)
                if not record['passed']:
                    kept = os.path.join(args.out, '%s_%d.log' % (name, k))
                    shutil.copyfile(os.path.join(run_tests.RESULTS, 'rostest-%s.log' % name), kept)
                    record['log'] = os.path.relpath(kept, run_tests.ROOT)
                    # A test's own report folder (results/tests/<test>/: metrics, trajectory plot),
                    # which the next run would overwrite.
                    report = os.path.join(run_tests.RESULTS, name)
                    if os.path.isdir(report):
                        kept_report = os.path.join(args.out, '%s_%d' % (name, k))
                        shutil.rmtree(kept_report, ignore_errors=True)
                        shutil.copytree(report, kept_report)
                        record['report'] = os.path.relpath(kept_report, run_tests.ROOT)
                    # Its JUnit files (results/tests/rostest/<test>/): what the test printed, such as
                    # fault_inputs' figures and a lost burst's trace, which the console log lacks.
                    junit = os.path.join(run_tests.RESULTS, 'rostest', name)
                    if os.path.isdir(junit):
                        kept_junit = os.path.join(args.out, '%s_%d_junit' % (name, k))
                        shutil.rmtree(kept_junit, ignore_errors=True)
                        shutil.copytree(junit, kept_junit)
                        record['junit'] = os.path.relpath(kept_junit, run_tests.ROOT)
                runs.append(record)
                verdict = 'passed' if record['passed'] else 'FAILED'
                print('repeat: %s run %d/%d %s (load %s)' % (name, k, args.times, verdict,
                                                             ' '.join(record['loadavg'])), flush=True)
    finally:
        for process in busy:
            process.kill()
            process.wait()
    summary = summarise(runs_by_test, args.times, args.busy)
    with open(os.path.join(args.out, 'repeat.json'), 'w') as f:
        json.dump(summary, f, indent=2)
    for name, test in summary['tests'].items():
        print('%s: %d of %d passed (longest streak %d)'
              % (name, test['passed'], test['runs'], test['longest_pass_streak']))
    print('%d of %d runs passed with %d busy processes' % (summary['passed'], summary['runs'], args.busy))
    return 0 if summary['all_passed'] else 1


if __name__ == '__main__':
    sys.exit(main())
