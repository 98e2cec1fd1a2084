"""move_base's and the localizer's top-level keys on the one mechanism (follower_nav.ros_params):
every key of config/move_base.yaml and config/localizer.yaml is a parameter() field whose unit and
range are the ones its YAML comment documents, and a bad value is a ParamError naming it."""
import os
import sys

import numpy as np
import pytest
import yaml

from follower_nav.localization import LocalizationParams, LocalizerStartParams, read_localizer_params
from follower_nav.navigator import NavigatorParams, read_navigation_params
from follower_nav.node_params import LocalizerNodeParams, MoveBaseNodeParams
from follower_nav.ros_params import ParamError, defaults, dict_getter, documented, read_dataclass

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'tools'))
import check_config_docs  # noqa: E402
from package_files import config_path  # noqa: E402

MOVE_BASE_TOP = (NavigatorParams, MoveBaseNodeParams)
LOCALIZER = (LocalizationParams, LocalizerStartParams, LocalizerNodeParams)


def load(name):
    with open(config_path(name)) as f:
        return yaml.safe_load(f)


def documented_in_yaml(name):
    entries, problems = check_config_docs.parse(config_path(name))
    assert not problems
    return {key: (unit.strip(), rng) for key, _value, unit, rng, _meaning in entries}


def declared(classes):
    out = {}
    for cls in classes:
        assert not set(out) & set(documented(cls)), cls      # no key declared twice
        out.update(documented(cls))
    return out


def test_move_base_top_level_keys_are_documented_with_the_rules_read():
    top = {key: doc for key, doc in documented_in_yaml('move_base').items() if '/' not in key}
    assert top == declared(MOVE_BASE_TOP)
    assert top['controller_frequency_hz'] == ('Hz', '[1, 100]')


def test_move_base_top_level_values_are_the_defaults():
    values = {key: value for key, value in load('move_base').items() if not isinstance(value, dict)}
    expected = {}
    for cls in MOVE_BASE_TOP:
        expected.update({key: list(v) if isinstance(v, tuple) else v for key, v in defaults(cls).items()})
    assert values == expected


def test_every_localizer_key_is_documented_with_the_rule_read():
    assert documented_in_yaml('localizer') == declared(LOCALIZER)


def test_the_localizer_yaml_is_read_whole_and_its_node_keys_as_given():
    config = load('localizer')
    params, tolerance_s, covariance = read_localizer_params(dict_getter(config))
    assert params == read_dataclass(LocalizationParams, dict_getter(config))
    assert tolerance_s == 0.3 and np.allclose(np.diag(covariance), [0.25, 0.25, 0.0685])
    node = read_dataclass(LocalizerNodeParams, dict_getter(config), required=True)
    assert node.initial_pose() == (-0.5, 0.0, 0.0) and node.saved_odom_pose == () and node.seed == 0


@pytest.mark.parametrize('cls, values, message', [
    (MoveBaseNodeParams, {'scan_timeout_s': 0}, r'~scan_timeout_s = 0 must be > 0'),
    (MoveBaseNodeParams, {'global_frame': ''}, r"~global_frame = '' must be a non-empty string"),
    (MoveBaseNodeParams, {'costmap_publish_frequency_hz': -1.0},
     r'~costmap_publish_frequency_hz = -1.0 must be >= 0'),
    (LocalizerNodeParams, {'saved_odom_pose': [1.0, 2.0]},
     r'~saved_odom_pose = \[1.0, 2.0\] must be \[\] or 3 numbers'),
    (LocalizerNodeParams, {'saved_odom_pose': [1.0, 2.0, float('nan')]}, r'~saved_odom_pose .* must be \[\] or 3'),
    (LocalizerNodeParams, {'initial_pose_x': float('inf')}, r'~initial_pose_x = inf must be of type float'),
    (LocalizerNodeParams, {'seed': -1}, r'~seed = -1 must be >= 0'),
    (LocalizerNodeParams, {'tf_broadcast': 'yes'}, r"~tf_broadcast = 'yes' must be of type bool"),
    (LocalizerStartParams, {'initial_cov_aa': -0.1}, r'~initial_cov_aa = -0.1 must be >= 0'),
    (LocalizerStartParams, {'transform_tolerance': -0.1}, r'~transform_tolerance = -0.1 must be >= 0'),
])
def test_a_bad_value_is_refused_naming_it(cls, values, message):
    with pytest.raises(ParamError, match=message):
        read_dataclass(cls, dict_getter(values))


def test_good_node_values_are_read():
    node = read_dataclass(LocalizerNodeParams, dict_getter({'saved_odom_pose': [1, 2.0, 0.5], 'initial_pose_x': 2}))
    assert node.saved_odom_pose == (1, 2.0, 0.5) and node.initial_pose_x == 2.0
    assert read_dataclass(MoveBaseNodeParams, dict_getter({})) == MoveBaseNodeParams()


def test_the_navigator_rate_is_read_by_the_builder_both_paths_call():
    config = load('move_base')
    assert read_navigation_params(dict_getter(config)).navigator.controller_frequency_hz == 10.0
    for bad in (0.5, 101.0):
        with pytest.raises(ParamError, match=r'~controller_frequency_hz = %r must be in \[1, 100\]' % bad):
            read_navigation_params(dict_getter(dict(config, controller_frequency_hz=bad)))
    with pytest.raises(ParamError, match=r'~back_up_speed_mps = 0.0 must be > 0'):
        read_navigation_params(dict_getter(dict(config, back_up_speed_mps=0.0)))
