"""Every transition of Figure 7 (and our extensions) with hand-built inputs, the
degraded modes, and each recovery strategy's sequence of states."""
import math

import pytest

from person_follower.control import (ControllerConfig, FollowerController, NavFeedback, NavStatus,
                                     PeopleFrame, Prediction, RobotPose, Scan, State, TargetObservation)
from person_follower.control.state_machine import ALLOWED_EDGES, IllegalTransition, StateMachine

DT_S = 0.1


class Rig:
    """A controller fed at 10 Hz with a free 360-beam scan and a pose the test moves by hand."""

    def __init__(self, **config):
        self.controller = FollowerController(ControllerConfig(**config))
        self.t = 0.0
        self.pose = (0.0, 0.0, 0.0)
        self.nav = NavFeedback()
        self.prediction = None
        self.ranges = [8.0] * 360
        self.outputs = []

    def step(self, target=None, people=True, odom=True, scan=True, n=1):
        for _ in range(n):
            self.t = round(self.t + DT_S, 6)
            robot = RobotPose(self.t, *self.pose) if odom else None
            frame = PeopleFrame(self.t, target) if people else None
            laser = Scan(self.t, self.ranges, -math.pi, 2 * math.pi / 360) if scan else None
            out = self.controller.update(self.t, robot, frame, self.prediction, self.nav, laser)
            self.outputs.append(out)
        return out

    def run_until(self, state, max_steps=400, **kwargs):
        for _ in range(max_steps):
            out = self.step(**kwargs)
            if out.state == state:
                return out
        raise AssertionError('never reached %s; stuck in %s (%s)' % (state.name, out.state.name, out.reason))

    def states(self):
        return [t.current for out in self.outputs for t in out.transitions]


def seen(x=3.0, y=0.0, distance_m=3.0, u=320.0, area=100000.0):
    return TargetObservation(center_u_px=u, box_area_px=area, position_xy=(x, y), distance_m=distance_m)


def good_prediction(goal=(6.0, 2.0), confidence=0.9, hypotheses=()):
    return lambda now_s: Prediction(now_s, True, goal_xy=goal, lpp_xy=goal, confidence=confidence,
                                    hypotheses_xy=hypotheses)


def tracking_rig(**config):
    rig = Rig(**config)
    out = rig.step(seen())
    assert (out.state, out.reason) == (State.TRACKING, 'target identified')
    rig.step(seen(), n=5)
    return rig


def lose_target(rig):
    return rig.run_until(State.LOP if rig.controller.state == State.TRACKING else rig.controller.state)


# --------------------------------------------------------------------------- Figure 7 edges
def test_init_waits_for_the_target_with_zero_velocity():
    rig = Rig()
    out = rig.step(n=10)
    assert out.state == State.INIT and (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0)
    assert out.publish_cmd is False      # idle: the base is left to rviz goals / teleoperation
    out = rig.step(seen())
    assert out.state == State.TRACKING
    assert [(t.previous, t.current, t.reason) for t in out.transitions] == [
        (State.INIT, State.TRACKING, 'target identified')]


def test_tracking_to_lop_only_after_the_lost_timeout():
    rig = tracking_rig()
    rig.step(n=3)                    # 0.3 s without the target: still tracking on the last box
    assert rig.controller.state == State.TRACKING
    out = rig.step()
    assert out.state == State.LOP
    assert out.reason.startswith('target not seen for 0.40 s')
    assert out.last_observed_xy == (3.0, 0.0)
    # Eq. 10 straight ahead to the LOP 3 m away: forward (ramped), no turn.
    assert out.cmd_v_mps > 0.0 and out.cmd_w_radps == 0.0


def test_lop_to_lpp_when_not_found_at_the_lop():
    rig = tracking_rig()
    rig.prediction = good_prediction(goal=(6.0, 2.0))
    lose_target(rig)
    rig.pose = (2.8, 0.0, 0.0)       # within lop_tolerance_m = 0.4 of (3, 0)
    out = rig.step()
    assert out.state == State.LPP
    assert out.reason.startswith('LOP reached (0.20 m); not found at the LOP: LPP (6.00, 2.00)')
    assert out.nav_goal is not None and out.nav_goal.xy == (6.0, 2.0)
    # No predicted path: arrive facing along LOP (3, 0) -> goal (6, 2), where the target went.
    assert out.nav_goal.yaw_rad == pytest.approx(math.atan2(2.0, 3.0))
    assert out.publish_cmd is False  # move_base drives in LPP


