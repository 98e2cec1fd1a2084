"""Live tuning: FollowerController.retune changes eq. 9 and the limits from the next update, and
cfg/FollowerController.cfg (as catkin generated it) agrees with config/follower_controller.yaml."""
import math
import os
import re
import sys

import pytest
import yaml

from person_follower.control import (ControllerConfig, FollowerController, PeopleFrame, RobotPose, Scan, State,
                                     TargetObservation)
from person_follower.control.controller import TUNABLE_PARAMETERS  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, 'tools'))
import check_config_docs  # noqa: E402
YAML = os.path.join(ROOT, 'config', 'follower_controller.yaml')
needs_workspace = pytest.mark.skipif('.ws' not in os.environ.get('ROS_PACKAGE_PATH', ''),
                                     reason='needs the sourced workspace (make unit / make test source it)')
DT_S = 0.05


def tracking(controller, steps, u=150.0, area=60000.0, start_s=0.0):
    """Feed `steps` frames of a target at column u (640x480, free scan); the last output."""
    out = None
    for i in range(1, steps + 1):
        t = round(start_s + i * DT_S, 6)
        target = TargetObservation(center_u_px=u, box_area_px=area, position_xy=(3.0, 0.0), distance_m=3.0)
        scan = Scan(t, [8.0] * 360, -math.pi, 2 * math.pi / 360)
        out = controller.update(t, RobotPose(t, 0.0, 0.0, 0.0), PeopleFrame(t, target), None, None, scan)
    return out


def test_retune_changes_the_tracking_law_and_the_limits_without_leaving_tracking():
    controller = FollowerController(ControllerConfig())
    out = tracking(controller, 40)
    assert out.state == State.TRACKING
    # eq. 9: w = k_tw * 170^2 = 258.8e-7 * 28900 = 0.748 rad/s; V = 85e-7 * (153600 - 60000) = 0.80 -> 0.6.
    assert out.cmd_w_radps == pytest.approx(0.7479, abs=1e-4)
    assert out.cmd_v_mps == pytest.approx(0.6)
    controller.retune(ControllerConfig().tuned({'k_tw': 1.0e-5, 'max_linear_mps': 0.4}))
    out = tracking(controller, 1, start_s=40 * DT_S)
    assert out.state == State.TRACKING and not out.transitions
    # Smoothing keeps its last command: w falls at 2 rad/s^2 (0.1 per 0.05 s step), v at 1.5 m/s^2.
    assert out.cmd_w_radps == pytest.approx(0.6479, abs=1e-4)
    assert out.cmd_v_mps == pytest.approx(0.525)
    out = tracking(controller, 40, start_s=41 * DT_S)
    assert out.cmd_w_radps == pytest.approx(1.0e-5 * 170 ** 2)     # 0.289 rad/s
    assert out.cmd_v_mps == pytest.approx(0.4)


def test_tuned_config_is_checked_like_the_yaml():
    config = ControllerConfig()
    with pytest.raises(ValueError, match='~slow_distance_m'):
        config.tuned({'slow_distance_m': 0.4})          # must stay > stop_distance_m (0.45)
    with pytest.raises(ValueError, match='~k_tv'):
        config.tuned({'k_tv': 'fast'})
    # Only tunable keys are taken: dynamic_reconfigure's 'groups' and the fixed parameters are ignored.
    assert config.tuned({'groups': {}, 'strategy': 'lop_search', 'k_lv': 2}) == \
        ControllerConfig(k_lv=2.0)


def test_retune_refuses_a_parameter_fixed_at_start_up():
    controller = FollowerController(ControllerConfig())
    with pytest.raises(ValueError, match="'lost_timeout_s' cannot change while running"):
        controller.retune(ControllerConfig(lost_timeout_s=1.0))
    assert controller.config == ControllerConfig()


def documented_bounds(range_text, values):
    """(low, low_open, high, high_open) of a YAML range comment; a parameter named as the
    bound resolves to its value in `values`."""
    text = range_text.strip()
    match = re.fullmatch(r'(>=?)\s*(\S+)', text)
    if match:
        bound = match.group(2)
        low = float(values[bound]) if bound in values else float(bound)
        return low, match.group(1) == '>', math.inf, True
    match = re.fullmatch(r'([\[(])\s*(\S+),\s*(\S+)\s*([\])])', text)
    assert match, 'unreadable range %r' % range_text
    return float(match.group(2)), match.group(1) == '(', float(match.group(3)), match.group(4) == ')'


@needs_workspace
def test_generated_cfg_defaults_and_ranges_agree_with_the_yaml():
    from person_follower.cfg import FollowerControllerConfig as Generated
    values = yaml.safe_load(open(YAML))
    documented = {key: rng for key, _v, _unit, rng, _m in check_config_docs.parse(YAML)[0]}
    assert set(Generated.defaults) == set(TUNABLE_PARAMETERS)
    for name in TUNABLE_PARAMETERS:
        assert Generated.defaults[name] == pytest.approx(float(values[name]), rel=1e-12), \
            '%s: cfg default %r, YAML %r (run make setup to regenerate the cfg)' % (
                name, Generated.defaults[name], values[name])
        low, high = Generated.min[name], Generated.max[name]
        assert low <= values[name] <= high, name
        # "> stop_distance_m": above the smallest that parameter can be (its slider min, or its
        # YAML value when it is not tunable); ControllerConfig.validate refuses the rest at run time.
        smallest = dict(values, **{p: Generated.min[p] for p in TUNABLE_PARAMETERS})
        doc_low, low_open, doc_high, high_open = documented_bounds(documented[name], smallest)
        assert low > doc_low if low_open else low >= doc_low, '%s: slider min %r outside %s' % (
            name, low, documented[name])
        assert high < doc_high if high_open else high <= doc_high, '%s: slider max %r outside %s' % (
            name, high, documented[name])
