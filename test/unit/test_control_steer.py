"""SafetyLayer.steer: while following, steer round an unknown obstacle or a standing person,
keeping the target in view, instead of slowing to a stop and turning away (issue 14 item 4:
side_room_bystanders lost the 1.2 m/s walker that way)."""
import dataclasses

import numpy as np
import pytest

from person_follower.control.safety import SafetyLayer, SafetyLimits, target_in_view
from test_control_safety import scan_at

# The natural profile's speeds; the slide off so that only the steer turns.
LIMITS = SafetyLimits(max_linear_mps=1.3, max_reverse_mps=0.3, max_angular_radps=1.0,
                      max_linear_accel_mps2=0.8, max_linear_decel_mps2=1.5, max_angular_accel_radps2=2.0,
                      stop_distance_m=0.45, slow_distance_m=1.0, robot_half_width_m=0.25, avoid_turn_radps=0.0,
                      steer_max_radps=0.6, steer_lookahead_s=1.0, view_half_angle_rad=0.45)
NONE = np.zeros((0, 2))


def moving_layer(limits=LIMITS, v=1.2):
    layer = SafetyLayer(limits)
    layer.last_v_mps, layer.last_w_radps, layer.last_s = v, 0.0, 0.0
    return layer


def test_the_target_is_in_view_from_the_end_of_the_arc():
    # 1 s at (1.2, 0.3): radius 4 m, heading 0.3 rad, at (4 sin 0.3, 4 (1 - cos 0.3)) = (1.182, 0.179);
    # the target at (3, 0) is atan2(-0.179, 1.818) = -0.098 rad off the old heading, -0.398 off the
    # new one: within 0.45. At 0.4 rad/s: radius 3 m, (1.168, 0.237), -0.129 - 0.4 = -0.529: not.
    assert target_in_view((3.0, 0.0), 1.2, 0.3, 1.0, 0.45)
    assert not target_in_view((3.0, 0.0), 1.2, 0.4, 1.0, 0.45)
    assert target_in_view((3.0, 0.0), 1.2, 0.0, 1.0, 0.45)
    assert not target_in_view((-1.0, 0.0), 1.2, 0.0, 1.0, 0.45)       # behind


def test_an_unknown_obstacle_in_the_look_ahead_is_steered_round_at_full_speed():
    # A return the map does not explain 1.2 m ahead, 0.35 m right; the target 3 m ahead. At
    # 1.2 m/s the braking distance is 1.44 / 3 = 0.48 m: the straight arc is not slowed yet, but it
    # comes within 0.25 + 0.25 = 0.50 m of the return after 1.2 - sqrt(0.5^2 - 0.35^2) = 0.843 m of
    # the 1.2 m look-ahead (free 0.80 m in 0.05 m steps). Steering left: 0.1 rad/s is free for
    # 0.85 m, 0.2 for 0.90 m, 0.3 for all 1.2 m (its closest approach is 0.512 m), and keeps the
    # target in view (-0.398 rad, above): 0.3 rad/s is taken, at full speed.
    points = np.array([[1.2, -0.35]])
    unknown = np.array([True])
    layer = moving_layer()
    assert layer.steer(points, unknown, 1.2, 0.0, None, (3.0, 0.0)) == pytest.approx(0.3)
    # Through filter: the command is 0.3 rad/s (the output ramps at 2 rad/s^2: 0.1 rad/s in
    # 0.05 s), the speed stays 1.2 m/s, and the note says so.
    scan = scan_at([[1.2, -0.35]])
    v, w, note = layer.filter(0.05, 1.2, 0.0, scan, unmapped=unknown, target_xy=(3.0, 0.0))
    assert v == pytest.approx(1.2) and w == pytest.approx(0.1)
    assert note == 'steering round (w 0.00 -> 0.30)'
    # Not following (no target), or the steer off: straight on, as before.
    steer_off = dataclasses.replace(LIMITS, steer_max_radps=0.0)
    for layer, target in ((moving_layer(), None), (moving_layer(steer_off), (3.0, 0.0))):
        v, w, note = layer.filter(0.05, 1.2, 0.0, scan, unmapped=unknown, target_xy=target)
        assert (v, w, note) == (pytest.approx(1.2), 0.0, '')
    # A wall return there (the map's) is passed at its own 0.30 m: nothing to steer round.
    assert moving_layer().steer(points, np.array([False]), 1.2, 0.0, None, (3.0, 0.0)) is None


def test_a_steer_that_would_lose_the_target_is_not_taken():
    # The same return, the target at (2, -0.6), right of it: steering left even 0.1 rad/s turns the
    # target out of view (radius 12 m: at (1.1995, 0.060), heading 0.1: atan2(-0.66, 0.80) - 0.1 =
    # -0.79 rad); steering right only comes nearer the return. The speed is not limited (the
    # conflict is beyond the braking distance): keep the law's turn.
    assert not target_in_view((2.0, -0.6), 1.2, 0.1, 1.0, 0.45)
    assert moving_layer().steer(np.array([[1.2, -0.35]]), np.array([True]), 1.2, 0.0, None, (2.0, -0.6)) is None


def test_a_standing_person_beside_the_way_is_steered_round_not_crawled_past():
    # A person standing 1.6 m ahead, 0.6 m right (radius 0.25): the crossing check keeps
    # 0.25 + 0.25 + 0.3 = 0.8 m between centres over its 2 s, so straight on it slows the robot to
    # x0.2 (0.24 m/s) until it stands, although waiting will never clear them. Steering left
    # 0.3 rad/s (in view of the target at (3, 0)) passes them at full speed: taken.
    standing = np.array([[1.6, -0.6, 0.0, 0.0, 0.25]])
    layer = moving_layer()
    assert layer._speed_on(NONE, np.zeros(0, dtype=bool), 1.2, 0.0, standing)[0] == pytest.approx(0.24)
    assert layer.steer(NONE, np.zeros(0, dtype=bool), 1.2, 0.0, standing, (3.0, 0.0)) == pytest.approx(0.3)
    # The target standing there (waiting) is followed, not steered round: its crossing-check slow-down
    # stays (the person within 0.25 + 0.3 m of the target's position is the target).
    assert layer.steer(NONE, np.zeros(0, dtype=bool), 1.2, 0.0, standing, (1.7, -0.5)) is None
    # Someone walking across there (1 m/s to the left) is yielded to as before, not steered round.
    walking = np.array([[1.6, -0.6, 0.0, 1.0, 0.25]])
    assert layer.steer(NONE, np.zeros(0, dtype=bool), 1.2, 0.0, walking, (3.0, 0.0)) is None


def test_too_late_to_steer_still_stops_and_turns_away():
    # The return 0.3 m ahead, 0.38 m right: already within 0.5 m and nearing, every arc's first step
    # is blocked: no candidate is better than stopping; the stop turns away from it (left) as before.
    layer = moving_layer(dataclasses.replace(LIMITS, avoid_turn_radps=0.5), v=0.6)
    v, w, note = layer.filter(0.05, 0.6, 0.0, scan_at([[0.3, -0.38]]), unmapped=np.array([True]),
                              target_xy=(3.0, 0.0))
    assert v == 0.0 and w > 0.0 and note.endswith('turning away') and 'steering' not in note
