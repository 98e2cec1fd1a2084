"""The ROS nodes and the lockstep runner read config/*.yaml the same way (issue 15, item 1).

Every key of a node's YAML takes exactly one declared route:
  shared     read by the one builder that both the node and evaluation/closed_loop.py call;
  node_only  read by the node alone: ROS wiring (topics, frames, tf, rates, files) that the
             lockstep runner, with no master, has no use for; each listed here with the reason;
  both       read outside the builder, by the node and by closed_loop.py alike.
A key added to a YAML, or to a builder, without a route fails here, as does a route that went
stale (a node_only key the node no longer names, a builder neither path calls). A shared key whose
YAML value the runner replaces with the episode's (the method, the seed, the evaluation's
detector degradations) is declared in OVERRIDDEN, and the runner may replace no other.
"""
import dataclasses
import os

import yaml

from follower_nav.costmap import CostmapParams
from follower_nav.global_planner import GlobalPlannerParams
from follower_nav.local_planner import LocalPlannerParams
from follower_nav.localization import LocalizationParams, read_localizer_params
from follower_nav.navigator import NavigatorParams, read_navigation_params
from follower_nav.node_params import LocalizerNodeParams, MoveBaseNodeParams
from follower_nav.ros_params import documented
from person_follower.control.controller import ControllerConfig
from person_follower.control.node_params import FollowerControllerNodeParams
from person_follower.perception import detector_config, identification_config
from person_follower.perception.detector import ModelFileMissing
from person_follower.prediction.online import (PREDICTORS, online_predictor_from_params,
                                               trajectory_predictor_params)
from package_files import config_path, node_path

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLOSED_LOOP = os.path.join(ROOT, 'src', 'person_follower', 'evaluation', 'closed_loop.py')


def source(path):
    with open(os.path.join(ROOT, path)) as f:
        return f.read()


def yaml_values(name):
    with open(config_path(name)) as f:
        return yaml.safe_load(f) or {}


def yaml_keys(name):
    """The keys of config/<name>.yaml, nested ones as 'group/key' (rosparam's names)."""
    with open(config_path(name)) as f:
        return set(flat_keys(yaml.safe_load(f) or {}))


def flat_keys(mapping, prefix=''):
    for key, value in mapping.items():
        if isinstance(value, dict):
            yield from flat_keys(value, prefix + key + '/')
        else:
            yield prefix + key


def recorded_keys(read):
    """The names a rospy.get_param-like reader asks for (with its defaults answered)."""
    asked = []

    def get(name, default=None):
        asked.append(name.lstrip('~'))
        return default
    read(get)
    return set(asked)


def fields(cls, prefix=''):
    return {prefix + f.name for f in dataclasses.fields(cls)}


def recording(params, asked, prefix=''):
    """A copy of the parameters dataclass ``params`` that adds to ``asked`` the name ('group/key') of
    every field read from it (its groups recorded the same way)."""
    cls = type(params)
    names = fields(cls)

    def read(self, name):
        if name in names:
            asked.add(prefix + name)
        return object.__getattribute__(self, name)
    spy = type('Recording' + cls.__name__, (cls,), {'__getattribute__': read})
    values = {}
    for f in dataclasses.fields(cls):
        value = getattr(params, f.name)
        values[f.name] = recording(value, asked, prefix + f.name + '/') if dataclasses.is_dataclass(value) else value
    return spy(**values)


def attribute_keys(build, params, variants):
    """The keys of a parameters dataclass that ``build(params)`` reads, over variants of its top-level
    values ({field: value} each), groups' keys as 'group/key'; a build that fails (a model file not
    there) counts what it read before."""
    asked = set()
    for variant in variants:
        try:
            build(recording(dataclasses.replace(params, **variant), asked))
        except ModelFileMissing:
            pass
    keys = set(documented(type(params)))
    for group in {key.split('/')[0] for key in keys if '/' in key} & asked:     # a group handed on whole
        asked |= {key for key in keys if key.startswith(group + '/')}
    return asked & keys


DETECTOR_BACKENDS = [{'backend': b} for b in ('ground_truth', 'ssd', 'hog', 'caffe')] + [
    {'backend': 'ssd', 'flow': dataclasses.replace(detector_config.FlowParams(), enabled=False)}]


