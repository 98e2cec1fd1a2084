"""No launch file gives a node a value its config YAML already holds (issue 15, item 1).

A node's parameters have one source: its package's config/<node>.yaml, with the simulated world's
overlay (config/sim_world.yaml) and a robot profile laid over it, the same files the lockstep runner
reads (evaluation/closed_loop.py StackConfig). A launch file that sets such a key again is a second
source that drifts: sim.launch passed surface_to_axis_m 0.2 through perception.launch's arg default
0.15 while the YAML said 0.15 and the world 0.2, and every test including perception.launch after
sim.launch passed 0.2 once more. So an arg that reaches a YAML key defaults to '' and sets the key
only when given (`<param if="$(eval arg('x') != '')" .../>`): the YAML's value stays the one default.

Every launch file (launch/, follower_nav's launch/) and every rostest file (test/ros*/) is loaded
with its defaults by roslaunch, recording each key a `<param>` tag (or inline `<rosparam>`) sets and
each key a YAML file loads. A key set by a tag that a loaded YAML defines must be
  - one the YAML leaves to the launch file (its value ''), or
  - ROS wiring that depends on which nodes a launch file starts (WIRING, by the file of the tag), or
  - a launch file's own run choice (LAUNCH_CHOICES, by the launch file loaded), or
  - in a test file: a value other than the YAMLs' (the test's own set-up), a test's pin of a value it
    depends on (PINNED), or an override of a launch file's run choice.
Every entry of those tables must still be used, so that none outlives its reason.
"""
import contextlib
import glob
import os

import pytest
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LAUNCH_FILES = sorted(glob.glob(os.path.join(ROOT, 'launch', '*.launch'))
                      + glob.glob(os.path.join(ROOT, 'src', 'follower_nav', 'launch', '*.launch')))
TEST_FILES = sorted(glob.glob(os.path.join(ROOT, 'test', 'ros*', '*.test'))
                    + glob.glob(os.path.join(ROOT, 'test', 'ros', '*.launch'))
                    + glob.glob(os.path.join(ROOT, 'src', 'follower_nav', 'test', 'ros', '*.test')))
DEFAULT_ARGS = {'replay.launch': ['bag:=/tmp/run.bag']}
needs_workspace = pytest.mark.skipif('.ws' not in os.environ.get('ROS_PACKAGE_PATH', ''),
                                     reason='needs the sourced workspace (make unit / make test source it)')

# (file holding the tag, key): why the launch file, not a YAML, decides it.
WIRING = {
    ('control_core.launch', '/follower_controller/cmd_vel_topic'):
        "with the mux (mux:=true) the controller commands the mux's follower input, not the base",
}
# (launch file loaded, key): that launch file's own choice for its run, and why.
LAUNCH_CHOICES = {
    ('demo.launch', '/person_detector/backend'): 'make demo runs the real SSD on the rendered people',
    ('demo.launch', '/follower_controller/strategy'): "the paper's experiment: its recovery",
    ('demo.launch', '/trajectory_predictor/model'): "the paper's experiment: its linear regression",
    ('demo.launch', '/episode_recorder/strategy'): 'labels the report with the strategy the demo runs (same arg)',
    ('demo.launch', '/episode_recorder/model'): 'labels the report with the model the demo runs (same arg)',
    ('demo.launch', '/episode_recorder/detector'): 'labels the report with the detector the demo runs (same arg)',
    ('demo.launch', '/episode_recorder/output_dir'):
        "an absolute path in the package ($(find)); the node runs in ~/.ros",
    ('follow.launch', '/target_identifier/learn_colour_at_start'):
        "on a robot the target's colours are learned at INIT (hsv model); the simulator's are configured",
    ('vision.launch', '/target_identifier/learn_colour_at_start'): 'as follow.launch: the vision half of a robot',
}
# (test file, key): a value equal to the YAML's that the test depends on, pinned against a change of the default.
PINNED = {
    ('perception_bad_input.test', '/target_identifier/identity_model'):
        "the test's INIT steps are the appearance model's",
    ('perception_bad_input.test', '/detector_without_model/backend'): 'the test is an SSD without its model file',
    ('nav_rviz_goal.test', '/localizer/initial_pose_x'): "the localizer starts at the scenario's robot start",
    ('fault_kills.test', '/localizer/initial_pose_a'):
        "the fault loop's robot start, x, y and yaw given together (test/ros/fault_stack.launch)",
}


