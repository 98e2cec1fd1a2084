"""The belief recovery strategy on the controller: viewpoints, re-choice rate, the LOP rule."""
import math

from person_follower.control import (ControllerConfig, FollowerController, NavFeedback, NavStatus, PeopleFrame,
                                     Prediction, RobotPose, Scan, State, TargetObservation)
from person_follower.control.strategies import BeliefStrategy, RecoveryContext
from follower_nav.geometry import wrap_angle

DT_S = 0.1


class Rig:
    """A controller at 10 Hz, a free scan, a predictor stub that counts its calls."""

    def __init__(self, predictions, **config):
        self.controller = FollowerController(ControllerConfig(strategy='belief', **config))
        self.t = 0.0
        self.nav = NavFeedback()
        self.predictions = predictions      # callable(now_s, call index) -> Prediction
        self.calls = []
        self.outputs = []

    def predict(self, now_s):
        self.calls.append(now_s)
        return self.predictions(now_s, len(self.calls) - 1)

    def step(self, target=None, n=1):
        for _ in range(n):
            self.t = round(self.t + DT_S, 6)
            out = self.controller.update(self.t, RobotPose(self.t, 0.0, 0.0, 0.0), PeopleFrame(self.t, target),
                                         self.predict, self.nav, Scan(self.t, [8.0] * 360, -math.pi,
                                                                      2 * math.pi / 360))
            self.outputs.append(out)
        return out

    def goals(self):
        return [out.nav_goal for out in self.outputs if out.nav_goal is not None]


def seen(distance_m=3.0):
    return TargetObservation(320.0, 100000.0, (distance_m, 0.0), distance_m)


def viewpoint(xy=(4.0, 2.0), yaw=1.2, near=0.1):
    return lambda now_s, k: Prediction(now_s, True, goal_xy=xy, lpp_xy=(6.0, 3.0), confidence=0.5,
                                       hypotheses_xy=(xy, (1.0, 1.0)), goal_yaw_rad=yaw,
                                       near_last_seen_probability=near)


def lost(rig, distance_m=3.0):
    rig.step(seen(distance_m), n=5)
    for _ in range(20):
        out = rig.step()
        if out.state != State.TRACKING:
            return out
    raise AssertionError('never lost')


def test_lost_goes_to_the_viewpoint_looking_along_its_yaw():
    rig = Rig(viewpoint())
    out = lost(rig)
    assert out.state == State.LPP and 'viewpoint (4.00, 2.00) looking 69 deg' in out.reason
    goal = out.nav_goal
    assert (goal.x_m, goal.y_m) == (4.0, 2.0) and goal.yaw_rad == 1.2


def test_most_likely_near_the_lop_goes_there_first():
    rig = Rig(viewpoint(near=0.7))
    out = lost(rig)
    assert out.state == State.LOP and 'most likely still near the LOP (p=0.70)' in out.reason


def test_a_viewpoint_at_the_lop_goes_to_the_lop_by_eq_10_first():
    # Last seen at (3, 0): the LOP. A viewpoint 1.41 m from it (<= 1.5 m) goes to the LOP by
    # eq. 10 (the robot drives itself: it publishes cmd_vel), one 1.56 m from it straight there.
    rig = Rig(viewpoint(xy=(4.0, 1.0)))
    out = lost(rig)
    assert out.state == State.LOP and 'the viewpoint (4.00, 1.00) is at the LOP' in out.reason
    assert out.publish_cmd and out.nav_goal is None
    assert Rig(viewpoint(xy=(4.1, 1.0))).controller.strategy.lop_viewpoint_radius_m == 1.5
    assert lost(Rig(viewpoint(xy=(4.2, 1.0)))).state == State.LPP


