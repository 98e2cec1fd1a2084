"""Every launch file (person_follower's launch/ and follower_nav's) parses with roslaunch and starts
the nodes (and machines) it should, each from its package."""
import glob
import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LAUNCH_DIRS = (os.path.join(ROOT, 'launch'), os.path.join(ROOT, 'src', 'follower_nav', 'launch'))
NAV_NODES = {'map_server', 'localizer', 'move_base', 'cmd_vel_mux'}      # follower_nav's nodes
needs_workspace = pytest.mark.skipif('.ws' not in os.environ.get('ROS_PACKAGE_PATH', ''),
                                     reason='needs the sourced workspace (make unit / make test source it)')

STACK = {'/person_detector', '/target_identifier', '/trajectory_predictor', '/map_server', '/move_base',
         '/follower_controller', '/cmd_vel_mux', '/diagnostic_aggregator'}
EXPECTED = {
    'follow': STACK | {'/localizer'},
    'sim': STACK | {'/simulator', '/robot_state_publisher'},
    'demo': STACK | {'/simulator', '/episode_recorder', '/robot_state_publisher', '/camera_throttle', '/recorder'},
    'replay': {'/player', '/rviz'},
    'vision': {'/person_detector', '/target_identifier'},
    'control': {'/trajectory_predictor', '/map_server', '/localizer', '/move_base', '/follower_controller',
                '/cmd_vel_mux', '/diagnostic_aggregator'},
    'nav': {'/map_server', '/localizer', '/move_base'},
    'perception': {'/person_detector', '/target_identifier'},
    'prediction': {'/trajectory_predictor'},
    'control_core': {'/follower_controller', '/cmd_vel_mux'},
    'diagnostics': {'/diagnostic_aggregator'},
}


DEFAULT_ARGS = {'replay': ['bag:=/tmp/run.bag']}


def load(name, args=(), assign_machines=True):
    import roslaunch.config
    args = list(args) or DEFAULT_ARGS.get(name, [])
    path = next(p for p in (os.path.join(d, name + '.launch') for d in LAUNCH_DIRS) if os.path.isfile(p))
    entry = (path, list(args)) if args else path
    return roslaunch.config.load_config_default([entry], None, verbose=False, assign_machines=assign_machines)


@needs_workspace
def test_every_launch_file_is_covered():
    paths = [p for d in LAUNCH_DIRS for p in glob.glob(os.path.join(d, '*.launch'))]
    names = [os.path.splitext(os.path.basename(p))[0] for p in paths]
    assert sorted(names) == sorted(EXPECTED)
    assert [os.path.basename(p) for p in glob.glob(os.path.join(LAUNCH_DIRS[1], '*.launch'))] == ['nav.launch']


@needs_workspace
@pytest.mark.parametrize('name', sorted(EXPECTED))
def test_launch_file_starts_its_nodes(name):
    config = load(name)
    nodes = {'/' + (n.namespace.strip('/') + '/' if n.namespace.strip('/') else '') + n.name for n in config.nodes}
    assert nodes == EXPECTED[name]
    for node in config.nodes:           # follower_nav's nodes from follower_nav, the others not
        if node.type in NAV_NODES:
            assert node.package == 'follower_nav', (node.name, node.package)
        else:
            assert node.package != 'follower_nav', (node.name, node.package)


@needs_workspace
def test_two_machine_split_assigns_machines():
    # Host names that need not resolve here: the machines are checked, not connected to.
    vision = load('vision', ['vision_host:=workstation.local'], assign_machines=False)
    control = load('control', ['robot_host:=robot.local'], assign_machines=False)
    assert {n.machine_name for n in vision.nodes} == {'vision'}
    assert vision.machines['vision'].address == 'workstation.local'
    assert {n.machine_name for n in control.nodes} == {'robot'}
    assert control.machines['robot'].address == 'robot.local'


@needs_workspace
def test_robot_topics_are_remapped_for_follower_nav():
    config = load('follow', ['scan_topic:=/base_scan', 'odom_topic:=/wheel_odom', 'cmd_vel_topic:=/base/cmd'])
    move_base = next(n for n in config.nodes if n.name == 'move_base')
    remaps = dict(move_base.remap_args)
    assert {k: remaps.get(k) for k in ('scan', 'odom', 'cmd_vel')} == {
        'scan': '/base_scan', 'odom': '/wheel_odom', 'cmd_vel': '/cmd_vel_mux/navigation'}
    # One publisher of the base's command: the velocity mux; the controller and move_base feed it.
    assert config.params['/cmd_vel_mux/output_topic'].value == '/base/cmd'
    assert config.params['/follower_controller/cmd_vel_topic'].value == '/cmd_vel_mux/follower'
    assert config.params['/cmd_vel_mux/inputs/navigation/topic'].value == '/cmd_vel_mux/navigation'
    assert config.params['/cmd_vel_mux/inputs/follower/topic'].value == '/cmd_vel_mux/follower'


