"""person_follower.control.crossing: predicting people in the way, with hand-checkable geometry."""
import math

import numpy as np

from person_follower.control.crossing import (MovingPerson, PersonTracks, ScanMovers, robot_path, speed_profile,
                                              to_robot_frame, yield_scale)

R = 0.25          # robot radius
CLEAR = 0.2       # required clearance


def person(x, y, vx=0.0, vy=0.0, r=0.25):
    return np.array([[x, y, vx, vy, r]])


def test_nobody_or_standing_robot_is_not_limited():
    assert yield_scale(0.6, 0.0, np.zeros((0, 5)), R, CLEAR, 2.0) == (1.0, -1)
    assert yield_scale(0.0, 0.5, person(1.0, 0.0), R, CLEAR, 2.0) == (1.0, -1)


def test_a_walker_crossing_in_front_makes_the_robot_wait():
    # 2 m ahead, 2 m to the right, walking left at 1 m/s: at the robot's line in 2 s, where a
    # robot at 0.6 m/s would be 1.2 m on (0.8 m short): too close at full speed.
    scale, who = yield_scale(0.6, 0.0, person(2.0, -2.0, 0.0, 1.0), R, CLEAR, 3.0)
    assert scale < 1.0 and who == 0
    # the scale found keeps 0.7 m (0.25 + 0.25 + 0.2) at every 0.1 s over 3 s
    t = np.arange(0.1, 3.0 + 1e-9, 0.1)
    d = np.hypot(2.0 - scale * 0.6 * t, -2.0 + 1.0 * t)
    assert d.min() >= 0.7


def test_a_walker_already_past_or_walking_away_is_no_conflict():
    assert yield_scale(0.6, 0.0, person(1.0, 1.5, 0.0, 1.0), R, CLEAR, 2.0) == (1.0, -1)     # crossed, leaving
    assert yield_scale(0.6, 0.0, person(2.0, 0.0, 1.0, 0.0), R, CLEAR, 2.0) == (1.0, -1)     # the target ahead


def test_someone_walking_at_the_robot_stops_it():
    assert yield_scale(0.6, 0.0, person(1.5, 0.0, -1.0, 0.0), R, CLEAR, 2.0) == (0.0, 0)


def test_a_close_person_allows_moving_away_only():
    assert yield_scale(0.6, 0.0, person(-0.6, 0.0), R, CLEAR, 2.0)[0] == 1.0                   # behind: drive off
    assert yield_scale(0.6, 0.0, person(0.6, 0.0), R, CLEAR, 2.0)[0] == 0.0                    # ahead: stand


def test_speed_profile_and_path_follow_the_base_limits():
    t = np.array([0.1, 0.3, 0.6, 1.0])
    assert np.allclose(speed_profile(0.0, 0.6, t, 1.0, 2.0), [0.1, 0.3, 0.6, 0.6])    # speeding up at 1 m/s^2
    assert np.allclose(speed_profile(0.6, 0.0, t, 1.0, 2.0), [0.4, 0.0, 0.0, 0.0])    # braking at 2 m/s^2
    assert np.allclose(speed_profile(0.2, 0.6, t, math.inf, 2.0), 0.6)                 # no limit: at once
    x, y = robot_path(0.0, 0.6, 0.0, 0.1, 3, 1.0, 2.0)
    assert np.allclose(x, [0.01, 0.03, 0.06]) and np.allclose(y, 0.0)                   # 0.1, 0.2, 0.3 m/s x 0.1 s


