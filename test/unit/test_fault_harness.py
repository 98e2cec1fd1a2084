"""test/ros/fault_harness.py's analysis, on recorded series (no ROS master): a kill's zero command
recorded at the kill's own clock tick, and the 'at speed' wait judged on the stretch already held."""
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, 'test', 'ros'))
fault_harness = pytest.importorskip('fault_harness')
Command, FaultRig, Series, Trial = (fault_harness.Command, fault_harness.FaultRig, fault_harness.Series,
                                    fault_harness.Trial)


def rig_with(commands=(), speeds=(), states=()):
    """A FaultRig without its node: cmd [(t, v, w, mono)], speed [(t, v)], states [(t, name)]."""
    rig = FaultRig.__new__(FaultRig)
    rig.cmd, rig.speed, rig.states = Series(), Series(), Series()
    for t, v, w, mono in commands:
        rig.cmd.add(t, Command(v, w, mono))
    for t, v in speeds:
        rig.speed.add(t, (v, 0.0))
    for t, name in states:
        rig.states.add(t, (name, ''))
    return rig


def controller_kill(commands):
    """A controller kill at t 10.0 (wall 100.0): the robot at 0.6 m/s, braking at 1.5 m/s² from 10.02."""
    speeds = [(10.0 - 0.02 * i, 0.6) for i in range(5)] + \
        [(10.02 + 0.02 * i, max(0.0, 0.6 - 1.5 * 0.02 * i)) for i in range(30)]
    rig = rig_with(commands, speeds)
    trial = Trial('kill -9 follower_controller', 10.0, 11.0, 0.6, None, start_mono=100.0)
    return rig.analyse(trial, reference_is_fault=True)


def test_a_zero_in_the_kills_own_tick_after_it_counts():
    # The dead controller's last command and the mux's zero both at the observer's 10.00 s, the
    # zero arriving 30 ms after the kill on the wall clock.
    trial = controller_kill([(9.98, 0.6, 0.0, 99.95), (10.0, 0.6, 0.0, 99.99), (10.0, 0.0, 0.0, 100.03)])
    assert trial.zero_cmd_s == 10.0 and trial.zero_cmd_latency_s == 0.0
    assert trial.last_moving_cmd_s is None and trial.cmd_latency_s == 0.0
    assert trial.standing_s is not None and trial.standing_latency_s == pytest.approx(0.42)


def test_a_command_in_the_kills_tick_before_it_is_not_after_it():
    # The moving command of the same tick arrived before the kill: no moving command after it,
    # and with no zero at all the trial says so (the base's own timeout stopped the robot).
    trial = controller_kill([(10.0, 0.6, 0.0, 99.99)])
    assert trial.last_moving_cmd_s is None and trial.zero_cmd_s is None
    # A moving command arriving after the kill in that tick counts as one (the check can fail).
    trial = controller_kill([(10.0, 0.6, 0.0, 100.01), (10.06, 0.0, 0.0, 100.07)])
    assert trial.last_moving_cmd_s == 10.0 and trial.zero_cmd_s == 10.06


def test_an_input_trial_still_starts_strictly_after_its_reference():
    rig = rig_with([(10.0, 0.6, 0.0, 100.0), (10.3, 0.0, 0.0, 100.3)], [(10.5, 0.0)])
    trial = rig.analyse(Trial('scan 1.0 s', 9.9, 11.0, 0.6, 10.0))
    assert trial.last_moving_cmd_s is None and trial.zero_cmd_s == 10.3


def held_rig(speed_of_t, states, until=20.0):
    speeds = [(round(0.02 * i, 2), speed_of_t(0.02 * i)) for i in range(int(until / 0.02) + 1)]
    return rig_with(speeds=speeds, states=states)


def test_moving_held_needs_the_whole_stretch_tracking_at_speed():
    rig = held_rig(lambda t: 0.6, [(0.05 * i, 'TRACKING') for i in range(400)])
    assert rig.moving_held(now=10.0)
    # Already held before the call: no new half second is waited for.
    assert rig.moving_held(now=5.0, hold_s=0.5)
    # ... but not from before a given time (a fault's end).
    assert not rig.moving_held(now=10.0, after_s=9.8)
    assert rig.moving_held(now=10.3, after_s=9.8)


def test_moving_held_fails_on_one_slow_sample_or_one_other_state():
    slow = held_rig(lambda t: 0.3 if abs(t - 9.8) < 0.01 else 0.6, [(0.05 * i, 'TRACKING') for i in range(400)])
    assert not slow.moving_held(now=10.0)
    assert slow.moving_held(now=10.4)
    states = [(0.05 * i, 'STOPPED' if i == 196 else 'TRACKING') for i in range(400)]
    stopped = held_rig(lambda t: 0.6, states)
    assert not stopped.moving_held(now=10.0)
    assert stopped.moving_held(now=10.4)
    # No speed sample near the stretch's start (the observer missed it): not held.
    gap = rig_with(speeds=[(9.9, 0.6), (10.0, 0.6)], states=[(0.05 * i, 'TRACKING') for i in range(400)])
    assert not gap.moving_held(now=10.0)
