"""The controller's core under faults: the clock jumping back, inputs from the future."""
import math

from person_follower.control import (ControllerConfig, FollowerController, NavFeedback, PeopleFrame, RobotPose,
                                     Scan, State, TargetObservation)
from person_follower.control.safety import Watchdog

TARGET = TargetObservation(center_u_px=320.0, box_area_px=60000.0, position_xy=(3.0, 0.0), distance_m=3.0)
FREE_SCAN = [8.0] * 360


def update(controller, t, stamp=None, target=TARGET):
    stamp = t if stamp is None else stamp
    return controller.update(t, RobotPose(stamp, 0.0, 0.0, 0.0), PeopleFrame(stamp, target), None, NavFeedback(),
                             Scan(stamp, FREE_SCAN, -math.pi, 2 * math.pi / 360))


def test_watchdog_names_inputs_from_the_future():
    watchdog = Watchdog({'people': 0.25})
    assert watchdog.stale(10.0, {'people': 9.9}) == ''
    assert watchdog.stale(10.0, {'people': 10.04}) == ''            # within 0.05 s: clock noise
    assert watchdog.stale(10.0, {'people': 30.0}) == 'people from 20.00 s in the future'
    assert watchdog.stale(10.0, {'people': 9.7}) == 'people stale (0.30 s > 0.25 s)'


def test_clock_jumping_back_stops_then_resumes_on_fresh_frames():
    controller = FollowerController(ControllerConfig())
    for i in range(1, 21):                                         # tracking at 20 Hz, 100.05 .. 101.0 s
        out = update(controller, 100.0 + 0.05 * i)
    assert out.state == State.TRACKING and out.cmd_v_mps > 0.0
    # A bag played again: the clock is back at 2.0 s; the latest inputs still carry ~101 s.
    out = update(controller, 2.0, stamp=101.0)
    assert out.state == State.STOPPED and out.reason == 'clock jumped back by 99.00 s'
    assert (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0) and out.publish_cmd
    out = update(controller, 2.05, stamp=101.0)                    # nothing new yet: inputs from the future
    assert out.state == State.STOPPED and out.note.startswith('watchdog: people from 98.95 s in the future')
    out = update(controller, 2.1)                                  # fresh frames of the new timeline
    assert out.state == State.TRACKING and out.reason == 'target re-identified in STOPPED'
    assert out.last_observed_xy == (3.0, 0.0)


def test_after_a_clock_jump_a_target_not_re_identified_is_searched_for():
    # fault_time_jump: after the jump the target stood close in front of the stopped robot and the
    # identifier did not re-identify it; the controller waited in STOPPED for ever. Now, once the inputs
    # are fresh, a target not in view for restart_search_after_s is searched for.
    controller = FollowerController(ControllerConfig(restart_search_after_s=1.0))
    for i in range(1, 21):                                         # tracking, 100.05 .. 101.0 s
        out = update(controller, 100.0 + 0.05 * i)
    assert out.state == State.TRACKING
    out = update(controller, 2.0, stamp=101.0)
    assert out.state == State.STOPPED and out.reason == 'clock jumped back by 99.00 s'
    out = update(controller, 2.05, stamp=101.0)                    # inputs from the future: no clock yet
    assert out.state == State.STOPPED
    t = 2.1
    for i in range(20):                                            # fresh inputs, the target not identified
        t = round(2.1 + 0.05 * i, 6)
        out = update(controller, t, target=None)
        assert out.state == State.STOPPED and (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0)
    out = update(controller, round(t + 0.05, 6), target=None)     # 1.0 s of fresh inputs
    assert out.state == State.SEARCHING
    assert out.reason == 'clock jumped back 1.1 s ago; target not in view for 1.0 s: searching'
    assert out.cmd_w_radps != 0.0 and out.publish_cmd
    out = update(controller, round(t + 0.1, 6))                    # the target in view again
    assert out.state == State.TRACKING and out.reason == 'target re-identified in SEARCHING'


