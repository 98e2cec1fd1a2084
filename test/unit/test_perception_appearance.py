"""The appearance model: descriptors, cue distances, cue statistics, the online combiner, the selector."""
import itertools
import math

import cv2
import numpy as np
import pytest

from person_follower.perception.appearance import (HISTOGRAM_BINS, AppearanceCandidate, AppearanceModel,
                                                   AppearanceSelector, CueStats, Descriptor, OnlineCombiner,
                                                   SelectorSettings, boxes_touch, describe_hsv, describe_part,
                                                   fitted_velocity, hellinger, probability)

WHITE = (245, 245, 245)          # RGB
OFF_WHITE = (235, 230, 215)      # the off-white bystander
NAVY = (30, 35, 60)
BROWN = (120, 100, 70)
FLOORS = {'torso_colour': 0.08, 'legs_colour': 0.08, 'brightness': 0.06, 'gain': 0.15, 'height': 0.04}


def hsv_pixels(rgb, n=200, gain=1.0):
    """n HSV pixels of a flat colour (RGB) lit by ``gain``."""
    bgr = np.clip(np.array(rgb[::-1], float) * gain, 0, 255).astype(np.uint8)
    return cv2.cvtColor(np.tile(bgr, (1, n, 1)), cv2.COLOR_BGR2HSV).reshape(-1, 3)


def person(shirt=WHITE, trousers=NAVY, height=1.75, gain=1.0, legs=True):
    return Descriptor(describe_hsv(hsv_pixels(shirt, gain=gain)),
                      describe_hsv(hsv_pixels(trousers, gain=gain)) if legs else None, height)


def test_histogram_bins_white_off_white_and_red_apart():
    white = describe_hsv(hsv_pixels(WHITE))
    off_white = describe_hsv(hsv_pixels(OFF_WHITE))
    red = describe_hsv(hsv_pixels((255, 0, 0)))
    assert white.histogram.shape == (HISTOGRAM_BINS,) and white.histogram.sum() == pytest.approx(1.0)
    assert white.histogram[0] == 1.0                   # achromatic
    # Off-white: S = 255 * 20/235 = 22 (8-bit), 0.0863: the first saturation band (centre 0.085,
    # the next 0.185), sharing (0.0863 - 0.085) / 0.1 = 0.013 of its weight with the second;
    # hue 60 * 15/20 = 45 deg = OpenCV 22 (second 15-unit hue bin): bins 1 + 0 * 12 + 1 and 1 + 12 + 1.
    assert off_white.histogram[2] == pytest.approx(1.0 - (22 / 255 - 0.085) / 0.1)
    assert off_white.histogram[14] == pytest.approx((22 / 255 - 0.085) / 0.1)
    assert red.histogram[1 + 4 * 12 + 0] == 1.0        # saturation band 5 (>= 0.7), hue bin 0
    assert hellinger(white.histogram, off_white.histogram) == pytest.approx(1.0)
    assert white.log_value == pytest.approx([math.log(245)] * 3)


def test_a_colour_shaded_across_a_saturation_edge_moves_its_weight_gradually():
    # Dark trousers, S 0.43 and 0.47 either side of the 0.45 edge: hard bands would put them in
    # different bins (Hellinger 1); soft ones share them between the bands centred at 0.35 and 0.575.
    shade, light = (describe_hsv(np.array([[112, round(s * 255), 60]] * 50, np.uint8)) for s in (0.43, 0.47))
    assert hellinger(shade.histogram, light.histogram) < 0.2
    assert shade.histogram[1 + 2 * 12 + 7] + shade.histogram[1 + 3 * 12 + 7] == pytest.approx(1.0)
    assert shade.histogram[1 + 3 * 12 + 7] == pytest.approx((110 / 255 - 0.35) / 0.225)


def test_hellinger_by_hand():
    assert hellinger(np.array([0.5, 0.5]), np.array([0.5, 0.5])) == pytest.approx(0.0, abs=1e-7)
    assert hellinger(np.array([1.0, 0.0]), np.array([0.0, 1.0])) == pytest.approx(1.0)
    assert hellinger(np.array([0.5, 0.5]), np.array([1.0, 0.0])) == pytest.approx(math.sqrt(1 - math.sqrt(0.5)))