def test_an_lpp_goal_faces_along_the_end_of_the_predicted_path():
    rig = tracking_rig()
    # A corner prediction: up to (5.7, 3) then along +x to the goal (7, 3); the goal faces +x.
    path = ((3.0, 0.0), (5.7, 0.0), (5.7, 3.0), (6.5, 3.0), (7.0, 3.0))
    rig.prediction = lambda now_s: Prediction(now_s, True, goal_xy=(7.0, 3.0), confidence=0.9, path_xy=path)
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    goal = rig.step().nav_goal
    assert goal.xy == (7.0, 3.0) and goal.yaw_rad == pytest.approx(0.0)


def test_lop_to_searching_at_once_when_lost_within_one_metre():
    rig = Rig()
    rig.step(seen(x=0.8, distance_m=0.8, u=100.0))
    out = rig.run_until(State.SEARCHING)
    assert [t.current for t in out.transitions] == [State.LOP, State.SEARCHING]
    assert out.reason == 'last observed distance 0.80 m < 1.00 m: searching at once'
    # Lost on the left of the image (c_u = 100 < 320): search turning left (w > 0), ramped at 2 rad/s^2.
    out = rig.step(n=5)
    assert out.cmd_v_mps == 0.0 and out.cmd_w_radps == pytest.approx(0.6)


def test_lpp_to_searching_when_the_goal_is_reached():
    rig = tracking_rig()
    rig.prediction = good_prediction()
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    goal = rig.step().nav_goal
    rig.nav = NavFeedback(NavStatus.ACTIVE, goal.goal_id)
    assert rig.step(n=5).state == State.LPP
    rig.nav = NavFeedback(NavStatus.SUCCEEDED, goal.goal_id - 1)   # an old goal's result is ignored
    assert rig.step().state == State.LPP
    rig.nav = NavFeedback(NavStatus.SUCCEEDED, goal.goal_id)
    out = rig.step()
    assert out.state == State.SEARCHING
    assert out.reason == 'goal reached; not found at the LPP: searching'
    assert out.publish_cmd is True and out.cancel_nav is False


def test_lpp_planner_failure_degrades_to_searching_with_the_reason():
    rig = tracking_rig()
    rig.prediction = good_prediction()
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    goal = rig.step().nav_goal
    rig.nav = NavFeedback(NavStatus.FAILED, goal.goal_id, 'no path to the goal')
    out = rig.step()
    assert out.state == State.SEARCHING
    assert out.reason.startswith('navigation failed: no path to the goal')


@pytest.mark.parametrize('recovery_state', [State.LOP, State.LPP, State.SEARCHING, State.STOPPED])
def test_reidentified_in_any_recovery_state_returns_to_tracking(recovery_state):
    rig = tracking_rig(search_timeout_s=1.0)
    rig.prediction = good_prediction()
    lose_target(rig)
    if recovery_state in (State.LPP, State.SEARCHING, State.STOPPED):
        rig.pose = (3.0, 0.0, 0.0)
        rig.step()
    if recovery_state in (State.SEARCHING, State.STOPPED):
        rig.nav = NavFeedback(NavStatus.SUCCEEDED, rig.controller.goal.goal_id)
        rig.step()
    if recovery_state == State.STOPPED:
        rig.run_until(State.STOPPED)
    assert rig.controller.state == recovery_state
    out = rig.step(seen(x=5.0, distance_m=2.0))
    assert out.state == State.TRACKING
    assert out.reason == 'target re-identified in %s' % recovery_state.name
    assert out.cancel_nav is (recovery_state == State.LPP)


