"""The trajectory predictor's parameters on the one mechanism (follower_nav.ros_params): the
ranges config/trajectory_predictor.yaml documents are the ones enforced, in the node and in
the lockstep runner alike, and a bad value stops start-up with a message naming it."""
import dataclasses
import os
import shutil
import sys

import pytest
import yaml

from follower_nav.ros_params import ParamError, defaults, documented
from person_follower.evaluation.closed_loop import PipelineOptions, StackConfig
from person_follower.prediction.belief import BeliefParams
from person_follower.prediction.online import (TrajectoryPredictorParams, online_predictor_from_params,
                                               trajectory_predictor_params)

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
YAML = os.path.join(ROOT, 'config', 'trajectory_predictor.yaml')
sys.path.insert(0, os.path.join(ROOT, 'tools'))
import check_config_docs  # noqa: E402
from package_files import load_node_module  # noqa: E402

GROUPS = ('map_aware', 'belief')      # their header lines carry a comment too; they hold no value


def config(**changes):
    """config/trajectory_predictor.yaml with changes; 'belief__x' changes belief/x."""
    with open(YAML) as f:
        values = yaml.safe_load(f)
    for key, value in changes.items():
        if '__' in key:
            group, name = key.split('__')
            values[group] = dict(values[group], **{name: value})
        else:
            values[key] = value
    return values


def normalised(range_text):
    text = range_text.strip()
    if text.startswith('{') and text.endswith('}'):
        return frozenset(option.strip() for option in text[1:-1].split(','))
    return text


def test_the_yaml_documents_exactly_the_rules_read():
    entries, problems = check_config_docs.parse(YAML)
    assert not problems
    in_yaml = {key: (unit.strip(), normalised(rng)) for key, _value, unit, rng, _meaning in entries
               if key not in GROUPS}
    declared = {key: (unit, normalised(rng)) for key, (unit, rng) in documented(TrajectoryPredictorParams).items()}
    assert in_yaml == declared
    assert documented(TrajectoryPredictorParams)['belief/num_particles'] == ('-', '[100, 20000]')


def test_the_yaml_defaults_load_and_are_the_dataclass_defaults():
    assert trajectory_predictor_params(config()) == TrajectoryPredictorParams()
    flat = {}
    for key, value in config().items():
        if key in GROUPS:
            flat.update({key + '/' + k: v for k, v in value.items()})
        else:
            flat[key] = value
    assert flat == defaults(TrajectoryPredictorParams)
    params = trajectory_predictor_params(config())
    assert params.model == 'cv_map' and params.history_size == 50 and params.belief.num_particles == 2000
    assert params.map_aware.max_hypotheses == 4 and isinstance(params.map_aware.wall_cost_gain, float)


def test_an_out_of_range_num_particles_is_refused_naming_the_node_the_parameter_and_the_rule():
    for bad in (99, 20001, 50):
        with pytest.raises(ParamError, match=r'^trajectory_predictor: parameter ~belief/num_particles = %d '
                                             r'must be in \[100, 20000\]' % bad):
            trajectory_predictor_params(config(belief__num_particles=bad))
    for edge in (100, 20000):              # the range is closed: both ends are accepted
        assert trajectory_predictor_params(config(belief__num_particles=edge)).belief.num_particles == edge
    with pytest.raises(ParamError, match=r'~belief/num_particles = 2000.5 must be of type int'):
        trajectory_predictor_params(config(belief__num_particles=2000.5))


@pytest.mark.parametrize('change, message', [
    (dict(history_size=1001), r'~history_size = 1001 must be in \[3, 1000\]'),
    (dict(min_sample_interval_s=1.5), r'~min_sample_interval_s = 1.5 must be in \[0, 1\]'),
    (dict(frame_match_tolerance_s=0.2), r'~frame_match_tolerance_s = 0.2 must be in \[0, 0.1\]'),
    (dict(view_column_step=0), r'~view_column_step = 0 must be in \[1, 64\]'),
    (dict(num_predicted=0), r'~num_predicted = 0 must be in \[1, 10000\]'),
    (dict(hold_index=100), r'~hold_index = 100 must be < ~num_predicted = 100'),
    (dict(model='kalman'), r"~model = 'kalman' must be one of \{lr, "),
    (dict(axis_constraint='yes'), r"~axis_constraint = 'yes' must be of type bool"),
    (dict(map_aware__graph_resolution_m=0.04), r'~map_aware/graph_resolution_m = 0.04 must be in \[0.05, 0.5\]'),
    (dict(belief__detection_probability=1.5), r'~belief/detection_probability = 1.5 must be in \[0, 1\]'),
    (dict(belief__wall_comfort_m=0.1), r'~belief/\*: .*wall_comfort_m = 0.1: must be > body_clearance_m'),
    (dict(horizon_s=3.0), r'unknown parameter\(s\): ~horizon_s'),
    (dict(belief__particles=10), r'unknown parameter\(s\): ~belief/particles'),
])
def test_a_bad_value_is_refused_naming_it(change, message):
    with pytest.raises(ParamError, match=r'^trajectory_predictor: .*' + message):
        trajectory_predictor_params(config(**change))


