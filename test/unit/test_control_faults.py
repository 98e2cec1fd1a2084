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


def test_clock_noise_is_not_a_jump():
    controller = FollowerController(ControllerConfig())
    for t in (1.0, 1.05, 1.1):
        out = update(controller, t)
    out = update(controller, 1.09, stamp=1.09)                      # 10 ms back: the same timeline
    assert out.state == State.TRACKING
