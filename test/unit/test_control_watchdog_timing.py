"""The watchdog's timing on a fake clock: the zero command reaches the base within an input's
timeout (0.3 s) of its last message, and inputs arriving as they normally do never stop the robot.

The fake clock is the simulator's: 0.02 s steps (50 Hz physics). On it a 20 Hz rospy timer ticks
at the first clock step at or after each 0.05 s target (intervals 0.06, 0.04, 0.06, ...);
odometry comes every step, the scan every 5th (10 Hz), camera frames every 2nd (25 Hz) and their
PersonArray `latency_s` later, stamped with the image's time. A command published at a tick
reaches the base cmd_latency_s (0.02 s) later. With `watch` the node's 50 Hz watch between the
cycles (FollowerController.watch_inputs) runs at every clock step and sends a zero command when
it finds an input stale.
"""
import math

import numpy as np
import pytest

from person_follower.control import (ControllerConfig, FollowerController, NavFeedback, PeopleFrame, RobotPose,
                                     Scan, State, TargetObservation)
from person_follower.control.safety import CyclePeriod, Watchdog, percentile_75

STEP_S = 0.02
TARGET = TargetObservation(center_u_px=320.0, box_area_px=60000.0, position_xy=(3.0, 0.0), distance_m=3.0)
FREE = [8.0] * 360


def run(duration_s, people_latency_s=0.04, stop=None, stop_at_s=math.inf, scan_delay_s=0.0, watch=False,
        stall=None, watch_until_s=math.inf):
    """The controller on the fake clock for duration_s; `stop` ('camera', 'scan' or 'odom') sends
    its last message at the last step before stop_at_s. `stall` (at_s, latency_s): the vision
    pipeline takes one frame at a time, the newest waiting (queue 1, as the detector), and the
    first frame at or after at_s takes latency_s (the others people_latency_s). Returns
    ([(tick or watch time, v, w, state)], the stopped input's last stamp)."""
    controller = FollowerController(ControllerConfig())
    latest = {'people': None, 'scan': None, 'odom': None}
    in_flight = []                       # (arrival time, kind, message stamped when taken)
    last_stamp = None
    ticks, next_tick_s = [], 0.05
    busy_until_s, waiting, stalled = -math.inf, None, False
    for step in range(int(round(duration_s / STEP_S)) + 1):
        t = round(step * STEP_S, 6)
        for kind, every, delay_s, make in (
                ('odom', 1, 0.0, lambda: RobotPose(t, 0.0, 0.0, 0.0)),
                ('scan', 5, scan_delay_s, lambda: Scan(t, FREE, -math.pi, 2 * math.pi / 360)),
                ('camera', 2, people_latency_s, lambda: PeopleFrame(t, TARGET))):
            if step % every == 0 and (stop != kind or t < stop_at_s):
                if kind == 'camera' and stall is not None:
                    waiting = make()        # the newest frame replaces one still waiting
                else:
                    in_flight.append((t + delay_s, 'people' if kind == 'camera' else kind, make()))
                last_stamp = t if stop == kind else last_stamp
        if waiting is not None and t >= busy_until_s - 1e-9:
            latency_s = people_latency_s
            if not stalled and t >= stall[0] - 1e-9:
                latency_s, stalled = stall[1], True
            busy_until_s = t + latency_s
            in_flight.append((busy_until_s, 'people', waiting))
            waiting = None
        for message in [m for m in in_flight if m[0] <= t + 1e-9]:
            in_flight.remove(message)
            latest[message[1]] = message[2]
        if watch and t < watch_until_s:     # its own timer: at every clock step, cycle or not
            stamp = {name: latest[name].stamp_s if latest[name] is not None else None for name in latest}
            if controller.watch_inputs(t, latest['people'], stamp['odom'], stamp['scan']):
                ticks.append((t, 0.0, 0.0, controller.state))
        if t >= next_tick_s - 1e-9:
            out = controller.update(t, latest['odom'], latest['people'], None, NavFeedback(), latest['scan'])
            ticks.append((t, out.cmd_v_mps, out.cmd_w_radps, out.state))
            next_tick_s += 0.05
    return ticks, last_stamp


