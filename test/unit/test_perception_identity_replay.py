"""The appearance model on features recorded from evaluation episodes (identity scenarios).

Each file in test/unit/data/identity is one episode's selector inputs as recorded by
tools/record_identity_features.py (ground_truth boxes in random order, photo-real people,
seed 1, paper/lr, waits), with the judge's truth of which candidate is the target. They are
replayed through a selector built from config/target_identifier.yaml.

lookalike_junction_ep1, lookalike_at_lop_ep2 (head to head, main be76146: the two episodes
where appearance lost the target and never re-identified it, tracking 0.04 and 0.06). The
target walked away alone in plain view; at 5.5 s (6.6 s) its legs, first seen after INIT (too
close: below the image), became a cue after their 10 frames. Nothing had learned how far the
legs of the walking target stray from their mean: the legs' spread was its floor (0.08), and
the brightness residual, now computed over the legs too, kept the torso's spread. The target
itself scored legs z 2.4-5, brightness z 2-5: P 0.0-0.5, lost, and then never certain again, so
nothing could learn otherwise (the controller went LOP, LPP, searched 20 s and stopped). Fixed:
a part that becomes mature brings the spread of its cues over the frames it was learned from
(``CueStats.widen``, never narrower).
"""
import dataclasses

import pytest

from identity_replay import candidate, load, replay, selector

LOST_TIMEOUT_S = 0.3     # config/follower_controller.yaml lost_timeout_s: a longer miss is a loss


def runs_not_chosen(frames):
    """Longest run (s) of frames where the true target is a candidate and nobody / somebody else is chosen."""
    longest, since = 0.0, None
    for f in frames:
        visible = any(f.is_target)
        chosen_target = f.chosen >= 0 and f.is_target[f.chosen]
        if visible and not chosen_target:
            since = f.time_s if since is None else since
            longest = max(longest, f.time_s - since)
        elif chosen_target:
            since = None
    return longest