def test_a_missing_key_is_refused():
    values = config()
    del values['max_gap_s']
    with pytest.raises(ParamError, match='parameter ~max_gap_s is missing'):
        trajectory_predictor_params(values)
    del values['belief']['seed']
    values['max_gap_s'] = 3.0
    with pytest.raises(ParamError, match='parameter ~belief/seed is missing'):
        trajectory_predictor_params(values)


def test_the_model_argument_overrides_the_yaml_and_is_checked():
    assert trajectory_predictor_params(config(), model='belief').model == 'belief'
    with pytest.raises(ParamError, match="~model = 'kalman' must be one of"):
        trajectory_predictor_params(config(), model='kalman')
    online = online_predictor_from_params(trajectory_predictor_params(config(), model='belief'))
    assert online.predictor.params == BeliefParams()
    assert online.history.capacity == 50 and online.lost_timeout_s == 1.0


def test_belief_params_from_a_dict_follow_the_same_rules():
    assert BeliefParams.from_dict({'num_particles': 100}).num_particles == 100
    with pytest.raises(ParamError, match=r'~belief/num_particles = 10 must be in \[100, 20000\]'):
        BeliefParams.from_dict({'num_particles': 10})
    assert BeliefParams(num_particles=10).num_particles == 10     # built in code (a unit test's few particles)


def test_the_lockstep_runner_reads_the_same_parameters_as_the_node(tmp_path):
    stack = StackConfig(PipelineOptions(model='map_aware'))
    assert stack.predictor == dataclasses.replace(trajectory_predictor_params(config()), model='map_aware')
    # A config folder whose trajectory_predictor.yaml breaks a range stops the runner as it stops the node.
    folder = tmp_path / 'config'
    shutil.copytree(os.path.join(ROOT, 'config'), str(folder))
    with open(str(folder / 'trajectory_predictor.yaml'), 'w') as f:
        yaml.safe_dump(config(belief__num_particles=50), f)
    with pytest.raises(ParamError, match=r'^trajectory_predictor: parameter ~belief/num_particles = 50 must be in'):
        StackConfig(PipelineOptions(config_dir=str(folder)))


def load_node():
    pytest.importorskip('rospy')
    pytest.importorskip('person_follower.msg')
    return load_node_module('trajectory_predictor')


def test_the_node_refuses_to_start_on_an_out_of_range_value(monkeypatch):
    node = load_node()
    fatal, built = [], []
    monkeypatch.setattr(node.rospy, 'init_node', lambda name, **kw: None)
    monkeypatch.setattr(node.rospy, 'get_param', lambda name, default=None: config(belief__num_particles=50))
    monkeypatch.setattr(node.rospy, 'logfatal', lambda fmt, *args: fatal.append(fmt % args))
    monkeypatch.setattr(node, 'TrajectoryPredictorNode', lambda params: built.append(params))
    with pytest.raises(SystemExit) as exit_info:
        node.main()
    assert exit_info.value.code == 2 and not built
    assert fatal == ['trajectory_predictor: parameter ~belief/num_particles = 50 must be in [100, 20000] '
                     '(see config/trajectory_predictor.yaml)']
    # With the YAML as it is, the node is built from exactly what the lockstep runner reads.
    monkeypatch.setattr(node.rospy, 'get_param', lambda name, default=None: config())
    monkeypatch.setattr(node.rospy, 'spin', lambda: None)
    node.main()
    assert built == [trajectory_predictor_params(config())] and len(fatal) == 1
