"""Simulator core: ray casting, drive model, rendering and scenario checks, by hand-computed numbers."""
import math
import os

import numpy as np
import pytest

from follower_nav.map_io import FREE, OCCUPIED, load_map
from person_follower.simulation.camera import TORSO, TORSO_CENTRE_FRACTION, CameraModel, PersonView, Renderer
from person_follower.simulation.people import Walker
from person_follower.simulation.raycast import GridRayCaster, cast_circles
from person_follower.simulation.robot import DiffDriveRobot, DriveLimits, integrate_unicycle
from person_follower.simulation.scenario import PersonSpec, ScenarioError, load_scenario
from person_follower.simulation.world import SimulationWorld

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def box_world():
    """A 10 m x 10 m room at 0.1 m cells: walls are the outer one-cell ring, origin (0, 0)."""
    grid = np.zeros((100, 100), dtype=bool)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = True
    return GridRayCaster(grid, 0.1, (0.0, 0.0), max_range_m=20.0)


def test_ray_ranges_match_hand_geometry():
    caster = box_world()
    # From (5, 5): the inner faces of the walls are at x = 0.1, x = 9.9, y = 0.1, y = 9.9.
    angles = np.array([0.0, math.pi / 2, math.pi, -math.pi / 2, math.pi / 4, math.atan2(2.0, 4.9)])
    ranges, vertical = caster.cast((5.0, 5.0), angles, 20.0)
    expected = [4.9, 4.9, 4.9, 4.9, 4.9 * math.sqrt(2), math.hypot(4.9, 2.0)]
    np.testing.assert_allclose(ranges, expected, atol=1e-9)
    assert vertical[0] and not vertical[1] and vertical[5]


def test_rays_beyond_max_range_return_inf():
    ranges, _ = box_world().cast((5.0, 5.0), np.array([0.0, 1.0]), 3.0)
    assert np.all(np.isinf(ranges))


def test_circle_cast_hits_the_near_side():
    ranges, index = cast_circles((0.0, 0.0), np.array([0.0, math.pi / 2, 0.05]),
                                 [(3.0, 0.0), (0.0, 10.0)], [0.5, 1.0])
    assert ranges[0] == pytest.approx(2.5)
    assert ranges[1] == pytest.approx(9.0)
    d = 3.0 * math.sin(0.05)                      # chord through the circle at 0.05 rad
    assert ranges[2] == pytest.approx(3.0 * math.cos(0.05) - math.sqrt(0.25 - d * d))
    assert list(index) == [0, 1, 0]


def test_drive_model_integrates_a_known_command():
    # A quarter circle of radius 1 m: v = 0.5 m/s, w = 0.5 rad/s for pi s turns pi/2.
    assert integrate_unicycle(0.0, 0.0, 0.0, 0.5, 0.5, math.pi) == pytest.approx((1.0, 1.0, math.pi / 2))
    assert integrate_unicycle(1.0, 2.0, math.pi / 2, 0.3, 0.0, 2.0) == pytest.approx((1.0, 2.6, math.pi / 2))
    robot = DiffDriveRobot((0.0, 0.0, 0.0), 0.25, DriveLimits(max_linear_accel_mps2=1.0))
    for _ in range(100):                          # 1 s of 0.01 s steps towards 0.5 m/s at 1 m/s^2
        pose, velocity = robot.propose(0.5, 0.0, 0.01)
        robot.commit(pose, velocity, 0.01)
    # accelerates for 0.5 s (0.125 m) then cruises 0.5 s (0.25 m)
    assert robot.velocity[0] == pytest.approx(0.5)
    assert robot.pose[0] == pytest.approx(0.375, abs=0.006)
    assert robot.odom_pose[0] == pytest.approx(robot.pose[0])


def test_drive_limits_clamp_the_command():
    robot = DiffDriveRobot((0.0, 0.0, 0.0), 0.25, DriveLimits(max_linear_mps=0.6, max_angular_radps=1.0,
                                                              max_linear_accel_mps2=100, max_angular_accel_radps2=100))
    assert robot.achievable_velocity(5.0, -5.0, 0.1) == pytest.approx((0.6, -1.0))


def open_room_renderer(camera=None):
    grid = np.zeros((400, 400), dtype=bool)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = True   # walls 10 m away from the centre
    caster = GridRayCaster(grid, 0.05, (-10.0, -10.0), max_range_m=14.0)
    return Renderer(camera or CameraModel(), caster)