def test_describe_part_counts_only_the_masked_pixels():
    image = np.zeros((20, 20, 3), np.uint8)
    image[:, :10] = (245, 245, 245)
    image[:, 10:] = (200, 60, 30)                      # blue (BGR)
    mask = np.zeros((20, 20), np.uint8)
    mask[:, :10] = 255
    part = describe_part(image, (0, 0, 19, 19), mask, min_pixels=40)
    assert part.pixels == 200 and part.histogram[0] == 1.0
    assert describe_part(image, (0, 0, 19, 19), mask, min_pixels=201) is None
    assert describe_part(image, (0, 0, 19, 19), mask, min_pixels=10, stride=2).pixels == 50


def test_one_gain_explains_a_darker_corridor_but_not_a_grey_shirt():
    model = AppearanceModel()
    model.learn([person()] * model.min_part_samples)
    dark = model.distances(person(gain=0.5))
    assert dark['torso_colour'] == pytest.approx(0.0, abs=1e-6) and dark['legs_colour'] == pytest.approx(0.0, abs=1e-6)
    assert dark['gain'] == pytest.approx(math.log(2), abs=0.02)       # all of it is the light ...
    assert dark['brightness'] == pytest.approx(0.0, abs=0.02)         # ... nothing left over
    grey = model.distances(person(shirt=(128, 128, 128)))
    # Torso log V down by log(245/128) = 0.65, legs unchanged: the median shift is half of it and
    # the residual is the other half, on average.
    assert grey['gain'] == pytest.approx(0.325, abs=0.02)
    assert grey['brightness'] == pytest.approx(0.325, abs=0.02)
    assert model.distances(person(height=1.62))['height'] == pytest.approx(0.13)


def test_model_learns_parts_seen_later_and_moves_slowly():
    # 10 frames to form a part (the default is a gait cycle, 32): the mean of its first frames while 1 / n is
    # above the learning rate, then the moving average.
    model = AppearanceModel(learning_rate=0.1, min_part_samples=10)
    model.learn([person(legs=False)] * 3)             # INIT up close: legs below the image
    assert model.legs is None and model.height_m == pytest.approx(1.75)
    model.update(person())                             # first time the legs are seen ...
    assert model.legs is not None and 'legs_colour' not in model.distances(person())   # ... not a cue yet
    for _ in range(model.min_part_samples - 2):
        model.update(person(trousers=BROWN))
    assert 'legs_colour' not in model.distances(person())
    model.update(person(trousers=BROWN))
    # The mean of its first frames: 1 navy, 9 brown.
    expected = (describe_hsv(hsv_pixels(NAVY)).histogram + 9 * describe_hsv(hsv_pixels(BROWN)).histogram) / 10
    assert model.legs.histogram == pytest.approx(expected)
    assert 'legs_colour' in model.distances(person())
    model.update(person(shirt=(128, 128, 128)))
    assert model.torso.histogram[0] == pytest.approx(1.0)               # grey is achromatic too
    assert model.torso.log_value[1] == pytest.approx(0.9 * math.log(245) + 0.1 * math.log(128))


def test_model_saved_as_a_parameter_comes_back_the_same_and_a_bad_one_is_refused():
    model = AppearanceModel()
    model.learn([person(), person(height=1.71)])
    restored = AppearanceModel()
    restored.take_param(model.to_param())
    assert restored.ready and restored.height_m == pytest.approx(1.73)
    assert restored.distances(person(height=1.73)) == pytest.approx(model.distances(person(height=1.73)))
    legless = AppearanceModel()
    legless.learn([person(legs=False, height=float('nan'))])
    back = AppearanceModel()
    back.take_param(legless.to_param())
    assert back.legs is None and back.height_m is None
    for bad in ({}, {'torso': {'histogram': [1.0], 'log_value': [5.0] * 3, 'pixels': 9}},
                {'torso': dict(model.to_param()['torso'], log_value=[float('nan')] * 3)},
                dict(model.to_param(), height_m='tall')):
        fresh = AppearanceModel()
        with pytest.raises(ValueError):
            fresh.take_param(bad)
        assert not fresh.ready