def test_a_clock_jump_before_the_target_was_acquired_or_after_giving_up_searches_for_nobody():
    # INIT waits for the operator's target as before; a follower that had given up (searched in vain)
    # stays stopped: only a jump that interrupted following or a recovery starts a search.
    waiting = FollowerController(ControllerConfig())
    given_up = FollowerController(ControllerConfig(search_timeout_s=0.5, close_loss_distance_m=5.0))
    for i in range(1, 11):
        update(waiting, 10.0 + 0.05 * i, target=None)
        out = update(given_up, 10.0 + 0.05 * i)
    t = 10.5
    while out.state != State.STOPPED:
        t = round(t + 0.05, 6)
        out = update(given_up, t, target=None)
    for controller, state in ((waiting, State.INIT), (given_up, State.STOPPED)):
        out = update(controller, 2.0, stamp=t)
        for i in range(1, 60):                                     # 3 s of fresh inputs, nobody in view
            out = update(controller, round(2.0 + 0.05 * i, 6), target=None)
            assert out.state == state


def test_clock_noise_is_not_a_jump():
    controller = FollowerController(ControllerConfig())
    for t in (1.0, 1.05, 1.1):
        out = update(controller, t)
    out = update(controller, 1.09, stamp=1.09)                      # 10 ms back: the same timeline
    assert out.state == State.TRACKING


def test_a_watchdog_stop_resumes_the_interrupted_recovery():
    controller = FollowerController(ControllerConfig())
    for i in range(1, 11):
        out = update(controller, 0.05 * i)
    for i in range(11, 30):                                        # the target walks out of view
        out = update(controller, 0.05 * i, target=None)
    assert out.state == State.LOP
    robot = RobotPose(1.5, 0.0, 0.0, 0.0)
    scan = Scan(1.5, FREE_SCAN, -math.pi, 2 * math.pi / 360)
    out = controller.update(1.5, robot, PeopleFrame(1.0, None), None, NavFeedback(), scan)   # people 0.5 s old
    assert out.state == State.STOPPED and out.reason.startswith('inputs failed: people stale')
    assert (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0)
    out = update(controller, 1.55, target=None)                    # the detector is back
    assert out.state == State.LOP and out.reason == 'inputs fresh again: resuming LOP'
    assert out.last_observed_xy == (3.0, 0.0)


def test_a_stop_after_searching_in_vain_does_not_resume():
    controller = FollowerController(ControllerConfig(search_timeout_s=0.5, close_loss_distance_m=5.0))
    for i in range(1, 11):
        out = update(controller, 0.05 * i)
    t = 0.5
    while out.state != State.STOPPED:
        t = round(t + 0.05, 6)
        out = update(controller, t, target=None)
        assert t < 5.0
    assert out.reason.startswith('target not found after searching')
    out = update(controller, t + 0.05, target=None)
    assert out.state == State.STOPPED


def test_aging_inputs_scale_the_speed_down_before_the_stop():
    watchdog = Watchdog({'people': 0.3, 'scan': 0.3})
    assert watchdog.speed_scale(10.0, {'people': 9.9, 'scan': 10.0}, 0.5) == (1.0, '')     # 0.1 s < 0.15 s
    scale, oldest = watchdog.speed_scale(10.0, {'people': 9.75, 'scan': 9.95}, 0.5)       # 0.25 s of 0.15..0.3
    assert oldest == 'people' and abs(scale - 1.0 / 3.0) < 1e-9
    assert watchdog.speed_scale(10.0, {'people': 9.75}, 1.0) == (1.0, '')                  # slowdown off


