"""Parameters as typed dataclasses (follower_nav.ros_params.parameter): the range a
config/*.yaml comment documents is the range the node enforces, and the YAML's values are
the dataclass's defaults."""
import os
import re
import sys

import pytest
import yaml

from follower_nav.costmap import CostmapParams
from follower_nav.global_planner import GlobalPlannerParams
from follower_nav.local_planner import LocalPlannerParams
from follower_nav.localization import LocalizationParams
from follower_nav.map_io import MapServerParams
from follower_nav.navigator import read_navigation_params
from follower_nav.ros_params import (Bounds, Each, NonEmpty, OneOf, ParamError, defaults, dict_getter, documented,
                                     read_dataclass)
from follower_nav.velocity_mux import CmdVelMuxParams, MuxInputParams, MuxLockParams, mux_from_config
from person_follower.control.controller import ControllerConfig
from person_follower.control.node_params import FollowerControllerNodeParams
from person_follower.diagnostics.stall_sampler import StallSamplerNamespace
from person_follower.evaluation.recorder_params import EpisodeRecorderParams
from person_follower.perception.detector_config import PersonDetectorParams, params_from_config
from person_follower.perception.identification_config import TargetIdentifierParams, identification_from_config
from person_follower.simulation.node_params import SimulatorParams

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'tools'))
import check_config_docs  # noqa: E402
from package_files import config_path, node_path  # noqa: E402

# node: the dataclasses its YAML's keys are read into
DECLARED = {'simulator': (SimulatorParams,), 'episode_recorder': (EpisodeRecorderParams,),
            'map_server': (MapServerParams,), 'person_detector': (PersonDetectorParams,),
            'target_identifier': (TargetIdentifierParams,),
            'follower_controller': (ControllerConfig, FollowerControllerNodeParams),
            'stall_sampler': (StallSamplerNamespace,)}    # not a node: loaded into a node's namespace
# Keys a node reads beside its dataclass, and why (each must still be read by the node).
BESIDE = {'target_identifier': {'learned_target': 'written by the node for its own restart'}}


def normalised(range_text):
    """{a, b} compared as a set (the order is the reader's, not a rule)."""
    text = range_text.strip()
    if text.startswith('{') and text.endswith('}'):
        return frozenset(option.strip() for option in text[1:-1].split(','))
    return text


@pytest.mark.parametrize('node', sorted(DECLARED))
def test_yaml_documents_exactly_the_rules_the_node_checks(node):
    entries, problems = check_config_docs.parse(config_path(node))
    assert not problems
    in_yaml = {key: (unit.strip(), normalised(rng)) for key, _value, unit, rng, _meaning in entries
               if key not in BESIDE.get(node, {})}
    declared = {key: (unit, normalised(rng)) for cls in DECLARED[node] for key, (unit, rng) in documented(cls).items()}
    assert in_yaml == declared


@pytest.mark.parametrize('node', sorted(DECLARED))
def test_yaml_values_are_the_defaults(node):
    with open(config_path(node)) as f:
        values = dict(flat(yaml.safe_load(f)))
    for key in BESIDE.get(node, {}):
        values.pop(key)
    assert values == {key: list(v) if isinstance(v, tuple) else v
                      for cls in DECLARED[node] for key, v in defaults(cls).items()}


@pytest.mark.parametrize('node', sorted(BESIDE))
def test_keys_beside_the_dataclass_are_read_by_the_node(node):
    with open(node_path(node)) as f:
        text = f.read()
    for key in BESIDE[node]:
        assert "'~%s'" % key in text, 'nodes/%s does not read ~%s' % (node, key)


def flat(mapping, prefix=''):
    for key, value in mapping.items():
        if isinstance(value, dict):
            yield from flat(value, prefix + key + '/')
        else:
            yield prefix + key, value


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


