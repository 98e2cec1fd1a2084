"""The ROS nodes and the lockstep runner read config/*.yaml the same way (issue 15, item 1).

Every key of a node's YAML takes exactly one declared route:
  shared     read by the one builder that both the node and evaluation/closed_loop.py call;
  node_only  read by the node alone: ROS wiring (topics, frames, tf, rates, files) that the
             lockstep runner, with no master, has no use for; each listed here with the reason;
  both       read outside the builder, by the node and by closed_loop.py alike.
A key added to a YAML, or to a builder, without a route fails here, as does a route that went
stale (a node_only key the node no longer names, a builder neither path calls).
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
from person_follower.prediction.online import TrajectoryPredictorParams
from package_files import config_path, node_path

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLOSED_LOOP = os.path.join(ROOT, 'src', 'person_follower', 'evaluation', 'closed_loop.py')


def source(path):
    with open(os.path.join(ROOT, path)) as f:
        return f.read()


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


# node: (its YAML, the shared builder's keys, (the node's call, closed_loop's call) of that builder,
#        node_only {key: why the runner needs none}, both: keys read beside the builder by both)
ROUTES = {
    'person_detector': (
        set(documented(detector_config.PersonDetectorParams)),
        ('read_dataclass(PersonDetectorParams', 'params_from_config('), {}, set()),
    'target_identifier': (
        set(documented(identification_config.TargetIdentifierParams)),
        ('read_dataclass(TargetIdentifierParams', 'identification_from_config('),
        {'learned_target': 'written by the node on the parameter server for its own restart; a run starts empty'},
        set()),
    'trajectory_predictor': (
        set(documented(TrajectoryPredictorParams)),
        ('trajectory_predictor_params(', 'trajectory_predictor_params('), {}, set()),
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
    for node, (_, (node_call, runner_call), _, _) in ROUTES.items():
        assert node_call in source(node_path(node)), 'nodes/%s does not call %s' % (node, node_call)
        assert runner_call in closed_loop, 'closed_loop.py does not call %s (%s)' % (runner_call, node)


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
        for key in (set(node_only) | both) - by_dataclass:
            assert "'~%s'" % key in text or "'%s'" % key in text, 'nodes/%s does not read %s' % (node, key)
        for key in both:
            assert "'%s'" % key in closed_loop or "'~%s'" % key in closed_loop, \
                'closed_loop.py does not read %s/%s' % (node, key)
        for key in node_only:
            assert "'%s'" % key not in closed_loop and "'~%s'" % key not in closed_loop, \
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