def test_searching_times_out_to_stopped():
    rig = Rig(search_timeout_s=2.0)
    rig.step(seen(x=0.5, distance_m=0.5))
    rig.run_until(State.SEARCHING)
    out = rig.run_until(State.STOPPED)
    assert out.reason == 'target not found after searching 2.1 s'
    assert (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0)
    assert rig.step(n=10).state == State.STOPPED


def test_the_state_machine_refuses_an_edge_that_figure_7_does_not_have():
    machine = StateMachine()
    with pytest.raises(IllegalTransition):
        machine.go(State.LOP, 0.0, 'cannot lose what was never tracked')
    machine.go(State.TRACKING, 1.0, 'target identified')
    with pytest.raises(IllegalTransition):
        machine.go(State.SEARCHING, 2.0, 'tracking never jumps to searching')
    assert State.INIT not in set().union(*ALLOWED_EDGES.values())
    assert machine.time_in_state_s(3.5) == 2.5


def test_lop_goes_by_navigation_when_the_straight_line_is_blocked():
    rig = tracking_rig()
    rig.prediction = good_prediction(goal=(6.0, 2.0))
    # A door-frame edge 1.5 m ahead, 0.2 m to the left, on eq. 10's straight line to the LOP (3, 0).
    beam = int(round((math.atan2(0.2, 1.5) + math.pi) / (2 * math.pi / 360)))
    rig.ranges = list(rig.ranges)
    rig.ranges[beam] = math.hypot(1.5, 0.2)
    out = lose_target(rig)
    assert out.state == State.LOP and out.nav_goal is not None and out.nav_goal.xy == (3.0, 0.0)
    assert out.publish_cmd is False and out.note == 'LOP by navigation: the straight line is blocked'
    assert out.last_predicted_xy is None          # the LOP goal is not an LPP
    rig.nav = NavFeedback(NavStatus.ACTIVE, out.nav_goal.goal_id)
    assert rig.step(n=3).publish_cmd is False     # navigation keeps driving, no re-send
    rig.nav = NavFeedback(NavStatus.SUCCEEDED, out.nav_goal.goal_id)
    out = rig.step()
    assert out.state == State.LPP and out.reason.startswith('LOP reached by navigation; not found at the LOP')
    assert out.nav_goal.xy == (6.0, 2.0)


def test_lop_mode_direct_keeps_eq10_even_when_blocked():
    rig = tracking_rig(lop_mode='direct')
    beam = int(round((math.atan2(0.2, 1.5) + math.pi) / (2 * math.pi / 360)))
    rig.ranges = list(rig.ranges)
    rig.ranges[beam] = math.hypot(1.5, 0.2)
    out = lose_target(rig)
    assert out.state == State.LOP and out.nav_goal is None and out.publish_cmd is True


# --------------------------------------------------------------------------- degraded modes
def test_people_stopping_stops_the_robot_within_half_a_second():
    rig = tracking_rig()
    assert rig.step(seen()).cmd_v_mps > 0.0
    stop_after_s = None
    for k in range(1, 8):
        out = rig.step(people=False)
        if out.cmd_v_mps == 0.0 and out.cmd_w_radps == 0.0:
            stop_after_s = k * DT_S
            break
    # A missing frame is "no people": stopped on the first cycle, with the reason.
    assert stop_after_s is not None and stop_after_s <= 0.5
    assert out.state == State.STOPPED and out.reason == 'inputs failed: no people'


def test_old_people_frames_trip_the_watchdog_after_the_timeout():
    rig = tracking_rig()
    frame_s = rig.t
    rig.controller.update(rig.t, RobotPose(rig.t, 0, 0, 0), PeopleFrame(frame_s, seen()), None, NavFeedback(),
                          Scan(rig.t, [8.0] * 360, -math.pi, 2 * math.pi / 360))
    for k in range(1, 6):
        now_s = frame_s + k * DT_S
        out = rig.controller.update(now_s, RobotPose(now_s, 0, 0, 0), PeopleFrame(frame_s, seen()), None,
                                    NavFeedback(), Scan(now_s, [8.0] * 360, -math.pi, 2 * math.pi / 360))
        # A repeated frame is neither a sighting nor a frame without the target: no loss. 0.1 s
        # old it is fresh; 0.2 s old it would be 0.32 s old when the next cycle's command reached
        # the base (10 Hz: 0.1 s, and cmd_latency_s 0.02 s), past the 0.3 s budget: stopped now.
        assert out.state == (State.TRACKING if k <= 1 else State.STOPPED), k
    assert out.state == State.STOPPED and (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0)
    assert out.reason == 'inputs failed: people stale (0.20 + 0.12 s > 0.30 s)'