def test_a_stopping_camera_brakes_the_robot_before_the_timeout():
    # 20 Hz: each command drives the base until the next one arrives, 0.05 + 0.02 s later, so the
    # frames are judged 0.07 s older than they are (Watchdog); the slowdown runs from 0.195 s
    # (0.65 x 0.3 s) of that age to the stop at 0.3 s.
    controller = FollowerController(ControllerConfig())
    for i in range(1, 41):                                          # 2 s of tracking at 20 Hz: full speed
        out = update(controller, 0.05 * i)
    assert out.cmd_v_mps > 0.5
    last_frame_s = 2.0
    commands = []
    for i in range(1, 9):                                           # the camera stops: frames stay at 2.0 s
        t = round(last_frame_s + 0.05 * i, 6)
        out = controller.update(t, RobotPose(t, 0.0, 0.0, 0.0), PeopleFrame(last_frame_s, TARGET), None,
                                NavFeedback(), Scan(t, FREE_SCAN, -math.pi, 2 * math.pi / 360))
        commands.append((round(t - last_frame_s, 2), out.cmd_v_mps, out.state))
    by_age = {age: (v, state) for age, v, state in commands}
    assert by_age[0.1][0] > 0.5                                     # 0.17 s: full speed
    assert 0.0 < by_age[0.15][0] <= 0.6 * 0.08 / 0.105 + 1e-9       # 0.22 s: braking, 76 % of the limit
    assert 0.0 < by_age[0.2][0] <= 0.6 * 0.03 / 0.105 + 1e-9        # 0.27 s: 29 % left
    assert by_age[0.25] == (0.0, State.STOPPED)                     # 0.32 s > 0.3 s: stopped
    # (the zero reaches the base 0.27 s after the frame)
    assert out.reason == 'inputs failed: people stale (0.25 + 0.07 s > 0.30 s)'


def test_a_restarted_controller_searches_for_a_target_out_of_view():
    # The controller was killed at a corner and respawned: the target stands out of the camera's
    # view. A fresh controller would wait in INIT for ever; a restarted one searches after 1 s.
    fresh = FollowerController(ControllerConfig())
    restarted = FollowerController(ControllerConfig(restart_search_after_s=1.0))
    restarted.resume_after_restart()
    for i in range(0, 20):                                         # 500.0 .. 500.95 s: nobody in view
        t = 500.0 + 0.05 * i
        out_fresh, out = update(fresh, t, target=None), update(restarted, t, target=None)
        assert out.state == State.INIT and out_fresh.state == State.INIT
    out_fresh, out = update(fresh, 501.0, target=None), update(restarted, 501.0, target=None)
    assert out_fresh.state == State.INIT
    assert out.state == State.SEARCHING
    assert out.reason == 'restarted after the target was acquired; not in view for 1.0 s: searching'
    assert out.cmd_w_radps != 0.0 and out.publish_cmd                # it turns to look
    out = update(restarted, 501.05)                                # the target comes into view
    assert out.state == State.TRACKING and out.reason == 'target re-identified in SEARCHING'


def test_a_restarted_controller_that_sees_the_target_tracks_at_once():
    restarted = FollowerController(ControllerConfig())
    restarted.resume_after_restart()
    out = update(restarted, 42.0)
    assert out.state == State.TRACKING and out.reason == 'target identified'


def test_a_dead_localizer_stops_the_robot_by_its_own_liveness_not_the_post_dated_transform():
    # map -> odom arrives with every scan (10 Hz) until 2.0 s, then the localizer dies. The pose
    # itself stays good (its transform is post-dated 0.3 s; odometry goes on); the arrivals age as
    # any input: the zero must be at the base within 0.3 s of the last one, i.e. at the first
    # cycle where age + 0.05 s period + 0.02 s latency > 0.3 s: 2.25 s (0.25 + 0.07 = 0.32 s).
    controller = FollowerController(ControllerConfig())
    out = None
    for i in range(1, 41):
        t = round(0.05 * i, 6)
        localized_s = math.floor(t * 10 + 1e-9) / 10
        out = controller.update(t, RobotPose(t, 0.0, 0.0, 0.0, localized_s=localized_s), PeopleFrame(t, TARGET),
                                None, NavFeedback(), Scan(t, FREE_SCAN, -math.pi, 2 * math.pi / 360))
    assert out.state == State.TRACKING and out.cmd_v_mps > 0.5
    states = {}
    for i in range(1, 7):
        t = round(2.0 + 0.05 * i, 6)
        out = controller.update(t, RobotPose(t, 0.0, 0.0, 0.0, localized_s=2.0), PeopleFrame(t, TARGET),
                                None, NavFeedback(), Scan(t, FREE_SCAN, -math.pi, 2 * math.pi / 360))
        states[round(t - 2.0, 2)] = (out.cmd_v_mps, out.state)
    assert states[0.1][1] == State.TRACKING and states[0.1][0] > 0.5          # 0.17 s: full speed
    assert states[0.2][1] == State.TRACKING and 0.0 < states[0.2][0] < 0.2    # 0.27 s: braking
    assert states[0.25] == (0.0, State.STOPPED)
    assert out.reason == 'inputs failed: localization stale (0.25 + 0.07 s > 0.30 s)'
    # A pose without the arrival (a static map -> odom, the lockstep runner) is not judged on it.
    assert Watchdog({'localization': 0.3}, optional=('localization',)).stale(10.0, {}) == ''
    assert Watchdog({'localization': 0.3}, optional=('localization',)).stale(10.0, {'localization': None}) \
        == 'no localization'


