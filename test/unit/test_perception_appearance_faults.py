"""The appearance model under fault_inputs' malformed bursts, reproduced from rendered frames.

In the whole stack (test/ros/fault_inputs.test, test_2_bursts) the appearance model lost a
walking target three times where the HSV range did not ("target not seen for 0.34-0.36 s"):

- *NaN depth, huge depth*: a second of depth images without one usable pixel. Without depth
  the parts are box fractions, every pixel of them, and that descriptor is not the depth-owned
  one the model was learned on; and with no position the target's track counted as lost
  after ``track_keep_s`` (0.5 s), after which a candidate without a position is refused by the
  gates. Fixed: a model of the box-fraction descriptor, learned alongside from the same
  certain frames, for people without depth (height and position then absent, not failed);
  the track's continuity counts sightings without a position too.
- *reversed camera frames*: the last five images played again newest first. Processed, an
  old frame places the target where it was up to a second ago, outside the gate round its
  map track: published as "not seen". Fixed: a frame not newer than the newest one processed
  (old, or a duplicate) is refused (``StaleFrame``) and the node skips it, publishing nothing,
  as tf2 ignores old and repeated data: the map track, the gates and the controller are about now.
"""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from person_follower.evaluation.closed_loop import load_config
from person_follower.perception.appearance import (AppearanceCandidate, AppearanceModel, AppearanceSelector,
                                                   CueStats, Descriptor, OnlineCombiner, SelectorSettings,
                                                   describe_hsv)
from person_follower.perception.detector import Detection
from person_follower.perception.identification_config import identification_from_config
from person_follower.perception.pipeline import StaleFrame

from rendered_frames import render, walking_target
from test_perception_appearance import BROWN, FLOORS, NAVY, WHITE, hsv_pixels, person

DT_S = 1.0 / 15.0
WALK_FROM_S = 1.5       # the target stands 1.5 m in front of the robot (INIT), then walks off at 1 m/s
FRAMES = 50


@pytest.fixture(scope='module')
def frames(tmp_path_factory):
    """(time, image, depth, detections, camera -> map, intrinsics) of the robot following a white-shirted
    target down the lab corridor at 1.5 m (its box cut by the image bottom), 15 Hz."""
    scenario = walking_target(tmp_path_factory.mktemp('walk'), 'walk', 5.7, WALK_FROM_S)
    rendered = render(scenario, FRAMES, DT_S, robot_speed_mps=1.0, robot_from_s=WALK_FROM_S)
    return [(t, image, depth, [Detection(b.u_min, b.v_min, b.u_max, b.v_max, 1.0, 1) for b in truth], camera,
             intrinsics) for t, image, depth, truth, camera, intrinsics in rendered]


def core(model='appearance'):
    config = load_config('target_identifier')
    config.update(surface_to_axis_m=0.2, identity_model=model)
    return identification_from_config(config)[1]


def followed(frames, until):
    """A core after INIT and walking frames up to index ``until``, the target chosen in each walking frame."""
    c = core()
    for k, (t, image, depth, detections, camera, intrinsics) in enumerate(frames[:until]):
        _, target = c.process(image, depth, detections, intrinsics, camera, t)
        if k > c.init.frames:
            assert target == 0, 'frame %d at %.2f s' % (k, t)
    return c


@pytest.mark.parametrize('bad_depth', [np.nan, 1e30], ids=['NaN depth', 'huge depth'])
def test_a_second_without_usable_depth_keeps_the_walking_target(frames, bad_depth):
    c = followed(frames, 30)
    for t, image, depth, detections, camera, intrinsics in frames[30:]:      # 1.3 s of it
        observations, target = c.process(image, np.full_like(depth, bad_depth), detections, intrinsics, camera, t)
        person_ = observations[0]
        # No depth: described by box fractions, no position, no height ...
        assert not person_.descriptor.depth_placed and not person_.has_position
        assert 'height' not in person_.cue_z and 'position' not in person_.cue_z
        # ... and still the target (before the fix: not seen from 0.47 s on, 'no position to check
        # against the gates', its torso z-score 1.7-3.3 against the depth model).
        assert target == 0, '%.2f s: %s %s' % (t, person_.rejected_because, person_.cue_z)