def test_a_standing_robot_waits_for_a_walker_passing_close_behind():
    # Measured in same_colour_crossing (episode 1): a walker crossing 0.6 m behind the robot at
    # 0.7 m/s, 0.67 m away and closing. The robot stands (v0 = 0) and navigation would speed up at
    # 0.8 m/s^2: in 0.1 s it gains 8 mm, the walker closes in anyway: no speed keeps them clear, and
    # driving off past a walker at arm's length is not allowed. Judged at the measured speed
    # (0: nothing to limit) the pause ended and the robot crept on beside them.
    walker = person(-0.6, -0.3, 0.0, 0.7)
    assert yield_scale(0.6, 0.0, walker, R, CLEAR, 2.0, v0_mps=0.0, accel_mps2=0.8, decel_mps2=1.5) == (0.0, 0)
    # once they are past (1.0 m away, leaving) it drives on
    assert yield_scale(0.6, 0.0, person(-0.6, 0.8, 0.0, 0.7), R, CLEAR, 2.0, v0_mps=0.0, accel_mps2=0.8)[0] == 1.0


def test_someone_overtaking_from_behind_is_driven_away_from():
    # 1.5 m behind, walking at the robot at 1.2 m/s; 0.7 m (0.25 + 0.25 + 0.2) is kept. Standing,
    # they are within 0.7 m after (1.5 - 0.7) / 1.2 = 0.67 s (the 7th 0.1 s step); at 0.6 m/s
    # they close at 0.6 m/s, after 1.33 s (the 14th step): full speed puts the conflict off longest.
    assert yield_scale(0.6, 0.0, person(-1.5, 0.0, 1.2, 0.0), R, CLEAR, 2.0) == (1.0, 0)


def test_robot_frame_rotation():
    rows = to_robot_frame([MovingPerson(1.0, 2.0, 1.0, 0.0, 0.3)], (1.0, 1.0, math.pi / 2))
    assert np.allclose(rows, [[1.0, 0.0, 0.0, -1.0, 0.3]])


def test_tracks_give_velocities_and_forget_old_people():
    tracks = PersonTracks(window_s=1.0, max_age_s=0.6)
    for i in range(11):                                    # track 4 walks +x at 1 m/s, 10 Hz
        tracks.update(10.0 + 0.1 * i, [(4, 0.1 * i, 2.0)])
    (p,) = tracks.current(11.1)
    assert math.isclose(p.vx_mps, 1.0) and math.isclose(p.vy_mps, 0.0, abs_tol=1e-9)
    assert math.isclose(p.x_m, 1.1)                         # extrapolated 0.1 s past the last sighting
    assert tracks.current(12.0) == []


def test_scan_movers_find_a_walking_blob_and_not_the_wall():
    movers = ScanMovers(min_updates=3, min_speed_mps=0.3)
    wall = np.column_stack((np.full(40, 3.0), np.linspace(-2.0, 2.0, 40)))       # 4 m wall, 0.1 m apart
    for k in range(6):                                     # a 0.3 m blob walking +y at 1 m/s, 10 Hz scans
        blob = np.column_stack((np.full(4, 1.5), np.linspace(-1.0, -0.7, 4) + 0.1 * k))
        movers.update(0.1 * k, (0.0, 0.0, 0.0), np.vstack((blob, wall)))
    (m,) = movers.current()
    assert m.source == 'scan' and abs(m.vy_mps - 1.0) < 1e-6 and abs(m.vx_mps) < 1e-6
    assert abs(m.x_m - 1.5) < 1e-6


def _body(y_from, width=0.3, x=1.5, n=4):
    """A body's scan returns 1.5 m ahead (robot at the origin facing +x): n points along y, in beam order."""
    return np.column_stack((np.full(n, x), np.linspace(y_from, y_from + width, n)))