def _walker_scan(t, walker_x, walker_y=0.0, radius=0.22, beams=360):
    """A free 360-beam scan but for one walker (radius 0.22 m) at (walker_x, walker_y), robot frame."""
    increment = 2 * math.pi / beams
    ranges = []
    for k in range(beams):
        b = -math.pi + k * increment
        along = walker_x * math.cos(b) + walker_y * math.sin(b)
        miss = walker_x ** 2 + walker_y ** 2 - along * along
        ranges.append(along - math.sqrt(radius ** 2 - miss) if along > 0 and miss <= radius ** 2 else 8.0)
    return Scan(t, ranges, -math.pi, increment)


def test_after_a_clock_jump_the_people_seen_before_it_are_forgotten():
    # fault_time_jump: a walker the scan saw before a 20 s jump back still stood 'at arm's length'
    # after it (the scan movers were not updated again until the clock passed the jump's start): the
    # robot stood 18 s, 'standing: someone 0.16 m away at (0.7, 0.0) m'.
    controller = FollowerController(ControllerConfig())
    for k in range(8):                      # a walker coming at the robot, 1.4 -> 0.7 m ahead, at 1 m/s
        t = 100.0 + 0.1 * k
        people = controller._people_around(t, RobotPose(t, 0.0, 0.0, 0.0), _walker_scan(t, 1.4 - 0.1 * k))
    assert len(people) == 1 and 0.3 < people[0, 0] < 0.8 and people[0, 2] < -0.5   # the blob's near side
    update(controller, 100.7, stamp=100.7)                         # (its scan is the one above: not newer)
    out = update(controller, 80.8, stamp=100.7)                    # the clock back by 20 s
    assert out.state == State.STOPPED and out.reason.startswith('clock jumped back')
    # The new timeline's scans: nobody there any more.
    for k in range(3):
        t = 80.85 + 0.1 * k
        free = Scan(t, FREE_SCAN, -math.pi, 2 * math.pi / 360)
        people = controller._people_around(t, RobotPose(t, 0.0, 0.0, 0.0), free)
    assert len(people) == 0