def test_the_strategy_without_a_lop_goes_to_the_viewpoint():
    strategy = BeliefStrategy()
    at_lop = viewpoint(xy=(4.0, 1.0))(0.0, 0)
    assert strategy.on_lost(RecoveryContext(0.0, at_lop, 0, 0.5, 3, lop_xy=(3.0, 0.0))).state == State.LOP
    assert strategy.on_lost(RecoveryContext(0.0, at_lop, 0, 0.5, 3, lop_xy=None)).state == State.LPP
    # Reached the LOP without finding the target: the viewpoint.
    step = strategy.after_lop(RecoveryContext(0.0, at_lop, 0, 0.5, 3, lop_xy=(3.0, 0.0)))
    assert step.state == State.LPP and step.goal_xy == (4.0, 1.0)


def test_the_paper_1m_rule_does_not_apply_to_the_belief():
    rig = Rig(viewpoint())
    out = lost(rig, distance_m=0.8)
    assert out.state == State.LPP


def test_the_viewpoint_is_rechosen_at_least_twice_a_second_and_resent_when_it_moves():
    moving = lambda now_s, k: viewpoint(xy=(4.0 + 0.3 * k, 2.0))(now_s, k)    # noqa: E731
    rig = Rig(moving, viewpoint_period_s=0.4)
    lost(rig)
    start = len(rig.calls)
    rig.step(n=20)                                  # 2 s in LPP
    gaps = [b - a for a, b in zip(rig.calls[start - 1:], rig.calls[start:])]
    assert len(rig.calls) - start >= 4 and max(gaps) <= 0.5 + 1e-9
    goals = rig.goals()
    # Re-sent only once the viewpoint moved more than goal_update_distance_m (0.5 m): every 2nd call.
    assert len(goals) >= 3
    assert all(math.dist(a.xy, b.xy) > 0.5 for a, b in zip(goals, goals[1:]))
    assert all(out.state == State.LPP and not out.publish_cmd for out in rig.outputs[-20:])   # no stop


def test_a_turned_look_direction_is_resent():
    turning = lambda now_s, k: viewpoint(yaw=1.2 if k < 2 else 2.0)(now_s, k)   # noqa: E731
    rig = Rig(turning)
    lost(rig)
    rig.step(n=10)
    yaws = [g.yaw_rad for g in rig.goals()]
    assert yaws[0] == 1.2 and yaws[-1] == 2.0


def test_after_a_viewpoint_the_next_one_then_searching_after_max_viewpoints():
    rig = Rig(viewpoint(), max_viewpoints=2)
    lost(rig)
    for expected in (State.LPP, State.SEARCHING):
        goal = rig.controller.goal
        rig.nav = NavFeedback(NavStatus.SUCCEEDED, goal.goal_id)
        out = rig.step()
        assert out.state == expected, out.reason
    assert 'not found from 2 viewpoints: searching' in out.reason


def test_a_refuted_belief_falls_back_to_the_lop_then_searching():
    refuted = lambda now_s, k: Prediction.failure(now_s, 'belief refuted')      # noqa: E731
    rig = Rig(refuted)
    out = lost(rig)
    assert out.state == State.LOP and 'belief refuted' in out.reason


def test_a_predictor_that_does_not_answer_once_keeps_its_last_viewpoint():
    # Answers once (on the loss), then is too slow: reaching the viewpoint goes on to the (last) viewpoint,
    # not to SEARCHING (the ROS run under load that stopped after "did not answer within 0.20 s").
    slow = lambda now_s, k: viewpoint()(now_s, k) if k < 1 else Prediction.failure(     # noqa: E731
        now_s, 'predictor did not answer within 0.20 s', unanswered=True)
    rig = Rig(slow)
    lost(rig)
    rig.step(n=3)
    goal = rig.controller.goal
    rig.nav = NavFeedback(NavStatus.SUCCEEDED, goal.goal_id)
    out = rig.step()
    assert out.state == State.LPP and 'viewpoint (4.00, 2.00)' in out.reason, out.reason
    # A verdict (the belief refuted) is taken at once.
    refuted = lambda now_s, k: viewpoint()(now_s, k) if k < 1 else Prediction.failure(  # noqa: E731
        now_s, 'belief refuted')
    rig = Rig(refuted)
    lost(rig)
    rig.step(n=3)
    rig.nav = NavFeedback(NavStatus.SUCCEEDED, rig.controller.goal.goal_id)
    assert rig.step().state == State.SEARCHING