def test_tf_failure_in_lpp_cancels_navigation_and_stops():
    rig = tracking_rig()
    rig.prediction = good_prediction()
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    rig.step()
    out = rig.step(odom=False)
    assert out.state == State.STOPPED and out.cancel_nav is True
    assert out.reason == 'inputs failed: no pose' and out.publish_cmd is True
    assert (out.cmd_v_mps, out.cmd_w_radps) == (0.0, 0.0)


def test_a_nan_box_is_not_a_sighting():
    rig = Rig()
    out = rig.step(TargetObservation(float('nan'), 50000.0, (3.0, 0.0), 3.0))
    assert out.state == State.INIT and out.note == 'target box not finite: ignored'
    rig = tracking_rig()
    out = rig.run_until(State.LOP, target=TargetObservation(320.0, float('inf'), (3.0, 0.0), 3.0))
    assert out.reason.startswith('target not seen for 0.40 s')


def test_scan_missing_stops_and_fresh_inputs_with_the_target_resume_tracking():
    rig = tracking_rig()
    out = rig.step(seen(), scan=False)
    assert out.state == State.STOPPED and out.reason == 'inputs failed: no scan'
    assert rig.step(seen()).state == State.TRACKING


def test_prediction_failure_skips_the_lpp_with_the_reason():
    rig = tracking_rig()
    rig.prediction = lambda now_s: Prediction.failure(now_s, 'too few points (3 < 10)')
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    out = rig.step()
    assert out.state == State.SEARCHING
    assert out.reason == ('LOP reached (0.00 m); not found at the LOP, prediction failed: '
                          'too few points (3 < 10): searching')


def test_a_predictor_that_raises_does_not_crash_the_controller():
    def broken(now_s):
        raise RuntimeError('service died')
    rig = tracking_rig()
    rig.prediction = broken
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    out = rig.step()
    assert out.state == State.SEARCHING and 'predictor raised RuntimeError: service died' in out.reason


def test_lop_timeout_moves_on_to_the_lpp():
    rig = tracking_rig(lop_timeout_s=1.0)
    rig.prediction = good_prediction()
    lose_target(rig)
    out = rig.run_until(State.LPP, max_steps=12)   # the robot "is blocked": the pose never changes
    assert out.reason.startswith('LOP not reached in 1.0 s (3.00 m left)')


def test_lpp_timeout_cancels_the_goal():
    rig = tracking_rig(lpp_timeout_s=1.0)
    rig.prediction = good_prediction()
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    rig.step()
    out = rig.run_until(State.SEARCHING, max_steps=12)
    assert out.cancel_nav is True and out.reason.startswith('goal not reached in 1.0 s')


def test_lpp_resends_the_goal_only_when_the_prediction_moved():
    rig = tracking_rig(repredict_period_s=0.5, goal_update_distance_m=0.5)
    goal = [(6.0, 2.0)]
    asked = []

    def predictor(now_s):
        asked.append(now_s)
        return Prediction(now_s, True, goal_xy=goal[0], confidence=0.9)
    rig.prediction = predictor
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    first = rig.step().nav_goal
    goal[0] = (6.3, 2.0)             # moved 0.3 m: kept
    assert all(o.nav_goal is None for o in [rig.step() for _ in range(6)])
    goal[0] = (7.0, 2.0)             # moved 1.0 m: re-sent with a new id
    sent = [o.nav_goal for o in [rig.step() for _ in range(6)] if o.nav_goal is not None]
    assert len(sent) == 1 and sent[0].xy == (7.0, 2.0) and sent[0].goal_id == first.goal_id + 1
    # Asked on loss, at the LOP (the loss prediction was usable, so no), then every 0.5 s in LPP.
    gaps = [round(b - a, 3) for a, b in zip(asked[1:], asked[2:])]
    assert gaps and all(g == 0.5 for g in gaps)