def test_the_cycle_period_is_the_timer_as_it_runs():
    period = CyclePeriod()
    assert period.tick(0.0) == 0.0                         # no interval yet
    for t in (0.06, 0.10, 0.16, 0.20, 0.26, 0.30, 0.36, 0.40):   # 20 Hz on a 0.02 s clock
        p = period.tick(t)
    assert p == pytest.approx(0.06)                        # the 75th percentile of 0.06 and 0.04
    assert period.tick(0.60) == pytest.approx(0.06)        # one late tick (0.2 s) does not move it
    for k in range(1, 20):                                 # a loop that keeps running at 10 Hz does
        p = period.tick(0.60 + 0.1 * k)
    assert p == pytest.approx(0.1)
    assert period.tick(10.0) == pytest.approx(0.1)         # a pause of 7.5 s is not an interval


def test_the_cycle_period_percentile_is_numpys_bit_for_bit():
    rng = np.random.default_rng(16)
    for n in range(1, 41):
        for _ in range(25):
            values = list(rng.choice([0.02, 0.04, 0.06, 0.08], n) + rng.normal(0.0, 1e-3, n) * rng.integers(0, 2))
            assert percentile_75(values) == float(np.percentile(values, 75))


def test_the_watchdog_judges_the_age_at_the_next_command():
    dog = Watchdog({'people': 0.3})
    # 0.21 s old now; the next command reaches the base 0.06 + 0.02 s later: 0.29 s, still fresh.
    assert dog.stale(10.0, {'people': 9.79}, lead_s=0.08) == ''
    # 0.23 s old: 0.31 s by then, past the budget: stale now, not one cycle later.
    assert dog.stale(10.0, {'people': 9.77}, lead_s=0.08) == 'people stale (0.23 + 0.08 s > 0.30 s)'
    assert dog.stale(10.0, {'people': 9.77}) == ''          # judged at the cycle alone it was "fresh"
    # The slowdown by the same age: 0.65 x 0.3 = 0.195 s to 0.3 s; 0.17 + 0.08 = 0.25 s -> 0.05/0.105.
    scale, oldest = dog.speed_scale(10.0, {'people': 9.83}, 0.65, lead_s=0.08)
    assert oldest == 'people' and scale == pytest.approx(0.05 / 0.105)


@pytest.mark.parametrize('watch', [False, True])
@pytest.mark.parametrize('stop', ['camera', 'scan', 'odom'])
def test_a_stopped_input_brings_a_zero_command_to_the_base_within_its_timeout(stop, watch):
    # The input stops at every phase of the 0.1 s that covers the camera's, the scan's and the
    # timer's cycles; the first zero command (at its tick, plus 0.02 s to the base) must be at the
    # base within 0.3 s of the input's last message, and the robot must not stop before the
    # input's next message was due.
    config = ControllerConfig()
    period_s = {'camera': 0.04, 'scan': 0.1, 'odom': 0.02}[stop]
    worst = -math.inf
    for phase in range(10):
        stop_at_s = 3.0 + 0.02 * phase
        ticks, last_s = run(4.0, stop=stop, stop_at_s=stop_at_s, watch=watch)
        moving_before = [v for t, v, _, _ in ticks if 2.0 < t < last_s]
        assert min(moving_before) > 0.59                    # full speed while the input flows
        zero_s = next(t for t, v, w, _ in ticks if t > last_s and v == 0.0 and w == 0.0)
        at_base_s = zero_s + config.cmd_latency_s
        assert at_base_s - last_s <= config.scan_timeout_s + 1e-9, (phase, zero_s, last_s)
        assert zero_s - last_s > period_s                   # not before its next message was due
        states = [s for t, _, _, s in ticks if t > last_s]
        assert State.STOPPED in states
        worst = max(worst, at_base_s - last_s)
    # The budget is used, not wasted: the worst phase is within one control period of it, with
    # the watch within one clock step.
    assert worst > config.scan_timeout_s - (0.02 + 1e-9 if watch else 0.06)


