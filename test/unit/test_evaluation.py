"""The judge on hand-built episodes, Wilson intervals, determinism from the seed."""
import math
import os

import pytest

from person_follower.evaluation.experiment import (EpisodeSpec, episode_seed, run_spec, summarise,
                                                   wilson_interval, worst_episode)
from person_follower.evaluation.judge import (MATCH_MIN_OVERLAP, NOBODY, Verdict, judge_choice, judge_episode,
                                              success_time, unmatched, verdicts)
from person_follower.evaluation.metrics import Choice, EpisodeRecord, LabelledBox
from person_follower.geometry import iou

HERE = os.path.dirname(os.path.abspath(__file__))
TARGET_BOX = (100, 100, 199, 399)
BYSTANDER_BOX = (400, 100, 449, 399)
WALL_BOX = (520, 40, 580, 200)                           # overlaps nobody


def hand_built_record(wrong_frames=(3,), reentry_onto_bystander=False, wrong_box=BYSTANDER_BOX):
    """Robot along x at 0.5 m/s for 20 s, the target 1 m ahead, a bystander always in view.

    Frames at 5 Hz; the target is out of view in [6, 10) s; the identifier reports the
    target's box, except in ``wrong_frames`` (``wrong_box``: the bystander's) and when it is out of
    view (nobody). Lost at 6 s, LOP, LPP at 7 s, TRACKING again at 10 s.
    """
    record = EpisodeRecord('hand', 'paper', 'lr', success_center=(10.0, 0.0), success_radius_m=0.6)
    for i in range(201):
        t = 0.1 * i
        record.add_sample(t, (0.5 * t, 0.0), (min(0.5 * t + 1.0, 10.4), 0.0))
    for i in range(100):
        t = 0.2 * i
        visible = not 6.0 <= t < 10.0
        boxes = [LabelledBox('bystander', False, BYSTANDER_BOX)]
        if visible:
            boxes.append(LabelledBox('target', True, TARGET_BOX))
        record.add_truth_frame(t, boxes)
        if not visible:
            record.add_choice(t)
        elif i in wrong_frames or (reentry_onto_bystander and i == 50):
            record.add_choice(t, wrong_box)
        else:
            record.add_choice(t, TARGET_BOX)
    record.add_transition(0.2, 'INIT', 'TRACKING', 'target identified')
    record.add_transition(6.0, 'TRACKING', 'LOP', 'lost')
    record.add_transition(7.0, 'LOP', 'LPP', 'not found at the LOP: LPP (5.00, 0.00)')
    record.add_transition(10.0, 'LPP', 'TRACKING', 're-identified')
    return record


def test_a_choice_is_judged_by_box_then_by_position():
    truth = [LabelledBox('t', True, (0, 0, 99, 99)), LabelledBox('b', False, (200, 0, 299, 99))]
    # IoU of (0, 0, 99, 149) with the target's box: 100*100 / (100*150) = 0.667.
    assert judge_choice(Choice(1.0, (0, 0, 99, 149)), truth, None) == Verdict(1.0, True, True, 't', 'box')
    # IoU 100*100 / (100*250) = 0.4 with the target, 0 with the bystander: the target, loosely boxed.
    assert judge_choice(Choice(1.0, (0, 0, 99, 249)), truth, None) == Verdict(1.0, True, True, 't', 'box')
    assert judge_choice(Choice(1.0, (205, 0, 299, 99)), truth, None) == Verdict(1.0, True, False, 'b', 'box')
    # No truth for the frame: by position, 0.5 m.
    assert judge_choice(Choice(1.0, (0, 0, 9, 9), (1.4, 0.0)), None, (1.0, 0.3)).correct is True
    assert judge_choice(Choice(1.0, (0, 0, 9, 9), (1.4, 0.0)), None, (1.0, 0.4)).correct is False
    unjudged = judge_choice(Choice(1.0, (0, 0, 9, 9)), None, (1.0, 0.0))
    assert unjudged.identified and unjudged.correct is None
    assert judge_choice(Choice(1.0), truth, (1.0, 0.0)) == Verdict(1.0, False, None)