@pytest.mark.parametrize('name', ['lookalike_junction_ep1.json.gz', 'lookalike_at_lop_ep2.json.gz'])
def test_a_part_that_joins_late_does_not_reject_the_walking_target(name):
    frames = replay(load(name))
    wrong = [f.time_s for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    assert sum(1 for f in frames if any(f.is_target)) > 150
    assert runs_not_chosen(frames) < LOST_TIMEOUT_S


def test_a_box_handed_the_targets_track_id_without_a_position_is_not_the_continuing_track():
    """crowd_two_way ep0 (head to head, main be76146: 2 wrong-target frames, 4 identity switches).
    At 0.80 s and 13.16 s the detector missed the target, and the tracker gave the target's id to
    another box inside the target's: a false detection on its shirt, the green walker behind it.
    Neither had a depth of its own (the box model, by box fractions: the target's white shirt
    filled them), and as the continuing track (bonus, the lower bar) they were chosen with P 0.78
    and 0.88. Fixed: without a map position to gate it, the continuing track must overlap the
    target's last box (IoU ``continuity_box_iou``; those two: 0.12 and 0.10)."""
    frames = replay(load('crowd_two_way_ep0.json.gz'))
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    assert sum(1 for f in frames if f.chosen >= 0) > 300
    assert runs_not_chosen(frames) < LOST_TIMEOUT_S


def test_a_torso_alone_does_not_re_identify_when_the_legs_are_in_view_but_not_seen():
    """identity_lighting ep1 (head to head: 8 wrong-target frames, a false recovery, failed). At
    17.4 s, the target lost in the dark segment, the grey shirt (185) standing 8 m away in the
    bright one (gain 1.35) was as white as the target's: torso z 0.2, gain 0.1. Its legs, in the
    image but with too few valid pixels at that range, were "unverified" (z 2): P 0.85, above the
    re-identification bar, and then the continuing track. Fixed: a part in view but not seen
    (``Descriptor.hidden``, not a part cut off by the image's border) leaves a new track
    ineligible; the file records ``hidden`` as the pipeline computed it.

    Still open (not asserted here): the target itself in the dark segment (gain 0.55) scores gain
    z 4 and is not re-identified for 9.6 s."""
    frames = replay(load('lighting_ep1.json.gz'))
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    assert sum(1 for f in frames if f.chosen >= 0) > 150


def test_a_false_detection_on_part_of_the_targets_body_is_not_kept_as_its_track():
    """identity_fresh_lookalike_ahead ep0 (recorded on main 6be3401's tree with the feet height added to
    the recorder: 1 wrong-target frame, the only one of appearance's 5 episodes; written after the model
    was frozen, a confirmation scenario until this fix). At 56.32 s the detector missed the target
    standing at the destination, and a false detection on its body, (284, 224, 355, 400) inside its
    box (292, 208, 384, 432), took its track id: head and feet cut off (height z 3.2 inside the 0.15 m
    limit; its bottom row 0.29 m above the floor, inside the 0.3 m feet check), the target's depth and
    torso; kept as the continuing track with P 0.80. Fixed: the feet's height above the floor is a cue
    (z 5.4 there: P 0.02); see test_perception_partial_box.py."""
    recorded = load('fresh_lookalike_ahead_ep0.json.gz')
    frames = replay(recorded)
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    visible = sum(1 for f in frames if any(f.is_target))
    chosen = sum(1 for f in frames if f.chosen >= 0 and f.is_target[f.chosen])
    assert visible > 900 and chosen > 0.95 * visible     # 990 of 1005 (992 without the feet cue)
    # The target's longest time visible but not chosen ends in a re-identification after a loss (31.1 s,
    # 7.9 s), with the feet cue as without it.
    for frame in recorded['frames']:
        for c in frame['candidates']:
            if c['descriptor'] is not None:
                c['descriptor']['feet_height_m'] = float('nan')
    assert runs_not_chosen(frames) <= runs_not_chosen(replay(recorded))


def test_the_identifier_is_not_what_bounds_the_tracking_rate_on_paper_two_corners():
    """paper_two_corners as written (``--no-randomise``: no detector misses, the walkers' own speeds; as
    make demo runs it), lockstep, ground_truth boxes, the sprites, recorded on main 7831e10: tracking
    rate 0.811 (883 of 1089 judged frames). The target was in the image in 922 frames and detected in
    887; the selector chose it in 883 of them, each frame it missed alone (the legs colour and
    brightness residual mid-stride, 4 frames). The suspicion that the legs model, learned from 10
    frames at INIT (less than a gait cycle), rejects the walking target for runs of frames does not
    hold on this scenario: what the tracking rate lacks is the time the target is out of view round
    the corners (4.7 s and 3.0 s) and the frames the detector misses. This fails if a change to the
    model makes it refuse the visible target (more than 1 % of its detected frames, or any run of
    misses as long as the controller's lost timeout) or take anyone else."""
    recorded = load('two_corners_as_written.json.gz')
    frames = replay(recorded)
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    detected = sum(1 for f in frames if any(f.is_target))
    chosen = sum(1 for f in frames if f.chosen >= 0 and f.is_target[f.chosen])
    in_view = sum(1 for f in recorded['frames'] if f['target_in_view'])
    assert (in_view, detected) == (922, 887)     # the recording itself: what no identifier can raise
    assert chosen >= 0.99 * detected              # 883
    assert runs_not_chosen(frames) < LOST_TIMEOUT_S


def test_a_look_alike_handed_the_targets_track_id_during_an_ambiguity_is_not_followed():
    """identity_lookalike_junction ep2 (session 6, main 68bc37f: 478 wrong-target frames, 2 false recoveries,
    12.6 s following the look-alike; first 10 s recorded). The look-alike walks 0.75 m beside the target,
    the same shirt, legs below the image (no legs cue yet), 3 cm shorter: to the model they are alike. At
    3.16 s the tracker swapped their ids: the target (id 0) and the look-alike (id 1, the target's id until
    then) were both probable (0.97, 0.96: ambiguous, nobody chosen; the look-alike 1.8 z from where the
    target was expected, the target 0.3). At 3.32 s the detector missed the target and the look-alike,
    alone, was the target's continuing track (P 0.95); from 4.00 s it was followed. Fixed: of two people
    alike to the model, the one farther from where the target is expected is remembered as a person seen
    with the target (later sightings better explained by it are not the target), and its id, if it was
    the target's, is no longer the continuing track.

    Then from 6 s the legs, first seen after INIT, became a cue, formed from their first 10 certain frames
    (0.4 s: less than a gait cycle) and the walking target scored legs colour z 3.9 and brightness z 3.8
    mid-stride (P 0.01-0.3, refused for 2.8 s): 167 of its 223 visible frames chosen. Fixed: a part that
    joins late is formed over one gait cycle (``part_min_frames`` 32, 1.28 s): 222 of 223."""
    frames = replay(load('lookalike_junction_ep2.json.gz'))
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    visible = sum(1 for f in frames if any(f.is_target))
    chosen = sum(1 for f in frames if f.chosen >= 0 and f.is_target[f.chosen])
    assert visible == 223 and chosen >= 0.95 * visible
    assert runs_not_chosen(frames) < LOST_TIMEOUT_S


def longest_refusal_in_view(frames):
    """Longest run (s, first to last frame) of consecutive frames where the true target is a candidate and is
    not chosen (a frame without the target as a candidate ends the run: out of view, missed)."""
    longest, since = 0.0, None
    for f in frames:
        if any(f.is_target) and not (f.chosen >= 0 and f.is_target[f.chosen]):
            since = f.time_s if since is None else since
            longest = max(longest, f.time_s - since)
        else:
            since = None
    return longest


def test_the_targets_legs_in_their_second_look_do_not_lose_it_at_the_turns():
    """paper_distractors as written (the scenario follow_distractors runs; main 24a64cd, lockstep). The
    target's trousers show a pale inner leg with the legs apart, mid-stride and side-on at the turns (median
    V 170 against the model's 60): the legs colour (z 2-4) and the brightness residual (z 3-4.6) rose
    together, one part moving two cues, and its continuing track fell to P 0.01-0.45 in runs of up to
    0.40 s (longer than the controller's 0.3 s: a loss; 5 such runs, ROS follow_distractors had 6-8
    losses). Chosen: 776 of the 879 frames where it is a candidate. Fixed: a part has a second look, learned
    from the continuing track's frames where every other cue is sure, once the same track shows the first
    look again within a gait cycle: 866 chosen, the longest refusal in view 0.16 s (the target leaving the
    image at corner 2, its height off)."""
    frames = replay(load('distractors_as_written.json.gz'))
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    assert sum(1 for f in frames if f.chosen >= 0 and f.is_target[f.chosen]) >= 860
    assert longest_refusal_in_view(frames) < LOST_TIMEOUT_S


def test_the_targets_double_crossing_in_front_of_it_is_not_followed():
    """identity_twins_crossing seed 1 ep 5 (main ee2a814: 2652 wrong-target frames from 5.76 s, followed the
    double for 114 s; recorded to 6.6 s on that code). The double, same shirt, trousers and height, crosses
    northbound right in front of the target: at 5.72 s their boxes touch, from 5.76 s one box is left (the
    target covered, visible 0.43 -> 0.14, not detected), with the target's track id 0.08 m from where the target
    was expected: its continuing track, taken; at 5.96 s the target comes out under the double's id and is
    "another person seen with the target". Fixed: a look-alike seen beside another within ``track_keep_s``
    and not in the frame, its last box covered by the best box (``merge_cover_fraction``), may be hidden in it:
    nobody chosen and the id not trusted; for ``track_keep_s`` after, the best is taken only once every other
    candidate who may be the hidden one is ``continuity_radius_m`` farther from where the target is expected.
    The second file (the same episode recorded to 9 s with the merge rule alone) has the southbound twin
    crossing too: the target missed and the twin, under the double's old id, taken at 6.68 s; then the target
    located on the wall behind at 6.9 m and the twin taken. On the code before: 17 and 23 wrong frames."""
    for name in ('twins_crossing_ep5.json.gz', 'twins_crossing_ep5_second.json.gz'):
        frames = replay(load(name))
        wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
        assert wrong == [], name
        hidden = [round(f.time_s, 2) for f in frames if f.ambiguous and 5.75 <= f.time_s <= 5.93]
        assert hidden == [5.76, 5.8, 5.88, 5.92], name        # 5.84: nobody detected
        # Chosen again once apart: the double goes north, the target on east.
        assert any(f.chosen >= 0 and f.is_target[f.chosen] for f in frames if 6.0 <= f.time_s <= 6.2), name
    frames = replay(load('twins_crossing_ep5_second.json.gz'))
    assert any(f.chosen >= 0 and f.is_target[f.chosen] for f in frames if 6.8 <= f.time_s <= 7.0)


def test_a_look_alike_stepping_into_the_image_after_a_loss_is_not_taken_on_one_frame():
    """identity_fresh_side_by_side seed 2 ep 6 (main c5d5690 with the merge rule above: 2372 wrong-target frames,
    a false recovery; recorded to 19.6 s). The target, lost at corner 1 at 7.7 s, comes back into the image
    at 18.56 s 10 s later (no gate left: the own gate beyond max_gate_radius_m) at P 0.79, 0.74; at 18.72 s the
    look-alike steps in beside it, a 31 px sliver at the image's border under the target's last track id, at
    P 0.88 on its first frame: taken, and the target "another person seen with the target" from then on. A
    frame later the two were ambiguous (P 0.92 and 0.62 without the continuity bonus). Fixed: after a loss
    a new track is the target once it was the unambiguous choice on reid_confirm_frames (3) consecutive
    frames: the target is taken at 19.04 s. With reid_confirm_frames 1 (as before) the look-alike is."""
    recorded = load('fresh_side_by_side_seed2_ep6.json.gz')
    # (Session 12: 'before' also without the look-alike memory, which alone refuses the look-alike there too;
    # session 13: and without following the others after a loss, with which the target is taken at 18.64 s.)
    before = replay(recorded, selector({'reid_confirm_frames': 1, 'lookalike_memory_s': 0.0,
                                        'follow_others_after_loss': False}))
    assert [round(f.time_s, 2) for f in before if f.chosen >= 0 and not f.is_target[f.chosen]][:1] == [18.72]
    frames = replay(recorded)
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    back = [round(f.time_s, 2) for f in frames if f.time_s > 18.0 and f.chosen >= 0 and f.is_target[f.chosen]]
    assert back[:1] == [19.04]


@pytest.mark.parametrize('name,back_s', [('twins_crossing_seed6_ep1.json.gz', 6.0),
                                         ('twins_crossing_seed6_ep3.json.gz', 6.04)])
def test_the_double_going_behind_the_target_is_remembered_in_the_box_it_vanishes_into(name, back_s):
    """identity_twins_crossing seed 6 eps 1 and 3 (main 40bb0b9: 2645 and 2610 wrong-target frames, the double
    followed from 5.9 s to the end; recorded to 12 s, kept to 7.2 s, where the target leaves the image). The
    double, walking north, goes behind the target from 5.60 s: still detected, but its pixels are the target's
    and its depth the wall's behind (6.90 m), so it no longer looks alike (P 0.00) and its box was last
    remembered at 5.56 s; at 5.76 s it vanishes, and the target's box covers only 0.64 of that old box (below
    ``merge_cover_fraction``): no merge, the target's id handed to the double coming out north, taken as the
    continuing track. Fixed: a remembered look-alike too hidden to tell (no position, someone else's depth, or
    located where the target cannot be) whose box touches a look-alike's keeps that box as its own (5.72 s:
    covered 0.90). Then nobody is chosen at 5.76 s, the double (P 0.78) is not taken, and the target is
    chosen again once out of the double's box.

    Session 17 (people seen with the target compared in metres): ep 1 keeps 9 target frames after 5.8 s, not 12. At
    5.84 s the target is 0.16 m from its own prediction and 0.16 m from the double's (id 2): no longer "another person
    seen with the target" (in gate units 0.14 of the double's gate against 0.18 of its own) but "a look-alike may be
    hidden in its box" (ambiguous), which it is: the double is behind it. The target is then "just out of a
    look-alike's box, not yet told apart" at 6.28, 6.32 and 6.76 s, 0.35 m from the double: a frame not chosen, none
    wrong (ep 3: 13 frames, 6.28 and 6.44 s refused, 6.68 s taken)."""
    frames = replay(load(name))
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    assert [round(f.time_s, 2) for f in frames if f.ambiguous and 5.74 <= f.time_s <= 5.78] == [5.76]
    back = [round(f.time_s, 2) for f in frames if f.time_s > 5.8 and f.chosen >= 0 and f.is_target[f.chosen]]
    assert back[:1] == [back_s]
    assert len(back) >= 9


def test_long_after_a_loss_a_torso_alone_is_judged_by_what_its_track_last_showed_of_the_legs():
    """identity_lighting seed 6 ep 3 (ident d99fff0: 2028 wrong-target frames, a false recovery, failed; recorded
    whole, kept to 34 s). Lost at 11.5 s, the target is back in view in the dark stretch from 13.7 s but not
    re-identified (gain z 4: in the dark the white shirt is as dark as a grey one; open). From 32.04 s the grey
    shirt (id 3) stands in the bright light 1.5 m from the robot, its box on the image's bottom edge: on some
    frames its legs are in view (legs z 5-6, P 0.02-0.06), on the others below the image, unverified (z 2,
    P 0.87, as white as the target). It was ambiguous with the target until 33.1 s and then taken (32.28 s
    with the farther-of-two rule, 33.16 s without). Fixed: a part a frame lacks counts as what the same track
    showed of it the last time it showed it, if that is worse than unverified (``part_evidence``): the grey
    stays at P 0.0x, and the target is re-identified at 32.28 s. bf4015d's fix (no re-identification from a
    torso alone after a loss) did the same here but could never re-identify a target standing close in front
    of the robot after a clock jump (the next test)."""
    recorded = load('lighting_seed6_ep3.json.gz')
    frames = replay(recorded)
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    # The target itself is chosen while tracking before the loss, and again from 32.28 s.
    assert sum(1 for f in frames if f.time_s < 11.5 and f.chosen >= 0 and f.is_target[f.chosen]) > 200
    back = [round(f.time_s, 2) for f in frames if f.time_s > 20.0 and f.chosen >= 0 and f.is_target[f.chosen]]
    assert back[:1] == [32.28]


def test_after_a_clock_jump_the_target_standing_close_with_its_legs_below_the_image_is_re_identified():
    """fault_time_jump (rostest): after the clock jumps back the identifier forgets the target's sightings
    (``reset_tracks``), and the target stands close in front of the stopped robot, its legs below the image.
    It is re-identified from its torso (legs unverified) on ``reid_confirm_frames`` frames: nothing its new
    track showed contradicts the model. (Under bf4015d it was never eligible again.)"""
    recorded = load('lighting_seed6_ep3.json.gz')
    sel = selector()
    replay({'init': recorded['init'], 'frames': [f for f in recorded['frames'] if f['time_s'] < 11.0]}, sel)
    sel.reset_tracks()                                   # the clock jumped back
    frame = next(f for f in recorded['frames'] if f['time_s'] >= 10.0)
    target = next(c for c in frame['candidates'] if c['is_target'])
    chosen = []
    for k in range(5):
        c = candidate(dict(target, track_id=99))
        c.descriptor = dataclasses.replace(c.descriptor, legs=None)      # below the image
        chosen.append(sel.select([c], 1.0 + 0.04 * k))
    assert chosen == [-1, -1, 0, 0, 0]


def test_with_nothing_but_the_look_to_tell_a_person_as_alike_to_a_look_alike_seen_before_is_not_taken():
    """identity_fresh_side_by_side with the SSD (seed 1 ep 0, paper/lr, natural; main 14c8181, 133 wrong-target
    frames in the first 30 s, 132 over the whole episode before). The look-alike beside the target at INIT is
    learned as a look-alike on certain frames (0.7-1.4 s, apart from the target). The target is lost at 9.4 s and,
    walking on up the corridor, too far for the SSD (boxes under 30 px wide): never detected again. At 19.4 s the
    look-alike, standing in the corridor, steps into the image: the same shirt, 2 cm shorter, its trousers not a cue
    (the target's legs never matured under the SSD's poor tracking, tracking rate 0.21): P 0.88-0.97, taken at
    19.48 s and followed (131 frames). The only gate near it is the controller's LOP gate, 17 m wide. Fixed: a
    new track that nothing but its look can tell (in no gate narrower than max_gate_radius_m) is not taken while
    a remembered look-alike's model explains it within ambiguity_margin of the target's ('as alike to a person
    seen apart from the target'), while the target's model is its torso alone (legs no cue; with both parts
    learned, the target's exact double of identity_twins_crossing is left to position as before: seed 1 ep 0's
    recovery at 30.24 s, refused without that condition, is kept). Still open (asserted as it is): the SSD's one
    box over the target and the look-alike walking side by side at 7.68 and 7.80 s (IoU 0.56 and 0.49 with the
    target's truth box).

    Session 17: 195 target frames, not 161: at 3.36-4.68 s the target walking beside the look-alike (0.5 m apart) was
    refused as "another person seen with the target", the look-alike's gate grown to 3.4 m since INIT (unseen 1.8 s):
    0.59 m from the look-alike's prediction (0.17 of its gate) against 0.37 m from its own (0.30). In metres it is the
    target's (identity_lookalike_junction's signature, ``_better_explained_by_other``)."""
    recorded = load('ssd_side_by_side_ep0.json.gz')
    frames = replay(recorded)
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == [7.68, 7.8]
    refused = [round(f.time_s, 2) for f in frames
               if any(c.why == 'as alike to a person seen apart from the target' for c in f.candidates)]
    assert refused and refused[0] == 19.4
    # The target itself is followed until the loss (session 17: 195 frames, 34 more than in gate units, above).
    assert sum(1 for f in frames if f.chosen >= 0 and f.is_target[f.chosen]) == 195


def test_the_look_alike_beside_the_target_at_init_is_remembered_though_their_boxes_touch():
    """identity_fresh_side_by_side with the SSD, seed 1 ep 1 (8ae4a0c: 150 wrong-target frames, a false recovery
    onto the look-alike at 16.8 s). As in ep 0 the target, lost at 7.6 s, was too far for the SSD, and the
    look-alike standing in the corridor was taken at 16.96 s (P 0.88, no narrow gate holding it). The look-alike
    memory was empty: the look-alike had been seen only beside the target, its box touching the target's (INIT
    too), never apart. Fixed: INIT's others are learned though their boxes touch (at INIT each person's pixels
    are their own, nearest first). Replay: 126 wrong frames -> 0. Session 17: 144 target frames, not 127: at 3.16-3.84 s
    the target (0.45 m from its own prediction) was refused as the look-alike unseen since INIT (0.19 m from its
    prediction but 0.04 of its 4.3 m gate against 0.48 of the target's 0.94 m); compared in metres it is the target."""
    frames = replay(load('ssd_side_by_side_ep1.json.gz'))
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    assert sum(1 for f in frames if f.chosen >= 0 and f.is_target[f.chosen]) == 144


def test_a_person_seen_beside_the_target_is_remembered_while_still_in_view_after_the_loss():
    """identity_lighting seed 1 ep 1 (natural walkers, main 8157b1e: 1990 wrong-target frames, a false recovery,
    failed; session 12 on a1b1dfb: 363; recorded whole, kept to 30 s). The grey shirt (185) stands in the bright
    stretch at (6.23, 9.49) from the start, in view beside the target and remembered as a person seen with it
    (``others``) until 17.40 s, the target's last chosen frame: the target then walks into the dark stretch and is
    not re-identified there (open). The grey shirt stayed in view, under the same tracker id, at the same spot;
    but the others' map tracks moved only on frames the target was chosen, so 3 s later (``others_memory_s``) it
    was a stranger again, as white as the target in the bright light (torso z 0.0, gain 0.0, legs below the image):
    held off by the look-alike memory on every other frame, taken at 22.24 s on the three frames between, and
    followed for the rest of the episode. Fixed: after a loss the others' map tracks follow their sightings
    (``_follow_others``), also across a new tracker id for the same person (24.88 s, 6 -> 11; 28.20 s, 11 -> 12:
    false detections on them took theirs). Without it (``follow_others_after_loss: false``) the replay took the
    grey shirt at 22.24 s; since the look-alike is compared on the target's own cues (session 14, the next test's fix)
    the look-alike memory alone holds it off too, so the rule is shown with that memory off: without either, the grey
    shirt is taken from 20.68 s; with this rule alone, never."""
    recorded = load('lighting_seed1_ep1_natural.json.gz')
    before = replay(recorded, selector({'follow_others_after_loss': False, 'lookalike_memory_s': 0.0}))
    assert [round(f.time_s, 2) for f in before if f.chosen >= 0 and not f.is_target[f.chosen]][:1] == [20.68]
    alone = replay(recorded, selector({'lookalike_memory_s': 0.0}))
    assert [round(f.time_s, 2) for f in alone if f.chosen >= 0 and not f.is_target[f.chosen]] == []
    memory_alone = replay(recorded, selector({'follow_others_after_loss': False}))
    assert [round(f.time_s, 2) for f in memory_alone if f.chosen >= 0 and not f.is_target[f.chosen]] == []
    frames = replay(recorded)
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    # Until the loss the target is chosen as before (the rule acts only after a loss).
    assert ([f.chosen for f in frames if f.time_s <= 17.44] == [f.chosen for f in before if f.time_s <= 17.44])
    refused = [round(f.time_s, 2) for f in frames if f.time_s > 22.0
               and any(c.why == 'another person seen with the target' for c in f.candidates)]
    assert 22.24 in refused and 25.0 in refused and 28.24 in refused


def test_a_box_wide_enough_for_two_people_is_not_the_target():
    """identity_fresh_side_by_side with the SSD, seed 1 ep 0 (natural, main 8157b1e: 2 wrong-target frames, the
    episode failed; recorded with each box's width at the person's depth, kept to 10 s). The look-alike walks
    beside the target, a step behind; at 7.68 and 7.80 s the SSD gives one box over both (IoU 0.49-0.56 with the
    target's truth box), the target's track id on it, its depth the target's: taken as the target's continuing
    track (P 0.98-0.99). That box is 0.86 and 0.87 m wide at the target's depth; the SSD's boxes of one person
    in this recording are 0.47 m wide (median), 0.63 m at most, and the widest sprite's truth box is 0.73 m
    (0.41 of a 1.8 m height). Fixed: a box wider than ``max_person_width_m`` (0.8 m) is not the target, and
    nothing is learned from it; the frame is ambiguous when the box looks like the target. (Session 17: 195 target
    frames, not 161, as in the test above: the target no longer refused as the look-alike at 3.36-4.68 s.)"""
    recorded = load('ssd_side_by_side_ep0_widths.json.gz')
    before = replay(recorded, selector({'max_person_width_m': 100.0}))
    assert [round(f.time_s, 2) for f in before if f.chosen >= 0 and not f.is_target[f.chosen]] == [7.68, 7.8]
    frames = replay(recorded)
    assert [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]] == []
    assert [round(f.time_s, 2) for f in frames if f.ambiguous and 7.6 <= f.time_s <= 7.9] == [7.68, 7.8]
    # The target's own frames are kept by this rule: 195 before and after (the 7.76 s box, 0.78 m wide, is the
    # target's), with ``behind_cover_fraction`` off in both. With it (session 20) 194: at 8.04 s the look-alike, a step
    # nearer, has an SSD box loose over the target's side, 0.75 of the target's own box inside it: ambiguous.
    chosen = sum(1 for f in frames if f.chosen >= 0 and f.is_target[f.chosen])
    assert chosen == 194
    frames = replay(recorded, selector({'behind_cover_fraction': 0.0}))
    before = replay(recorded, selector({'max_person_width_m': 100.0, 'behind_cover_fraction': 0.0}))
    chosen = sum(1 for f in frames if f.chosen >= 0 and f.is_target[f.chosen])
    assert chosen == sum(1 for f in before if f.chosen >= 0 and f.is_target[f.chosen]) == 195