def test_the_box_fraction_descriptor_is_compared_with_the_box_model_learned_alongside(frames):
    c = followed(frames, 30)
    selector = c.selector
    assert selector.box_model.ready and selector.box_model.samples['torso'] > c.init.frames
    for t, image, depth, detections, camera, intrinsics in frames[30:40]:
        observations, _ = c.process(image, np.full_like(depth, np.nan), detections, intrinsics, camera, t)
        by_box = observations[0].descriptor
        like = selector.box_stats.z('torso_colour', selector.box_model.distances(by_box)['torso_colour'])
        unlike = selector.stats.z('torso_colour', selector.model.distances(by_box)['torso_colour'])
        # The box fractions of a box cut by the image bottom hold the shoulders and the wall beside
        # them: nearer the box model than the depth-owned torso model (z 1.0-1.4 against 2.0-2.5 here).
        assert observations[0].cue_z['torso_colour'] == pytest.approx(like)
        assert like < 0.75 * unlike, '%.2f s' % t


def test_old_frames_replayed_newest_first_are_refused_and_the_target_kept(frames):
    """fault_inputs' 'reversed camera': the last five images again, newest first, two after every new one."""
    c = followed(frames, 30)
    replayed = frames[25:30][::-1] * 8
    for k, (t, image, depth, detections, camera, intrinsics) in enumerate(frames[30:]):
        _, target = c.process(image, depth, detections, intrinsics, camera, t)
        assert target == 0, '%.2f s' % t
        for old in replayed[2 * k:2 * k + 2]:
            with pytest.raises(StaleFrame):
                c.process(old[1], old[2], old[3], old[5], old[4], old[0])
            assert c.newest_time_s == t
    # The same frame again (a duplicate, same stamp) is not newer: refused too, and learned from once
    # (25 copies would shrink every cue's spread 0.95^25 = 0.28 times).
    variance = dict(c.selector.stats.var)
    with pytest.raises(StaleFrame):
        c.process(image, depth, detections, intrinsics, camera, t)
    assert c.selector.stats.var == variance


@pytest.mark.parametrize('model', ['hsv', 'appearance'])
def test_after_the_clock_jumped_back_older_stamps_are_a_new_timeline(frames, model):
    c = core(model)
    t, image, depth, detections, camera, intrinsics = frames[0]
    c.process(image, depth, detections, intrinsics, camera, 5.0)
    with pytest.raises(StaleFrame):
        c.process(image, depth, detections, intrinsics, camera, 4.9)
    c.forget_timeline()
    assert c.newest_time_s is None
    c.process(image, depth, detections, intrinsics, camera, 0.1)
    assert c.newest_time_s == 0.1


def mixed(rgb, other, fraction, n=200):
    """A part whose ``fraction`` of pixels are ``rgb``, the rest ``other`` (a wall in the box)."""
    k = int(round(fraction * n))
    return describe_hsv(np.concatenate([hsv_pixels(rgb, k), hsv_pixels(other, n - k)]))