def test_config_errors_name_the_parameter():
    with pytest.raises(ValueError, match='~strategy'):
        ControllerConfig.from_dict({'strategy': 'teleport'})
    with pytest.raises(ValueError, match='~slow_distance_m'):
        ControllerConfig.from_dict({'stop_distance_m': 1.0, 'slow_distance_m': 0.5})
    with pytest.raises(ValueError, match='~max_linear_mps'):
        ControllerConfig.from_dict({'max_linear_mps': 'fast'})
    with pytest.raises(ValueError, match='~strategy is missing'):
        ControllerConfig.from_dict({}, require_all=True)


# --------------------------------------------------------------------------- strategies
def run_recovery(strategy, prediction, arrive_at_goals=True, **config):
    """Track, lose the target 3 m ahead, reach each place the controller goes to."""
    rig = tracking_rig(**dict(dict(strategy=strategy, search_timeout_s=1.0), **config))
    rig.prediction = prediction
    goals = []
    for _ in range(200):
        out = rig.step()
        if out.nav_goal is not None:
            goals.append(out.nav_goal.xy)
        if out.state == State.LOP:
            rig.pose = (3.0, 0.0, 0.0)
        elif out.state == State.LPP and arrive_at_goals:
            rig.nav = NavFeedback(NavStatus.SUCCEEDED, rig.controller.goal.goal_id)
        elif out.state == State.STOPPED:
            break
    return rig.states(), goals, rig


def test_paper_strategy_lop_then_lpp_then_searching():
    states, goals, _ = run_recovery('paper', good_prediction(goal=(6.0, 2.0)))
    assert states == [State.TRACKING, State.LOP, State.LPP, State.SEARCHING, State.STOPPED]
    assert goals == [(6.0, 2.0)]


def test_lop_search_strategy_never_asks_for_a_prediction_and_searches_randomly():
    def must_not_be_called(now_s):
        raise AssertionError('lop_search asked the predictor')
    states, goals, rig = run_recovery('lop_search', must_not_be_called, search_timeout_s=6.0)
    assert states == [State.TRACKING, State.LOP, State.SEARCHING, State.STOPPED]
    assert goals == [] and rig.controller.search_mode == 'random'
    searching = [o for o in rig.outputs if o.state == State.SEARCHING]
    assert any(o.cmd_v_mps > 0.0 for o in searching)   # random search drives, not only rotates


def test_predictive_strategy_goes_straight_to_a_confident_goal():
    states, goals, rig = run_recovery('predictive', good_prediction(goal=(6.0, 2.0), confidence=0.8))
    assert states == [State.TRACKING, State.LPP, State.SEARCHING, State.STOPPED]
    assert goals == [(6.0, 2.0)]
    lost = [t for o in rig.outputs for t in o.transitions if t.current == State.LPP][0]
    assert lost.reason.startswith('target not seen for 0.40 s; target lost, confident prediction: LPP')


def test_predictive_strategy_falls_back_to_the_lop_when_unsure():
    states, goals, rig = run_recovery('predictive', good_prediction(goal=(6.0, 2.0), confidence=0.3))
    assert states == [State.TRACKING, State.LOP, State.LPP, State.SEARCHING, State.STOPPED]
    lop = [t for o in rig.outputs for t in o.transitions if t.current == State.LOP][0]
    assert 'prediction confidence 0.30 < 0.50' in lop.reason


def test_map_aware_strategy_tries_the_ranked_hypotheses_in_order():
    hypotheses = ((5.7, 4.0), (5.7, -4.0))      # both branches of a T-junction, best first
    states, goals, _ = run_recovery('map_aware', good_prediction(goal=(5.7, 4.0), hypotheses=hypotheses))
    assert states == [State.TRACKING, State.LPP, State.LPP, State.SEARCHING, State.STOPPED]
    assert goals == [(5.7, 4.0), (5.7, -4.0)]