# node: (its YAML, the shared builder's keys, (the node's call, closed_loop's call) of that builder,
#        node_only {key: why the runner needs none}, both: keys read beside the builder by both)
ROUTES = {
    'person_detector': (
        attribute_keys(detector_config.detection_steps_from_params, detector_config.params_from_config(),
                       DETECTOR_BACKENDS),
        ('detection_steps_from_params(', 'detection_steps_from_params('),
        {'image_topic': 'the runner hands each frame to the detection steps itself: no topics',
         'ground_truth_topic': 'as image_topic: the ground_truth boxes come with their frame',
         'gt_max_age_s': "the runner has each frame's true boxes with it: nothing to match by stamp"},
        set()),
    'target_identifier': (
        set(documented(identification_config.TargetIdentifierParams)),
        ('read_dataclass(TargetIdentifierParams', 'identification_from_config('),
        {'learned_target': 'written by the node on the parameter server for its own restart; a run starts empty'},
        set()),
    'trajectory_predictor': (
        attribute_keys(online_predictor_from_params, trajectory_predictor_params(yaml_values('trajectory_predictor')),
                       [{'model': model} for model in PREDICTORS]),
        ('online_predictor_from_params(', 'online_predictor_from_params('),
        {'base_frame': 'no tf', 'frame_id': 'the frame of its messages', 'tf_timeout_s': 'no tf',
         'depth_topic': 'the runner hands each depth frame to view_from_camera itself: no topics',
         'camera_info_topic': 'as depth_topic: the intrinsics come with the frame',
         'scan_topic': 'the runner hands each scan to scan_view itself, with the pose it steps the controller on',
         'frame_match_tolerance_s': "pairs the identifier's verdict and the depth frame by stamp; the runner "
                                    'has both of one frame together',
         'particles_rate_hz': 'publishing rate of ~particles: nothing to publish',
         'predict_on_loss': 'publishes a prediction unasked when the target is lost; in the runner the '
                            'controller asks'},
        # belief_predict_rate_hz: both keep the belief's prediction by prediction/belief_cache.py's policy
        {'view_band_rows', 'view_column_step', 'belief_predict_rate_hz'}),
    'move_base': (
        recorded_keys(read_navigation_params),
        ('read_navigation_params(', 'build_navigator('),
        {'global_frame': 'the runner works in the map frame', 'robot_base_frame': 'no tf',
         'costmap_publish_frequency_hz': 'nothing to publish', 'transform_tolerance_s': 'no tf',
         'odom_timeout_s': 'odometry comes every tick', 'scan_timeout_s': 'the scan comes every tick',
         'scan_tf_timeout_s': 'no tf',
         'planner_process': 'the runner plans inline: lockstep, nothing to keep in time'},
        set()),
    'localizer': (
        recorded_keys(read_localizer_params),
        ('read_localizer_params(', 'read_localizer_params('),
        {'global_frame_id': 'no tf', 'odom_frame_id': 'no tf', 'base_frame_id': 'no tf', 'tf_timeout_s': 'no tf',
         'tf_broadcast': 'no tf', 'startup_backdate_s': 'stamps of map -> odom in tf; the runner has no tf',
         'initial_pose_x': "the runner starts at the scenario's start (launch args)",
         'initial_pose_y': 'as initial_pose_x', 'initial_pose_a': 'as initial_pose_x',
         'seed': "the runner's filter is seeded from the episode's seed",
         'save_pose_period_s': 'no parameter server to save the pose to', 'saved_odom_pose': 'as save_pose_period_s'},
        set()),
    'follower_controller': (
        fields(ControllerConfig),
        ('read_config(ControllerConfig', 'read_config(ControllerConfig'),
        dict.fromkeys(fields(FollowerControllerNodeParams) - {'rate_hz'},
                      'topics, frames, tf, services and the mux: ROS wiring'),
        set()),
}
ROUTES['follower_controller'][2]['rate_hz'] = 'the runner controls on every camera frame (control_every_frames)'
# Besides the shared builder, both paths read the parameters the same way (the dataclass from the
# parameter server, the same dataclass from the YAML).
READERS = {'person_detector': ('read_dataclass(PersonDetectorParams', 'params_from_config('),
           'trajectory_predictor': ('trajectory_predictor_params(', 'trajectory_predictor_params(')}