def test_the_targets_own_loose_ssd_boxes_count_as_the_target():
    """Boxes the SSD gave the target in make demo's (session 14) and follow_same_colour_ssd's (session 15)
    bags, with the frame's truth: IoU 0.07-0.49 with its visible box, nobody else in the image. At
    IoU 0.5 they were wrong-target frames; a one-person scenario has nobody else to follow."""
    recorded = [((300, 152, 482, 479), (230, 111, 558, 474)),   # 3.56 s, twice as wide (IoU 0.49)
                ((216, 185, 296, 479), (169, 184, 270, 475)),   # 9.12 s, shifted left (IoU 0.42)
                ((439, 157, 615, 479), (435, 149, 511, 433)),   # 4.44 s, the left half (IoU 0.34)
                ((443, 210, 471, 466), (427, 178, 511, 479)),   # 33.64 s, carried past a corner (IoU 0.29)
                ((331, 106, 607, 479), (443, 103, 519, 199))]   # 3.20 s, its head at 1.1 m (IoU 0.07)
    for truth_box, chosen in recorded:
        assert iou(chosen, truth_box) < 0.5
        verdict = judge_choice(Choice(1.0, chosen), [LabelledBox('target', True, truth_box, 0.5)], None)
        assert verdict == Verdict(1.0, True, True, 'target', 'box')


def test_a_lookalikes_box_beside_the_target_still_counts_wrong():
    """A look-alike walking beside the target, their boxes overlapping: a box on the look-alike is
    wrong even though it overlaps the target too (IoU 0.22), and so is a box the judge cannot tell
    apart (equal overlaps)."""
    target, lookalike = (100, 100, 199, 399), (170, 100, 269, 399)
    truth = [LabelledBox('target', True, target), LabelledBox('twin', False, lookalike)]
    loose_on_twin = (165, 90, 285, 410)
    assert iou(loose_on_twin, target) > MATCH_MIN_OVERLAP and iou(loose_on_twin, lookalike) < 0.9
    assert judge_choice(Choice(1.0, loose_on_twin), truth, None) == Verdict(1.0, True, False, 'twin', 'box')
    between = (135, 100, 234, 399)                       # centred between the two: equal IoU
    assert iou(between, target) == pytest.approx(iou(between, lookalike))
    assert judge_choice(Choice(1.0, between), truth, None) == Verdict(1.0, True, False, 'twin', 'box')
    m = judge_episode(hand_built_record(wrong_frames=(3,)))
    assert m['wrong_target_frames'] == 1 and m['unmatched_choice_frames'] == 0


def test_a_box_on_the_target_in_front_of_a_twin_counts_the_target():
    """identity_twins_crossing seed 15 ep 13 at 6.68 s (session 15: its one wrong-target frame and its false
    recovery): the target in front of the southbound twin, whose visible box holds the target's; the box chosen is
    the target's (IoU 0.94; 0.33 with the twin) and wholly inside the twin's. The highest IoU at IOU_MATCH or more
    decides."""
    target, twin, bystander = (259, 199, 335, 479), (256, 157, 465, 479), (0, 179, 103, 479)
    truth = [LabelledBox('target', True, target), LabelledBox('twin_southbound', False, twin),
             LabelledBox('random_bystander', False, bystander)]
    chosen = (260, 199, 339, 479)
    assert iou(chosen, target) > 0.9 and iou(chosen, twin) < 0.5
    assert judge_choice(Choice(6.68, chosen), truth, None) == Verdict(6.68, True, True, 'target', 'box')
    # A box on the twin itself (its IoU highest) is still the twin.
    assert judge_choice(Choice(6.68, (258, 160, 460, 479)), truth, None).identity == 'twin_southbound'


def test_a_box_on_empty_wall_counts_unmatched():
    truth = [LabelledBox('target', True, TARGET_BOX), LabelledBox('bystander', False, BYSTANDER_BOX)]
    verdict = judge_choice(Choice(1.0, WALL_BOX), truth, None)
    assert verdict == Verdict(1.0, True, False, NOBODY, 'box') and unmatched(verdict)
    # Overlapping the target by less than MATCH_MIN_OVERLAP is not the target either.
    sliver = (195, 100, 294, 399)                        # 5 of its 100 columns on the target: 0.05 of the box
    assert judge_choice(Choice(1.0, sliver), truth, None).identity == NOBODY