def test_a_secondary_goal_is_named_in_the_reason():
    def secondary(now_s):
        return Prediction(now_s, True, goal_xy=(5.7, 14.0), lpp_xy=(5.7, 16.0), goal_is_secondary=True,
                          confidence=0.9)
    _, goals, rig = run_recovery('paper', secondary)
    lpp = [t for o in rig.outputs for t in o.transitions if t.current == State.LPP][0]
    assert 'secondary goal (5.70, 14.00)' in lpp.reason and goals == [(5.7, 14.0)]


def test_a_prediction_object_is_used_only_while_fresh():
    # Object mode (e.g. the node's goal-topic fallback): older than prediction_max_age_s = 2 s is ignored.
    rig = tracking_rig(prediction_max_age_s=2.0)
    rig.prediction = Prediction(rig.t - 3.0, True, goal_xy=(6.0, 2.0), confidence=0.9)
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    out = rig.step()
    assert out.state == State.SEARCHING and 'no prediction available' in out.reason
    rig = tracking_rig(prediction_max_age_s=2.0)
    rig.prediction = Prediction(rig.t, True, goal_xy=(6.0, 2.0), confidence=0.9)
    lose_target(rig)
    rig.pose = (3.0, 0.0, 0.0)
    out = rig.step()
    assert out.state == State.LPP and out.nav_goal.xy == (6.0, 2.0)


def test_stopped_holds_zero_velocity_for_stop_hold_s_then_leaves_the_base():
    rig = tracking_rig(stop_hold_s=1.0)
    stopped = rig.step(people=False)                    # no people at all: STOPPED at once
    assert stopped.state == State.STOPPED and stopped.reason == 'inputs failed: no people'
    assert stopped.publish_cmd is True and (stopped.cmd_v_mps, stopped.cmd_w_radps) == (0.0, 0.0)
    held = [rig.step(people=False) for _ in range(15)]  # 0.1 .. 1.5 s after entering STOPPED
    assert [o.publish_cmd for o in held] == [True] * 10 + [False] * 5
    assert all((o.cmd_v_mps, o.cmd_w_radps) == (0.0, 0.0) for o in held)
    # The target back with fresh inputs: the controller drives again.
    assert rig.step(seen()).publish_cmd is True


def test_lop_keeps_eq10_when_only_the_target_itself_stands_on_the_line():
    # same_colour_distractor with the SSD (CI, session 16): the target stood 1.2 m ahead, the
    # detector missed it, and the line to the LOP was "blocked" by the target's own legs: move_base
    # planned round them and turned the camera 34 degrees off the person. A return the map does
    # not explain within a person's radius (+ 0.15 m) of the LOP is the target: eq. 10 faces it.
    import numpy as np
    from follower_nav.map_io import OccupancyMap
    free = np.zeros((100, 100), dtype=np.int8)          # 10 x 10 m, no walls

    def lop_with_return_at(x, y, occupancy):
        rig = tracking_rig()
        rig.pose = (2.0, 5.0, 0.0)                          # the LOP will be 3 m ahead, at (5, 5)
        rig.controller.set_map(OccupancyMap(occupancy, 0.1))
        rig.step(seen(x=5.0, y=5.0), n=3)
        beam = int(round((math.atan2(y, x) + math.pi) / (2 * math.pi / 360)))
        rig.ranges = list(rig.ranges)
        rig.ranges[beam] = math.hypot(x, y)
        return lose_target(rig)

    out = lop_with_return_at(2.8, 0.1, free)             # 0.22 m short of the LOP: the target's legs
    assert out.state == State.LOP and out.nav_goal is None and out.publish_cmd is True
    out = lop_with_return_at(1.5, 0.2, free)             # half way: someone else in the way
    assert out.nav_goal is not None and out.note == 'LOP by navigation: the straight line is blocked'
    walled = free.copy()
    walled[49:52, 47:50] = 100                           # a pillar at (4.7-5.0, 4.9-5.2): the map's
    out = lop_with_return_at(2.8, 0.1, walled)           # the same return, explained by the map
    assert out.nav_goal is not None and out.note == 'LOP by navigation: the straight line is blocked'