def test_a_look_alike_back_in_view_after_the_search_is_compared_on_the_targets_own_cues():
    """identity_lighting seed 1 ep 1 again (natural walkers, main 7e9dba1, with the fix above: 1942 wrong-target frames,
    a false recovery at 35.44 s in SEARCHING, failed; recorded to 42 s, kept to 36 s). The target, lost in the dark
    stretch at 17.4 s, is not re-identified (open). The grey shirt, learned as a look-alike at 17.08 s (a certain frame,
    apart from the target) and followed as a person seen with it until out of view at 20.6 s, comes back into view
    after the search's turn at 35.32 s under a new tracker id (18), 2 m from the last observed position: no narrow gate
    holds it, and the look-alike memory must. The target's model has no legs cue (never mature: below the image up
    close), so its score of the grey shirt has the torso alone (log-odds 2.3-3.1); the look-alike's model, learned from
    one frame, was compared with the legs too, scored with the target's statistics of a part that is no cue for it
    (legs colour z 2.4-4.8, and the legs in the brightness residual, z 1.5-2.7): log-odds -3.9 to -0.6, the grey
    shirt unlike itself, taken at 35.44 s (P 0.96) and followed. Fixed: the look-alike is compared on the target's own
    evidence (torso, height, feet; not the legs). Every other replay file keeps its choices frame for frame."""
    frames = replay(load('lighting_seed1_ep1_natural_36s.json.gz'))
    wrong = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    back = [f for f in frames if 35.3 <= f.time_s <= 36.0 and f.candidates]
    assert len(back) >= 15
    assert all(f.chosen == -1 for f in back)
    assert [c.why for c in back[3].candidates] == ['as alike to a person seen apart from the target']
    # Until the loss the choices are those of the 30 s recording's test above (the rule acts after a loss only).
    assert sum(1 for f in frames if f.chosen >= 0 and f.is_target[f.chosen]) == 289