def test_the_detector_reads_its_tracker_group_under_tracker_slash():
    params = params_from_config({'tracker': {'alpha': 1}, 'backend': 'hog'})
    assert params.backend == 'hog' and params.tracker.alpha == 1.0 and isinstance(params.tracker.alpha, float)
    assert params.tracker.beta == 0.2                                   # the default of a key not given
    assert documented(PersonDetectorParams)['tracker/alpha'] == ('-', '(0, 1]')
    with pytest.raises(ParamError, match=r'~tracker/alpha = 0 must be in \(0, 1\]'):
        params_from_config({'tracker': {'alpha': 0}})
    with pytest.raises(ParamError, match=r"~backend = 'yolo' must be one of \{ssd, caffe, hog, ground_truth\}"):
        params_from_config(backend='yolo')
    with pytest.raises(ParamError, match="~image_topic = '' must be a non-empty string"):
        params_from_config(image_topic='')
    with pytest.raises(ParamError, match='~num_threads = 2.5 must be of type int'):
        params_from_config(num_threads=2.5)


def identifier(**values):
    with open(os.path.join(ROOT, 'config', 'target_identifier.yaml')) as f:
        config = yaml.safe_load(f)
    config.update(values)
    return identification_from_config(config)


def test_the_identifier_refuses_bad_lists_and_inconsistent_values_naming_them():
    params, _ = identifier(target_hsv_lower=[0, 0, 170.0], roi_below_top_m=[0.3, 0.6])
    assert params.roi_below_top_m == (0.3, 0.6)
    with pytest.raises(ParamError, match=r'~target_hsv_lower = \[0, 0, 300\] must be 3 numbers, each in \[0, 255\]'):
        identifier(target_hsv_lower=[0, 0, 300])
    with pytest.raises(ParamError, match=r'~roi_below_top_m = \[0.3\] must be 2 numbers'):
        identifier(roi_below_top_m=[0.3])
    with pytest.raises(ParamError, match=r'~target_hsv_lower .* must be 3 numbers'):
        identifier(target_hsv_lower=[0, True, 170])
    with pytest.raises(ParamError, match='~target_hsv_lower / ~target_hsv_upper: HSV bound .* out of range'):
        identifier(target_hsv_lower=[200, 0, 170])                      # H < 180: HsvRange's rule
    identifier(target_hsv_lower=[200, 0, 170], learn_colour_at_start=True)   # learned at INIT: not used
    with pytest.raises(ParamError, match='~roi_right must exceed ~roi_left'):
        identifier(roi_left=0.8)
    with pytest.raises(ParamError, match='~legs_roi_right must exceed ~legs_roi_left'):
        identifier(legs_roi_left=0.8)
    identifier(legs_roi_left=0.8, identity_model='hsv')                  # the hsv model has no legs ROI
    with pytest.raises(ParamError, match='~max_depth_m must exceed ~min_depth_m'):
        identifier(max_depth_m=0.2)
    with pytest.raises(ParamError, match='~cue_weight_bounds must be'):
        identifier(cue_weight_bounds=[2.0, 4.0])                        # prior_cue_weight 1 outside
    with pytest.raises(ParamError, match='~keep_probability must not exceed ~reid_probability'):
        identifier(keep_probability=0.85)
    with pytest.raises(ParamError, match="~position_method = 'mean' must be one of"):
        identifier(position_method='mean')


def test_rule_texts_of_strings_and_lists():
    assert str(NonEmpty()) == 'non-empty' and not NonEmpty().contains('') and not NonEmpty().contains(3)
    assert str(Each(Bounds(0.0, 2.0), 2)) == '[0, 2]'
    assert Each(Bounds(0.0, 2.0), 2).contains((0.0, 2.0)) and not Each(Bounds(0.0, 2.0), 2).contains([0.0, 2.5])
    assert not Each(Bounds(0.0), 2).contains([0.0, float('nan')])