def test_following_a_false_detection_is_counted_apart_and_fails():
    record = hand_built_record(wrong_frames=(3, 4, 5), wrong_box=WALL_BOX)   # 0.6 s on a wall box
    m = judge_episode(record)
    assert m['unmatched_choice_frames'] == 3 and m['wrong_target_frames'] == 0
    assert m['unmatched_choice_time_fraction'] == pytest.approx(0.6 / 18.8)
    assert m['wrong_target_time_fraction'] == 0.0
    assert m['tracked_frames'] == 95 - 20 - 3
    assert m['identity_switches'] == 0                   # target, (nobody), target: the same person
    assert m['longest_wrong_follow_s'] == pytest.approx(0.6)
    assert m['reached_destination'] is True and m['success'] is False
    m = judge_episode(hand_built_record(wrong_frames=(), reentry_onto_bystander=True, wrong_box=WALL_BOX))
    [loss] = m['recoveries']
    assert loss['false_recoveries'] == 1 and loss['false_recovery_onto'] == [NOBODY]
    assert m['unmatched_choice_frames'] == 1


def test_judge_of_a_hand_built_episode():
    m = judge_episode(hand_built_record())
    # The robot enters the 0.6 m region round (10, 0) at x = 9.4 m, t = 18.8 s (target at 10.4 m, inside + 0.5).
    assert m['success'] is True and m['reached_destination'] is True and m['strict_success'] is True
    assert m['travel_time_s'] == pytest.approx(18.8)
    assert m['robot_distance_m'] == pytest.approx(9.4)
    # Frames up to 18.8 s: t = 0, 0.2, ..., 18.8 -> 95; nobody chosen in [6, 10) -> 20; frame 3 wrong.
    assert m['frames'] == 95
    assert m['tracked_frames'] == 95 - 20 - 1
    assert m['wrong_target_frames'] == 1 and m['unjudged_frames'] == 0
    assert m['tracking_rate'] == pytest.approx(74 / 95)
    assert m['identity_switches'] == 2                      # target -> bystander -> target
    assert m['longest_wrong_follow_s'] == pytest.approx(0.2)  # one frame
    assert m['wrong_target_time_fraction'] == pytest.approx(0.2 / 18.8)
    assert m['longest_out_of_view_s'] == pytest.approx(4.0)
    [loss] = m['recoveries']
    assert loss['states'] == ['LOP', 'LPP', 'TRACKING']
    assert loss['recovered'] and loss['recovery_time_s'] == pytest.approx(4.0)
    assert loss['censored_time_s'] == pytest.approx(4.0) and loss['false_recoveries'] == 0
    assert loss['tdr_lost_m'] == pytest.approx(3.0)
    assert loss['tdr_recovered_m'] == pytest.approx(5.0)
    assert loss['recovery_distance_m'] == pytest.approx(2.0)
    assert loss['recovery_velocity_mps'] == pytest.approx(0.5)


def test_reentry_onto_someone_else_is_a_false_recovery():
    record = hand_built_record(reentry_onto_bystander=True)      # frame 50 (t = 10 s): the bystander
    m = judge_episode(record)
    [loss] = m['recoveries']
    assert loss['false_recoveries'] == 1 and loss['false_recovery_onto'] == ['bystander']
    assert loss['recovered_at_s'] == pytest.approx(10.2)         # the next frame, TRACKING the target
    assert m['false_recoveries'] == 1
    assert m['success'] is True                                  # 0.2 s on the bystander < 0.5 s


def test_following_a_wrong_person_for_half_a_second_fails():
    m = judge_episode(hand_built_record(wrong_frames=(3, 4, 5)))    # 0.6, 0.8, 1.0 s: 3 frames = 0.6 s
    assert m['longest_wrong_follow_s'] == pytest.approx(0.6)
    assert m['reached_destination'] is True and m['success'] is False
    m = judge_episode(hand_built_record(wrong_frames=(3, 4)))        # 0.4 s
    assert m['success'] is True


