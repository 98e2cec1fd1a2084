"""The fast renderer draws what the session-3 renderer (reference_renderer.py, its code kept verbatim) drew.

Same colour image pixel for pixel, same depth image bit for bit (NaN where NaN), same
true boxes, on fixed poses: the reference follower's episodes of three shipped scenarios
(walls, corners, people occluding each other, a lit scenario), and random placements of
one to five library people at 0.4-10 m, some cut by the image border. Both person models.
"""
import math
import os

import numpy as np
import pytest

from person_follower.simulation.camera import PersonView
from person_follower.simulation.lockstep import LockstepRunner
from person_follower.simulation.policies import GroundTruthFollower
from person_follower.simulation.scenario import load_scenario
from person_follower.simulation.sprites import DEFAULT_DIR, MANIFEST
from person_follower.simulation.world import SimulationConfig, SimulationWorld

from reference_renderer import ReferenceRenderer

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
needs_library = pytest.mark.skipif(not os.path.isfile(os.path.join(DEFAULT_DIR, MANIFEST)),
                                   reason='the sprite library is built by make setup')


def reference_for(world):
    r = world.renderer
    return ReferenceRenderer(r.camera, r.caster, r.wall_height_m, r.min_box_pixels, r.lighting, r.sprites,
                             r.texture_contrast)


def assert_same(fast, slow):
    image, depth, boxes = fast
    ref_image, ref_depth, ref_boxes = slow
    assert image.dtype == ref_image.dtype and depth.dtype == ref_depth.dtype
    differing = int(np.count_nonzero(np.any(image != ref_image, axis=2)))
    assert differing == 0, '%d pixels differ' % differing
    assert np.array_equal(depth, ref_depth, equal_nan=True)
    assert boxes == ref_boxes


def scenario_world(name, person_model):
    return load_scenario(os.path.join(ROOT, 'scenarios', name + '.yaml')), SimulationConfig(person_model=person_model)


@needs_library
@pytest.mark.parametrize('person_model', ['sprites', 'blocks'])
@pytest.mark.parametrize('name', ['paper_distractors', 'identity_lighting', 'crowd_two_way'])
def test_episode_frames_are_the_same_as_the_reference_renderers(name, person_model):
    scenario, config = scenario_world(name, person_model)
    compared = []

    def observe(world, observation, truth_boxes):
        if round(world.time_s / 0.02) % 50 == 0:              # every 1 s of the episode
            xy, yaw = world.camera_pose()
            views = world.person_views()
            assert_same(world.renderer.render(xy, yaw, views), reference_for(world).render(xy, yaw, views))
            compared.append(len(views))

    runner = LockstepRunner(scenario, GroundTruthFollower(), seed=0, config=config, render_camera=False,
                            observer=observe)
    runner.run(stop_when=lambda world: len(compared) >= 12)
    assert len(compared) >= 12


@needs_library
def test_random_placements_are_the_same_as_the_reference_renderers():
    scenario, config = scenario_world('paper_two_corners', 'sprites')
    world = SimulationWorld(scenario.with_people([]), config=config)
    reference = reference_for(world)
    rng = np.random.default_rng(7)
    free = np.argwhere(world._wall_distance_m >= 0.35)
    grid = world.map
    points = np.column_stack([grid.origin_x + (free[:, 1] + 0.5) * grid.resolution,
                              grid.origin_y + (free[:, 0] + 0.5) * grid.resolution])
    boxes_seen = 0
    for frame in range(40):
        x, y = points[rng.integers(len(points))]
        yaw = float(rng.uniform(-math.pi, math.pi))
        people = []
        for k in range(int(rng.integers(1, 6))):
            bearing = yaw + rng.uniform(-0.7, 0.7)                 # some beyond the 30 deg half field of view
            distance = rng.uniform(0.4, 10.0)
            people.append(PersonView('p%d' % k, (x + distance * math.cos(bearing), y + distance * math.sin(bearing)),
                                     0.22, float(rng.uniform(1.5, 1.95)), (40, 40, 200), (60, 60, 60),
                                     (130, 160, 200), k == 0, heading_rad=float(rng.uniform(-math.pi, math.pi)),
                                     walked_m=float(rng.uniform(0, 10)), speed_mps=float(rng.choice([0.0, 0.8])),
                                     appearance=int(rng.integers(0, 64))))
        fast = world.renderer.render((x, y), yaw, people)
        assert_same(fast, reference.render((x, y), yaw, people))
        boxes_seen += len(fast[2])
    assert boxes_seen >= 40                                      # the placements did show people