def test_a_belief_refuted_on_the_way_drops_the_viewpoint_at_once():
    refuted = lambda now_s, k: viewpoint()(now_s, k) if k < 1 else Prediction.failure(  # noqa: E731
        now_s, 'belief refuted: the camera saw 99 % of it without the target')
    rig = Rig(refuted, viewpoint_period_s=0.4)
    out = lost(rig)
    assert out.state == State.LPP
    lost_s = rig.t
    for _ in range(5):                              # the next ask is due within 0.4 s; no goal reached
        out = rig.step()
        if out.state != State.LPP:
            break
    assert out.state == State.SEARCHING and rig.t - lost_s <= 0.4 + 1e-9, out.reason
    assert out.reason.startswith('viewpoint dropped') and 'belief refuted' in out.reason
    assert out.cancel_nav
    # Unanswered asks are no verdict: the viewpoint is kept (see the test above).


def test_an_unanswered_ask_does_not_keep_a_stale_prediction():
    # The last answer is older than prediction_max_age_s (2 s): the failure is taken.
    slow = lambda now_s, k: viewpoint()(now_s, k) if k < 1 else Prediction.failure(     # noqa: E731
        now_s, 'predictor did not answer within 0.20 s', unanswered=True)
    rig = Rig(slow)
    lost(rig)
    rig.step(n=25)                                  # 2.5 s of re-asking without an answer
    assert not rig.controller.prediction.success and rig.controller.prediction.unanswered


def test_the_strategy_alone():
    strategy = BeliefStrategy()
    context = RecoveryContext(0.0, viewpoint()(0.0, 0), goals_tried=3, confidence_threshold=0.5, max_viewpoints=3)
    assert strategy.after_goal(context).state == State.SEARCHING
    context = RecoveryContext(0.0, viewpoint()(0.0, 0), goals_tried=1, confidence_threshold=0.5, max_viewpoints=3)
    step = strategy.after_goal(context)
    assert step.state == State.LPP and step.goal_xy == (4.0, 2.0)
    assert strategy.goal_index(5) == 0 and not strategy.close_loss_searches


def test_a_viewpoint_looking_at_the_lop_goes_to_the_lop_by_eq_10_first():
    # paper_two_corners episode 31 (seed 1, natural walker): lost at the first corner, the LOP
    # (5.81, 1.73) up the new corridor; the viewpoint (5.12, 0.12), 1.75 m short of it, looking 65 deg,
    # the LOP 67 deg from it: eq. 10 drives to the LOP looking that way (move_base crept to the viewpoint
    # and looked up the corridor 4.4 s after the loss). Looking elsewhere, or farther than 3 m: the viewpoint.
    strategy = BeliefStrategy()

    def on_lost(xy, yaw_deg):
        prediction = Prediction(0.0, True, goal_xy=xy, lpp_xy=(5.8, 4.0), confidence=0.5, hypotheses_xy=(xy,),
                                goal_yaw_rad=math.radians(yaw_deg), near_last_seen_probability=0.0)
        return strategy.on_lost(RecoveryContext(0.0, prediction, 0, 0.5, 6, lop_xy=(5.81, 1.73)))
    step = on_lost((5.12, 0.12), 65.0)
    assert step.state == State.LOP and 'looks at the LOP (2 deg off its look, 1.75 m)' in step.reason
    assert on_lost((5.12, 0.12), 30.0).state == State.LPP         # the LOP 37 deg off its look
    assert on_lost((5.12, 0.12), 160.0).state == State.LPP        # looking into a side room
    assert on_lost((5.6, -1.4), 86.0).state == State.LPP          # 3.14 m short of the LOP
    assert strategy.lop_look_distance_m == 3.0 and strategy.lop_look_angle_rad == 0.5