# Shared keys whose YAML value the runner replaces with the episode's: {key: the option it comes from}.
OVERRIDDEN = {
    'person_detector': {'backend': 'detector', 'gt_miss_rate': 'detector_miss_rate',
                        'gt_jitter_px': 'detector_jitter_px', 'gt_false_positive_rate': 'detector_false_positive_rate',
                        'seed': 'seed'},
    'follower_controller': {'strategy': 'strategy', 'random_seed': 'seed'},
    'trajectory_predictor': {'model': 'model'},
}
# Nodes whose node-only keys are fields of the shared dataclass, read as its attributes (p.image_topic).
READ_AS_ATTRIBUTES = {'person_detector', 'trajectory_predictor'}
# Node-only keys a node reads as one dataclass of its own rather than by name.
NODE_DATACLASSES = {'follower_controller': FollowerControllerNodeParams, 'move_base': MoveBaseNodeParams,
                    'localizer': LocalizerNodeParams}


def test_every_key_has_one_route():
    for node, (shared, _, node_only, both) in ROUTES.items():
        keys = yaml_keys(node)
        routed = shared | set(node_only) | both
        assert not keys - routed, '%s.yaml keys read by no path or by one only: %s' % (node, sorted(keys - routed))
        assert not routed - keys, '%s: read but not in its YAML (a default only code sees): %s' \
            % (node, sorted(routed - keys))
        assert not shared & set(node_only) and not shared & both and not both & set(node_only), node


def test_both_paths_call_the_shared_builder():
    closed_loop = source(CLOSED_LOOP)
    for node, (_, calls, _, _) in ROUTES.items():
        for node_call, runner_call in (calls,) + ((READERS[node],) if node in READERS else ()):
            assert node_call in source(node_path(node)), 'nodes/%s does not call %s' % (node, node_call)
            assert runner_call in closed_loop, 'closed_loop.py does not call %s (%s)' % (runner_call, node)


def test_the_detection_builder_reads_every_key_but_the_ros_wiring():
    read = ROUTES['person_detector'][0]
    assert {'flow/rate_hz', 'flow/max_carry_s', 'tracker/max_unseen_s', 'gt_min_visible_fraction',
            'ssd_model', 'hog_win_stride_px', 'caffe_model'} <= read
    assert not read & {'image_topic', 'ground_truth_topic', 'gt_max_age_s'}


def episode_options():
    """PipelineOptions with every option the runner lays over the YAML away from its default."""
    from person_follower.evaluation.closed_loop import PipelineOptions
    return PipelineOptions(strategy='belief', model='belief', detector='ground_truth', detector_miss_rate=0.25,
                           detector_jitter_px=3.5, detector_false_positive_rate=0.125, seed=12345)


def replaced_fields(configured, used, prefix=''):
    """The fields (as 'group/key') whose value differs between two instances of a dataclass."""
    out = set()
    for f in dataclasses.fields(configured):
        a, b = getattr(configured, f.name), getattr(used, f.name)
        if dataclasses.is_dataclass(a):
            out |= replaced_fields(a, b, prefix + f.name + '/')
        elif a != b:
            out.add(prefix + f.name)
    return out


def test_the_runner_replaces_only_the_declared_keys_with_the_episode_s():
    from person_follower.evaluation.closed_loop import StackConfig, episode_detector_params
    from person_follower.prediction.online import trajectory_predictor_params
    from follower_nav.ros_params import read_config
    options = episode_options()
    config = StackConfig(options)
    # The simulated world configures the ground_truth backend (config/sim_world.yaml): from another one
    # configured, every declared key's replacement shows.
    configured = dataclasses.replace(config.detector, backend='hog')
    assert config.detector.backend == 'ground_truth'
    detector = episode_detector_params(options, configured)
    assert replaced_fields(configured, detector) == set(OVERRIDDEN['person_detector'])
    for key, option in OVERRIDDEN['person_detector'].items():
        assert getattr(detector, key) == getattr(options, option), key
    assert replaced_fields(config.detector, episode_detector_params(
        type(options)(detector='ssd'), config.detector)) <= {'backend'}   # the SSD as configured
    with open(config_path('follower_controller')) as f:
        controller = read_config(ControllerConfig, merge_sim_world('follower_controller', yaml.safe_load(f)),
                                 required=True)
    assert replaced_fields(controller, config.controller) == set(OVERRIDDEN['follower_controller'])
    with open(config_path('trajectory_predictor')) as f:
        predictor = trajectory_predictor_params(merge_sim_world('trajectory_predictor', yaml.safe_load(f)))
    assert replaced_fields(predictor, config.predictor) == set(OVERRIDDEN['trajectory_predictor'])
    for node, keys in OVERRIDDEN.items():
        assert set(keys) <= ROUTES[node][0], '%s: an overridden key must be a shared one' % node