def _run_stop_chain(controller, t0, steps, latency_s, target_seen, nav_mps, odometry_speed):
    """The stop chain in lockstep, shared by the two cases below: the controller at 20 Hz -> cmd_vel_mux
    (config/cmd_vel_mux.yaml's follower 50 / 0.25 s and navigation 10 / 0.5 s inputs) -> a base following
    its latest command at 1.5 m/s^2 in 0.01 s steps, each command 0.02 s on its way. The people frames
    reach the controller latency_s after their image; their stamp is the older of colour and depth (the
    depth stops at t0); target_seen(colour stamp) says whether the target is in a frame. Navigation
    commands nav_mps at 10 Hz from 0.1 s after it has a goal. Odometry reports the base's speed when
    odometry_speed, else none. Returns (the last moving command at the base, the robot standing, the
    base's speed at t0, the controller's outputs), times from t0."""
    from follower_nav.velocity_mux import MuxInput, VelocityMux
    step = 0.01
    mux = VelocityMux([MuxInput('follower', 50, 0.25), MuxInput('navigation', 10, 0.5)])
    base_cmd, v, v_t0, goal_s = (0.0, 0.0), 0.0, None, None
    pending, outputs, last_moving_s, standing_s = [], [], None, None
    for k in range(1, steps):
        t = round(k * step, 6)
        if k % 5 == 0:
            colour_s = round(t - latency_s, 6)
            frame = PeopleFrame(min(colour_s, t0), TARGET if target_seen(colour_s) else None)
            robot = RobotPose(t, 0.0, 0.0, 0.0, v, 0.0) if odometry_speed else RobotPose(t, 0.0, 0.0, 0.0)
            scan = Scan(t, FREE_SCAN, -math.pi, 2 * math.pi / 360)
            out = controller.update(t, robot, frame, None, NavFeedback(), scan)
            outputs.append((round(t - t0, 3), out))
            goal_s = t if out.nav_goal is not None else None if out.cancel_nav else goal_s
            if out.publish_cmd:
                pending.append((t + 0.02, mux.command('follower', t, out.cmd_v_mps, out.cmd_w_radps)))
        if goal_s is not None and k % 10 == 0 and t >= goal_s + 0.1:
            pending.append((t + 0.02, mux.command('navigation', t, nav_mps, 0.0)))
        pending.append((t + 0.02, mux.tick(t)))
        for arrival_s, command in [p for p in pending if p[0] <= t + 1e-9]:
            pending.remove((arrival_s, command))
            if command is not None:
                base_cmd = command
                last_moving_s = t - t0 if t > t0 and abs(command[0]) > 1e-6 else last_moving_s
        v += max(-1.5 * step, min(1.5 * step, base_cmd[0] - v))
        v_t0 = v if v_t0 is None and t >= t0 else v_t0
        if t > t0 and standing_s is None and abs(v) < 0.01 and controller.state == State.STOPPED:
            standing_s = t - t0
    return last_moving_s, standing_s, v_t0, outputs


def _stop_chain(latency_s, lost_before_s, lop_mode='navigation', **config):
    """fault_inputs' depth drop-out: the depth stops at T0 = 2.0 s and the target is unseen in the frames
    stamped lost_before_s and less before it (they keep coming); navigation drives at 0.5 m/s once it has a
    goal; odometry reports no motion. See _run_stop_chain."""
    t0 = 2.0
    controller = FollowerController(ControllerConfig(lop_mode=lop_mode, **config))
    return _run_stop_chain(controller, t0, 400, latency_s, lambda colour_s: colour_s <= t0 - lost_before_s,
                           nav_mps=0.5, odometry_speed=False)


def test_a_depth_drop_out_as_navigation_takes_over_still_stands_in_time():
    # fault_inputs, two busy processes: 'depth 5.0 s: standing 0.68 s after the last message, moving command
    # at 0.08 s'. The target was lost as the depth stopped; LOP went to navigation and the controller fell
    # silent, but the mux kept its last (full-speed) command on the base for 0.25 s and navigation's off it:
    # nothing braked the robot before the watchdog's zero. Here 0.65 s before the fix (last moving at 0.06 s),
    # now as when the controller drives the LOP itself.
    # 0 (and this chain's odometry reporting no motion): silent at once, as before the fix
    assert _stop_chain(0.06, 0.3, handover_hold_s=0.0)[1] > 0.6
    direct_last_s, direct_standing_s, _, _ = _stop_chain(0.06, 0.3, lop_mode='direct')
    last_s, standing_s, v_t0, outputs = _stop_chain(0.06, 0.3)
    assert v_t0 > 0.5
    states = [out.state for _, out in outputs]
    assert State.LOP in states and State.STOPPED in states
    handed = [(age, out) for age, out in outputs if out.state == State.LOP and out.nav_goal is None]
    assert handed and all(out.publish_cmd and 'braking navigation' in out.note for _, out in handed)
    assert standing_s <= last_s + v_t0 / 1.5 + 0.04      # fault_inputs' own check: braking from the last command
    assert standing_s <= 0.6                              # issue 14: standing within 0.6 s from 0.6 m/s
    assert abs(standing_s - direct_standing_s) <= 0.02


