"""Scenario lighting: brighter and darker regions of the map, on walls, floor, ceiling and people."""
import os

import numpy as np
import pytest

from person_follower.simulation.camera import LIGHT_STEPS, CameraModel, PersonView, Renderer, lighting_gain
from person_follower.simulation.raycast import GridRayCaster
from person_follower.simulation.scenario import LightRegion, ScenarioError, load_scenario

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HEADER = 'map: ../maps/lab_corridor.yaml\nduration_s: 10\nrobot: {start: [0, 0, 0]}\n'


def write_scenario(tmp_path, text):
    folder = tmp_path / 'scenarios'
    folder.mkdir()
    (tmp_path / 'maps').symlink_to(os.path.join(ROOT, 'maps'))
    path = folder / 'lit.yaml'
    path.write_text(HEADER + text)
    return str(path)


def test_lighting_is_read_from_the_scenario(tmp_path):
    path = write_scenario(tmp_path, 'lighting:\n  - {region: [4.7, 2.0, 6.7, 8.0], gain: 1.4}\n'
                                    '  - {region: [4.7, 8.0, 6.7, 14.0], gain: 0.5}\n')
    scenario = load_scenario(path)
    assert scenario.lighting == (LightRegion((4.7, 2.0, 6.7, 8.0), 1.4), LightRegion((4.7, 8.0, 6.7, 14.0), 0.5))
    assert load_scenario(os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml')).lighting == ()


@pytest.mark.parametrize('text, field', [
    ('lighting: {region: [0, 0, 1, 1], gain: 2}\n', 'lighting'),
    ('lighting: [{region: [0, 0, 1], gain: 2}]\n', 'lighting[0].region'),
    ('lighting: [{region: [1, 0, 0, 1], gain: 2}]\n', 'lighting[0].region'),
    ('lighting: [{region: [0, 0, 1, 1], gain: 0}]\n', 'lighting[0].gain'),
    ('lighting: [{region: [0, 0, 1, 1], gain: 5}]\n', 'lighting[0].gain'),
    ('lighting: [{region: [0, 0, 1, 1]}]\n', 'lighting[0].gain'),
    ('lighting: [{region: [0, 0, 1, 1], gain: 1, colour: red}]\n', 'lighting[0]'),
])
def test_malformed_lighting_names_the_field(tmp_path, text, field):
    path = write_scenario(tmp_path, text)
    with pytest.raises(ScenarioError) as error:
        load_scenario(path)
    assert path in str(error.value) and field in str(error.value)


def test_overlapping_regions_multiply():
    lights = (LightRegion((0.0, 0.0, 2.0, 2.0), 1.5), LightRegion((1.0, 1.0, 3.0, 3.0), 0.5))
    gain = lighting_gain(lights, np.array([0.5, 1.5, 2.5, 5.0]), np.array([0.5, 1.5, 2.5, 5.0]))
    assert gain == pytest.approx([1.5, 0.75, 0.5, 1.0])


def room_renderer(lighting=()):
    grid = np.zeros((400, 400), dtype=bool)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = True   # walls 10 m from the centre
    caster = GridRayCaster(grid, 0.05, (-10.0, -10.0), max_range_m=14.0)
    return Renderer(CameraModel(), caster, lighting=lighting)


def grey_person(position):
    return PersonView('p', position, 0.22, 1.75, (100, 100, 100), (60, 60, 60), (120, 140, 160), True)


def test_a_dark_region_darkens_only_what_lies_in_it():
    # The camera at the origin looks along +x at the wall 10 m away; the left half-plane (y > 0)
    # beyond x = 4 is at half the light: floor, wall and ceiling there, and a person standing there.
    dark = (LightRegion((4.0, 0.0, 20.0, 20.0), 0.5),)
    person = grey_person((6.0, 1.5))
    plain, _, plain_boxes = room_renderer().render((0.0, 0.0), 0.0, [person])
    lit, _, lit_boxes = room_renderer(dark).render((0.0, 0.0), 0.0, [person])
    camera = CameraModel()
    assert [(b.u_min, b.v_min, b.u_max, b.v_max) for b in lit_boxes] == \
        [(b.u_min, b.v_min, b.u_max, b.v_max) for b in plain_boxes]

    def expected(pixel):
        return np.clip(np.rint(pixel.astype(float) * (0.5 * LIGHT_STEPS) / LIGHT_STEPS), 0, 255)

    u_left, u_right = 100, 540                      # columns looking left (y > 0) and right (y < 0)
    v_wall = int(camera.cy) + 5                     # the far wall just under the horizon
    v_near_floor = camera.height - 5                # the floor 3.46 m ahead: x < 4, not in the region
    v_far_floor = 400                               # the floor 5.1 m ahead
    v_ceiling = 140                                 # the ceiling 5.7 m ahead
    for v, u in ((v_wall, u_left), (v_ceiling, u_left), (v_far_floor, u_left)):
        assert np.array_equal(lit[v, u], expected(plain[v, u]))
    for v, u in ((v_wall, u_right), (v_ceiling, u_right), (v_far_floor, u_right), (v_near_floor, u_left)):
        assert np.array_equal(lit[v, u], plain[v, u])
    box = plain_boxes[0]
    centre = ((box.v_min + box.v_max) // 2, (box.u_min + box.u_max) // 2)
    assert np.array_equal(lit[centre], expected(plain[centre]))


def test_a_person_in_a_bright_region_is_brighter_and_saturates():
    bright = (LightRegion((5.0, -1.0, 7.0, 1.0), 2.0),)
    plain, _, boxes = room_renderer().render((0.0, 0.0), 0.0, [grey_person((6.0, 0.0))])
    lit, _, _ = room_renderer(bright).render((0.0, 0.0), 0.0, [grey_person((6.0, 0.0))])
    box = boxes[0]
    centre = ((box.v_min + box.v_max) // 2, (box.u_min + box.u_max) // 2)
    assert np.array_equal(lit[centre], np.minimum(2 * plain[centre].astype(int), 255))