def test_a_part_becoming_mature_hands_over_its_frames_and_widens_but_never_narrows_the_spread():
    model = AppearanceModel()
    model.learn([person(legs=False)] * 3)
    matured = [model.update(person()) for _ in range(model.min_part_samples)]
    assert matured[:-1] == [[]] * (model.min_part_samples - 1) and matured[-1] == ['legs']
    assert len(model.formed_from('legs')) == model.min_part_samples and model.formed_from('legs') == []
    assert model.update(person()) == []
    stats = CueStats(FLOORS)
    stats.widen([{'legs_colour': 0.1}, {'legs_colour': 0.3}, {'gain': 0.0}], ('legs_colour', 'gain'))
    assert stats.mean['legs_colour'] == pytest.approx(0.2)
    assert stats.var['legs_colour'] == pytest.approx(0.02)             # (0.1^2 + 0.1^2) / (2 - 1)
    assert stats.mean['gain'] == 0.0 and stats.var['gain'] == pytest.approx(0.15 ** 2)   # one value: unchanged
    stats.widen([{'legs_colour': 0.2}, {'legs_colour': 0.2}], ('legs_colour',))
    assert stats.mean['legs_colour'] == pytest.approx(0.2) and stats.var['legs_colour'] == pytest.approx(0.02)


def test_cue_statistics_are_one_sided_floored_and_capped():
    stats = CueStats(FLOORS, rate=0.5, z_max=8.0)
    assert stats.z('height', 0.02) == pytest.approx(0.5)               # 0.02 / floor 0.04
    assert stats.z('height', 10.0) == 8.0                              # capped
    stats.update({'height': 0.1})
    stats.update({'height': 0.1})
    assert stats.mean['height'] == pytest.approx(0.075)
    assert stats.z('height', 0.0) == 0.0                               # closer than usual: no evidence against
    assert stats.z('height', None) == 0.0


def test_combiner_starts_from_the_prior_and_learns_which_cue_separates_the_hard_negative():
    combiner = OnlineCombiner(prior_weight=1.0, prior_intercept=4.0, weight_bounds=(0.5, 4.0), learning_rate=0.05)
    assert combiner.log_odds({}) == pytest.approx(4.0)
    assert combiner.log_odds({'torso_colour': 2.0, 'height': 1.0}) == pytest.approx(1.0)
    # A same-shirted stranger: torso typical, legs 3 sigma away; the target typical in everything.
    before = combiner.weights
    for _ in range(200):
        combiner.update({}, [{'legs_colour': 3.0, 'height': 0.5}])
    after = combiner.weights
    assert after['legs_colour'] > before['legs_colour'] + 0.5
    assert after['torso_colour'] == pytest.approx(before['torso_colour'], abs=0.05)
    assert all(0.5 <= w <= 4.0 for w in after.values())
    assert probability(combiner.log_odds({'legs_colour': 3.0, 'height': 0.5})) < 0.5


def test_combiner_learns_the_same_model_from_the_same_frames():
    """SGDClassifier shuffled each step's rows with numpy's unseeded global random state: two runs of
    one evaluation episode learned different weights (log-odds apart by 1e-12 after 44 frames of the
    identification bench, then growing) and were not reproducible."""
    def learned():
        combiner = OnlineCombiner(learning_rate=0.05)
        for k in range(30):
            combiner.update({'torso_colour': 0.1 * (k % 3)},
                            [{'legs_colour': 3.0, 'height': 0.5}, {'torso_colour': 2.5}, {'gain': 1.0 + 0.1 * k}])
        return combiner.weights, combiner.intercept
    assert learned() == learned()


def selector(**settings):
    return AppearanceSelector(AppearanceModel(), CueStats(FLOORS), OnlineCombiner(), SelectorSettings(**settings))


def cand(track_id, xy, descriptor=None, box=None):
    return AppearanceCandidate(track_id, descriptor or person(), xy, box=box)


def started(s, others=()):
    """A selector after INIT on a white/navy 1.75 m target at (2, 0), track 1."""
    target = cand(1, (2.0, 0.0), box=(280, 60, 360, 479))
    s.initialise([person()] * 10, target, list(others), 0.0)
    return s


def test_two_identical_people_with_no_history_are_ambiguous_in_any_order():
    for order in itertools.permutations([cand(5, (4.0, 1.0)), cand(6, (4.0, -1.0))]):
        s = selector()
        s.model.learn([person()])
        assert s.select(list(order), 1.0) == -1
        assert s.ambiguous


def test_the_continuing_target_is_kept_and_a_stranger_in_its_shirt_but_other_trousers_is_not_taken():
    s = started(selector())
    stranger = person(trousers=BROWN)
    for k in range(1, 30):
        t = 0.04 * k
        frame = [cand(9, (2.0, 1.5), stranger, (500, 100, 560, 470)),
                 cand(1, (2.0 + 0.02 * k, 0.0), box=(280, 60, 360, 479))]
        assert s.select(frame, t) == 1
    # The target leaves the view; the stranger walks to where the target was heading.
    for k in range(30, 60):
        frame = [cand(9, (2.6 + 0.02 * (k - 30), 0.2), stranger, (300, 100, 360, 470))]
        assert s.select(frame, 0.04 * k) == -1
        assert not s.ambiguous