def test_a_frame_stalled_in_the_pipeline_does_not_stop_the_robot_with_the_watch():
    # The quiet make demo (session 14): single frames took 0.16-0.24 s from image to PersonArray
    # (the SSD with the frames behind it dropped), so the people were up to 0.24 s old between
    # two PersonArrays; at 20 Hz the cycle, which must stop the robot 0.06 + 0.02 s before the
    # budget runs out, stopped it (8 watchdog stops in 70 s). Here a frame takes 0.22 s at each
    # phase of the timer: up to 0.24 s old at a clock step (0.28 s with the watch's lead), fresh.
    def stops(watch):
        count = 0
        for phase in range(10):
            ticks, _ = run(4.0, stall=(3.0 + 0.02 * phase, 0.22), watch=watch)
            states = [s for t, _, _, s in ticks if t > 2.0]
            count += State.STOPPED in states
            if watch:
                assert all(v > 0.0 for t, v, _, _ in ticks if t > 2.0)   # not one zero command
        return count
    assert stops(watch=True) == 0
    assert stops(watch=False) > 0          # without the watch the cycle stopped it


@pytest.mark.parametrize('latency_s', [0.0, 0.04, 0.08])
def test_inputs_arriving_as_they_do_never_stop_or_slow_the_robot(latency_s):
    # 25 Hz people up to 0.08 s behind their images, a 10 Hz scan: 10 s at full speed, never stopped.
    ticks, _ = run(10.0, people_latency_s=latency_s)
    after_start = [(v, s) for t, v, _, s in ticks if t > 2.0]
    assert all(s == State.TRACKING for _, s in after_start)
    assert min(v for v, _ in after_start) > 0.59


def test_a_late_vision_pipeline_costs_speed_before_it_stops_the_robot():
    # People 0.12 s behind their images are up to 0.18 s old at a tick (0.26 s with the lead):
    # slower, not stopped. 0.22 s behind: up to 0.28 + 0.08 s, past the budget: stopped.
    slowed, _ = run(6.0, people_latency_s=0.12)
    after = [(v, s) for t, v, _, s in slowed if t > 2.0]
    assert all(s == State.TRACKING for _, s in after)
    assert 0.0 < min(v for v, _ in after) < 0.59
    stopped, _ = run(6.0, people_latency_s=0.22)
    assert any(s == State.STOPPED for t, _, _, s in stopped if t > 1.0)


def test_without_the_watch_ticking_the_cycle_judges_by_its_own_period():
    # The watch's timer stops (its thread dead, starved) at 2.5 s and the camera at 3.0 s: the
    # cycle no longer counts on the watch's next zero and stops the robot a control period early.
    config = ControllerConfig()
    ticks, last_s = run(4.0, stop='camera', stop_at_s=3.0, watch=True, watch_until_s=2.5)
    zero_s = next(t for t, v, w, _ in ticks if t > last_s and v == 0.0 and w == 0.0)
    assert zero_s + config.cmd_latency_s - last_s <= config.people_timeout_s + 1e-9
    controller = FollowerController(config)
    for k in range(40):                                  # the watch ticked at 50 Hz until 0.8 s
        controller.watch_inputs(0.02 * k, None, None, None)
    out = controller.update(0.9, RobotPose(0.9, 0.0, 0.0, 0.0), PeopleFrame(0.6, TARGET), None, NavFeedback(),
                            Scan(0.9, FREE, -math.pi, 2 * math.pi / 360))
    assert out.note == 'watchdog: people stale (0.30 + 0.02 s > 0.30 s)'    # no cycle period yet: 0 + 0.02


def test_with_the_watch_braking_still_begins_as_early_for_the_standing_goal():
    # The robot stands within 0.6 s of an input's last message from 0.6 m/s only if braking (1.5
    # m/s^2: 0.4 s) begins early; the watch moves the stop later (its lead 0.04 s against 0.08 s)
    # but not the start of the slowdown (input_slowdown_fraction x 0.3 s less the cycle's lead).
    def first_slow_age(watch):
        ticks, last_s = run(4.0, stop='camera', stop_at_s=3.0, watch=watch)
        return next(round(t - last_s, 2) for t, v, _, _ in ticks if t > last_s and v < 0.59)
    assert first_slow_age(True) == first_slow_age(False) <= 0.16
