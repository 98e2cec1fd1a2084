"""tools/repeat_demo.py: the summary of repeated demo runs (make demo-repeat)."""
import os
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'tools'))

import repeat_demo  # noqa: E402

LOG = """[INFO] started
[WARN] no transform camera_rgb_optical_frame -> map: Lookup would require extrapolation 0.03s into the future
[INFO] TRACKING
scan skipped: Extrapolation into the future
"""


def metrics(success, rate, recovered=(True, True), loc_p95=None):
    m = {'success': success, 'tracking_rate': rate, 'collisions': 0, 'wrong_target_frames': 0,
         'recoveries': [{'recovered': r} for r in recovered]}
    if loc_p95 is not None:
        m['localization_error'] = {'p95_m': loc_p95}
    return m


def test_extrapolation_lines_found_whatever_the_case():
    lines = repeat_demo.extrapolation_lines(LOG)
    assert len(lines) == 2
    assert lines[1] == 'scan skipped: Extrapolation into the future'


def test_summary_counts_a_run_without_metrics_as_a_failure():
    runs = [repeat_demo.run_record(0, metrics(True, 0.8, loc_p95=0.06), 0, '', 60.0),
            repeat_demo.run_record(1, metrics(False, 0.3, recovered=(True, False), loc_p95=0.09), 1, LOG, 125.0),
            repeat_demo.run_record(2, None, 2, 'roslaunch died', 5.0),
            repeat_demo.run_record(3, metrics(True, 0.7), 0, '', 61.0)]
    s = repeat_demo.summarise(runs)
    assert (s['runs'], s['successes']) == (4, 2)
    assert s['success_rate'] == 0.5
    low, high = s['success_ci95']
    assert 0.14 < low < 0.16 and 0.84 < high < 0.86     # Wilson 2/4: 0.150-0.850
    assert s['tracking_rate'] == {'min': 0.3, 'median': 0.7, 'max': 0.8}
    assert s['runs_without_metrics'] == [2]
    assert s['extrapolation_warnings'] == 2
    assert (s['losses'], s['losses_recovered']) == (6, 5)
    assert s['localization_error_p95_m_max'] == 0.09


def test_bad_arguments_are_refused():
    with pytest.raises(SystemExit):
        repeat_demo.parse_args(['--runs', '0'])
    with pytest.raises(SystemExit):
        repeat_demo.parse_args(['--', 'LOCALIZER'])
    assert repeat_demo.parse_args(['--runs', '3', '--', 'LOCALIZER=true']).make_vars == ['LOCALIZER=true']