def test_an_off_white_shirt_is_not_the_white_target():
    s = started(selector())
    assert s.select([cand(7, (2.1, 0.0), person(shirt=OFF_WHITE))], 0.5) == -1
    # Unseen 0.6 s (> track_keep_s): the target's new track is taken on its reid_confirm_frames-th (3rd) frame.
    assert [s.select([cand(8, (2.1, 0.0), person())], t) for t in (0.6, 0.64, 0.68)] == [-1, -1, 0]


def test_a_person_seen_beside_the_target_is_not_taken_when_the_target_hides():
    """An identical twin walking 0.8 m beside the target: while the target is hidden the twin is
    the only candidate, in the target's gate, and looks the same: it is not taken."""
    s = started(selector())
    for k in range(1, 20):
        t = 0.04 * k
        frame = [cand(1, (2.0 + 0.04 * k, 0.0), box=(200, 60, 300, 479)),
                 cand(2, (2.0 + 0.04 * k, 0.8), box=(420, 60, 520, 479))]
        assert s.select(frame, t) == 0
    for k in range(20, 30):
        t = 0.04 * k
        assert s.select([cand(2, (2.0 + 0.04 * k, 0.8), box=(420, 60, 520, 479))], t) == -1
    # The target back where it was heading: taken again.
    assert s.select([cand(2, (3.2, 0.8), box=(420, 60, 520, 479)),
                     cand(3, (3.2, 0.0), box=(200, 60, 300, 479))], 1.2) == 1


def test_height_and_position_gates():
    s = started(selector())
    assert s.select([cand(4, (2.0, 0.0), person(height=1.95))], 0.04) == -1      # 0.2 m too tall
    assert s.select([cand(4, (5.0, 0.0))], 0.08) == -1                           # 3 m away in 0.08 s
    assert s.select([cand(4, (2.1, 0.0))], 0.12) == 0


def test_boxes_touch():
    assert boxes_touch((0, 0, 10, 10), (10, 0, 20, 10))
    assert not boxes_touch((0, 0, 10, 10), (15, 0, 20, 10))
    assert boxes_touch((0, 0, 10, 10), (15, 0, 20, 10), margin_px=5)


def legs_showing_floor(fraction):
    """The white/navy target with ``fraction`` of its legs box showing the grey floor between the legs."""
    n = int(round(200 * fraction))
    legs = np.concatenate([hsv_pixels(NAVY, n=200 - n), hsv_pixels((128, 128, 128), n=200)[:n]])
    return Descriptor(describe_hsv(hsv_pixels(WHITE)), describe_hsv(legs), 1.75)


def test_a_cue_that_varies_with_the_gait_widens_its_spread_and_keeps_the_walking_target():
    # A gait cycle of three frames: legs together, 10 % and 20 % floor between the legs. Shirt,
    # height and position say it is the target. With the legs spread learned only from frames where
    # the legs looked typical it stayed narrow and the 20 % frame was dropped at every step (13 of
    # the last 40 frames here; the once-a-second losses in plain view of the simulator's people).
    s = started(selector())
    gait = [person(), legs_showing_floor(0.1), legs_showing_floor(0.2)]
    chosen = [s.select([cand(1, (2.0 + 0.04 * k, 0.0), gait[k % 3], (280, 60, 360, 479))], 0.04 * k)
              for k in range(1, 151)]
    assert chosen[-40:] == [0] * 40
    # The wider legs spread does not take a stranger whose trousers differ entirely.
    assert s.select([cand(9, (8.1, 0.0), person(trousers=BROWN), (280, 60, 360, 479))], 6.1) == -1


PALE = (200, 200, 225)           # the sprites' pale inner trouser leg, seen with the legs apart


def legs_apart(pale_fraction=0.5):
    """The white/navy target mid-stride or side-on: ``pale_fraction`` of its legs pale."""
    n = int(round(200 * pale_fraction))
    legs = np.concatenate([hsv_pixels(NAVY, n=200 - n), hsv_pixels(PALE, n=200)[:n]])
    return Descriptor(describe_hsv(hsv_pixels(WHITE)), describe_hsv(legs), 1.75)