def test_a_collision_fails_and_a_long_time_out_of_view_fails_strict_success():
    record = hand_built_record()
    record.collisions = 1
    assert judge_episode(record)['success'] is False
    record = hand_built_record()
    for key in list(record.truth_frames):                # the target out of view from 2 s to 14 s
        if 2.0e6 <= key < 14.0e6:
            record.truth_frames[key] = [b for b in record.truth_frames[key] if not b.is_target]
    for choice in record.choices:
        if 2.0 <= choice.time_s < 14.0:
            choice.box = None
    m = judge_episode(record)
    assert m['longest_out_of_view_s'] == pytest.approx(12.0)
    assert m['success'] is True and m['strict_success'] is False


def test_an_unrecovered_loss_is_censored_at_the_horizon():
    record = hand_built_record()
    record.transitions = record.transitions[:3]          # never back to TRACKING
    record.horizon_s = 30.0
    m = judge_episode(record)
    assert m['success'] is False and m['reached_destination'] is False
    assert m['travel_time_s'] == pytest.approx(20.0)
    [loss] = m['recoveries']
    assert loss['recovered'] is False and loss['recovery_time_s'] is None
    assert loss['censored_time_s'] == pytest.approx(24.0)


def test_success_needs_the_latest_choice_to_be_the_target():
    record = hand_built_record()
    for choice in record.choices:
        if choice.time_s > 15.0:
            choice.box = BYSTANDER_BOX
    assert success_time(record) is None


def test_success_is_not_judged_before_the_robot_is_ever_at_the_destination(monkeypatch):
    import person_follower.evaluation.judge as judge
    record = hand_built_record()
    success_s = success_time(record)
    assert success_s is not None
    calls = []
    monkeypatch.setattr(judge, 'verdicts', lambda r: calls.append(r) or verdicts(r))
    record.samples = [s for s in record.samples if s.time_s < success_s]
    assert success_time(record) is None and calls == []      # never there: no choice judged
    assert success_time(hand_built_record()) == success_s and len(calls) == 1


def test_goals_are_scored_against_the_true_target_when_reached():
    record = hand_built_record()
    record.add_goal(7.0, (5.0, 0.0), 'LPP', 'not found at the LOP: LPP (5.00, 0.00)')
    [loss] = judge_episode(record)['recoveries']
    [goal] = loss['goals']
    # The robot (x = 0.5 t) is within 0.5 m of x = 5 at t = 9 s; the target is at 5.5 m then.
    assert goal['reached'] and goal['scored_at_s'] == pytest.approx(9.0)
    assert goal['distance_m'] == pytest.approx(0.5) and goal['hit'] and goal['kind'] == 'lpp'
    record = hand_built_record()
    record.add_goal(7.0, (20.0, 0.0), 'LPP', 'not found at the LOP: secondary goal (20.00, 0.00)')
    record.add_goal(6.5, (4.0, 0.0), 'LOP', 'LOP by navigation')       # not an LPP goal: not scored
    m = judge_episode(record)
    [goal] = m['recoveries'][0]['goals']
    # Never reached: scored when given up, at the recovery (10 s), the target at 6 m: 14 m off.
    assert not goal['reached'] and goal['scored_at_s'] == pytest.approx(10.0)
    assert goal['distance_m'] == pytest.approx(14.0) and not goal['hit'] and goal['kind'] == 'secondary'
    assert m['goals'] == 1 and m['goal_hits_2m'] == 0


def test_verdicts_follow_the_choices():
    judged = verdicts(hand_built_record())
    assert len(judged) == 100 and [v.correct for v in judged[2:5]] == [True, False, True]


def test_wilson_interval_by_hand():
    low, high = wilson_interval(9, 10)
    # p = 0.9, n = 10, z = 1.96: centre (0.9 + z²/20) / (1 + z²/10) = 0.7890, half-width 0.1931
    assert (low, high) == pytest.approx((0.5958, 0.9821), abs=1e-3)
    assert wilson_interval(0, 0) == (0.0, 0.0)