def test_selector_compares_a_box_fraction_descriptor_with_the_box_model_by_hand():
    """Synthetic: by box fractions the white/navy target's torso is 60 % shirt and 40 % brown wall."""
    by_box = Descriptor(mixed(WHITE, BROWN, 0.6), describe_hsv(hsv_pixels(NAVY)), float('nan'), depth_placed=False)
    s = AppearanceSelector(AppearanceModel(), CueStats(FLOORS), OnlineCombiner(), SelectorSettings())
    box = (280, 60, 360, 479)
    s.initialise([person()] * 10, AppearanceCandidate(1, person(), (2.0, 0.0), box=box), [], 0.0,
                 box_descriptors=[by_box] * 10)
    # Against the depth model the torso is Hellinger sqrt(1 - sqrt(0.6)) = 0.47 away: z = 0.47 / 0.08
    # = 5.9, log-odds 4 + 1.5 (continuing) - 5.9 - brightness: below keep_probability. Against the
    # box model: 0.
    assert s.model.distances(by_box)['torso_colour'] == pytest.approx(math.sqrt(1 - math.sqrt(0.6)), abs=1e-3)
    assert s.box_model.distances(by_box)['torso_colour'] == pytest.approx(0.0, abs=1e-6)
    no_depth = AppearanceCandidate(1, by_box, None, box=box)
    assert s.select([no_depth], 0.1) == 0
    assert no_depth.z['torso_colour'] == 0.0 and 'height' not in no_depth.z
    # Without a box model (none learned) a person without depth is not compared at all.
    learned, s.box_model = s.box_model, AppearanceModel()
    blind = AppearanceCandidate(1, by_box, None, box=box)
    assert s.select([blind], 0.2) == -1 and blind.why.startswith('no depth')
    s.box_model = learned
    # A new track without depth has no position to check against the gate round the target's track (radius 0.7 +
    # 1.5 x 0.8 s = 1.9 m). Nobody but the target was seen looking like it: no position is no evidence against it,
    # and it is judged by its look as a new track is (confirmed on reid_confirm_frames consecutive frames).
    strangers = [AppearanceCandidate(2, by_box, None, box=box) for _ in range(3)]
    assert [s.select([c], 0.8 + 0.04 * k) for k, c in enumerate(strangers)] == [-1, -1, 0]
    assert strangers[0].why == 'a re-identification not yet confirmed'


@pytest.mark.parametrize('look_alike_seen', [False, True])
def test_a_person_without_a_position_passes_the_gates_only_while_nobody_alike_was_seen(look_alike_seen):
    """Issue 13 (session 19): identity_lookalike_junction seed 15 ep 4, the target whole in the image at 10.4-11.6 m,
    beyond the depth's range, refused for "no position to check against the gates". Where a person is cannot be told
    without depth, but that is no evidence against who it is, unless someone else who looks like the target was seen:
    then where they are is the only tell, and the unlocated person stays refused."""
    s = AppearanceSelector(AppearanceModel(), CueStats(FLOORS), OnlineCombiner(), SelectorSettings())
    box, beside = (280, 60, 360, 479), (420, 60, 500, 479)
    others = [AppearanceCandidate(5, person(trousers=BROWN), (2.0, 0.8), box=beside)] if look_alike_seen else []
    by_box = Descriptor(person().torso, person().legs, float('nan'), depth_placed=False)
    s.initialise([person()] * 10, AppearanceCandidate(1, person(), (2.0, 0.0), box=box), others, 0.0,
                 box_descriptors=[by_box] * 10)
    assert bool(s.lookalikes) == look_alike_seen
    gate = [SimpleNamespace(xy=(2.0, 0.0), radius_m=3.0)]       # the controller's LOP gate
    far = [AppearanceCandidate(7, by_box, None, box=(300, 200, 330, 300)) for _ in range(3)]
    chosen = [s.select([c], 2.0 + 0.04 * k, gate) for k, c in enumerate(far)]
    if look_alike_seen:
        assert chosen == [-1, -1, -1] and far[2].why == 'no position to check against the gates'
    else:
        assert chosen == [-1, -1, 0]
    # Switched off (before session 19): refused by the gates whoever was seen.
    s.s.unlocated_when_nobody_alike = False
    late = AppearanceCandidate(8, by_box, None, box=(300, 200, 330, 300))
    assert s.select([late], 2.4, gate) == -1 and late.why == 'no position to check against the gates'


def test_the_track_continues_through_sightings_without_a_position():
    """Chosen without a position for longer than track_keep_s (0.5 s) the track still continues."""
    s = AppearanceSelector(AppearanceModel(), CueStats(FLOORS), OnlineCombiner(), SelectorSettings())
    box = (280, 60, 360, 479)
    s.initialise([person()] * 10, AppearanceCandidate(1, person(), (2.0, 0.0), box=box), [], 0.0,
                 box_descriptors=[person()] * 10)
    no_depth = Descriptor(person().torso, person().legs, float('nan'), depth_placed=False)
    for k in range(1, 20):                      # 1.9 s without depth
        assert s.select([AppearanceCandidate(1, no_depth, None, box=box)], 0.1 * k) == 0
    assert s.last_seen_s == 0.0 and s.last_chosen_s == pytest.approx(1.9)
