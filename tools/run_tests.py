#!/usr/bin/python3
"""Run the pytest units and every rostest of both packages (person_follower: test/; follower_nav:
src/follower_nav/test/), then print one line `N passed, N failed`.

CI reads only that closing line and the exit status, so both kinds of test are
counted here from their JUnit XML files (catkin_test_results' summary is not used).
"""
import argparse
import glob
import os
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(ROOT, 'results', 'tests')
ROSTEST_TIMEOUT_S = 600
# The test/ folders of the two catkin packages: person_follower (the clone) and follower_nav.
PACKAGE_TESTS = (os.path.join(ROOT, 'test'), os.path.join(ROOT, 'src', 'follower_nav', 'test'))


def stop_group(proc, grace_s=15.0):
    """SIGINT to the process group of ``proc`` (roslaunch shuts its nodes down), SIGKILL after grace_s."""
    try:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        pass
    except ProcessLookupError:
        return
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()


def count_junit(path):
    """Return (passed, failed, skipped, failed_names) from a JUnit XML file."""
    passed = failed = skipped = 0
    names = []
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        return 0, 1, 0, ['%s (unreadable results: %s)' % (path, exc)]
    for case in root.iter('testcase'):
        kinds = {child.tag for child in case}
        name = '%s.%s' % (case.get('classname', ''), case.get('name', ''))
        if kinds & {'failure', 'error'}:
            failed += 1
            names.append('%s%s' % (name, failure_reason(case)))
        elif 'skipped' in kinds:
            skipped += 1
        else:
            passed += 1
    return passed, failed, skipped, names


def failure_reason(case, limit=600):
    """': <why>' for a failed JUnit test case, on one line and at most `limit` characters, so that
    the closing lines of a CI log (often all that is kept of it) say why, not only what, failed."""
    for child in case:
        if child.tag in ('failure', 'error'):
            text = ' '.join(((child.get('message') or '') + ' ' + (child.text or '')).split())
            if len(text) > limit:
                text = text[:limit - 3] + '...'
            return ': ' + text if text else ''
    return ''


def unit_workers(requested):
    """pytest-xdist workers for the units: `requested`, or one per core up to 2. The units are
    CPU-bound and independent of each other; the rostests stay serial: they measure rates and
    latencies, which a second test beside them would change."""
    try:
        import xdist  # noqa: F401  (Debian's python3-pytest-xdist, in make setup's apt list)
    except ImportError:
        print('run_tests: pytest-xdist missing (make setup installs it): the units run serially', flush=True)
        return 1
    return requested if requested else min(2, os.cpu_count() or 1)


def run_units(workers=0):
    xml = os.path.join(RESULTS, 'pytest.xml')
    workers = unit_workers(workers)
    folders = [os.path.join(tests, 'unit') for tests in PACKAGE_TESTS if os.path.isdir(os.path.join(tests, 'unit'))]
    cmd = [sys.executable, '-m', 'pytest', '-q', '-p', 'no:cacheprovider', '--junitxml=' + xml] + \
        (['-n', str(workers)] if workers > 1 else []) + folders
    print('== pytest:', ' '.join(cmd), flush=True)
    rc = subprocess.call(cmd, cwd=ROOT)
    if rc == 5:  # no tests collected
        return 0, 0, 0, []
    result = count_junit(xml)
    if rc != 0 and result[1] == 0:
        return result[0], 1, result[2], ['pytest exited with %d' % rc]
    return result


def run_rostest(test_file):
    """Run one .test file with its own results folder; count the test nodes' own results."""
    name = os.path.splitext(os.path.basename(test_file))[0]
    base = os.path.join(RESULTS, 'rostest', name)
    shutil.rmtree(base, ignore_errors=True)
    cmd = ['rostest', '--results-base-dir=' + base, test_file]
    print('== rostest:', name, flush=True)
    start = time.time()
    log = os.path.join(RESULTS, 'rostest-%s.log' % name)
    with open(log, 'w') as out:
        # Its own process group: on a timeout the launched nodes are stopped with rostest (killing
        # rostest alone left them running, orphaned, for the rest of the session).
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, cwd=ROOT, start_new_session=True)
        try:
            rc = proc.wait(timeout=ROSTEST_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            rc = 'timeout after %d s' % ROSTEST_TIMEOUT_S
            stop_group(proc)
    passed = failed = skipped = 0
    names = []
    # rosunit-<test-name>.xml holds each test node's cases; rostest's own file only says it ran.
    for xml in sorted(glob.glob(os.path.join(base, '*', 'rosunit-*.xml'))):
        p, f, s, n = count_junit(xml)
        passed, failed, skipped, names = passed + p, failed + f, skipped + s, names + n
    if rc != 0 and failed == 0:
        failed, names = failed + 1, names + ['%s (rostest exit %s)' % (name, rc)]
    elapsed_s = time.time() - start
    log_name = os.path.relpath(log, ROOT)
    print('   %s: %d passed, %d failed in %.0f s (log %s)' % (name, passed, failed, elapsed_s, log_name), flush=True)
    if failed:
        with open(log) as f:
            tail = f.read()[-3000:]
        print('   --- tail of %s ---\n%s' % (log, tail), flush=True)
    return passed, failed, skipped, names


def workspace_is_this_clone():
    """True when the sourced workspace's person_follower is this clone (not another one)."""
    try:
        found = subprocess.run(['rospack', 'find', 'person_follower'], capture_output=True, text=True,
                               timeout=60).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return False
    return bool(found) and os.path.realpath(found) == os.path.realpath(ROOT)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--units-only', action='store_true')
    parser.add_argument('--rostests-only', action='store_true')
    parser.add_argument('--unit-workers', type=int, default=0,
                        help='pytest-xdist workers for the units (default: one per core, at most 2; 1: serial)')
    parser.add_argument('rostests', nargs='*', help='only these .test files')
    args = parser.parse_args()
    os.makedirs(RESULTS, exist_ok=True)
    if not args.units_only and not workspace_is_this_clone():
        print('run_tests: this clone\'s workspace is not sourced: run `make test`, or '
              '`source .ws/devel/setup.bash` first', file=sys.stderr)
        return 2
    totals = [0, 0, 0]
    failures = []

    def add(result):
        for i in range(3):
            totals[i] += result[i]
        failures.extend(result[3])

    if not args.rostests_only and not args.rostests:
        add(run_units(args.unit_workers))
    if not args.units_only:
        files = args.rostests or [path for tests in PACKAGE_TESTS
                                  for path in sorted(glob.glob(os.path.join(tests, 'ros', '*.test')))]
        for test_file in files:
            add(run_rostest(os.path.abspath(test_file)))
    for name in failures:
        print('FAILED:', name)
    line = '%d passed, %d failed' % (totals[0], totals[1])
    if totals[2]:
        line += ', %d skipped' % totals[2]
    print(line)
    return 1 if totals[1] else 0


if __name__ == '__main__':
    sys.exit(main())
