"""Parameters as typed dataclasses (follower_nav.ros_params.parameter): the range a
config/*.yaml comment documents is the range the node enforces, and the YAML's values are
the dataclass's defaults."""
import dataclasses
import os
import sys

import pytest
import yaml

from follower_nav.map_io import MapServerParams
from follower_nav.ros_params import Bounds, OneOf, ParamError, dict_getter, documented, read_dataclass
from person_follower.evaluation.recorder_params import EpisodeRecorderParams
from person_follower.simulation.node_params import SimulatorParams

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'tools'))
import check_config_docs  # noqa: E402

DECLARED = {'simulator': SimulatorParams, 'episode_recorder': EpisodeRecorderParams, 'map_server': MapServerParams}


def normalised(range_text):
    """{a, b} compared as a set (the order is the reader's, not a rule)."""
    text = range_text.strip()
    if text.startswith('{') and text.endswith('}'):
        return frozenset(option.strip() for option in text[1:-1].split(','))
    return text


@pytest.mark.parametrize('node', sorted(DECLARED))
def test_yaml_documents_exactly_the_rules_the_node_checks(node):
    entries, problems = check_config_docs.parse(os.path.join(ROOT, 'config', node + '.yaml'))
    assert not problems
    in_yaml = {key: (unit.strip(), normalised(rng)) for key, _value, unit, rng, _meaning in entries}
    declared = {key: (unit, normalised(rng)) for key, (unit, rng) in documented(DECLARED[node]).items()}
    assert in_yaml == declared


@pytest.mark.parametrize('node', sorted(DECLARED))
def test_yaml_values_are_the_defaults(node):
    with open(os.path.join(ROOT, 'config', node + '.yaml')) as f:
        values = yaml.safe_load(f)
    defaults = {f.name: f.default for f in dataclasses.fields(DECLARED[node])}
    assert values == defaults


def read(cls, **values):
    return read_dataclass(cls, dict_getter(values))


def test_a_value_outside_its_range_names_the_parameter_and_the_rule():
    with pytest.raises(ParamError, match=r'~physics_rate_hz = 5 must be in \[10, 1000\]'):
        read(SimulatorParams, scenario='a.yaml', physics_rate_hz=5)
    with pytest.raises(ParamError, match=r'~odom_rate_hz = 0 must be in \(0, 200\]'):
        read(SimulatorParams, scenario='a.yaml', odom_rate_hz=0)
    with pytest.raises(ParamError, match=r"~depth_encoding = 'mono8' must be one of \{32FC1, 16UC1\}"):
        read(SimulatorParams, scenario='a.yaml', depth_encoding='mono8')
    with pytest.raises(ParamError, match=r'~sample_rate_hz = 0.0 must be in \(0, 100\]'):
        read(EpisodeRecorderParams, scenario='a.yaml', sample_rate_hz=0.0)


def test_a_value_of_the_wrong_type_is_refused_not_converted():
    with pytest.raises(ParamError, match='~timeout_s .* must be of type float'):
        read(EpisodeRecorderParams, scenario='a.yaml', timeout_s='two minutes')
    with pytest.raises(ParamError, match='~scan_beams .* must be of type int'):
        read(SimulatorParams, scenario='a.yaml', scan_beams=360.5)
    with pytest.raises(ParamError, match='~publish_map_to_odom .* must be of type bool'):
        read(SimulatorParams, scenario='a.yaml', publish_map_to_odom='yes')


def test_rules_across_fields_are_checked_by_validate():
    with pytest.raises(ParamError, match='scan_range_max_m = 0.1 must exceed scan_range_min_m = 0.15'):
        read(SimulatorParams, scenario='a.yaml', scan_range_max_m=0.1)
    with pytest.raises(ParamError, match='scenario must name'):
        read(SimulatorParams)
    with pytest.raises(ParamError, match='frame_id must be a non-empty frame name'):
        read(MapServerParams, frame_id='')


def test_good_values_are_read_and_an_int_is_taken_for_a_float():
    params = read(SimulatorParams, scenario='a.yaml', speed_factor=2, robot_max_linear_mps=1.2)
    assert params.speed_factor == 2.0 and isinstance(params.speed_factor, float)
    assert params.base_limits() == {'max_linear_mps': 1.2}


def test_range_texts():
    assert str(Bounds(0.0, low_open=True)) == '> 0'
    assert str(Bounds(0)) == '>= 0'
    assert str(Bounds(0.0, 0.5)) == '[0, 0.5]'
    assert str(Bounds(10.0, 170.0, low_open=True)) == '(10, 170]'
    assert str(Bounds(high=1.0, high_open=True)) == '< 1'
    assert str(OneOf(('a', 'b'))) == '{a, b}'
    assert Bounds(10.0, 170.0, low_open=True).contains(170.0) and not Bounds(10.0, 170.0, low_open=True).contains(10.0)