def test_searching_after_the_belief_drives_on_not_spinning_in_place():
    # Issue 12 (b): SEARCHING after a refuted belief turned in place until the search timed out
    # (paper_distractors episode 18 on c5d5690): the belief strategy inherited the paper's `rotate`
    # search, which never leaves the spot the camera has already seen all round. It searches as the
    # previous work [7] does (`random`: turn, then drive a leg), which moves the camera to new places.
    refuted = lambda now_s, k: viewpoint()(now_s, k) if k < 1 else Prediction.failure(  # noqa: E731
        now_s, 'belief refuted: the camera saw 99 % of it without the target')
    rig = Rig(refuted, viewpoint_period_s=0.4)
    lost(rig)
    out = rig.step(n=5)
    assert out.state == State.SEARCHING and rig.controller.search_mode == 'random'
    searching = [rig.step() for _ in range(100)]          # 10 s
    assert all(o.state == State.SEARCHING for o in searching)
    assert max(o.cmd_v_mps for o in searching) > 0.2      # it drives a leg


def test_no_lop_first_when_the_robot_is_nearer_the_lop_than_the_viewpoint():
    # fresh10_t_right_stop_by_wall episode 4: lost 1.9 m from the target standing at the LOP, the viewpoint
    # 2.1 m from the LOP looking at it: the drive to the LOP (eq. 10) would go the other way, to 0.7 m of a
    # target too near to re-identify. Farther from the LOP than the viewpoint, the LOP is still on the way.
    strategy = BeliefStrategy()
    looking = viewpoint(xy=(1.0, 0.0), yaw=0.0)(0.0, 0)          # 2 m short of the LOP (3, 0), looking at it
    behind = RecoveryContext(0.0, looking, 0, 0.5, 3, lop_xy=(3.0, 0.0), robot_xy=(-1.0, 0.0))
    assert strategy.on_lost(behind).state == State.LOP
    nearer = RecoveryContext(0.0, looking, 0, 0.5, 3, lop_xy=(3.0, 0.0), robot_xy=(1.5, 0.5))
    step = strategy.on_lost(nearer)
    assert step.state == State.LPP and step.goal_xy == (1.0, 0.0) and 'nearer it than the viewpoint' in step.reason
    assert strategy.on_lost(RecoveryContext(0.0, looking, 0, 0.5, 3, lop_xy=(3.0, 0.0))).state == State.LOP
    # A look from where the robot stands (as far from the LOP as the robot): the LOP by eq. 10 looks past it.
    here = RecoveryContext(0.0, looking, 0, 0.5, 3, lop_xy=(3.0, 0.0), robot_xy=(1.0, 0.0))
    assert strategy.on_lost(here).state == State.LOP


def test_the_lop_last_stretch_turns_to_the_belief_look_and_the_look_ends_the_lop():
    # identity_lookalike_junction seed 15 episode 4: lost as the target turned a corner north; eq. 10 drove
    # to the LOP facing east, the target walking up the north corridor 86 deg to the side when the LOP was
    # reached. Within lop_turn_distance_m (1 m) of the LOP the belief's look, from a viewpoint within 1 m of
    # the robot, turns the camera; reaching the look ends the LOP (the next viewpoint). The paper's strategy,
    # the look farther than 1 m, or a look the camera has already (within view_half_angle_rad): eq. 10.
    def run(strategy, robot_x, look_deg, yaw_after=None):
        # (the paper's 1 m rule, lost 0.7 m away, would search at once)
        controller = FollowerController(ControllerConfig(strategy=strategy, close_loss_distance_m=0.5))
        look = lambda now_s: Prediction(now_s, True, goal_xy=(robot_x + 0.2, 0.2), lpp_xy=(3.0, 4.0),  # noqa: E731
                                        confidence=0.5, goal_yaw_rad=math.radians(look_deg),
                                        near_last_seen_probability=0.0)
        t, outs, yaw = 0.0, [], 0.0
        nav, scan = NavFeedback(), lambda t: Scan(t, [8.0] * 360, -math.pi, 2 * math.pi / 360)
        for k in range(25):
            t = round(t + DT_S, 6)
            if yaw_after is not None and controller.lop_looking:
                yaw = yaw_after
            target = TargetObservation(320.0, 100000.0, (3.0, 0.0), 3.0 - robot_x) if k < 5 else None
            outs.append(controller.update(t, RobotPose(t, robot_x, 0.0, yaw), PeopleFrame(t, target), look, nav,
                                          scan(t)))
        return outs, controller
    outs, controller = run('belief', 2.3, 80.0)
    turning = [o for o in outs if o.state == State.LOP]
    assert controller.lop_looking and turning[-1].cmd_w_radps > 0.5      # 1 rad/s^2 of the 2 the limit allows
    assert BeliefStrategy.lop_turn_distance_m == 1.0
    done, _ = run('belief', 2.3, 80.0, yaw_after=math.radians(75.0))
    assert done[-1].state == State.LPP and 'looked 80 deg 0.70 m from the LOP' in done[-1].reason
    for strategy, robot_x, look_deg in (('paper', 2.3, 80.0), ('belief', 1.9, 80.0), ('belief', 2.3, 20.0)):
        outs, controller = run(strategy, robot_x, look_deg)
        lop = [o for o in outs if o.state == State.LOP]
        assert lop and not controller.lop_looking and all(abs(o.cmd_w_radps) < 1e-6 for o in lop), \
            (strategy, robot_x, look_deg)