def test_the_controller_reads_every_key_required_and_checks_a_config_built_in_code():
    with open(os.path.join(ROOT, 'config', 'follower_controller.yaml')) as f:
        values = yaml.safe_load(f)
    assert read_dataclass(ControllerConfig, dict_getter(values), required=True) == ControllerConfig()
    del values['mux_input']
    with pytest.raises(ParamError, match='parameter ~mux_input is missing'):
        read_dataclass(FollowerControllerNodeParams, dict_getter(values), required=True)
    with pytest.raises(ParamError, match=r'~k_tv = -1.0 must be > 0'):
        ControllerConfig(k_tv=-1.0).validate()
    with pytest.raises(ParamError, match=r"~lop_mode = 'fly' must be one of \{auto, direct, navigation\}"):
        ControllerConfig(lop_mode='fly').validate()
    with pytest.raises(ParamError, match=r'~cmd_latency_s = 0.3 must be < the input timeouts'):
        ControllerConfig.from_dict({'cmd_latency_s': 0.3})
    with pytest.raises(ParamError, match=r"~max_viewpoints = 1.5 must be of type int"):
        ControllerConfig.from_dict({'max_viewpoints': 1.5})


def test_the_mux_yaml_documents_the_rules_of_each_input_and_lock():
    entries, problems = check_config_docs.parse(config_path('cmd_vel_mux'))
    assert not problems
    groups = {'inputs': MuxInputParams, 'locks': MuxLockParams}
    in_yaml, declared = {}, {}
    for key, _value, unit, rng, _meaning in entries:
        in_yaml[key] = (unit.strip(), rng)
        *group, field = key.split('/')
        cls = groups[group[0]] if group else CmdVelMuxParams
        declared[key] = documented(cls)[field]
    assert in_yaml == declared
    assert {key for key, *_ in entries if '/' not in key} == set(documented(CmdVelMuxParams))
    with pytest.raises(ParamError, match=r'parameter ~inputs/a/priority is missing'):
        mux_from_config({'inputs': {'a': {'topic': '/a', 'timeout_s': 0.5}}})
    with pytest.raises(ParamError, match=r'~rate_hz = 0 must be in \(0, 100\]'):
        read_dataclass(CmdVelMuxParams, dict_getter({'rate_hz': 0}))


MOVE_BASE_GROUPS = {'costmap': CostmapParams, 'global_planner': GlobalPlannerParams,
                    'local_planner': LocalPlannerParams}


def test_move_base_yaml_documents_the_rules_of_its_costmap_and_planners():
    """The three groups' dataclasses (their code defaults are the libraries' and differ from the
    node's YAML in places, e.g. the padded costmap radius: only the rules are compared here)."""
    entries, problems = check_config_docs.parse(config_path('move_base'))
    assert not problems
    in_yaml = {key: (unit.strip(), rng) for key, _value, unit, rng, _meaning in entries
               if key.split('/')[0] in MOVE_BASE_GROUPS}
    declared = {group + '/' + key: doc
                for group, cls in MOVE_BASE_GROUPS.items() for key, doc in documented(cls).items()}
    assert in_yaml == declared
    with open(config_path('move_base')) as f:
        config = yaml.safe_load(f)
    with pytest.raises(ParamError, match=r'~global_planner/smooth_iterations = -1 must be >= 0'):
        read_navigation_params(dict_getter(dict(config, global_planner=dict(config['global_planner'],
                                                                            smooth_iterations=-1))))
    with pytest.raises(ParamError, match=r'~local_planner/sim_dt_s = 2.0 must be <= sim_time_s = 1.6'):
        read_navigation_params(dict_getter(dict(config, local_planner=dict(config['local_planner'],
                                                                           sim_dt_s=2.0))))
    with pytest.raises(ParamError, match=r'~costmap/inflation_radius_m = -0.1 must be >= 0'):
        CostmapParams(inflation_radius_m=-0.1).validate()