def flat(mapping, prefix):
    from rosgraph.names import ns_join
    for key, value in (mapping or {}).items():
        name = ns_join(prefix, key)
        if isinstance(value, dict):
            yield from flat(value, name)
        else:
            yield name, value


@contextlib.contextmanager
def recording():
    """roslaunch with its <param> tags and <rosparam> loads recorded: {'set': [(key, value, tag's file)],
    'yaml': [(key, value, YAML file)]} in load order."""
    import roslaunch.loader
    import roslaunch.xmlloader
    from rosgraph.names import ns_join
    records = {'set': [], 'yaml': []}
    param_tag, load_rosparam = roslaunch.xmlloader.XmlLoader._param_tag, roslaunch.loader.Loader.load_rosparam

    def recorded_param_tag(self, tag, context, ros_config, force_local=False, verbose=True):
        param = param_tag(self, tag, context, ros_config, force_local, verbose)
        if param is not None:           # the tag's if/unless let it through
            records['set'].append((ns_join(context.ns, param.key), param.value, context.filename))
        return param

    def recorded_load_rosparam(self, context, ros_config, cmd, param, file_, text, verbose=True, subst_function=None):
        load_rosparam(self, context, ros_config, cmd, param, file_, text, verbose, subst_function)
        if cmd != 'load':
            return
        if file_:
            with open(file_) as f:
                text = f.read()
        data = yaml.safe_load(subst_function(text) if subst_function else text)
        where = ns_join(context.ns, param) if param else context.ns
        pairs = flat(data, where) if isinstance(data, dict) else [(where, data)]
        records['yaml' if file_ else 'set'].extend((key, value, file_ or context.filename) for key, value in pairs)

    roslaunch.xmlloader.XmlLoader._param_tag = recorded_param_tag
    roslaunch.loader.Loader.load_rosparam = recorded_load_rosparam
    try:
        yield records
    finally:
        roslaunch.xmlloader.XmlLoader._param_tag = param_tag
        roslaunch.loader.Loader.load_rosparam = load_rosparam


def load(path, args=()):
    import roslaunch.config
    args = list(args) or DEFAULT_ARGS.get(os.path.basename(path), [])
    with recording() as records:
        config = roslaunch.config.load_config_default([(path, args) if args else path], None, verbose=False)
    return config, records


def findings(path):
    """What a launch or test file, loaded with its defaults, sets that a loaded YAML defines and no rule
    allows; and the table entries it used."""
    _, records = load(path)
    name = os.path.basename(path)
    is_test = path in TEST_FILES
    choice_keys = {key for _, key in LAUNCH_CHOICES}
    yaml_values = {}
    for key, value, _ in records['yaml']:
        yaml_values.setdefault(key, []).append(value)
    bad, used = [], set()
    for key, value, tag_file in records['set']:
        if key not in yaml_values or all(v == '' for v in yaml_values[key]):
            continue
        tag = os.path.basename(tag_file)
        if (tag, key) in WIRING:
            used.add(('wiring', tag, key))
        elif (name, key) in LAUNCH_CHOICES:
            used.add(('choice', name, key))
        elif is_test and (name, key) in PINNED:
            used.add(('pinned', name, key))
        elif is_test and (value != yaml_values[key][-1] or key in choice_keys):
            pass
        else:
            bad.append('%s: %s = %r set in %s; the YAMLs give %r' % (name, key, value, tag, yaml_values[key]))
    return bad, used