def test_a_walker_merging_with_someone_standing_coasts_then_is_forgotten():
    # fresh15_alcove_wait (belief/belief, seed 16, episode 0): the target walking out of the alcove
    # passed a bystander standing 0.3 m from the robot; within gap_m of them it made one blob with
    # them, too wide for a person, and vanished from the prediction (navigation's pause ended).
    # Here a walker (0.3 m wide) walks +y at 1 m/s (10 Hz scans) towards someone standing at
    # y = 0 .. 0.45.
    movers = ScanMovers(coast_s=0.5)
    standing = _body(0.0, width=0.45, n=6)
    for k in range(6):                     # walker at y = -1.0 .. -0.5 (0.2 m or more from them)
        movers.update(0.1 * k, (0.0, 0.0, 0.0), np.vstack((_body(-1.0 + 0.1 * k), standing)))
    (walker,) = movers.current()
    assert abs(walker.vy_mps - 1.0) < 1e-6 and abs(walker.y_m + 0.35) < 1e-6
    # At 0.6 s the walker's returns end 0.1 m from theirs: one blob 0.85 m wide, no candidate.
    merged = np.vstack((_body(-0.4), standing))
    assert movers.candidates(merged, np.ones(len(merged), dtype=bool)) == []
    movers.update(0.6, (0.0, 0.0, 0.0), merged)
    # The walker is carried on at its velocity for coast_s after its last sighting (0.5 s) ...
    (walker,) = movers.current()
    assert abs(walker.y_m + 0.25) < 1e-6 and abs(walker.vy_mps - 1.0) < 1e-6
    movers.update(1.0, (0.0, 0.0, 0.0), standing)      # 0.5 s unseen: still carried on
    (walker,) = movers.current()
    assert abs(walker.y_m - 0.15) < 1e-6
    # ... and forgotten once unseen longer (the robot does not yield to a ghost).
    movers.update(1.1, (0.0, 0.0, 0.0), standing)
    assert movers.current() == []


def test_a_coasting_walker_found_again_is_the_same_mover():
    movers = ScanMovers(coast_s=0.5)
    for k in range(5):                                           # walking +y at 1 m/s
        movers.update(0.1 * k, (0.0, 0.0, 0.0), _body(-1.0 + 0.1 * k, x=2.0))
    movers.update(0.5, (0.0, 0.0, 0.0), np.zeros((0, 2)))        # one scan without it (hidden)
    movers.update(0.6, (0.0, 0.0, 0.0), _body(-0.4, x=2.0))      # where it walked to
    (walker,) = movers.current()                                 # a mover at once, not 3 scans anew
    assert abs(walker.y_m + 0.25) < 1e-6 and abs(walker.vy_mps - 1.0) < 1e-6


def _drive(controller, t, people=(), target=None, v=0.0):
    """One update at t: the robot at the origin facing +x (measured speed v), people by track."""
    from person_follower.control import NavFeedback, PeopleFrame, Prediction, RobotPose, Scan

    def predict(now_s):
        return Prediction(now_s, True, goal_xy=(6.0, 0.0), lpp_xy=(6.0, 0.0), confidence=0.9)
    return controller.update(t, RobotPose(t, 0.0, 0.0, 0.0, v, 0.0), PeopleFrame(t, target, people=people),
                             predict, NavFeedback(), Scan(t, [8.0] * 360, -math.pi, 2 * math.pi / 360))


def test_the_follower_yields_to_a_walker_crossing_its_way():
    from person_follower.control import ControllerConfig, FollowerController, TargetObservation
    controller = FollowerController(ControllerConfig())
    target = TargetObservation(320.0, 30000.0, (3.0, 0.0), 3.0)        # far: eq. 9 drives at full speed
    t = 0.0
    for _ in range(30):
        t = round(t + 0.05, 6)
        out = _drive(controller, t, ((1, 3.0, 0.0),), target)
    assert out.cmd_v_mps > 0.5
    for k in range(12):                          # track 2 walks across at 1 m/s, from 1.5 m to the right
        t = round(t + 0.05, 6)
        out = _drive(controller, t, ((1, 3.0, 0.0), (2, 1.2, -1.5 + 0.05 * k)), target)
    # slower than the 0.6 m/s it drove at, to let the walker cross first (the base brakes at 1.5 m/s^2)
    assert out.cmd_v_mps < 0.5 and ('slowing' in out.note or 'yielding' in out.note), out