@needs_workspace
@pytest.mark.parametrize('name', ['follow', 'sim', 'control'])
def test_only_the_mux_publishes_the_base_command(name):
    config = load(name)
    move_base = next(n for n in config.nodes if n.name == 'move_base')
    assert dict(move_base.remap_args).get('cmd_vel') == '/cmd_vel_mux/navigation'
    assert config.params['/cmd_vel_mux/output_topic'].value == '/cmd_vel'
    assert config.params['/follower_controller/base_owner_topic'].value == '/cmd_vel_mux/active'


@needs_workspace
def test_sim_loads_the_simulated_robot_and_follow_takes_the_users_urdf(tmp_path):
    sim = load('sim')
    assert sim.params['/robot_description'].value == open(os.path.join(ROOT, 'urdf', 'sim_robot.urdf')).read()
    follow = load('follow')
    assert '/robot_description' not in follow.params
    assert '/robot_state_publisher' not in {'/' + n.name for n in follow.nodes}
    urdf = tmp_path / 'my_robot.urdf'
    urdf.write_text('<robot name="mine"><link name="base_link"/></robot>')
    follow = load('follow', ['robot_description:=%s' % urdf])
    assert follow.params['/robot_description'].value == urdf.read_text()
    assert '/robot_state_publisher' in {'/' + n.name for n in follow.nodes}


@needs_workspace
def test_demo_records_the_run_and_replay_plays_it_on_its_clock():
    demo = load('demo', ['output_dir:=/tmp/out'])
    recorder = next(n for n in demo.nodes if n.name == 'recorder')
    topics = recorder.args.split()
    assert topics[:3] == ['--lz4', '-O', '/tmp/out/run.bag']
    for topic in ('/tf', '/tf_static', '/scan', '/odom', '/target_identifier/people', '/follower_controller/state',
                  '/trajectory_predictor/predicted_path', '/move_base/global_plan', '/move_base/local_plan',
                  '/cmd_vel', '/camera/rgb/image_throttled'):
        assert topic in topics
    assert '/camera/rgb/image_raw' not in topics          # only the throttled camera
    throttle = next(n for n in demo.nodes if n.name == 'camera_throttle')
    assert throttle.args.split() == ['messages', '/camera/rgb/image_raw', '2.0', '/camera/rgb/image_throttled']
    assert {n.name for n in load('demo', ['record:=false']).nodes}.isdisjoint({'recorder', 'camera_throttle'})
    replay = load('replay', ['bag:=/tmp/out/run.bag', 'rviz:=false'])
    player = next(n for n in replay.nodes if n.name == 'player')
    assert player.args.split() == ['--clock', '--quiet', '-r', '1.0', '-s', '0.0', '/tmp/out/run.bag',
                                   '/camera/rgb/image_throttled:=/camera/rgb/image_raw']
    assert replay.params['/use_sim_time'].value is True
    assert {n.name for n in replay.nodes} == {'player'}      # no robot_state_publisher: the bag has /tf_static
    assert '-l' in next(n for n in load('replay', ['bag:=/b.bag', 'loop:=true']).nodes if n.name == 'player').args


@needs_workspace
@pytest.mark.parametrize('name', ['follow', 'sim', 'control', 'vision'])
def test_stack_nodes_respawn(name):
    """Every node of the stack comes back after a delay when it dies (the simulator, the robot
    itself, is required instead); respawn:=false turns it off."""
    config = load(name, ['localizer:=true'] if name == 'sim' else [])
    stack = [n for n in config.nodes if n.package in ('person_follower', 'follower_nav') and n.type != 'simulator']
    assert stack and all(n.respawn and n.respawn_delay == 1.0 and not n.required for n in stack), \
        [(n.name, n.respawn, n.respawn_delay, n.required) for n in stack]
    if name != 'vision':
        assert next(n for n in config.nodes if n.name == 'diagnostic_aggregator').respawn
    if name == 'sim':
        assert next(n for n in config.nodes if n.type == 'simulator').required
    quiet = load(name, ['respawn:=false'])
    assert not any(n.respawn for n in quiet.nodes if n.package in ('person_follower', 'follower_nav'))


def test_every_include_of_nav_launch_names_its_map():
    """follower_nav's nav.launch has no default map (the maps are person_follower's): an include
    that runs its map_server without map_file would stop the launch (map_server is required)."""
    import xml.etree.ElementTree as ET
    files = [p for pattern in ('launch/*.launch', 'test/ros/*.launch', 'test/ros/*.test', 'test/ros_ssd/*.test',
                               'test/ros_episodes/*.test')
             for p in glob.glob(os.path.join(ROOT, pattern))]
    includes = 0
    for path in files:
        for include in ET.parse(path).iter('include'):
            if include.get('file', '').endswith('/launch/nav.launch'):
                includes += 1
                args = {a.get('name'): a.get('value') for a in include.iter('arg')}
                assert 'map_file' in args or args.get('use_map_server') == 'false', \
                    '%s includes nav.launch without map_file' % os.path.relpath(path, ROOT)
    assert includes >= 7