def merge_sim_world(node, values):
    """A node's YAML with config/sim_world.yaml's layer for it, as sim.launch and the runner load it."""
    from person_follower.evaluation.closed_loop import merge_overlay
    with open(config_path('sim_world')) as f:
        return merge_overlay(values, (yaml.safe_load(f) or {}).get(node))


def test_node_only_and_both_keys_are_read_where_declared():
    closed_loop = source(CLOSED_LOOP)
    for node, (_, _, node_only, both) in ROUTES.items():
        text = source(node_path(node))
        by_dataclass = set()
        if node in NODE_DATACLASSES:
            cls = NODE_DATACLASSES[node]
            assert 'read_config(%s' % cls.__name__ in text or 'read_dataclass(%s' % cls.__name__ in text, \
                'nodes/%s does not read %s' % (node, cls.__name__)
            assert cls.__name__ not in closed_loop, '%s is read by closed_loop.py: not node-only' % cls.__name__
            by_dataclass = fields(cls)
            assert by_dataclass == set(node_only), '%s: %s is not its node-only keys' % (node, cls.__name__)
        attribute = '.%s' if node in READ_AS_ATTRIBUTES else "'%s'"
        for key in (set(node_only) | both) - by_dataclass:
            assert "'~%s'" % key in text or "'%s'" % key in text or attribute % key in text, \
                'nodes/%s does not read %s' % (node, key)
        for key in both:
            assert "'%s'" % key in closed_loop or "'~%s'" % key in closed_loop or attribute % key in closed_loop, \
                'closed_loop.py does not read %s/%s' % (node, key)
        for key in node_only:
            assert "'%s'" % key not in closed_loop and "'~%s'" % key not in closed_loop \
                and attribute % key not in closed_loop, \
                '%s/%s is read by closed_loop.py: not node-only' % (node, key)


def test_the_localizer_reader_reads_the_filter_its_stamps_and_its_start():
    assert recorded_keys(read_localizer_params) == fields(LocalizationParams) | {
        'transform_tolerance', 'initial_cov_xx', 'initial_cov_yy', 'initial_cov_aa'}


def test_the_navigation_builder_reads_its_dataclasses():
    expected = (fields(CostmapParams, 'costmap/') | fields(GlobalPlannerParams, 'global_planner/')
                | fields(LocalPlannerParams, 'local_planner/') | fields(NavigatorParams))
    assert recorded_keys(read_navigation_params) == expected


def test_overlays_only_replace_keys_the_nodes_read():
    for overlay in ('sim_world', 'robot_natural'):
        with open(config_path(overlay)) as f:
            layers = yaml.safe_load(f)
        for node, values in layers.items():
            if node == 'simulator':
                continue            # the simulator's own keys (robot_*), read by profile_base and nodes/simulator
            keys = set(flat_keys(values))
            unknown = sorted(keys - yaml_keys(node))
            assert not unknown, '%s.yaml sets keys %s.yaml has not: %s' % (overlay, node, unknown)


def test_the_runner_lays_sim_world_over_the_defaults_even_from_an_older_config_folder(tmp_path):
    import shutil
    from person_follower.evaluation.closed_loop import PipelineOptions, StackConfig
    with open(os.path.join(ROOT, 'config', 'target_identifier.yaml')) as f:
        assert yaml.safe_load(f)['surface_to_axis_m'] != 0.2           # real people: the overlay makes it 0.2
    assert StackConfig(PipelineOptions()).identifier['surface_to_axis_m'] == 0.2
    for name in os.listdir(os.path.join(ROOT, 'config')):
        if name != 'sim_world.yaml':
            shutil.copy(os.path.join(ROOT, 'config', name), str(tmp_path))
    assert StackConfig(PipelineOptions(config_dir=str(tmp_path))).identifier['surface_to_axis_m'] == 0.2
    (tmp_path / 'sim_world.yaml').write_text('target_identifier:\n  surface_to_axis_m: 0.1\n')
    assert StackConfig(PipelineOptions(config_dir=str(tmp_path))).identifier['surface_to_axis_m'] == 0.1