def _in_lpp():
    """The predictive strategy's controller after 1 s tracking the target 3 m ahead and 0.5 s without
    it: a confident prediction took it straight to LPP (navigation drives). Returns it and the time."""
    from person_follower.control import ControllerConfig, FollowerController, State, TargetObservation
    controller = FollowerController(ControllerConfig(strategy='predictive'))
    target = TargetObservation(320.0, 30000.0, (3.0, 0.0), 3.0)
    t = 0.0
    for _ in range(20):
        t = round(t + 0.05, 6)
        _drive(controller, t, ((1, 3.0, 0.0),), target)
    for _ in range(10):
        t = round(t + 0.05, 6)
        out = _drive(controller, t, ())
    assert out.state == State.LPP and not out.publish_cmd
    return controller, t


def test_navigation_is_paused_for_a_walker_in_the_way():
    controller, t = _in_lpp()
    for k in range(8):                           # driving at 0.5 m/s, someone walks at it from 1.5 m
        t = round(t + 0.05, 6)
        out = _drive(controller, t, ((5, 1.5 - 0.05 * k, 0.0),), v=0.5)
    assert out.publish_cmd and (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0)
    assert out.note.startswith('navigation paused')


def test_a_navigation_pause_holds_while_the_robot_stands():
    """The pause is judged at the speed navigation would take, not at the robot's measured 0."""
    controller, t = _in_lpp()
    for k in range(13):                          # standing; a walker crosses 0.9 m ahead at 1 m/s, from 1 m right
        t = round(t + 0.05, 6)
        out = _drive(controller, t, ((6, 0.9, -1.0 + 0.05 * k),), v=0.0)
        if k >= 5:      # a velocity from 0.2 s of sightings on; navigation speeding up would meet them
            assert out.publish_cmd and (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0), (k, out)
            assert out.note.startswith('navigation paused'), out.note
    for k in range(12):                          # past, 1.5 m to the left and walking on: navigation drives
        t = round(t + 0.05, 6)
        out = _drive(controller, t, ((6, 0.9, 1.5 + 0.05 * k),), v=0.0)
    assert not out.publish_cmd, out


def test_navigation_is_not_paused_for_someone_standing_beside_its_way():
    """A person standing 1.2 m ahead and 0.4 m to the side (the corridor bystander of
    paper_distractors, as a follow_distractors run met them in LPP) is in the way of the straight
    line, not of navigation's plan round them: waiting for them to pass would never end."""
    from person_follower.control import ControllerConfig, FollowerController, State, TargetObservation
    controller = FollowerController(ControllerConfig(strategy='predictive'))
    target = TargetObservation(320.0, 30000.0, (3.0, 0.0), 3.0)
    t = 0.0
    for _ in range(20):
        t = round(t + 0.05, 6)
        _drive(controller, t, ((1, 3.0, 0.0),), target)
    for _ in range(10):
        t = round(t + 0.05, 6)
        out = _drive(controller, t, ())
    assert out.state == State.LPP and not out.publish_cmd
    for k in range(20):                          # standing still, 1 s of sightings
        t = round(t + 0.05, 6)
        out = _drive(controller, t, ((7, 1.2, -0.4),), v=0.0)
        assert not out.publish_cmd, (k, out)
    for k in range(12):                          # the same person walks at the robot: paused
        t = round(t + 0.05, 6)
        out = _drive(controller, t, ((7, 1.2 - 0.05 * k, -0.4),), v=0.0)
    assert out.publish_cmd and (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0), out
    assert out.note.startswith('navigation paused'), out.note


def test_navigation_is_paused_while_someone_stands_at_arm_length_behind_the_robot():
    """corner_occluder episode 29 (paper/lr, seed 1): in LPP the robot stood with the branch walker
    waiting 0.03 m behind it; the pause held only for walkers, so navigation drove off at
    0.03-0.15 m/s as they set off past it (0.024 m while moving). Anyone at arm's length
    (arm_length_m, 0.2 m), standing too, pauses navigation; 0.3 m away they do not."""
    for gap_m, paused in ((0.05, True), (0.3, False)):
        controller, t = _in_lpp()
        for k in range(6):
            t = round(t + 0.05, 6)
            out = _drive(controller, t, ((8, -(0.25 + 0.25 + gap_m), 0.0),), v=0.0)
        assert out.publish_cmd == paused, (gap_m, out)
        if paused:
            assert (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0)
            assert out.note.startswith('navigation paused: someone 0.05 m away'), out.note