def test_a_new_id_first_explained_by_a_person_seen_with_the_target_stays_them_while_tracked():
    """identity_lookalike_junction seed 15 ep 1 (natural walkers, paper/lr, main 0f9a062: 1331 wrong-target frames, 2
    false recoveries, failed; recorded whole, kept to 24 s). The look-alike (id 0, the target's shirt, near-black
    trousers, 3 cm shorter) walked beside the target and was remembered as a person seen with it. The target was lost
    at 15.48 s turning north at the first corner; the look-alike, still walking east, went out of view at 16.60 s and
    came back round the corner under a new tracker id (13) at 18.68 s, 0.76 m from where its map track predicted it
    (gate units 0.2) and 1.9 m from where the target's did (0.34): "another person seen with the target". But that
    was decided anew on every frame, both gates growing with the time unseen, and the look-alike walked north as the
    target had: from 19.32 s it was nearer the target's gate, a stranger, inside the LOP gate (7.3 m: no narrow gate)
    at P 0.81, re-identified at 19.40 s and followed. Fixed: after a loss, a new id first seen better explained by a
    followed person seen with the target takes over that person's map track (``keep_explained_tracks``); while the
    tracker keeps the id it is that person. Here the target is re-identified when it comes into view at 21.80 s
    (id 14, 8.8 m up the corridor). Every other replay file keeps its choices frame for frame. (Session 17: without
    ``keep_explained_tracks`` the look-alike is now taken at 20.56 s, 84 wrong frames, not at 19.40 s, 111: compared
    in metres it stays nearer its own prediction than the target's a little longer.)"""
    recorded = load('lookalike_junction_seed15_ep1_natural.json.gz')
    before = replay(recorded, selector({'keep_explained_tracks': False}))
    wrong_before = [round(f.time_s, 2) for f in before if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong_before[:1] == [20.56] and len(wrong_before) > 80
    frames = replay(recorded)
    assert [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]] == []
    alone = [f for f in frames if 18.6 <= f.time_s <= 21.5 and len(f.candidates) == 1]
    assert len(alone) > 50 and all(f.chosen == -1 and f.candidates[0].why == 'another person seen with the target'
                                   for f in alone)
    back = [round(f.time_s, 2) for f in frames if f.chosen >= 0 and f.is_target[f.chosen] and f.time_s > 19.0]
    assert back[:1] == [21.8]
    # Until the loss the target is chosen as before (the rule acts only after a loss).
    assert [f.chosen for f in frames if f.time_s <= 18.6] == [f.chosen for f in before if f.time_s <= 18.6]


