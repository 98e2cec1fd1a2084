"""The truth boundary: the robot's software gets sensor data only, and box order tells nothing."""
import dataclasses
import itertools
import os

import pytest

from person_follower.evaluation.closed_loop import load_config
from person_follower.perception.detector import Detection, GroundTruthBoxInput
from person_follower.perception.identification_config import identification_from_config
from person_follower.perception.position import CameraIntrinsics, optical_frame_in_map
from person_follower.simulation.lockstep import LockstepRunner, Observation, Policy, RobotSetup
from person_follower.simulation.scenario import load_scenario

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAP = os.path.join(ROOT, 'maps', 'lab_corridor.yaml')


def two_people_scenario(tmp_path, reverse=False, shirts=((245, 245, 245), (200, 40, 40))):
    people = [
        '  - id: target\n    path: [[2.0, 0.6]]\n    shirt_rgb: [%d, %d, %d]\n' % shirts[0],
        '  - id: other\n    path: [[2.6, -0.7]]\n    shirt_rgb: [%d, %d, %d]\n' % shirts[1],
    ]
    if reverse:
        people.reverse()
    path = tmp_path / ('two_%s.yaml' % ('reversed' if reverse else 'written'))
    path.write_text('name: two\nmap: %s\nduration_s: 1.0\nrobot:\n  start: [-0.5, 0.0, 0.0]\ntarget: target\n'
                    'people:\n%s' % (MAP, ''.join(people)))
    return load_scenario(str(path))


class Recorder(Policy):
    def reset(self, setup):
        self.setup = setup
        self.observations = []

    def act(self, observation):
        self.observations.append(observation)
        return 0.0, 0.0


def run(scenario, seed=4):
    policy = Recorder()
    LockstepRunner(scenario, policy, seed=seed, camera_rate_hz=25.0).run(duration_s=0.8)
    return policy


def test_the_policy_gets_sensor_data_and_its_own_setup_only(tmp_path):
    policy = run(two_people_scenario(tmp_path))
    assert type(policy.setup) is RobotSetup
    assert {f.name for f in dataclasses.fields(RobotSetup)} == {'camera', 'lidar', 'base', 'map_path'}
    assert {f.name for f in dataclasses.fields(Observation)} == {
        'time_s', 'odom_pose', 'odom_velocity', 'map_to_odom', 'scan', 'image', 'depth', 'boxes'}
    frames = [o for o in policy.observations if o.image is not None]
    assert len(frames) == 20
    for observation in frames:
        assert len(observation.boxes) == 2
        for box in observation.boxes:
            assert type(box) is GroundTruthBoxInput        # corners and visibility: no id, flag or position
            assert {f.name for f in dataclasses.fields(box)} == {'u_min', 'v_min', 'u_max', 'v_max',
                                                                 'visible_fraction'}


def test_box_order_is_random_and_not_the_scenario_order(tmp_path):
    written = run(two_people_scenario(tmp_path))
    reversed_ = run(two_people_scenario(tmp_path, reverse=True))
    firsts = []
    for a, b in zip(written.observations, reversed_.observations):
        if a.image is None:
            continue
        # The same boxes whatever the scenario's order of people ...
        assert sorted(dataclasses.astuple(x) for x in a.boxes) == sorted(dataclasses.astuple(x) for x in b.boxes)
        firsts.append(a.boxes[0].u_min < 320)                # the left person (the target) first?
    # ... and the first box is sometimes one person, sometimes the other.
    assert 0 < sum(firsts) < len(firsts)


def frame_of(scenario):
    """One rendered frame of the world: image, depth, truth boxes and the camera -> map transform."""
    runner = LockstepRunner(scenario, Recorder(), seed=0)
    world = runner.world
    image, depth, truth = world.render_camera()
    (x, y), yaw = world.camera_pose()
    camera = optical_frame_in_map((x, y), world.camera.height_m, yaw)
    cam = world.camera
    intrinsics = CameraIntrinsics(cam.fx, cam.fy, cam.cx, cam.cy, width=cam.width, height=cam.height)
    return image, depth, truth, camera, intrinsics


def chosen_boxes(frame, order, identity_model, frames=5):
    """The box the identifier picks in each of ``frames`` frames, detections given in ``order``."""
    image, depth, truth, camera, intrinsics = frame
    config = load_config('target_identifier')
    config.update(surface_to_axis_m=0.2, identity_model=identity_model)
    # INIT on the person nearest in front (the target, 2.6 m away and 0.21 of the width off centre).
    config.update(init_max_distance_m=3.0, init_center_tolerance=0.3)
    _, identification = identification_from_config(config)
    boxes = [(b.u_min, b.v_min, b.u_max, b.v_max) for b in truth]
    picks = []
    init_frames = config['init_frames'] if identification.learning else 0
    for i in range(init_frames + frames):
        detections = [Detection(*boxes[j], 0.9, track_id=10 + j) for j in order]
        people, index = identification.process(image, depth, detections, intrinsics, camera, 0.04 * i)
        if i < init_frames:
            continue
        picks.append(None if index < 0 else (people[index].detection.u_min, people[index].detection.v_min))
    return picks


HSV_TIE = pytest.mark.xfail(strict=True, reason='identity_model hsv breaks colour-score ties by the order of '
                            'the boxes (issue 13); the appearance model does not')


@pytest.mark.parametrize('identity_model', ['appearance', 'hsv'])
def test_identification_does_not_depend_on_box_order_with_different_shirts(tmp_path, identity_model):
    frame = frame_of(two_people_scenario(tmp_path))
    results = [chosen_boxes(frame, order, identity_model) for order in itertools.permutations(range(2))]
    assert results[0] == results[1]
    assert all(pick is not None and pick[0] < 320 for pick in results[0])   # the white shirt, on the left


@pytest.mark.parametrize('identity_model', ['appearance', pytest.param('hsv', marks=HSV_TIE)])
def test_identification_does_not_depend_on_box_order_with_identical_shirts(tmp_path, identity_model):
    frame = frame_of(two_people_scenario(tmp_path, shirts=((245, 245, 245), (245, 245, 245))))
    results = [chosen_boxes(frame, order, identity_model) for order in itertools.permutations(range(2))]
    assert results[0] == results[1]
    # The appearance model learned the person in front at INIT and keeps to them (issue 13).
    assert all(pick is not None and pick[0] < 320 for pick in results[0])