def _gap_when_standing(v, distance, walker_mps, decel, reaction_s, cos_b=1.0, dt=1e-3):
    """The gap (m, beyond both radii) left when a robot driving v (cos_b of it towards the walker),
    braking at decel after reaction_s, stands, the walker walking straight at it all along."""
    t, gap = 0.0, distance - 2 * R
    while v > 0.0:
        gap -= (walker_mps + cos_b * v) * dt
        t += dt
        if t >= reaction_s:
            v = max(0.0, v - decel * dt)
    return gap


def test_the_approach_limit_lets_the_robot_stand_before_a_walker_who_turns_at_it():
    from person_follower.control.crossing import approach_speed_limit
    # A walker 2 m ahead walking at 1.2 m/s across the robot's line (90 degrees off it): constant
    # velocity says they pass, but they may turn at the robot at once. At the limit, braking at
    # 1.5 m/s^2 after 0.1 s, the robot stands just as the gap has closed to the clearance.
    limit, who = approach_speed_limit(person(2.0, 0.0, 0.0, 1.2), R, CLEAR, 1.5, 0.1)
    assert who == 0 and 0.5 < limit < 1.2
    assert abs(_gap_when_standing(limit, 2.0, 1.2, 1.5, 0.1) - CLEAR) < 0.01
    assert _gap_when_standing(limit + 0.1, 2.0, 1.2, 1.5, 0.1) < CLEAR
    # half the heading towards them (60 degrees off the line): only that part of the robot's travel counts
    x, y = 2.0 * 0.5, 2.0 * math.sqrt(0.75)
    oblique, _ = approach_speed_limit(person(x, y, -1.2, 0.0), R, CLEAR, 1.5, 0.1)
    assert oblique > limit and abs(_gap_when_standing(oblique, 2.0, 1.2, 1.5, 0.1, cos_b=0.5) - CLEAR) < 0.01
    # closer than the walker covers in the reaction time: stand
    assert approach_speed_limit(person(0.8, 0.0, 0.0, 1.2), R, CLEAR, 1.5, 0.1) == (0.0, 0)


def test_the_approach_limit_ignores_who_stands_walks_away_or_is_behind():
    from person_follower.control.crossing import approach_speed_limit
    far = (math.inf, -1)
    assert approach_speed_limit(person(1.5, 0.0), R, CLEAR, 1.5, 0.1) == far                  # standing
    assert approach_speed_limit(person(1.5, 0.0, 1.2, 0.0), R, CLEAR, 1.5, 0.1) == far        # the target ahead
    assert approach_speed_limit(person(1.5, 0.0, 1.0, 1.0), R, CLEAR, 1.5, 0.1) == far        # 45 degrees off away
    assert approach_speed_limit(person(-1.5, 0.0, 1.2, 0.0), R, CLEAR, 1.5, 0.1) == far       # behind, closing
    assert approach_speed_limit(person(1.5, 0.0, 0.5, 1.0), R, CLEAR, 1.5, 0.1)[1] == 0       # 63 degrees off: counts


def test_navigation_is_paused_for_a_walker_who_may_turn_at_the_robot():
    """corner_occluder episode 14 (seed 1, all three methods): in LOP handed to navigation, the
    robot drove 0.69 m/s with the branch walker 1.34 m away at (1.16, -0.68) m, walking (-0.61,
    -0.83) m/s: past the robot's right at constant velocity, so nothing paused it; 0.1 s later the
    walker turned along the corridor at the robot, which braked too late and touched them
    (closest approach -0.003 m). Standing before such a turn allows about 0.45 m/s there."""
    controller, t = _in_lpp()
    for k in range(21):                          # 1 s of sightings of the walker's straight line
        t = round(t + 0.05, 6)
        back = 0.05 * (20 - k)
        out = _drive(controller, t, ((8, 1.16 + 0.61 * back, -0.68 + 0.83 * back),), v=0.69)
    assert out.publish_cmd and (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0), out
    assert out.note.startswith('navigation paused: a walker approaching'), out.note