def test_a_look_alike_unseen_since_init_does_not_explain_the_target_walking_off_beside_where_it_stood():
    """identity_lookalike_junction seed 15 ep 2 (natural walkers, paper/cv_map, main 4eaf6ee: 2462 wrong-target frames,
    2 false recoveries, the look-alike followed for 98 s; recorded whole, kept to 10 s). The look-alike stood beside the
    target at INIT and is remembered as a person seen with it, not seen since. At 3.08 s, as the target starts to walk,
    its own continuing track was refused as "another person seen with the target": the look-alike's gate had grown to
    4.7 m, and in gate units the target, 0.08 m from where it was expected and 0.51 m from the look-alike, was as near
    to either (0.108 of the look-alike's gate against 0.10 of its own). Lost, the look-alike re-identified at 4.32 s.
    Fixed (session 17): compared in metres, inside the other's gate, and an other explains only the frame's candidate
    nearest to them (``_better_explained_by_other``). Replay: 141 wrong frames from 4.32 s before, 0 after; the target
    chosen on all 237 frames it is in view."""
    import math
    from person_follower.perception.appearance import AppearanceSelector

    def in_gate_units(self, c, time_s):          # session 16's rule
        if self.target_track is None:
            return None
        to_target = math.dist(c.position_xy, self.expected_position(time_s)) / self.gate_radius(time_s)
        for track_id, other in self.others.items():
            radius = self.s.gate_radius_m + self.s.max_target_speed_mps * max(0.0, time_s - other.time_s)
            to_other = math.dist(c.position_xy, other.predict(time_s, self.s.prediction_horizon_s)) / radius
            if to_other < 1.0 and to_other < to_target:
                return track_id
        return None

    recorded = load('lookalike_junction_seed15_ep2_natural.json.gz')
    sel = selector()
    sel._better_explained_by_other = in_gate_units.__get__(sel, AppearanceSelector)
    before = replay(recorded, sel)
    wrong_before = [round(f.time_s, 2) for f in before if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong_before[:1] == [4.32] and len(wrong_before) == 141
    frames = replay(recorded)
    assert [round(f.time_s, 2) for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]] == []
    visible = [f for f in frames if any(f.is_target)]
    assert len(visible) == 237 and all(f.chosen >= 0 and f.is_target[f.chosen] for f in visible)