def test_navigation_keeps_the_base_when_the_inputs_are_fresh_or_the_hand_over_is_past():
    # Fresh inputs: the controller falls silent at the hand-over as before (navigation drives); inputs
    # that age once the base is navigation's (past handover_hold_s) with the robot standing (odometry 0)
    # leave it to navigation (until stale): nothing to brake.
    controller = FollowerController(ControllerConfig(lop_mode='navigation'))
    for i in range(1, 21):
        out = update(controller, 0.05 * i)
    assert out.state == State.TRACKING and out.cmd_v_mps > 0.5
    for i in range(21, 28):                           # fresh frames without the target: lost, LOP by navigation
        out = update(controller, round(0.05 * i, 6), target=None)
    assert out.state == State.LOP and out.publish_cmd is False
    t = round(0.05 * 27, 6)
    for i in range(1, 8):                             # 0.35 s later the people frames age: navigation keeps driving
        out = controller.update(t + 0.05 * i, RobotPose(t + 0.05 * i, 0.0, 0.0, 0.0), PeopleFrame(t + 0.05 * 5, None),
                                None, NavFeedback(), Scan(t + 0.05 * i, FREE_SCAN, -math.pi, 2 * math.pi / 360))
        if out.state == State.LOP:
            assert out.publish_cmd is False


def _navigation_stop_chain(latency_s, nav_mps=0.6, **config):
    """A drop-out while navigation holds the base: the target is lost at 1.0 s (fresh frames without it),
    LOP is handed to navigation, which drives at nav_mps from 1.1 s; at T0 = 2.5 s, long past
    handover_hold_s, the depth stops; odometry reports the base's speed. See _run_stop_chain."""
    controller = FollowerController(ControllerConfig(lop_mode='navigation', **config))
    return _run_stop_chain(controller, 2.5, 500, latency_s, lambda colour_s: colour_s < 1.0,
                           nav_mps=nav_mps, odometry_speed=True)


def test_a_drop_out_while_navigation_drives_stands_in_time():
    # Navigation has held the base for 1.4 s at 0.6 m/s when the depth stops: the aging inputs brake
    # navigation's motion (odometry's speed) as they brake the controller's own commands (issue 14: the
    # robot stops whenever an input it needs is stale, whoever drives; standing within 0.6 s from 0.6 m/s).
    # Silent, the controller left navigation's 0.6 m/s on the base until the watchdog's zero: standing
    # 0.66 s after the last depth image for every latency here; now 0.56 s, as when it drives itself.
    for latency_s in (0.0, 0.06, 0.1):
        last_s, standing_s, v_t0, outputs = _navigation_stop_chain(latency_s)
        assert v_t0 > 0.59
        before = [out for age, out in outputs if -1.0 < age < 0.0]
        assert before and all(out.state == State.LOP and not out.publish_cmd for out in before)   # navigation's
        braking = [out for age, out in outputs if out.state == State.LOP and out.publish_cmd]
        assert braking and all('braking navigation' in out.note for out in braking)
        assert all(b.cmd_v_mps <= a.cmd_v_mps + 1e-9 for a, b in zip(braking, braking[1:]))    # never faster
        assert standing_s <= 0.6
        assert standing_s <= last_s + v_t0 / 1.5 + 0.04


def test_late_inputs_brake_navigation_once_and_a_drop_out_after_them_again():
    # Frames 0.13-0.18 s old on arrival (load) age past the slowdown's start all the time: the controller
    # brakes navigation once, for the slowdown's span, then leaves it the base (before: it kept
    # re-publishing its last command over navigation for as long as they were late); the drop-out ages them
    # further, and it brakes again: standing within 0.6 s of the last frame's arrival.
    for latency_s in (0.13, 0.18):
        last_s, standing_s, v_t0, outputs = _navigation_stop_chain(latency_s)
        assert v_t0 > 0.59
        braking = [age for age, out in outputs if out.state == State.LOP and out.publish_cmd]
        assert braking and braking[0] < -0.5 and max(b for b in braking if b < 0.0) - braking[0] <= 0.25
        assert any(age > 0.0 for age in braking)
        assert standing_s - latency_s <= 0.6