def test_the_follower_slows_for_a_walker_who_may_turn_at_it_but_not_for_its_target():
    from person_follower.control.safety import SafetyLayer, SafetyLimits
    walker = person(1.16, -0.68, -0.61, -0.83)
    layer = SafetyLayer(SafetyLimits(max_linear_mps=1.4))
    layer.last_v_mps, layer.last_s = 0.69, -0.04
    v, _, note = layer.filter(0.0, 0.69, 0.0, None, people=walker, reaction_s=0.06)
    assert abs(v - (0.69 - 1.5 * 0.04)) < 1e-9 and 'slowing to 0.54 m/s for a walker approaching' in note, (v, note)
    layer = SafetyLayer(SafetyLimits(max_linear_mps=1.4))
    layer.last_v_mps, layer.last_s = 0.69, -0.04
    v, _, note = layer.filter(0.0, 0.69, 0.0, None, people=walker, target_xy=(1.16, -0.68), reaction_s=0.06)
    assert v == 0.69 and note == '', (v, note)


def _wall_and_walker_scan(t, walker_x):
    """A 360-beam scan from the robot at (1, 1) facing +x: a wall along y = 3 and a walker
    (radius 0.22) 0.25 m off it, at (walker_x, 2.75), all in the robot frame."""
    from person_follower.control import Scan
    beams = 360
    increment = 2 * math.pi / beams
    ranges = []
    centre = np.array([walker_x - 1.0, 1.75])
    for k in range(beams):
        b = -math.pi + k * increment
        d = np.array([math.cos(b), math.sin(b)])
        r = 2.0 / d[1] if d[1] > 1e-9 else math.inf                    # the wall at y = 2 (robot frame)
        along = float(centre @ d)
        miss = float(centre @ centre) - along * along
        if along > 0 and miss <= 0.22 ** 2:
            r = min(r, along - math.sqrt(0.22 ** 2 - miss))
        ranges.append(r if r <= 10.0 else math.inf)
    return Scan(t, ranges, -math.pi, increment, range_max_m=10.0)


def test_a_walker_along_a_wall_is_a_scan_mover_once_the_map_explains_the_wall():
    """corner_occluder episode 28: the branch walker, 0.25 m off the corridor's wall, made one blob
    with the wall, too wide for a person: unseen by the scan (the camera looked elsewhere) until
    0.1 m from the robot. With the map's walls taken out first, they are a mover."""
    from follower_nav.map_io import OccupancyMap
    from person_follower.control import ControllerConfig, FollowerController, RobotPose
    data = np.zeros((60, 60), dtype=np.int8)          # 6 x 6 m of 0.1 m cells; the wall: row 30 (y 3.0-3.1)
    data[30, :] = 100
    found, last_seen_s = {}, {}
    for with_map in (False, True):
        controller = FollowerController(ControllerConfig())
        if with_map:
            controller.set_map(OccupancyMap(data, 0.1))
        people = None
        for k in range(6):
            t = 0.1 * k
            people = controller._people_around(t, RobotPose(t, 1.0, 1.0, 0.0), _wall_and_walker_scan(t, 4.0 - 0.1 * k))
        found[with_map] = people
        last_seen_s[with_map] = [b['seen_s'] for b in controller.scan_movers.blobs]
    # Without the map, this last scan (0.5 s) has the walker and the wall in one blob: the walker is
    # not in it, and what is reported is the mover of the scans before (apart from the wall there),
    # carried on since 0.4 s (ScanMovers.coast_s); where they stay one blob, it would be lost.
    assert len(found[False]) == 1 and last_seen_s[False] == [0.4]
    assert last_seen_s[True] == [0.5]
    (x, y, vx, vy, _), = found[True]
    assert abs(x - (3.5 - 1.0)) < 0.15 and abs(y - 1.75) < 0.15 and abs(vx + 1.0) < 0.2 and abs(vy) < 0.2