@needs_workspace
def test_no_launch_or_test_file_repeats_a_config_value():
    bad, used = [], set()
    for path in LAUNCH_FILES + TEST_FILES:
        found, entries = findings(path)
        bad += found
        used |= entries
    assert not bad, 'launch files setting what config/*.yaml holds (an arg for it defaults to \'\'):\n' + '\n'.join(bad)
    stale = ({('wiring',) + k for k in WIRING} | {('choice',) + k for k in LAUNCH_CHOICES}
             | {('pinned',) + k for k in PINNED}) - used
    assert not stale, 'entries no launch file needs any more: %s' % sorted(stale)


@needs_workspace
def test_the_named_case_surface_to_axis_is_in_no_launch_or_test_file():
    for path in LAUNCH_FILES + TEST_FILES + glob.glob(os.path.join(ROOT, 'test', 'ros', '*.py')):
        with open(path) as f:
            assert 'surface_to_axis_m' not in f.read(), path


def params(config):
    return {key: p.value for key, p in config.params.items()}


@needs_workspace
def test_sim_launch_gives_the_stack_the_runner_s_values_and_args_win_over_them():
    from person_follower.evaluation.closed_loop import PipelineOptions, StackConfig
    from person_follower.perception.detector_config import params_from_config
    sim = params(load(os.path.join(ROOT, 'launch', 'sim.launch'))[0])
    with open(os.path.join(ROOT, 'config', 'sim_world.yaml')) as f:
        world = yaml.safe_load(f)
    for key, value in flat(world, '/'):
        assert sim[key] == value, key                              # the world's overlay reaches the nodes
    runner = StackConfig(PipelineOptions())
    assert sim['/target_identifier/surface_to_axis_m'] == runner.identifier['surface_to_axis_m'] == 0.2
    defaults = PipelineOptions()        # the runner's episode options default to the world's detector
    assert defaults.detector == sim['/person_detector/backend']
    assert defaults.detector_jitter_px == sim['/person_detector/gt_jitter_px']
    assert defaults.detector_miss_rate == sim['/person_detector/gt_miss_rate'] == params_from_config().gt_miss_rate
    given = params(load(os.path.join(ROOT, 'launch', 'sim.launch'),
                        ['detector:=ssd', 'gt_jitter_px:=0.5', 'strategy:=belief', 'model:=belief', 'seed:=7',
                         'start_x:=1.5', 'localizer:=true', 'patience:=natural'])[0])
    assert given['/person_detector/backend'] == 'ssd' and given['/person_detector/gt_jitter_px'] == 0.5
    assert given['/follower_controller/strategy'] == 'belief' and given['/trajectory_predictor/model'] == 'belief'
    assert given['/simulator/seed'] == 7 and given['/localizer/initial_pose_x'] == 1.5
    assert given['/simulator/publish_map_to_odom'] is False and given['/simulator/patience'] == 'natural'
    assert given['/target_identifier/surface_to_axis_m'] == 0.2


@needs_workspace
def test_perception_launch_alone_is_the_yaml_s_and_a_real_robot_s():
    alone = params(load(os.path.join(ROOT, 'launch', 'perception.launch'))[0])
    with open(os.path.join(ROOT, 'config', 'target_identifier.yaml')) as f:
        identifier = yaml.safe_load(f)
    with open(os.path.join(ROOT, 'config', 'person_detector.yaml')) as f:
        detector = yaml.safe_load(f)
    assert alone['/target_identifier/surface_to_axis_m'] == identifier['surface_to_axis_m'] == 0.15
    assert alone['/person_detector/backend'] == detector['backend'] == 'ssd'
    follow = params(load(os.path.join(ROOT, 'launch', 'follow.launch'))[0])
    assert follow['/target_identifier/surface_to_axis_m'] == 0.15 and follow['/person_detector/backend'] == 'ssd'