def test_localizer_yaml_documents_the_rules_of_the_filter():
    entries, problems = check_config_docs.parse(config_path('localizer'))
    assert not problems
    declared = documented(LocalizationParams)
    in_yaml = {key: (unit.strip(), normalised(rng)) for key, _value, unit, rng, _meaning in entries if key in declared}
    assert in_yaml == {key: (unit, normalised(rng)) for key, (unit, rng) in declared.items()}
    with pytest.raises(ParamError, match=r'~kld_z = 1.0 must be in \(0, 1\)'):
        LocalizationParams(kld_z=1.0).validate()
    with pytest.raises(ParamError, match=r'~min_particles = 3000 must be <= max_particles = 2000'):
        read_dataclass(LocalizationParams, dict_getter({'min_particles': 3000}))
    with pytest.raises(ParamError, match=r"~laser_model_type = 'beam' must be one of"):
        read_dataclass(LocalizationParams, dict_getter({'laser_model_type': 'beam'}))


ALL_NODES = ('person_detector', 'target_identifier', 'trajectory_predictor', 'follower_controller', 'simulator',
             'episode_recorder', 'map_server', 'localizer', 'move_base', 'cmd_vel_mux')
# Nodes whose log line takes the node's name from the ParamError itself (the reader puts it there).
NAMED_BY_THE_READER = {'trajectory_predictor': ('prediction/online.py', "ParamError('%s: %s (see config/")}


def fatal_handlers(text):
    """The except clauses of ``text`` that catch ParamError (or a base of it) and call rospy.logfatal:
    [(names of the caught classes, logfatal's arguments as source, the sys.exit code or None)]."""
    import ast
    out = []
    for node in ast.walk(ast.parse(text)):
        if not isinstance(node, ast.ExceptHandler) or node.type is None:
            continue
        caught = {ast.unparse(t) for t in (node.type.elts if isinstance(node.type, ast.Tuple) else [node.type])}
        if not caught & {'ParamError', 'ValueError', 'Exception'}:
            continue
        fatal, code = None, None
        for inner in ast.walk(ast.Module(body=node.body, type_ignores=[])):
            if isinstance(inner, ast.Call) and ast.unparse(inner.func) == 'rospy.logfatal':
                fatal = [ast.unparse(a) for a in inner.args]
            if isinstance(inner, ast.Call) and ast.unparse(inner.func) == 'sys.exit' and inner.args:
                code = ast.unparse(inner.args[0])
        if fatal is not None:
            out.append((caught, fatal, code))
    return out


@pytest.mark.parametrize('node', ALL_NODES)
def test_bad_configuration_stops_every_node_with_status_2_naming_it(node):
    """One error class (ParamError, a ValueError) names the parameter and the rule; every node's handler
    logs it after the node's name and exits with 2."""
    with open(node_path(node)) as f:
        text = f.read()
    handlers = [h for h in fatal_handlers(text) if h[1] and h[2] == '2']
    assert handlers, 'nodes/%s: no handler of ParamError that logs and exits with 2' % node
    name_constants = dict(re.findall(r"^(\w+) = '(\w+)'$", text, re.M))
    for caught, fatal, _ in handlers:
        first = fatal[0]
        named = first.strip('\'"').startswith(node + ':') or (
            first.strip('\'"').startswith('%s:') and name_constants.get(fatal[1]) == node)
        if not named and node in NAMED_BY_THE_READER:
            module, text_of_the_reader = NAMED_BY_THE_READER[node]
            with open(os.path.join(ROOT, 'src', 'person_follower', module)) as f:
                named = text_of_the_reader in f.read()
        assert named, 'nodes/%s: %s logged without the node name (%s)' % (node, sorted(caught), ', '.join(fatal))


def test_the_error_names_the_parameter_and_the_rule():
    with pytest.raises(ParamError) as error:
        read_dataclass(PersonDetectorParams, dict_getter({'tracker': {'alpha': 0.0}}))
    assert str(error.value) == 'parameter ~tracker/alpha = 0.0 must be in (0, 1]'
    assert issubclass(ParamError, ValueError)