def white_shirt_person(position, person_id='p', is_target=True):
    return PersonView(person_id, position, 0.22, 1.75, (250, 250, 250), (40, 30, 30), (130, 160, 200), is_target)


def test_shirt_pixels_appear_where_the_projection_says():
    camera = CameraModel()
    renderer = open_room_renderer(camera)
    image, depth, boxes = renderer.render((0.0, 0.0), 0.0, [white_shirt_person((3.0, 0.5))])
    assert len(boxes) == 1
    # Torso centre at 3 m ahead, 0.5 m to the left, height 1.1375 m.
    h = TORSO_CENTRE_FRACTION * 1.75
    u, v = camera.project(3.0 - 0.22, 0.5, h - camera.height_m)

    def is_shirt(pixel):  # white, shaded at most 30 % towards the silhouette's edge
        return min(pixel) >= 0.7 * 250 and max(pixel) - min(pixel) <= 2

    assert is_shirt(image[int(round(v)), int(round(u))])
    # The torso's top edge is at 0.82 * 1.75 m, seen at depth 3 m - 0.22 m at the centre column.
    _, v_top = camera.project(3.0, 0.5, TORSO[1] * 1.75 - camera.height_m)
    assert is_shirt(image[int(v_top) + 2, int(round(u))])
    assert not is_shirt(image[int(v_top) - 4, int(round(u))])
    box = boxes[0]
    assert box.u_min <= u <= box.u_max and box.v_min <= v <= box.v_max
    assert box.visible_fraction > 0.5


