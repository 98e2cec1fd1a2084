"""bench/bench_safety.py: a run of some phases replaces only their figures in safety.json."""
import importlib.util
import json
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SPEC = importlib.util.spec_from_file_location('bench_safety', os.path.join(ROOT, 'bench', 'bench_safety.py'))
bench_safety = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(bench_safety)


def test_a_partial_run_keeps_the_other_phases_figures(tmp_path):
    path = str(tmp_path / 'safety.json')
    earlier = {'faults': {'camera 1.0 s': {'zero_cmd_s': {'p95': 0.2}}, 'kill -9 localizer': {'old': 1},
                          'kill -9 person_detector': {'old': 1}},
               'phases': {'inputs': {'loadavg_before': [1, 1, 1]}, 'kills': {'loadavg_before': [2, 2, 2]}},
               'trials_per_fault': 5, 'wall_minutes': 30}
    with open(path, 'w') as f:
        json.dump(earlier, f)
    out = bench_safety.previous_results(path)
    # A new kills run: its three faults replaced, the inputs and localizer figures kept.
    result = {'faults': {'kill -9 person_detector': {'new': 1}, 'kill -9 target_identifier': {'new': 1},
                         'kill -9 follower_controller': {'new': 1}},
              'phase': {'loadavg_before': [3, 3, 3]}}
    bench_safety.merge_phase(out, 'kills', result, 20, 12.34)
    assert out['faults']['camera 1.0 s'] == {'zero_cmd_s': {'p95': 0.2}}
    assert out['faults']['kill -9 localizer'] == {'old': 1}
    assert out['faults']['kill -9 person_detector'] == {'new': 1}
    assert set(out['faults']) == {'camera 1.0 s', 'kill -9 localizer', 'kill -9 person_detector',
                                  'kill -9 target_identifier', 'kill -9 follower_controller'}
    assert out['phases']['inputs'] == {'loadavg_before': [1, 1, 1]}
    assert out['phases']['kills']['trials_per_fault'] == 20 and out['phases']['kills']['wall_minutes'] == 12.3
    assert out['phases']['kills']['loadavg_before'] == [3, 3, 3]
    assert 'trials_per_fault' not in out          # per phase now


def test_a_missing_or_broken_file_starts_empty(tmp_path):
    assert bench_safety.previous_results(str(tmp_path / 'none.json')) == {'faults': {}, 'phases': {}}
    broken = tmp_path / 'broken.json'
    broken.write_text('{"faults": ')
    assert bench_safety.previous_results(str(broken)) == {'faults': {}, 'phases': {}}


def test_every_fault_of_a_phase_is_named():
    assert bench_safety.phase_faults('inputs') == ['camera 1.0 s', 'depth 1.0 s', 'scan 1.0 s', 'odom 1.0 s',
                                                   'tf 1.0 s']
    assert bench_safety.phase_faults('kills') == ['kill -9 person_detector', 'kill -9 target_identifier',
                                                  'kill -9 follower_controller']
    assert bench_safety.phase_faults('localizer') == ['kill -9 localizer']
    assert bench_safety.phase_faults('load') == []