def test_a_part_with_a_second_look_keeps_the_target_through_its_gait_and_turns():
    # Legs together (navy) in 5 frames of 8, apart (half pale) in 3: the legs colour and the brightness
    # residual both jump (one part, two cues). With one look per part the pale frames were refused at every
    # step (paper_distractors: 6-8 losses a run at the turns); with a second look, learned from frames where
    # every other cue is sure and confirmed by the same track's first look, they are kept.
    s = started(selector())
    box = (280, 60, 360, 479)
    for k in range(1, 41):         # the legs mature (part_min_frames 32)
        assert s.select([cand(1, (2.0 + 0.04 * k, 0.0), person(), box)], 0.04 * k) == 0
    assert s.model.mature('legs')
    gait = [person()] * 5 + [legs_apart()] * 3
    chosen = [s.select([cand(1, (3.6 + 0.04 * k, 0.0), gait[k % 8], box)], 1.6 + 0.04 * k) for k in range(1, 121)]
    assert chosen[-80:] == [0] * 80
    assert s.model.second_samples['legs'] >= s.model.second_look_min_frames
    # The second look does not take a stranger whose trousers differ from both looks.
    assert s.select([cand(9, (8.5, 0.0), person(trousers=BROWN), box)], 6.5) == -1


def test_a_look_alike_handed_the_targets_track_id_does_not_teach_its_trousers_as_a_second_look():
    # The tracker hands the target's id to a person in the same shirt, of the same height, where the target is
    # expected, in the pale trousers: every cue but the legs says it is the target. Its legs are pending as a
    # second look, but the track never shows the target's first look again: never learned, never followed.
    s = started(selector())
    box = (280, 60, 360, 479)
    for k in range(1, 41):
        assert s.select([cand(1, (2.0 + 0.04 * k, 0.0), person(), box)], 0.04 * k) == 0
    look_alike = person(trousers=PALE)
    chosen = [s.select([cand(1, (3.6 + 0.04 * k, 0.0), look_alike, box)], 1.6 + 0.04 * k) for k in range(1, 101)]
    assert chosen == [-1] * 100
    assert s.model.second['legs'] is None


def side_by_side_walk(s, wall_behind=False):
    """identity_fresh_side_by_side ep 1, as candidates: a look-alike walks 0.7 m beside the target, passes
    behind it, steps in front of it (the tracker hands it the target's id) and turns away (+y) while the
    target walks on (+x). The covered person has no position (``wall_behind``: the wall's, 1.7 m behind, as
    the depth gave before PixelOwnership.claim_behind_m and is_background). Returns the choices: 'target',
    'lookalike' or None per frame."""
    choices = []
    target_box, beside_box = (200, 60, 300, 479), (340, 60, 440, 479)
    for k in range(1, 61):
        t = 0.04 * k
        target_xy = (2.0 + 0.032 * k, 0.0)
        covered = None
        if k <= 20:          # side by side, apart in the image
            lookalike_xy, lookalike_box, ids = (target_xy[0] - 0.1, -0.7), beside_box, (1, 2)
        elif k <= 40:        # crossing: behind the target, then in front of it, the boxes nearly one
            f = min(0.9, (k - 20) / 8.0)
            lookalike_box = tuple(int(round(b + f * (a - b))) for a, b in zip(target_box, beside_box))
            if k <= 30:
                lookalike_xy, ids, covered = (target_xy[0] + 0.2, -0.7 + 0.6 * f), (1, 2), 'lookalike'
            else:
                lookalike_xy, ids, covered = (target_xy[0] + 0.05, -0.05), (2, 1), 'target'
        else:                # apart again: the look-alike to the side (+y), the target on (+x)
            lookalike_xy, lookalike_box, ids = (3.33, 0.03 * (k - 40)), (60, 60, 160, 479), (2, 1)

        def seen(xy, who):
            if covered != who:
                return xy
            return (xy[0] + 1.7, xy[1]) if wall_behind else None
        frame = [cand(ids[0], seen(target_xy, 'target'), box=target_box),
                 cand(ids[1], seen(lookalike_xy, 'lookalike'), box=lookalike_box)]
        chosen = s.select(frame, t)
        choices.append({-1: None, 0: 'target', 1: 'lookalike'}[chosen])
    return choices


