"""One composition of navigation's scan input (issue 15, item 1): nodes/move_base and the lockstep runner
(evaluation/closed_loop.py) feed every laser scan to the costmap through the one entry point
``Navigator.on_scan``, with a goal or without, and neither marks, clears or re-builds the costmap
itself. Until session 10 the runner fed it only while a goal was active and cleared the obstacle
layer on a new goal after a finished one, while the node fed every scan: the two navigated on
different costmaps."""
import ast
import os

from follower_nav.costmap import Costmap
from follower_nav.navigator import NavState, Navigator
from person_follower.evaluation.closed_loop import FollowerPipeline, PipelineOptions
from person_follower.simulation.lockstep import LockstepRunner

from test_perception_box_flow import crossing

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLOSED_LOOP = os.path.join(ROOT, 'src', 'person_follower', 'evaluation', 'closed_loop.py')
MOVE_BASE = os.path.join(ROOT, 'src', 'follower_nav', 'nodes', 'move_base')
# What only Navigator.on_scan (and the navigator's recoveries) may do to the costmap.
COSTMAP_WRITES = {'update_from_scan', 'update_obstacles', 'scan_in_map', 'clear_obstacle_layer', 'clear_points'}
# ROS services the runner has no counterpart of: {file: {function: the writes it may make}}.
SERVICE_HANDLERS = {MOVE_BASE: {'on_clear_costmaps': {'clear_obstacle_layer'}}}


def source(path):
    with open(path) as f:
        return f.read()


def costmap_writes(text, allowed=None):
    """The costmap writes the code ``text`` makes itself, as 'function: receiver.method()', but for the
    ones ``allowed`` ({function: methods}) in the named functions."""
    allowed = allowed or {}
    found = []
    for function in ast.walk(ast.parse(text)):
        if not isinstance(function, (ast.FunctionDef, ast.Module)):
            continue
        body = function.body if isinstance(function, ast.FunctionDef) else [
            n for n in function.body if not isinstance(n, (ast.FunctionDef, ast.ClassDef))]
        name = getattr(function, 'name', '<module>')
        for statement in body:
            for node in ast.walk(statement):
                if isinstance(node, ast.Call) and isinstance(node.func, (ast.Attribute, ast.Name)):
                    method = node.func.attr if isinstance(node.func, ast.Attribute) else node.func.id
                    if method in COSTMAP_WRITES and method not in allowed.get(name, ()):
                        found.append('%s: %s()' % (name, ast.unparse(node.func)))
    return sorted(set(found))


def test_both_feed_scans_through_on_scan_and_write_the_costmap_nowhere_else():
    for path in (MOVE_BASE, CLOSED_LOOP):
        text = source(path)
        assert 'navigator.on_scan(' in text, '%s does not feed its scans to Navigator.on_scan' % path
        writes = costmap_writes(text, SERVICE_HANDLERS.get(path))
        assert not writes, '%s writes the costmap itself: %s' % (os.path.basename(path), writes)


def test_the_check_finds_the_old_runner_s_feeding():
    old = '''
def act(self, observation):
    if self.navigator.state not in NavState.TERMINAL:
        self.update_costmap(pose)
    if self.navigator.state in NavState.TERMINAL:
        self.navigator.costmap.clear_obstacle_layer()
def update_costmap(self, pose):
    self.navigator.update_from_scan(laser_pose, scan.ranges_m)
'''
    assert costmap_writes(old) == ['act: self.navigator.costmap.clear_obstacle_layer()',
                                   'update_costmap: self.navigator.update_from_scan()']
    assert costmap_writes(source(MOVE_BASE)) == ['on_clear_costmaps: self.navigator.costmap.clear_obstacle_layer()']


def test_the_runner_feeds_every_scan_with_a_goal_or_without(tmp_path, monkeypatch):
    """The lockstep runner on a crossing, 4 s: each tick that brings a scan feeds it to on_scan once,
    whatever the navigator's state (idle before any goal included), and the runner never clears the
    costmap (only a recovery would)."""
    fed, cleared = [], []
    on_scan, clear = Navigator.on_scan, Costmap.clear_obstacle_layer

    def spy_on_scan(self, *args):
        fed.append(self.state)
        return on_scan(self, *args)

    def spy_clear(self, *args, **kwargs):
        cleared.append(args)
        return clear(self, *args, **kwargs)
    monkeypatch.setattr(Navigator, 'on_scan', spy_on_scan)
    monkeypatch.setattr(Costmap, 'clear_obstacle_layer', spy_clear)
    pipeline = FollowerPipeline(PipelineOptions())
    scans = []
    act = pipeline.act

    def counting_act(observation):
        scans.append(observation.scan is not None)
        return act(observation)
    pipeline.act = counting_act
    LockstepRunner(crossing(tmp_path), pipeline).run(duration_s=4.0, stop_when_successful=False)
    assert sum(scans) >= 35                             # the LiDAR's 10 Hz
    assert len(fed) == sum(scans)
    assert fed.count(NavState.IDLE) >= 10               # before any goal: the old runner fed none of these
    assert not cleared