def test_on_a_navigation_leg_the_look_takes_the_base_once_the_line_to_the_lop_is_clear():
    # paper_single_corner seed 11 episode 0: lost at the lab's door, eq. 10's line to the LOP round the door's
    # frame blocked, so move_base drove the leg, turning the camera only as its path turned (re-identified 3.8 s
    # after the loss). Once the robot is round the frame (the line clear), the belief's look from a viewpoint
    # within 1 m of the robot takes the base from navigation, 3 m from the LOP (farther than the eq. 10 leg's
    # 1 m), from the motion navigation left (odometry's 0.5 m/s, not a stop). While the line is blocked (inside
    # the door: the frame hides what the viewpoint shows), for the paper's strategy, or a viewpoint 1.5 m away:
    # navigation drives on.
    def run(strategy, blocked_until_s, viewpoint_dx_m=0.5):
        controller = FollowerController(ControllerConfig(strategy=strategy, close_loss_distance_m=0.5))
        # At the loss the viewpoint is at the LOP (3, 0) (the belief strategy goes there first); from 1 s on, as if
        # the robot had come through the door, it is viewpoint_dx_m from the robot.
        look = lambda now_s: Prediction(  # noqa: E731
            now_s, True, goal_xy=(2.8 if now_s < 1.0 else viewpoint_dx_m, 0.3), lpp_xy=(3.0, 4.0), confidence=0.5,
            goal_yaw_rad=math.radians(80.0), near_last_seen_probability=0.0)
        t, outs = 0.0, []
        for k in range(30):
            t = round(t + DT_S, 6)
            ranges = [8.0] * 360
            if t <= blocked_until_s:
                ranges[180] = 1.5          # straight ahead (angle_min -pi): a return on the line to the LOP
            target = TargetObservation(320.0, 100000.0, (3.0, 0.0), 3.0) if k < 5 else None
            nav = NavFeedback(NavStatus.ACTIVE, controller.goal.goal_id) if controller.goal is not None \
                else NavFeedback()
            outs.append(controller.update(t, RobotPose(t, 0.0, 0.0, 0.0, 0.5, 0.0), PeopleFrame(t, target), look,
                                          nav, Scan(t, ranges, -math.pi, 2 * math.pi / 360)))
        return outs, controller
    outs, controller = run('belief', blocked_until_s=2.0)
    lop = [(round(o.time_in_state_s, 2), o) for o in outs if o.state == State.LOP]
    assert lop and lop[0][1].nav_goal is not None                     # handed to navigation: the line is blocked
    by_navigation = [o for o in outs if o.state == State.LOP and not o.publish_cmd]
    assert by_navigation and all(not o.cancel_nav for o in by_navigation)
    taken = [o for o in outs if o.cancel_nav]
    assert len(taken) == 1 and taken[0].publish_cmd and taken[0].state == State.LOP
    assert taken[0].cmd_w_radps > 0.0 and taken[0].cmd_v_mps > 0.4    # from odometry's 0.5 m/s, not from 0
    assert controller.lop_looking == math.radians(80.0) and not controller.lop_via_navigation
    for strategy, viewpoint_dx_m in (('paper', 0.5), ('belief', 1.5)):
        outs, controller = run(strategy, blocked_until_s=2.0, viewpoint_dx_m=viewpoint_dx_m)
        lop = [o for o in outs if o.state == State.LOP]
        assert lop and all(not o.cancel_nav and not o.publish_cmd for o in lop[1:]), (strategy, viewpoint_dx_m)
        assert controller.lop_looking is None and controller.lop_via_navigation
    outs, controller = run('belief', blocked_until_s=10.0)              # blocked all along
    assert not any(o.cancel_nav for o in outs) and controller.lop_via_navigation