def test_episode_seed_depends_on_seed_scenario_and_episode_only():
    assert episode_seed(1, 'a', 0) == episode_seed(1, 'a', 0)
    assert len({episode_seed(1, 'a', 0), episode_seed(2, 'a', 0), episode_seed(1, 'b', 0),
                episode_seed(1, 'a', 1)}) == 4


def test_same_seed_gives_an_identical_summary():
    spec = EpisodeSpec(os.path.join(HERE, 'data', 'short_corner.yaml'), 'paper', 'lr', 0, seed=3)

    def summary():
        metrics = run_spec(spec)
        metrics.pop('wall_time_s')
        return summarise({(spec.key, metrics['scenario']): [metrics]}, 1, 3)
    first, second = summary(), summary()
    assert first == second
    cell = first['results']['paper/lr']['short_corner']
    assert cell['episodes'] == 1 and not math.isnan(cell['success_rate'])


def test_top_speed_of_the_hand_built_robot():
    assert judge_episode(hand_built_record())['top_speed_mps'] == pytest.approx(0.5)


def test_each_episode_seeds_its_random_search_and_the_profile_overlays_the_defaults():
    from person_follower.evaluation.closed_loop import PipelineOptions, StackConfig, merge_overlay
    assert StackConfig(PipelineOptions(seed=5)).controller.random_seed == 5
    assert StackConfig(PipelineOptions(seed=6)).controller.random_seed == 6
    default = StackConfig(PipelineOptions())
    natural = StackConfig(PipelineOptions(profile='natural'))
    assert natural.controller.max_linear_mps == 1.4 > default.controller.max_linear_mps
    assert natural.navigation['local_planner']['max_vel_x'] == 1.4
    assert natural.navigation['local_planner']['sim_time_s'] == default.navigation['local_planner']['sim_time_s']
    assert merge_overlay({'a': {'b': 1, 'c': 2}}, {'a': {'b': 3}}) == {'a': {'b': 3, 'c': 2}}
    with pytest.raises(ValueError):
        StackConfig(PipelineOptions(profile='rocket'))


def test_the_worst_episode_is_a_failure_first_then_the_longest_loss():
    def episode(index, success, losses, tracking=0.8, **extra):
        m = {'episode': index, 'episode_seed': 100 + index, 'success': success, 'reached_destination': success,
             'tracking_rate': tracking, 'collisions': 0, 'false_recoveries': 0, 'longest_wrong_follow_s': 0.0,
             'recoveries': [{'censored_time_s': t, 'recovered': r} for t, r in losses]}
        m.update(extra)
        return m
    a = episode(0, True, [(3.0, True)])
    b = episode(1, True, [(9.0, True), (1.0, True)])          # the longest loss of the successes
    c = episode(2, False, [(2.0, True), (6.0, False)])        # a failure: worst whatever its losses
    d = episode(3, False, [(4.0, False)], longest_wrong_follow_s=0.7)
    assert worst_episode([a, b])['episode'] == 1
    assert worst_episode([a, b])['why'] == 'a success: the longest loss of the cell'
    worst = worst_episode([a, b, c, d])
    assert (worst['episode'], worst['episode_seed'], worst['longest_loss_s']) == (2, 102, 6.0)
    assert (worst['losses'], worst['unrecovered_losses']) == (2, 1)
    assert worst['why'] == 'destination not reached; 1 loss(es) never recovered'
    assert 'followed a wrong person for 0.7 s' in worst_episode([a, d])['why']
    assert worst_episode([]) is None


def test_time_lost_sums_every_loss_of_an_episode():
    from person_follower.evaluation.experiment import summarise_cell
    first = dict(judge_episode(hand_built_record()), episode=0)      # lost at 6 s, the target again at 10 s
    second = dict(first, episode=1, recoveries=[])
    assert summarise_cell([first, second])['time_lost_s_mean'] == pytest.approx((4.0 + 0.0) / 2)