def test_depth_at_the_box_centre_is_the_true_distance():
    renderer = open_room_renderer()
    image, depth, boxes = renderer.render((0.0, 0.0), 0.0, [white_shirt_person((2.5, 0.0))])
    box = boxes[0]
    centre = depth[(box.v_min + box.v_max) // 2, (box.u_min + box.u_max) // 2]
    # The body axis is 2.5 m ahead; the front of the 0.22 m cylinder faces the camera.
    assert abs(centre - (2.5 - 0.22)) < 0.01
    assert box.distance_m == pytest.approx(2.5)


def test_person_behind_a_wall_is_not_drawn_and_has_no_box():
    grid = np.zeros((200, 200), dtype=bool)
    grid[90:110, 120:122] = True          # a 1 m wide, 0.1 m thick wall 1 m ahead of the camera
    caster = GridRayCaster(grid, 0.05, (-5.0, -5.0), max_range_m=14.0)
    renderer = Renderer(CameraModel(), caster)
    empty, _, _ = renderer.render((0.0, 0.0), 0.0, [])
    image, _, boxes = renderer.render((0.0, 0.0), 0.0, [white_shirt_person((3.0, 0.0))])
    assert boxes == []
    assert np.array_equal(image, empty)


def test_nearer_person_occludes_the_farther_one():
    renderer = open_room_renderer()
    near = white_shirt_person((2.0, 0.0), 'near', is_target=False)
    far = white_shirt_person((4.0, 0.05), 'far')
    _, _, boxes = renderer.render((0.0, 0.0), 0.0, [far, near])
    by_id = {b.person_id: b for b in boxes}
    assert 'near' in by_id
    assert by_id['near'].visible_fraction > 0.5
    assert 'far' not in by_id or by_id['far'].visible_fraction < 0.3


def test_walker_follows_its_path_and_waits_for_the_robot():
    spec = PersonSpec('t', ((0.0, 0.0), (2.0, 0.0), (2.0, 2.0)), speed_mps=1.0, start_delay_s=1.0,
                      wait_for_robot_m=3.0)
    walker = Walker(spec)
    walker.step(1.0, robot_xy=(0.0, 0.0))
    assert walker.position == (0.0, 0.0)                  # still in its start delay
    walker.step(3.0, robot_xy=(0.0, 0.0))
    assert walker.position == pytest.approx((2.0, 1.0))   # 3 m along the polyline
    walker.step(1.0, robot_xy=(-5.0, 0.0))
    assert walker.position == pytest.approx((2.0, 1.0))   # robot more than 3 m behind: waits
    walker.step(5.0, robot_xy=(2.0, 0.0))
    assert walker.position == pytest.approx((2.0, 2.0)) and walker.finished


def test_a_held_walker_stays_at_its_start_while_its_delay_runs_on():
    spec = PersonSpec('t', ((0.0, 0.0), (4.0, 0.0)), speed_mps=1.0, start_delay_s=1.0)
    walker = Walker(spec)
    walker.step(0.5, may_leave=False)
    walker.step(1.5, may_leave=False)                   # the delay is over, but it is held
    assert walker.position == (0.0, 0.0) and walker.at_start
    walker.step(1.0)                                     # released: walks at once (its delay was spent)
    assert walker.position == pytest.approx((1.0, 0.0)) and not walker.at_start
    walker.step(1.0, may_leave=False)                    # once on its way, a hold does not stop it
    assert walker.position == pytest.approx((2.0, 0.0))
    # Released before its delay is over: exactly as a walker never held.
    free, held = Walker(spec), Walker(spec)
    held.step(0.6, may_leave=False)
    free.step(0.6)
    for walker in (free, held):
        walker.step(1.4)
    assert held.position == free.position == pytest.approx((1.0, 0.0))


def test_the_world_holds_only_the_target():
    scenario = load_scenario(os.path.join(ROOT, 'scenarios', 'same_colour_crossing.yaml'))   # a crosser at 6.5 s
    world = SimulationWorld(scenario, seed=0)
    world.hold_target = True
    starts = {p.person_id: p.position for p in world.people}
    for _ in range(500):                                 # 10 s: past every start delay
        world.step(0.02, 0.0, 0.0)
    target = world.target
    assert target.position == starts[target.person_id]
    assert any(p.position != starts[p.person_id] for p in world.people if not p.is_target)
    world.hold_target = False
    world.step(0.5, 0.0, 0.0)
    assert target.position != starts[target.person_id]


def test_world_scan_sees_the_corridor_walls_and_a_person():
    scenario = load_scenario(os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml'))
    world = SimulationWorld(scenario, seed=0)
    ranges = world.scan()
    angles = world.lidar.angles()
    ahead = ranges[np.argmin(np.abs(angles))]
    # Robot at (-0.5, 0) facing +x, target standing at (1.0, 0) with radius 0.22 m.
    assert ahead == pytest.approx(1.5 - 0.22, abs=0.05)
    behind = ranges[0]                                    # -pi: towards the lab's west wall at x = -2.5
    assert behind == pytest.approx(2.0, abs=0.05)


def test_world_counts_a_collision_and_does_not_pass_through_walls():
    scenario = load_scenario(os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml'))
    scenario = scenario.with_people([])
    world = SimulationWorld(scenario, seed=0)
    world.robot.pose = (-2.0, 0.0, math.pi)               # 0.5 m from the west wall, facing it
    for _ in range(200):
        world.step(0.02, 0.5, 0.0)
    assert len(world.collisions) == 1 and world.collisions[0].what == 'wall'
    assert world.robot.pose[0] > -2.5 + 0.2


def test_same_seed_gives_the_same_noisy_world():
    scenario = load_scenario(os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml'))
    a, b = SimulationWorld(scenario, seed=7), SimulationWorld(scenario, seed=7)
    for world in (a, b):
        world.robot.odom_noise = (0.05, 0.05)
        for _ in range(50):
            world.step(0.02, 0.4, 0.2)
    assert a.robot.odom_pose == b.robot.odom_pose
    assert np.array_equal(a.scan(), b.scan())


def test_map_to_odom_composes_to_the_true_pose():
    scenario = load_scenario(os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml')).with_people([])
    world = SimulationWorld(scenario, seed=3)
    world.robot.odom_noise = (0.1, 0.1)
    for _ in range(100):
        world.step(0.02, 0.5, 0.3)
    mx, my, myaw = world.map_to_odom()
    ox, oy, oyaw = world.robot.odom_pose
    x = mx + math.cos(myaw) * ox - math.sin(myaw) * oy
    y = my + math.sin(myaw) * ox + math.cos(myaw) * oy
    assert (x, y) == pytest.approx(world.robot.pose[:2], abs=1e-9)


@pytest.mark.parametrize('text, field', [
    ('map: ../maps/lab_corridor.yaml\nduration_s: 10\n', 'robot'),
    ('map: nowhere.yaml\nduration_s: 10\nrobot: {start: [0, 0, 0]}\n', 'map'),
    ('map: ../maps/lab_corridor.yaml\nrobot: {start: [0, 0, 0]}\n', 'duration_s'),
    ('map: ../maps/lab_corridor.yaml\nduration_s: 10\nrobot: {start: [0, 0]}\n', 'robot.start'),
    ('map: ../maps/lab_corridor.yaml\nduration_s: 10\nrobot: {start: [0, 0, 0]}\n'
     'people: [{id: a, path: [[0, 0], [1, x]]}]\n', 'people[0].path[1]'),
    ('map: ../maps/lab_corridor.yaml\nduration_s: 10\nrobot: {start: [0, 0, 0]}\n'
     'people: [{id: a, path: [[0, 0]], speed_mps: -1}]\n', 'people[0].speed_mps'),
    ('map: ../maps/lab_corridor.yaml\nduration_s: 10\nrobot: {start: [0, 0, 0]}\ntarget: b\n'
     'people: [{id: a, path: [[0, 0]]}]\n', 'target'),
    ('map: [unclosed\n', 'YAML'),
])
def test_malformed_scenarios_name_the_file_and_field(tmp_path, text, field):
    folder = tmp_path / 'scenarios'
    folder.mkdir()
    (tmp_path / 'maps').symlink_to(os.path.join(ROOT, 'maps'))
    path = folder / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(ScenarioError) as error:
        load_scenario(str(path))
    assert str(path) in str(error.value) and field in str(error.value)


def test_every_shipped_scenario_loads():
    names = sorted(f for f in os.listdir(os.path.join(ROOT, 'scenarios')) if f.endswith('.yaml'))
    assert {'paper_two_corners.yaml', 'paper_single_corner.yaml', 'paper_distractors.yaml',
            'same_colour_distractor.yaml'} <= set(names)
    for name in names:
        scenario = load_scenario(os.path.join(ROOT, 'scenarios', name))
        assert scenario.target is not None, name
        grid = load_map(scenario.map_path)
        for person in scenario.people:
            assert grid.is_free(np.array(person.path)).all(), (name, person.person_id)
        assert grid.is_free(np.array(scenario.robot.start[:2])), name


def test_lab_corridor_map_matches_the_paper_geometry():
    grid = load_map(os.path.join(ROOT, 'maps', 'lab_corridor.yaml'))
    assert grid.resolution == 0.05
    # The far corridor wall is parallel to x at y = 15.2 m (Figure 10f).
    assert grid.is_free(np.array([[8.0, 15.15]]))[0]
    assert grid.values_at(np.array([[8.0, 15.25]]))[0] == OCCUPIED
    # The corridor is 2 m wide; the lab door is 1.2 m wide.
    assert grid.is_free(np.array([[4.75, 5.0], [6.65, 5.0]])).all()
    assert not grid.is_free(np.array([[4.6, 5.0], [6.8, 5.0]])).any()
    assert grid.is_free(np.array([[4.6, 0.0], [4.6, 0.55], [4.6, -0.55]])).all()
    assert not grid.is_free(np.array([[4.6, 0.65], [4.6, -0.65]])).any()
    assert grid.values_at(np.array([[20.0, 0.0]]))[0] == -1
    assert FREE == 0


def test_a_walker_steps_into_the_moving_robots_path():
    from person_follower.simulation.people import Walker
    from person_follower.simulation.scenario import PersonSpec
    walker = Walker(PersonSpec('crosser', ((3.0, 2.0),), speed_mps=1.0, step_in_m=3.0, step_in_ahead_m=1.5))
    walker.step(0.1, (0.0, 0.0))
    walker.step(0.1, (0.5, 0.0))                    # the robot moves +x; 3.2 m away: not yet
    assert walker.stepped_in_s is None and walker.position == (3.0, 2.0)
    walker.step(0.1, (1.0, 0.0))                    # 2.83 m away: it steps in, towards (2.5, 0.0)
    assert walker.stepped_in_s is not None
    for _ in range(60):
        walker.step(0.1, (1.0, 0.0))
    # across (2.5, 0) - (3, 2) = (-0.5, -2) of 2.06 m, then 2 m on along it, and stands
    k = 2.0 / (0.25 + 4.0) ** 0.5
    assert abs(walker.position[0] - (2.5 - 0.5 * k)) < 1e-6 and abs(walker.position[1] + 2.0 * k) < 1e-6


def test_collisions_tell_a_moving_robot_from_a_standing_one():
    import os
    from person_follower.simulation.scenario import load_scenario
    from person_follower.simulation.world import SimulationWorld
    scenario = load_scenario(os.path.join(os.path.dirname(__file__), '..', '..', 'scenarios',
                                          'paper_single_corner.yaml'))
    world = SimulationWorld(scenario, seed=1)        # the target stands 1.5 m ahead for 3 s
    world.step(0.02, 0.0, 0.0)
    assert world.collisions == [] and world.min_person_clearance_moving_m == float('inf')
    for _ in range(140):                             # drive into them at 0.5 m/s
        world.step(0.02, 0.5, 0.0)
    assert [c.what for c in world.collisions] == ['target'] and world.collisions[0].robot_moving
    assert world.min_person_clearance_moving_m < 0.01


def test_a_person_walking_into_a_standing_robot_is_counted_apart():
    import os
    from dataclasses import replace
    from person_follower.simulation.scenario import load_scenario
    from person_follower.simulation.world import SimulationWorld
    scenario = load_scenario(os.path.join(os.path.dirname(__file__), '..', '..', 'scenarios',
                                          'paper_single_corner.yaml'))
    walker = replace(scenario.people[0], path=((1.5, 0.0), (-2.0, 0.0)), start_delay_s=0.0, wait_for_robot_m=0.0,
                     segment_speeds_mps=(), speed_mps=1.0, avoids_standing_robot=False)
    world = SimulationWorld(replace(scenario, people=(walker,)), seed=1)
    for _ in range(100):                             # the robot stands at (-0.5, 0); they walk through it
        world.step(0.02, 0.0, 0.0)
    assert len(world.collisions) == 1 and not world.collisions[0].robot_moving
    assert world.min_person_clearance_moving_m == float('inf')


def _head_on(end_x=-2.0):
    """paper_single_corner with one person walking from 1.5 m ahead of the robot at (-0.5, 0) through it at 1 m/s."""
    import os
    from dataclasses import replace
    from person_follower.simulation.scenario import load_scenario
    from person_follower.simulation.world import SimulationWorld
    scenario = load_scenario(os.path.join(os.path.dirname(__file__), '..', '..', 'scenarios',
                                          'paper_single_corner.yaml'))
    walker = replace(scenario.people[0], path=((1.5, 0.0), (end_x, 0.0)), start_delay_s=0.0, wait_for_robot_m=0.0,
                     segment_speeds_mps=(), speed_mps=1.0)
    return SimulationWorld(replace(scenario, people=(walker,)), seed=1)


def test_a_person_steps_round_a_standing_robot_in_their_way():
    """People do not walk into a robot that stands still in their way (as into no wall): they step
    aside and pass it AVOID_MARGIN_M clear, then go back onto their way."""
    from person_follower.simulation.people import Walker
    world = _head_on(end_x=-4.0)
    closest = float('inf')
    for _ in range(200):
        world.step(0.02, 0.0, 0.0)
        p = world.people[0]
        closest = min(closest, math.dist(p.position, world.robot.pose[:2]) - p.radius_m - world.robot.radius_m)
        assert math.hypot(*p.velocity) <= math.hypot(1.0, Walker.SIDESTEP_MPS) + 1e-6
    assert world.collisions == []
    assert closest > Walker.AVOID_MARGIN_M - 0.02, closest
    assert abs(world.people[0].position[1]) < 1e-9 and world.people[0].position[0] < -2.0    # back on the way


def test_a_person_does_not_step_round_a_moving_robot():
    """The robot moving towards them must yield itself: the walker keeps their way."""
    world = _head_on()
    world.step(0.02, 0.3, 0.0)                       # standing at the first step: a first step aside
    aside = world.people[0].position[1]
    for _ in range(80):                              # 1.6 s driving (ramping up to 0.3 m/s) towards them
        world.step(0.02, 0.3, 0.0)
        if world.collisions:
            break                                    # bumped, the base stalls: standing now
        assert world.people[0].position[1] == aside  # held, no further
    assert [c.what for c in world.collisions] == ['target'] and world.collisions[0].robot_moving