def test_stopped_by_a_wall_ahead_the_look_turns_in_place_instead_of_being_turned_away():
    # fresh18_t_split seed 20 episode 4: at the T-junction's corner the LOP look (72 deg) asked eq. 10's v on; the
    # safety layer stopped it for the wall's corner ahead and turned the robot away from it, against the look, each
    # cycle the look asked for v again: 50 deg in 3.4 s, the target walked out of the depth range (28.9 s lost).
    # Once the safety layer has stopped the look's forward v, the look turns in place and is reached; with
    # nothing ahead it drives on towards the LOP while turning, as before.
    wall = [(2.45, 0.35 + 0.02 * k) for k in range(60)]      # a wall's end up and to the left (map frame)

    def scan(t, x, y, yaw, points):
        ranges = [8.0] * 360
        for px, py in points:
            bearing = wrap_angle(math.atan2(py - y, px - x) - yaw)
            beam = int((bearing + math.pi) / (2 * math.pi / 360)) % 360
            ranges[beam] = min(ranges[beam], math.hypot(px - x, py - y))
        return Scan(t, ranges, -math.pi, 2 * math.pi / 360)

    def run(points):
        controller = FollowerController(ControllerConfig(strategy='belief', close_loss_distance_m=0.5))
        look = lambda now_s: Prediction(now_s, True, goal_xy=(2.5, 0.2), lpp_xy=(3.0, 4.0),  # noqa: E731
                                        confidence=0.5, goal_yaw_rad=math.radians(80.0),
                                        near_last_seen_probability=0.0)
        t, x, y, yaw, outs = 0.0, 2.1, 0.0, 0.0, []      # 0.9 m short of the LOP (3, 0)
        for k in range(35):
            t = round(t + DT_S, 6)
            target = TargetObservation(320.0, 100000.0, (3.0, 0.0), 3.0 - x) if k < 5 else None
            out = controller.update(t, RobotPose(t, x, y, yaw), PeopleFrame(t, target), look, NavFeedback(),
                                    scan(t, x, y, yaw, points))
            outs.append(out)
            if out.publish_cmd and target is None:       # standing while it tracks
                x += out.cmd_v_mps * math.cos(yaw) * DT_S
                y += out.cmd_v_mps * math.sin(yaw) * DT_S
                yaw += out.cmd_w_radps * DT_S
        return outs, controller
    outs, controller = run(wall)
    lop = [o for o in outs if o.state == State.LOP]
    assert controller.lop_look_in_place
    assert all(o.cmd_w_radps >= 0.0 for o in lop), [round(o.cmd_w_radps, 2) for o in lop]   # never turned away
    looked = [o for o in outs if 'looked 80 deg' in o.reason]
    assert looked and looked[0].state == State.LPP
    outs, controller = run([])
    assert not controller.lop_look_in_place
    assert max(o.cmd_v_mps for o in outs if o.state == State.LOP) > 0.1            # eq. 10's v on, turning