def test_the_targets_id_back_after_a_gap_or_out_of_reach_does_not_vouch_for_the_look_alike_at_the_lop():
    """identity_lookalike_at_lop seed 15 (natural walkers, paper/cv_map; session 15's 30 episodes: 9 wrong-target frames
    in eps 14, 19, 24, 25; recorded on session 16's main, kept to 18.0 / 18.2 s). The target walks past the look-alike
    standing at the LOP on the same line of sight, and the look-alike, never detected apart from the target before,
    comes out of the overlap carrying the target's tracker id.
    - Ep 19: the target hidden at the corner 16.80-17.12 s (no box at all); at 17.16 s its id is on the look-alike,
      0.67 m from the prediction, inside the continuity reach; its legs not seen (no cue for a continuing track):
      P 0.84-0.95, taken on 5 frames until its brown legs showed (z 8). Fixed: the continuing id back after more than
      ``reacquired_gap_s`` unseen is the tracker's guess and must show the parts the model knows, as a new track must.
    - Ep 25: at 17.44 s the id jumps 0.8 m onto the look-alike, out of reach (not continuing), and at 17.60 s, the reach
      grown, it was the continuing track again: taken at P 0.84 and 0.80 (17.60 s is the target's by this file's IoU
      label, the judge's wrong frame with 17.64 s). Fixed: the target's id seen out of reach is no longer the target's
      (``drop_id_out_of_reach``).
    Every other replay file keeps its choices (session 16's ep 24, not stored: its one frame, 18.08 s, the box over
    both at the look-alike's spot at P 0.53, is not chosen either)."""
    before = replay(load('lookalike_at_lop_seed15_ep19_natural.json.gz'),
                    selector({'reacquired_gap_s': 1e9, 'drop_id_out_of_reach': False, 'view_change_hold_s': 0.0}))
    assert [round(f.time_s, 2) for f in before if f.chosen >= 0 and not f.is_target[f.chosen]] == [
        17.16, 17.2, 17.24, 17.28, 17.32]
    gap_only = replay(load('lookalike_at_lop_seed15_ep19_natural.json.gz'), selector({'drop_id_out_of_reach': False}))
    assert [f.time_s for f in gap_only if f.chosen >= 0 and not f.is_target[f.chosen]] == []
    frames = replay(load('lookalike_at_lop_seed15_ep19_natural.json.gz'))
    assert [f.time_s for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]] == []
    # The target's own frames are all kept: only those 5 change, and the view-change hold (not in ``before``) adds
    # only the target's own.
    assert all(f.chosen == b.chosen or (b.chosen < 0 and f.is_target[f.chosen])
               for f, b in zip(frames, before) if not 17.1 < f.time_s < 17.4)
    # 355 before session 19's view-change hold; with it 10 more, every one the target's (no wrong frame above).
    assert sum(1 for f in frames if f.chosen >= 0) == 365

    recorded = load('lookalike_at_lop_seed15_ep25_natural.json.gz')
    before = replay(recorded, selector({'reacquired_gap_s': 1e9, 'drop_id_out_of_reach': False,
                                        'view_change_hold_s': 0.0}))
    assert [round(f.time_s, 2) for f in before if f.chosen >= 0 and f.time_s > 17.5] == [17.6, 17.64]
    assert [round(f.time_s, 2) for f in before if f.chosen >= 0 and not f.is_target[f.chosen]] == [17.64]
    frames = replay(recorded)
    assert [round(f.time_s, 2) for f in frames if f.chosen >= 0 and f.time_s > 17.42] == []
    # Those 2 fewer than ``before`` (392), and 9 more of the target's own with the view-change hold (session 19).
    assert [f.time_s for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]] == []
    assert sum(1 for f in frames if f.chosen >= 0) == sum(1 for f in before if f.chosen >= 0) - 2 + 9 == 399


def judged_wrong(recorded, frames):
    """Times of the chosen frames whose box the judge gives to someone else than the target (judge.best_match on the
    file's truth boxes; the files' ``is_target`` is IoU >= 0.5 with the target, which a box over both can also pass)."""
    from types import SimpleNamespace
    from person_follower.evaluation.judge import best_match
    wrong = []
    for f, stored in zip(frames, recorded['frames']):
        box = stored['candidates'][f.chosen]['box'] if f.chosen >= 0 else None
        if box is None:
            continue
        truth = [SimpleNamespace(person_id=p, box=tuple(b), is_target=t) for p, b, t in stored['truth']]
        match = best_match(tuple(box), truth)
        if match is not None and not match.is_target:
            wrong.append(round(f.time_s, 2))
    return wrong


def test_a_refused_sighting_of_the_targets_id_does_not_restart_its_continuity():
    """identity_lookalike_at_lop seed 16 (not tuned on in session 17; natural walkers, paper/cv_map; recorded on main
    1a1f90d, kept to 18.0 s): the lead's 30 episodes after ``reacquired_gap_s`` left 6 wrong-target frames, eps 1 and
    27, both the look-alike standing at the LOP (14.65, 2.11) carrying the target's tracker id, its legs below the image
    (no legs cue for a continuing track).
    - Ep 27: the target hidden from 16.92 s; at 17.24 s its id is on the look-alike, back after the gap, so it had to
      show its legs' last evidence (z 4.2): P 0.05, refused. At 17.28 s it was 0.04 s after that sighting, no longer
      "back after a gap": P 0.80-0.96, taken 17.28-17.40 s (4 frames) until its brown legs showed (z 8).
    - Ep 1: the id last chosen at 17.08 s, seen at 17.20 s on the box over both at P 0.01 (refused), none at 17.24-17.32
      s, on the look-alike at 17.36 s (0.16 s after the refused sighting, 0.55 m from it): P 0.75 / 0.90, 2 frames (the
      file's IoU label calls them the target's: IoU 0.67 with its box, 0.95 with the look-alike's).
    Fixed: the gap is counted from the id's last frame as the target (chosen), not its last sighting: a sighting that
    was not chosen did not vouch for who wears the id. Both episodes then have no wrong frame; ep 1 keeps all its
    target frames, ep 27 all but 0.04 s at 25.88 s (P 0.48: the model learned otherwise since; not in this file).
    Every other replay file keeps its choices."""
    recorded = load('lookalike_at_lop_seed16_ep1_natural.json.gz')
    frames = replay(recorded)
    assert judged_wrong(recorded, frames) == []          # main: [17.36, 17.4]
    # 17.12 and 17.16 s: the target itself turning at the corner, kept by the view-change hold (session 19); the
    # look-alike, back under its id after the gap, is not.
    assert [round(f.time_s, 2) for f in frames if f.chosen >= 0 and 17.1 < f.time_s < 17.9] == [17.12, 17.16]
    assert all(frames[i].is_target[frames[i].chosen] for i, f in enumerate(frames) if 17.1 < f.time_s < 17.9
               and f.chosen >= 0)
    # main 1a1f90d: 389, those 2 more; session 18: 387; with the view-change hold 396, the 9 more the target's own.
    assert sum(1 for f in frames if f.chosen >= 0) == 396
    recorded = load('lookalike_at_lop_seed16_ep27_natural.json.gz')
    frames = replay(recorded)
    assert judged_wrong(recorded, frames) == []          # main: [17.28, 17.32, 17.36, 17.4]
    assert [round(f.time_s, 2) for f in frames if f.chosen >= 0 and 16.9 < f.time_s < 18.0] == []
    # main 1a1f90d: 402, those 4 more; session 18: 398; with the view-change hold 411, the 13 more the target's own.
    assert sum(1 for f in frames if f.chosen >= 0) == 411