def test_navigation_is_not_braked_when_standing_nor_once_the_inputs_are_fresh_again():
    # A robot standing has nothing to brake: navigation keeps the base (the watchdog stops it if the input
    # goes stale). A late frame that arrives in time ends the braking: navigation drives again.
    outputs = _navigation_stop_chain(0.06, nav_mps=0.0)[3]
    assert outputs[-1][1].state == State.STOPPED
    assert not any(out.publish_cmd for age, out in outputs if out.state == State.LOP and age > -1.0)
    controller = FollowerController(ControllerConfig(lop_mode='navigation'))
    for i in range(1, 21):
        out = update(controller, 0.05 * i)
    for i in range(21, 40):                           # lost: LOP by navigation, which drives at 0.6 m/s
        t = round(0.05 * i, 6)
        out = controller.update(t, RobotPose(t, 0.0, 0.0, 0.0, 0.6, 0.0), PeopleFrame(t, None), None,
                                NavFeedback(), Scan(t, FREE_SCAN, -math.pi, 2 * math.pi / 360))
    assert out.state == State.LOP and not out.publish_cmd
    t = round(0.05 * 39, 6)
    for i in range(1, 4):                             # the frames age (0.20 s at the third cycle): braking
        out = controller.update(t + 0.05 * i, RobotPose(t + 0.05 * i, 0.0, 0.0, 0.0, 0.6, 0.0), PeopleFrame(t, None),
                                None, NavFeedback(), Scan(t + 0.05 * i, FREE_SCAN, -math.pi, 2 * math.pi / 360))
    assert out.state == State.LOP and out.publish_cmd and 'braking navigation' in out.note and out.cmd_v_mps < 0.6
    t2 = round(t + 0.2, 6)                            # a fresh frame: navigation drives again
    out = controller.update(t2, RobotPose(t2, 0.0, 0.0, 0.0, 0.5, 0.0), PeopleFrame(t2, None), None,
                            NavFeedback(), Scan(t2, FREE_SCAN, -math.pi, 2 * math.pi / 360))
    assert out.state == State.LOP and not out.publish_cmd


def _lost_after_missing_frames(latency_s, missing):
    """People frames at 15 Hz (image stamps) reaching the controller (20 Hz) latency_s after their image;
    the target missing in `missing` frames in a row from 0.5 s on. The state it ends in."""
    controller = FollowerController(ControllerConfig(lop_mode='direct'))
    frames = [round(k / 15.0, 4) for k in range(1, 25)]
    without = [f for f in frames if f >= 0.5][:missing]
    state = None
    for k in range(1, 30):
        t = round(0.05 * k, 4)
        arrived = [f for f in frames if f + latency_s <= t + 1e-9]
        if arrived:
            f = arrived[-1]
            state = controller.update(t, RobotPose(t, 0.0, 0.0, 0.0), PeopleFrame(f, None if f in without else TARGET),
                                      None, NavFeedback(), Scan(t, FREE_SCAN, -math.pi, 2 * math.pi / 360)).state
            if state not in (State.INIT, State.TRACKING):
                return state
    return state


def test_frames_that_arrive_late_do_not_count_their_latency_as_time_unseen():
    # fault_inputs' bursts, two busy processes: 'target not seen for 0.32 s', re-identified 0.06 s later. The
    # time unseen was the clock's since the last frame with the target, so a pipeline 0.15 s behind lost the
    # target after 2 frames without it (0.13 s of images), 0.1 s behind after 3; now it takes the frames of
    # lost_timeout_s (0.3 s: 5 frames at 15 Hz) whatever their latency.
    for latency_s in (0.0, 0.1, 0.15):
        assert _lost_after_missing_frames(latency_s, 4) == State.TRACKING
        assert _lost_after_missing_frames(latency_s, 5) == State.LOP
