"""Velocity mux: one owner of /cmd_vel by priority and timeout, locks stop the base."""
import os

import pytest
import yaml

from follower_nav.velocity_mux import MuxInput, MuxLock, VelocityMux, mux_from_config

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def mux():
    return VelocityMux([MuxInput('teleop', 100, 0.5), MuxInput('follower', 50, 0.25),
                        MuxInput('navigation', 10, 0.5)], [MuxLock('safety_stop', 255, 0.0)])


def test_the_highest_fresh_input_drives_and_the_others_are_dropped():
    m = mux()
    assert m.command('navigation', 0.0, 0.1, 0.0) == (0.1, 0.0)          # alone: it drives
    assert m.command('follower', 0.05, 0.5, 0.2) == (0.5, 0.2)          # higher: takes over at once
    assert m.command('navigation', 0.1, 0.1, 0.0) is None               # masked
    assert m.owner(0.1) == 'follower'
    assert m.command('teleop', 0.2, -0.2, 0.0) == (-0.2, 0.0)           # a person overrides
    assert m.command('follower', 0.25, 0.5, 0.2) is None
    assert m.owner(0.25) == 'teleop'


def test_a_silent_owner_times_out_to_the_next_input_or_to_a_stop():
    m = mux()
    m.command('navigation', 0.0, 0.1, 0.0)
    m.command('follower', 0.0, 0.5, 0.0)
    assert m.tick(0.2) is None                          # follower still fresh (0.2 <= 0.25 s)
    assert m.owner(0.2) == 'follower'
    m.command('navigation', 0.2, 0.12, 0.0)
    # 0.26 s after the follower's last command the base changes hands: navigation's latest command.
    assert m.tick(0.26) == (0.12, 0.0) and m.owner(0.26) == 'navigation'
    assert m.tick(0.3) is None                          # passed on as it comes, not repeated
    # Navigation silent for more than 0.5 s: one zero command, then nothing.
    assert m.tick(0.71) == (0.0, 0.0) and m.owner(0.71) == ''
    assert m.tick(0.8) is None


def test_a_lock_stops_the_base_and_keeps_every_input_off_it_until_released():
    m = mux()
    m.command('teleop', 0.0, 0.3, 0.0)
    assert m.set_lock('safety_stop', 0.1, True) == (0.0, 0.0)
    assert m.command('teleop', 0.15, 0.3, 0.0) == (0.0, 0.0)            # held at zero
    assert m.tick(5.0) == (0.0, 0.0) and m.owner(5.0) == 'safety_stop'  # no timeout: held
    m.set_lock('safety_stop', 5.1, False)
    assert m.command('follower', 5.2, 0.4, 0.0) == (0.4, 0.0)


def test_a_lock_with_a_timeout_is_released_when_not_refreshed():
    m = VelocityMux([MuxInput('follower', 50, 0.25)], [MuxLock('bumper', 200, 0.5)])
    m.set_lock('bumper', 0.0, True)
    assert m.command('follower', 0.4, 0.4, 0.0) == (0.0, 0.0)
    assert m.command('follower', 0.6, 0.4, 0.0) == (0.4, 0.0)           # 0.6 s > 0.5 s: released


def test_outranks_tells_a_source_when_to_stay_silent():
    m = mux()
    assert m.outranks('teleop', 'follower') and m.outranks('safety_stop', 'follower')
    assert not m.outranks('navigation', 'follower')      # the follower may take the base from an rviz goal
    assert not m.outranks('follower', 'follower') and not m.outranks('', 'follower')


def test_non_finite_commands_do_not_refresh_an_input():
    m = mux()
    m.command('follower', 0.0, 0.5, 0.0)
    m.command('follower', 0.2, float('nan'), 0.0)
    assert m.tick(0.3) == (0.0, 0.0)                     # timed out 0.25 s after the last good one


def test_config_file_builds_the_documented_order():
    with open(os.path.join(ROOT, 'config', 'cmd_vel_mux.yaml')) as f:
        config = yaml.safe_load(f)
    m, topics = mux_from_config(config)
    order = sorted(list(m.inputs.values()) + list(m.locks.values()), key=lambda i: -i.priority)
    assert [i.name for i in order] == ['safety_stop', 'teleop', 'follower', 'navigation']
    assert topics['navigation'] == '/cmd_vel_mux/navigation' and config['output_topic'] == '/cmd_vel'


@pytest.mark.parametrize('config, message', [
    ({'inputs': {'a': {'topic': '/a', 'priority': 300, 'timeout_s': 0.5}}}, 'inputs/a/priority'),
    ({'inputs': {'a': {'topic': '', 'priority': 1, 'timeout_s': 0.5}}}, 'inputs/a/topic'),
    ({'inputs': {'a': {'topic': '/a', 'priority': 1, 'timeout_s': 0.0}}}, 'inputs/a/timeout_s = 0.0 must be > 0'),
    ({'inputs': {'a': {'topic': '/a', 'priority': 1, 'timeout_s': 0.5},
                 'b': {'topic': '/a', 'priority': 2, 'timeout_s': 0.5}}}, 'must all differ'),
    ({'inputs': {'a': {'topic': '/a', 'priority': 1, 'timeout_s': 0.5},
                 'b': {'topic': '/b', 'priority': 1, 'timeout_s': 0.5}}}, 'priorities must differ'),
    ({'inputs': {}}, 'at least one input'),
])
def test_bad_configuration_is_refused_naming_the_parameter(config, message):
    with pytest.raises(ValueError, match=message):
        mux_from_config(config)


def test_commands_from_before_the_clock_jumped_back_hold_nothing():
    m = mux()
    m.command('follower', 30.0, 0.5, 0.0)
    assert m.owner(30.1) == 'follower'
    assert m.owner(10.0) == ''                     # a bag played again: the follower's command is 20 s ahead
    assert m.command('navigation', 10.0, 0.1, 0.0) == (0.1, 0.0)
    m.command('follower', 12.0, 0.5, 0.0)
    assert m.owner(11.97) == 'follower'            # 30 ms ahead: clock noise between threads, still fresh


def test_a_source_that_is_gone_is_released_at_once_not_at_its_timeout():
    # The follower's node died 0.05 s after its last command (its publisher disconnected): the
    # base stops then, not 0.25 s after the command; a lower input still fresh takes over.
    m = mux()
    m.command('follower', 0.0, 0.5, 0.0)
    assert m.holds_command('follower')
    assert m.release('follower', 0.05) == (0.0, 0.0) and m.owner(0.05) == ''
    assert not m.holds_command('follower') and m.tick(0.1) is None
    m.command('navigation', 0.1, 0.1, 0.0)
    m.command('follower', 0.1, 0.5, 0.0)
    assert m.release('follower', 0.15) == (0.1, 0.0) and m.owner(0.15) == 'navigation'
    assert m.release('teleop', 0.15) is None                      # nothing held: nothing changes
    with pytest.raises(KeyError):
        m.release('joystick', 0.2)