def test_a_look_alike_stepping_in_front_of_the_target_is_not_followed():
    """The boxes of two people one behind the other cannot say which is which, nor can the tracker's ids;
    with a look-alike among them nobody is chosen until they are apart, and then the target is where it was
    heading. Without the rule (occlusion_iou 1) the look-alike, holding the target's id, is followed."""
    for wall_behind in (True, False):
        before = side_by_side_walk(started(selector(occlusion_iou=1.0)), wall_behind)
        assert before.count('lookalike') >= 5
        choices = side_by_side_walk(started(selector()), wall_behind)
        assert 'lookalike' not in choices
        assert choices[:26] == ['target'] * 26
        # Apart after 0.7 s unchosen (a loss): re-identified on its reid_confirm_frames-th (3rd) frame. (Session 17:
        # a frame earlier, at 1.84 s, than in gate units: at 1.68 s the look-alike, 0.03 m from its own prediction and
        # 0.06 m from the target's, is "another person seen with the target" in metres; in gate units it was 0.04 of
        # its gate against 0.036 of the target's, the two ambiguous.)
        assert choices[44:] == [None] + ['target'] * 15


def lookalike_handed_the_id(s):
    """identity_fresh_side_by_side seed 2 ep 4, as candidates: the detector misses the target for a frame as
    a look-alike steps into the image 0.6 m from it, and the tracker hands the look-alike the target's id;
    then both are seen, the target under a new id. Returns the choices per frame."""
    choices = []
    for k in range(1, 41):
        t = 0.04 * k
        target = (2.0 + 0.03 * k, 0.0)
        lookalike = (target[0] - 0.35, 0.5)
        # The scenario's look-alike: the target's shirt, near-black trousers, 2 cm shorter.
        alike = person(trousers=(30, 30, 36), height=1.73)
        if k <= 20:
            frame = [cand(1, target, box=(200, 60, 300, 479))]
        elif k == 21:
            frame = [cand(1, lookalike, alike, box=(60, 60, 160, 479))]
        else:
            frame = [cand(1, lookalike, alike, box=(60, 60, 160, 479)), cand(3, target, box=(200, 60, 300, 479))]
        chosen = s.select(frame, t)
        choices.append(None if chosen < 0 else ('lookalike' if frame[chosen].position_xy == lookalike else 'target'))
    return choices


def test_the_targets_id_on_a_look_alike_0_6_m_away_is_not_its_continuing_track():
    """A person cannot move 0.6 m in 40 ms: the tracker's id there is not the target's continuation (no
    bonus, no lower bar). Without that (continuity_radius_m 10) the look-alike is taken and the target lost."""
    before = lookalike_handed_the_id(started(selector(continuity_radius_m=10.0)))
    assert 'lookalike' in before[20:] and 'target' not in before[20:]
    choices = lookalike_handed_the_id(started(selector()))
    assert 'lookalike' not in choices
    assert choices[:20] == ['target'] * 20
    assert choices[-10:] == ['target'] * 10


def test_a_look_alike_seen_beside_the_target_is_not_taken_the_frame_the_target_is_missed():
    """identity_fresh_side_by_side seed 3 ep 9: a look-alike (P 0.78-0.83 on its own) walks 0.5 m beside the
    chosen target; the one frame the detector misses the target it is the only candidate, in the gate and
    alike: it is a person seen with the target, not the target."""
    s = started(selector())
    alike = person(trousers=(30, 30, 36), height=1.73)
    for k in range(1, 31):
        t = 0.04 * k
        target = (2.0 + 0.03 * k, 0.0)
        beside = cand(2, (target[0], 0.5), alike, box=(60, 60, 160, 479))
        frame = [beside] if k == 21 else [beside, cand(1, target, box=(200, 60, 300, 479))]
        chosen = s.select(frame, t)
        assert chosen == (-1 if k == 21 else 1), k


def test_fitted_velocity_is_the_least_squares_slope_of_the_positions():
    # 1 m/s south, swaying 2 cm out and back in x: the walk is kept, the sway (symmetric in time) fits to 0.
    times = [0.0, 0.04, 0.08, 0.12]
    xys = [(6.30, 0.00), (6.32, -0.04), (6.32, -0.08), (6.30, -0.12)]
    assert np.allclose(fitted_velocity(times, xys), [0.0, -1.0])
    assert np.allclose(fitted_velocity([1.0, 1.5], [(0.0, 0.0), (0.5, 0.25)]), [1.0, 0.5])
