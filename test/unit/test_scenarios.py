"""Scenario files: every one loads, malformed ones are named by file and field, and the walkers' patience."""
import glob
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

from person_follower.simulation.people import NATURAL_SPEED_RANGE_MPS, Walker, with_patience
from person_follower.simulation.scenario import PersonSpec, ScenarioError, load_scenario

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAP = os.path.join(ROOT, 'maps', 'lab_corridor.yaml')
NEW_SCENARIOS = ('door_after_corner', 's_bend', 't_junction_walk_on', 'hall_three_exits', 'corner_occluder',
                 'stop_past_corner', 'long_fast_loop', 'crowd_two_way')


def write(tmp_path, text, name='s.yaml'):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def scenario_text(path='[[1.0, 0.0], [5.7, 0.0], [5.7, -8.0]]', extra=''):
    return ('name: t\nmap: %s\nduration_s: 30\nrobot:\n  start: [-0.5, 0.0, 0.0]\ntarget: target\n'
            'people:\n  - id: target\n    path: %s\n%s' % (MAP, path, extra))


def test_every_scenario_loads_with_its_paths_in_free_space():
    files = sorted(glob.glob(os.path.join(ROOT, 'scenarios', '*.yaml')))
    names = {load_scenario(f).name for f in files}
    assert set(NEW_SCENARIOS) <= names
    maps = {os.path.basename(load_scenario(os.path.join(ROOT, 'scenarios', n + '.yaml')).map_path)
            for n in NEW_SCENARIOS}
    assert len(maps - {'lab_corridor.yaml'}) >= 2             # at least two new buildings


def test_a_path_through_a_wall_is_named(tmp_path):
    # From the lab straight east through its wall at x = 4.5, not through the door (|y| < 0.6).
    path = write(tmp_path, scenario_text('[[1.0, 2.0], [6.0, 2.0]]'))
    with pytest.raises(ScenarioError, match=r"field 'people\[0\]\.path\[0\.\.1\]' of 'target' crosses a wall"):
        load_scenario(path)
    assert load_scenario(path, check_paths=False).target.path[1] == (6.0, 2.0)


def test_a_standing_person_in_a_wall_a_start_off_the_map_are_named(tmp_path):
    with pytest.raises(ScenarioError, match=r"'people\[0\]\.path\[0\]'"):
        load_scenario(write(tmp_path, scenario_text('[[4.6, 2.0]]')))
    text = scenario_text().replace('start: [-0.5, 0.0, 0.0]', 'start: [40.0, 0.0, 0.0]')
    with pytest.raises(ScenarioError, match=r"'robot\.start'"):
        load_scenario(write(tmp_path, text))


def test_binary_and_non_yaml_files_are_named(tmp_path):
    binary = tmp_path / 'b.yaml'
    binary.write_bytes(bytes(range(256)))
    with pytest.raises(ScenarioError, match='b.yaml: not a text'):
        load_scenario(str(binary))
    with pytest.raises(ScenarioError, match='not valid YAML'):
        load_scenario(write(tmp_path, 'a: [1, 2\n'))
    with pytest.raises(ScenarioError, match=r"'people\[0\]\.speed_mps' must be > 0"):
        load_scenario(write(tmp_path, scenario_text(extra='    speed_mps: -1\n')))


def test_evaluate_reports_bad_scenarios_before_running_any_episode(tmp_path):
    bad = write(tmp_path, scenario_text('[[1.0, 2.0], [6.0, 2.0]]'), 'through_wall.yaml')
    binary = tmp_path / 'binary.yaml'
    binary.write_bytes(b'\x89PNG\r\n\x1a\n\x00\x00')
    run = subprocess.run([sys.executable, os.path.join(ROOT, 'tools', 'evaluate.py'), '--episodes', '1',
                          '--scenarios', '%s,%s,no_such_scenario,paper_single_corner' % (bad, binary),
                          '--out', str(tmp_path / 'out')], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert "through_wall.yaml: field 'people[0].path[0..1]'" in run.stderr
    assert 'binary.yaml: not a text (YAML) file' in run.stderr
    assert 'no_such_scenario: no such scenario' in run.stderr
    assert 'no episode was run' in run.stderr and 'Traceback' not in run.stderr
    assert not (tmp_path / 'out' / 'summary.json').exists()


def test_waiting_walkers_wait_and_natural_ones_do_not():
    spec = PersonSpec('t', ((0.0, 0.0), (10.0, 0.0)), speed_mps=0.5, wait_for_robot_m=2.0, is_target=True,
                      dwell_s=(0.0, 0.0))
    waits = Walker(with_patience(spec, 'waits'))
    natural = Walker(with_patience(spec, 'natural', natural_speed_mps=1.2))
    far_robot = (-5.0, 0.0)                      # 5 m behind: a waiting walker stands still
    for _ in range(50):
        waits.step(0.1, far_robot)
        natural.step(0.1, far_robot)
    assert waits.position == (0.0, 0.0)
    assert natural.position[0] == pytest.approx(6.0)            # 5 s at 1.2 m/s
    with pytest.raises(ValueError):
        with_patience(spec, 'impatient')
    assert with_patience(PersonSpec('b', ((1.0, 1.0),)), 'natural').path == ((1.0, 1.0),)


def test_natural_speed_is_drawn_per_episode_and_pauses_stay():
    from person_follower.evaluation.experiment import apply_perturbation, draw_perturbation
    from follower_nav.map_io import load_map
    scenario = load_scenario(os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml'))
    occupancy = load_map(scenario.map_path)
    speeds = []
    for seed in range(20):
        perturbation = draw_perturbation(np.random.default_rng(seed), scenario, occupancy)
        natural = apply_perturbation(scenario, perturbation, 'natural').target
        waits = apply_perturbation(scenario, perturbation, 'waits').target
        assert natural.wait_for_robot_m == 0.0 and natural.segment_speeds_mps == ()
        assert waits.wait_for_robot_m == scenario.target.wait_for_robot_m
        assert natural.dwell_s == scenario.target.dwell_s == waits.dwell_s
        speeds.append(natural.speed_mps)
    assert NATURAL_SPEED_RANGE_MPS[0] <= min(speeds) < max(speeds) <= NATURAL_SPEED_RANGE_MPS[1]


def test_the_natural_robot_profile_allows_the_walkers_speed():
    with open(os.path.join(ROOT, 'config', 'robot_natural.yaml')) as f:
        profile = yaml.safe_load(f)
    top = NATURAL_SPEED_RANGE_MPS[1]
    assert profile['simulator']['robot_max_linear_mps'] > top
    assert profile['follower_controller']['max_linear_mps'] > top
    assert profile['move_base']['local_planner']['max_vel_x'] > top