def test_the_turning_targets_own_new_view_is_kept_while_nobody_else_can_be_the_target():
    """identity_lookalike_junction seed 15 ep 0 (natural walkers, paper/cv_map; recorded on main eceefbf, kept to
    16.0 s; the default method never recovered 13 of its 30 episodes there). The target turns north at the first
    corner 4 m ahead; at 14.56 s the renderer switches it from its back view to its side view. From 14.72 s it is
    whole in the image and refused by its look: brightness z 1.4-4.6 and legs colour z 0.3-3.0 at once, position z
    0.8-1.9 (the turn leaves the straight-on prediction), P 0.01-0.37, until the wall hides it at 15.32 s. Nobody
    competes: the look-alike, 2.5 m behind at the image's edge, is outside the expected position. Main chose it on
    none of the 15 frames 14.72-15.28 s. Fixed: the view-change hold (``view_change_hold_s``): its continuing track,
    seen on every frame, alone where the target can be, the shirt, height and feet still typical, stays the target;
    nothing is learned from it."""
    recorded = load('lookalike_junction_seed15_ep0_natural.json.gz')
    for overrides, expected in (({'view_change_hold_s': 0.0}, 0), ({}, 15)):
        frames = replay(recorded, selector(overrides))
        assert judged_wrong(recorded, frames) == []
        turning = [f for f in frames if 14.7 < f.time_s < 15.3]
        assert len(turning) == 15 and all(any(f.is_target) for f in turning)
        assert sum(1 for f in turning if f.chosen >= 0 and f.is_target[f.chosen]) == expected
    assert runs_not_chosen([f for f in frames if f.time_s < 15.3]) < LOST_TIMEOUT_S


def test_a_stale_map_track_does_not_outweigh_the_narrow_gate_the_target_is_in():
    """identity_lookalike_junction seed 15 ep 15 (natural walkers, paper/cv_map; recorded on session 19's tree with the
    view-change hold, eae766e, kept to 23.0 s: 1637 wrong-target frames, 2 false recoveries in the closed loop). The
    target lost at corner 1 (14.8 s), at 21.24 s it is 9.3 m up the north corridor, 0.6 m from the LPP (gate 1.5 m),
    and the look-alike walks north 1.5 m ahead of the robot in the LOP's 11 m gate: ambiguous (P 0.89 and 0.83). The
    one farther from where the target is expected was remembered as the other person, and "where the target is
    expected" was its map track's prediction, 6.4 s unseen: (13.6, 2.2), 1.0 m from the look-alike. The target was
    then "another person seen with the target" and the look-alike re-identified at 21.36 s. Fixed: a narrow gate
    holding one of the two says where the target is expected before a stale map track does."""
    recorded = load('lookalike_junction_seed15_ep15_natural.json.gz')
    frames = replay(recorded)
    assert judged_wrong(recorded, frames) == []                       # eae766e: from 21.36 s on
    assert [round(f.time_s, 2) for f in frames if f.time_s > 21.0 and f.chosen >= 0][:1] == [21.56]
    assert all(f.is_target[f.chosen] for f in frames if f.chosen >= 0)


def test_a_box_mostly_inside_a_nearer_look_alikes_box_is_not_chosen():
    """identity_twins_crossing seed 20 ep 3 with the SSD at 10 Hz (natural walkers, paper/cv_map; recorded on main
    812af8d, kept to 12.0 s: 2 wrong-target frames in the lead's 10 SSD episodes). At 5.64-5.72 s the target, 4.4 m
    away, goes behind its double walking north 3.3 m away. The target's box, carried between detections under its id,
    stays 135 px wide while the target's visible part shrinks to 66 px: 0.75 and 0.91 of it inside the double's box,
    IoU only 0.43 and 0.50 (the double's box is the larger, ``occlusion_iou`` misses it), its own torso pixels 305 and
    98 (1000-1300 before). Chosen at P 0.99 on 5.68 and 5.72 s; the judge gives the box to the double. Fixed
    (``behind_cover_fraction``): a box mostly inside a nearer look-alike's box is ambiguous. Open loop over the
    stored replays the rule costs 11 target frames of 9109 and adds no wrong one: 10 with ground-truth boxes, the far
    target's box wholly inside a near look-alike's (identity_lookalike_junction seed 15 ep 1, 23.48-23.96 s), and 1
    with the SSD, a nearer look-alike's loose box over the target's (ssd_side_by_side_ep0_widths, 8.04 s)."""
    recorded = load('twins_crossing_seed20_ep3_ssd.json.gz')
    before = replay(recorded, selector({'behind_cover_fraction': 0.0}))
    assert judged_wrong(recorded, before) == [5.68, 5.72]
    frames = replay(recorded)
    assert judged_wrong(recorded, frames) == []
    assert [f.ambiguous for f in frames if 5.66 < f.time_s < 5.74] == [True, True]
    # Every other frame keeps its choice: 115 chosen, all the target's.
    assert sum(1 for f in frames if f.chosen >= 0) == sum(1 for f in before if f.chosen >= 0) - 2 == 115


