"""tools/repeat_rostests.py: the summary of repeated rostest runs (make rostest-repeat)."""
import json
import os
import sys
import time

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'tools'))

import repeat_rostests  # noqa: E402


def run(k, passed, reasons=()):
    record = dict(run=k, passed=passed, wall_s=40.0 + k, loadavg=['2.0', '2.0', '2.0'], reasons=list(reasons))
    if not passed:
        record['log'] = 'results/tests/repeat/x_%d.log' % k
    return record


def test_longest_streak_counts_passes_in_a_row():
    assert repeat_rostests.longest_streak([]) == 0
    assert repeat_rostests.longest_streak([True, True, False, True, True, True, False]) == 3
    assert repeat_rostests.longest_streak([False, False]) == 0


def test_summary_tells_flaky_from_failing_and_keeps_the_reasons():
    runs = {'steady': [run(k, True) for k in range(1, 6)],
            'flaky': [run(1, True), run(2, False, ['__main__.T.test_a: belief refuted']), run(3, True)],
            'broken': [run(1, False, ['x']), run(2, False, ['y'])]}
    summary = repeat_rostests.summarise(runs, times=5, busy=2)
    assert summary['runs'] == 10 and summary['passed'] == 7 and not summary['all_passed']
    assert summary['flaky'] == ['flaky'] and summary['failing'] == ['broken']
    assert summary['tests']['steady']['longest_pass_streak'] == 5
    flaky = summary['tests']['flaky']
    assert flaky['passed'] == 2 and flaky['longest_pass_streak'] == 1
    assert flaky['failures'] == [dict(run=2, reasons=['__main__.T.test_a: belief refuted'],
                                      loadavg=['2.0', '2.0', '2.0'], log='results/tests/repeat/x_2.log')]
    assert summary['busy_processes'] == 2
    assert repeat_rostests.summarise({'steady': runs['steady']}, 5, 0)['all_passed']
    assert not repeat_rostests.summarise({}, 5, 0)['all_passed']      # nothing ran: not a pass


@pytest.mark.parametrize('argv', [['--times', '0'], ['--busy', '-1'], ['no/such/file.test']])
def test_bad_arguments_are_refused(argv):
    with pytest.raises(SystemExit):
        repeat_rostests.parse_args(argv)


def test_busy_processes_run_until_stopped():
    busy = repeat_rostests.start_busy(2)
    try:
        time.sleep(0.3)
        assert [process.poll() for process in busy] == [None, None]      # still spinning
    finally:
        for process in busy:
            process.kill()
            process.wait()
    assert all(process.returncode is not None for process in busy)


def test_a_fresh_clone_without_a_results_folder_runs(tmp_path, monkeypatch):
    # Session 13: the first repeat in a fresh clone died on results/tests/ missing (FileNotFoundError
    # for rostest-<test>.log) before any test ran.
    results = tmp_path / 'results' / 'tests'
    test_file = tmp_path / 'x.test'
    test_file.write_text('<launch/>')
    monkeypatch.setattr(repeat_rostests.run_tests, 'RESULTS', str(results))
    monkeypatch.setattr(repeat_rostests.run_tests, 'workspace_is_this_clone', lambda: True)

    def fake_rostest(path):
        with open(os.path.join(repeat_rostests.run_tests.RESULTS, 'rostest-x.log'), 'w') as out:
            out.write('ran %s\n' % path)
        return 1, 0, 0, []
    monkeypatch.setattr(repeat_rostests.run_tests, 'run_rostest', fake_rostest)
    out = tmp_path / 'repeat'
    assert repeat_rostests.main(['--times', '2', '--out', str(out), str(test_file)]) == 0
    summary = json.loads((out / 'repeat.json').read_text())
    assert summary['runs'] == 2 and summary['all_passed']


def test_a_failed_run_keeps_its_junit_files(tmp_path, monkeypatch):
    # Session 18: fault_inputs' failed burst printed its trace into the JUnit file, which the next run
    # overwrote: only the console log was kept.
    results = tmp_path / 'results' / 'tests'
    test_file = tmp_path / 'x.test'
    test_file.write_text('<launch/>')
    monkeypatch.setattr(repeat_rostests.run_tests, 'RESULTS', str(results))
    monkeypatch.setattr(repeat_rostests.run_tests, 'workspace_is_this_clone', lambda: True)
    runs = []

    def fake_rostest(path):
        runs.append(path)
        junit = results / 'rostest' / 'x' / 'person_follower'
        junit.mkdir(parents=True, exist_ok=True)
        (junit / 'rosunit-x.xml').write_text('run %d' % len(runs))
        (results / 'rostest-x.log').write_text('ran\n')
        return (1, 0, 0, []) if len(runs) == 2 else (0, 1, 0, ['x: failed'])
    monkeypatch.setattr(repeat_rostests.run_tests, 'run_rostest', fake_rostest)
    out = tmp_path / 'repeat'
    assert repeat_rostests.main(['--times', '3', '--out', str(out), str(test_file)]) == 1
    assert (out / 'x_1_junit' / 'person_follower' / 'rosunit-x.xml').read_text() == 'run 1'
    assert (out / 'x_3_junit' / 'person_follower' / 'rosunit-x.xml').read_text() == 'run 3'
    assert not (out / 'x_2_junit').exists()
    summary = json.loads((out / 'repeat.json').read_text())
    assert summary['tests']['x']['failures'][0]['junit'].endswith('x_1_junit')