def test_a_person_seen_with_the_target_moving_as_they_do_stays_them_just_after_its_last_choice():
    """identity_fresh_oncoming_twin seed 20 ep 21 (ground truth, natural walkers, paper/cv_map; recorded on main
    20b3701, kept to 8.4 s: 2756 wrong-target frames in the closed loop, the twin followed from 7.76 s to the end; ep 0
    the same at 7.64 s). The twin, in the target's shirt and near-identical trousers, walks south down the corridor the
    target turns north into. Its map track (a person seen with the target) was last moved at 7.20 s, at (6.29, 0.36);
    the target was last chosen at 7.32 s, then the twin vanished behind it (7.36-7.48 s) and came out under its own id
    at 7.52 s, refused as "another person seen with the target" while its stale track was nearer than the target's. But
    the target's track, extrapolated east at 1.1 m/s past the corner where the target turned north, crept towards the
    twin: at 7.76 s the twin at (6.29, -0.24) was 0.21 m from where the target was expected and 0.22 m from its own
    stale prediction, and 0.44 s after the target's last choice (within ``track_keep_s``: no confirmation frames) it was
    taken at P 0.94. Fixed (``follow_others_by_motion``): its id's sightings since 7.52 s move south as its track does,
    not east as the target's: they keep moving its track, and it stays the person it is."""
    recorded = load('oncoming_twin_seed20_ep21.json.gz')
    before = replay(recorded, selector({'follow_others_by_motion': False}))
    assert judged_wrong(recorded, before)[:3] == [7.76, 7.88, 7.92]
    assert len(judged_wrong(recorded, before)) == 15       # the twin at 7.76 s and on every frame from 7.88 s
    frames = replay(recorded)
    assert judged_wrong(recorded, frames) == []
    at = {round(f.time_s, 2): f for f in frames}
    twin = [c for c in at[7.76].candidates if c.track_id == 1]
    assert [c.why for c in twin] == ['another person seen with the target']
    # Up to the twin's first wrong frame every choice is the same: the rule only moves the twin's track after 7.52 s.
    assert ([f.chosen for f in frames if f.time_s < 7.75] == [f.chosen for f in before if f.time_s < 7.75])


def test_after_a_loss_a_look_alike_walking_against_the_targets_heading_is_not_taken():
    """fresh21_ident_oncoming_late seed 20 ep 0 (ground truth, natural walkers, paper/cv_map; recorded on e4944ca, whose
    identification is main 982dc1a's, kept to 14 s: 2539 wrong-target frames in the closed loop). The target, walking
    north at 0.9 m/s up the corridor past corner 1, is last chosen at 8.28 s and leaves the view. At 11.84 s a
    look-alike (an off-white shirt, near-navy trousers, 3 cm taller) steps into the image alone, walking south at 0.5
    m/s towards the robot, inside only the LOP's 6.9 m gate: torso z 0, height z 0.2, its legs below the image
    (unverified, z 2), P 0.85 on three frames: re-identified at 11.96 s and followed to the end. Fixed
    (``oncoming_refusal_s``): within 10 s of the target's last sighting, a new track in no narrow gate whose id walks
    against the target's last heading is not taken."""
    recorded = load('oncoming_late_seed20_ep0.json.gz')
    before = replay(recorded, selector({'oncoming_refusal_s': 0.0}))
    wrong_before = judged_wrong(recorded, before)
    assert wrong_before[:3] == [11.96, 12.0, 12.04] and len(wrong_before) == 51    # the look-alike to the file's end
    frames = replay(recorded)
    assert judged_wrong(recorded, frames) == []
    at = {round(f.time_s, 2): f for f in frames}
    # Refused from its third sighting (the first with a fitted velocity): south at 0.5 m/s, the target's heading north.
    assert [c.why for c in at[11.92].candidates] == ["walking against the target's last heading"]
    # Every choice of the target is kept: the rule changes only the look-alike's frames.
    assert [f.chosen for f in frames if f.time_s < 11.9] == [f.chosen for f in before if f.time_s < 11.9]


def test_after_a_loss_a_look_alike_taking_the_targets_id_head_on_is_not_taken_in_its_gate():
    """fresh21_ident_oncoming_late seed 20 ep 4 (recorded on 9705bd7, kept to 12 s: 2683 wrong-target frames in the
    closed loop, as on main). The look-alike, walking south, meets the target head-on in view at 9.8 s; the tracker
    hands the target's id to it at 9.88 s; the target goes out of view at 10.04 s, and the look-alike, walking on south
    at 0.8 m/s through the target's own 2.6 m gate, is re-identified at 10.44 s (P 0.93). In a gate too: the target's
    own gate is where it was heading, and the person coming the other way walks through it (``oncoming_refusal_s``
    applies in every gate)."""
    recorded = load('oncoming_late_seed20_ep4.json.gz')
    before = replay(recorded, selector({'oncoming_refusal_s': 0.0}))
    wrong_before = judged_wrong(recorded, before)
    assert wrong_before[0] == 10.44 and len(wrong_before) == 39                # the look-alike to the file's end
    frames = replay(recorded)
    assert judged_wrong(recorded, frames) == []
    at = {round(f.time_s, 2): f for f in frames}
    assert [c.why for c in at[10.44].candidates] == ["walking against the target's last heading"]
    assert [f.chosen for f in frames if f.time_s < 10.4] == [f.chosen for f in before if f.time_s < 10.4]


def test_a_look_alike_in_a_wide_gate_or_farther_inside_a_narrow_one_is_not_taken_for_the_target():
    """identity_fresh_lookalike_ahead seed 20 ep 3 (recorded on 9705bd7, kept to 22.6 s: 1956 wrong-target frames in the
    closed loop, main 1942). Lost at corner 1; in LPP the look-alike walks north towards the T-junction (14, 6) a metre
    ahead of the target. At 21.60-21.68 s it is inside only the LOP's 9 m gate (P 0.83-0.93), the target, a sliver at
    the image's left edge (P 0.09-0.37), inside the LPP's 1.5 m gate: main took the look-alike at 21.68 s. With that
    refused at 21.60-21.64 s (``narrow_gate_rivals``), both are inside the LPP's gate at 21.88 s and ambiguous; the one
    remembered as "the other" was the farther from the target's map track, 9.5 s stale at the LOP 5-6 m south: the
    target, so the look-alike was taken at 22.00 s. Now the one farther inside the narrow gate (as a fraction of its
    radius: 0.99 against the target's 0.71) is the other, and the target is re-identified at 22.00 s."""
    recorded = load('lookalike_ahead_seed20_ep3.json.gz')
    before = replay(recorded, selector({'narrow_gate_rivals': False}))
    assert judged_wrong(recorded, before)[:2] == [21.68, 21.72]
    frames = replay(recorded)
    assert judged_wrong(recorded, frames) == []
    at = {round(f.time_s, 2): f for f in frames}
    for t in (21.6, 21.64):
        why = {c.track_id: c.why for c in at[t].candidates}
        assert why[9] == 'in a wide gate only, another candidate in a narrow one'
    assert {c.track_id: c.why for c in at[21.92].candidates}[9] == 'another person seen with the target'
    assert at[22.0].chosen >= 0 and at[22.0].is_target[at[22.0].chosen]
    assert [f.chosen for f in frames if f.time_s < 21.6] == [f.chosen for f in before if f.time_s < 21.6]
