"""BoxFlow: the detector's boxes carried to newer frames by optical flow (perception/detector_flow.py).

Rendered frames of a sprite person crossing the corridor in front of the standing robot (our own
renderer, no image data stored): a box given in one frame, carried 1 to 4 frames (33 to 133 ms)
on, must land on the person's truth box there, much closer than the box left where it was; a box
on a person that vanishes (the region turns flat) or one older than max_carry_s is dropped.
"""
import numpy as np
import pytest

import cv2

from person_follower.geometry import iou
from person_follower.perception.detector import Detection
from person_follower.perception.detector_flow import BoxFlow, FlowSchedule
from person_follower.simulation.scenario import load_scenario

from rendered_frames import render
from test_truth_boundary import MAP

DT_S = 1.0 / 30.0


def crossing(folder):
    """The target crosses 3 m ahead of the robot from left to right at 1.2 m/s."""
    path = folder / 'crossing.yaml'
    path.write_text(
        'name: crossing\nmap: %s\nduration_s: 10.0\nrobot:\n  start: [-0.5, 0.0, 0.0]\ntarget: target\npeople:\n'
        '  - id: target\n    path: [[2.5, 0.8], [2.5, -0.8]]\n    segment_speeds_mps: [1.2]\n'
        '    start_delay_s: 0.0\n    shirt_rgb: [200, 40, 40]\n    trouser_rgb: [30, 35, 60]\n' % MAP)
    return load_scenario(str(path))


@pytest.fixture(scope='module')
def frames(tmp_path_factory):
    """[(time, grey image, truth box array)] of the crossing, 30 frames a second."""
    out = []
    for t, image, _depth, truth, _camera, _intrinsics in render(crossing(tmp_path_factory.mktemp('flow')), 30, DT_S):
        box = truth[0]
        out.append((t, cv2.cvtColor(image, cv2.COLOR_BGR2GRAY),
                    np.array([box.u_min, box.v_min, box.u_max, box.v_max], dtype=float)))
    return out


def detection(box, track_id=3):
    return Detection(int(box[0]), int(box[1]), int(box[2]), int(box[3]), 0.9, track_id)


# The sprite's gait frames change the person's outline from one frame to the next (arms and legs
# swing, the truth box's width jumps by up to 25 %): a carried box cannot follow that, only the
# person's place. Measured on main 318a658's renderer: mean IoU carried / left behind 0.94 / 0.84 (gap 1),
# 0.88 / 0.73 (2), 0.77 / 0.52 (4); centre error median 0.5, 2.5, 3.8 px.
@pytest.mark.parametrize('gap, min_mean_iou', [(1, 0.9), (2, 0.85), (4, 0.72)])
def test_carried_box_lands_on_the_person(frames, gap, min_mean_iou):
    carried_iou, left_iou, centre_error, lost = [], [], [], 0
    for start in range(2, 25):
        t0, grey0, box0 = frames[start]
        t1, grey1, box1 = frames[start + gap]
        flow = BoxFlow()
        flow.start(grey0, t0, [detection(box0)])
        carried = flow.carry(grey1, t1)
        if not carried:
            lost += 1
            continue
        assert carried[0].track_id == 3 and carried[0].confidence == 0.9
        moved = carried[0].as_array()
        carried_iou.append(iou(moved, box1))
        left_iou.append(iou(box0, box1))
        centre_error.append(abs(0.5 * (moved[0] + moved[2]) - 0.5 * (box1[0] + box1[2])))
    assert lost <= 1
    assert np.mean(carried_iou) > min_mean_iou
    assert np.mean(carried_iou) > np.mean(left_iou) + 0.08     # the person moved: a box left behind is off
    assert np.median(centre_error) < 4.0


def test_chained_frames_follow_the_person(frames):
    """Carried on frame after frame for 267 ms (longer than the SSD takes for one frame)."""
    flow = BoxFlow()
    t0, grey0, box0 = frames[2]
    flow.start(grey0, t0, [detection(box0)])
    for t, grey, box in frames[3:11]:
        carried = flow.carry(grey, t)
        assert len(carried) == 1
        assert iou(carried[0].as_array(), box) > 0.65, (t, carried[0], box)
    assert iou(box0, frames[10][2]) < 0.55      # the person did move: a box left behind would be off


def test_a_person_that_vanishes_is_dropped_not_extrapolated(frames):
    flow = BoxFlow()
    t0, grey0, box0 = frames[5]
    t1, grey1, _ = frames[6]
    flow.start(grey0, t0, [detection(box0)])
    flat = grey1.copy()
    u0, v0, u1, v1 = (int(x) for x in box0)
    flat[max(0, v0 - 40):v1 + 40, max(0, u0 - 40):u1 + 40] = 128
    assert flow.carry(flat, t1) == []


def spoiled(grey, box, seed=None):
    """The frame with the person's region turned upside down (``seed`` None) or into noise: texture that
    does not move as the frame before, as when the sprite's gait frame changes; few corners track."""
    out = grey.copy()
    u0, v0, u1, v1 = (int(x) for x in box)
    region = out[v0:v1 + 1, u0:u1 + 1]
    out[v0:v1 + 1, u0:u1 + 1] = (region[::-1, :] if seed is None
                                 else np.random.default_rng(seed).integers(0, 256, region.shape, dtype=np.uint8))
    return out


def carried_through(flow, frames, spoilt):
    """IoU with the truth of the box carried into frames 3-11 (None: no box), frames in ``spoilt`` spoiled."""
    t0, grey0, box0 = frames[2]
    flow.start(grey0, t0, [detection(box0)])
    out = []
    for k in range(3, 12):
        t, grey, box = frames[k]
        carried = flow.carry(spoiled(grey, box, spoilt[k]) if k in spoilt else grey, t)
        out.append(iou(carried[0].as_array(), box) if carried else None)
    return out


def test_a_weak_step_moves_the_box_by_its_own_velocity(frames):
    """Frame 7 spoiled: the box goes on at the velocity of its steps before (229 px/s here) and picks its person
    up again; without weak steps (max_weak_steps 0, as shipped and as the flow before session 22) it is dropped
    there."""
    ious = carried_through(BoxFlow(max_weak_steps=2), frames, {7: None})
    assert all(x is not None and x > 0.8 for x in ious), ious
    assert carried_through(BoxFlow(), frames, {7: None})[4:] == [None] * 5      # off, as shipped


def test_weak_steps_in_a_row_are_counted_and_limited(frames):
    """Frame 7 upside down: the steps into it and out of it (its corners are upside down) are weak, each
    moving the box by the velocity measured before them; with max_weak_steps 1 the second is not (the few
    corners' median or dropped, as before session 22); the next good step measures a new velocity."""
    for max_weak_steps in (2, 1):
        flow = BoxFlow(max_weak_steps=max_weak_steps)
        t0, grey0, box0 = frames[2]
        flow.start(grey0, t0, [detection(box0)])
        for t, grey, _ in frames[3:7]:
            flow.carry(grey, t)
        velocity = flow.boxes[0].velocity_px_s
        moves = []
        for k in (7, 8):
            t, grey, box = frames[k]
            before = flow.boxes[0].detection.u_min
            flow.carry(spoiled(grey, box) if k == 7 else grey, t)
            moves.append((flow.boxes[0].weak_steps, flow.boxes[0].detection.u_min - before) if flow.boxes else None)
        step_px = round(velocity[0] * DT_S)
        if max_weak_steps == 2:
            assert moves == [(1, step_px), (2, step_px)], (moves, step_px)
            t, grey, _ = frames[9]
            flow.carry(grey, t)
            assert flow.boxes[0].weak_steps == 0 and not np.array_equal(flow.boxes[0].velocity_px_s, velocity)
        else:
            assert moves[0] == (1, step_px) and moves[1] != (2, step_px), (moves, step_px)


def test_a_new_detection_of_a_carried_track_takes_its_velocity_over(frames):
    """A detection whose first step is weak goes on at the velocity of the same track's carried box; a
    person not carried before has no velocity and is dropped there."""
    for track_id, kept in ((3, True), (4, False)):
        flow = BoxFlow(max_weak_steps=2)
        t0, grey0, box0 = frames[2]
        flow.start(grey0, t0, [detection(box0)])
        for t, grey, _ in frames[3:7]:
            flow.carry(grey, t)
        t6, grey6, box6 = frames[6]
        flow.start(grey6, t6, [detection(box6, track_id)])
        t7, grey7, box7 = frames[7]
        carried = flow.carry(spoiled(grey7, box7), t7)
        assert bool(carried) == kept, track_id
        if kept:
            assert iou(carried[0].as_array(), box7) > 0.8


def late_detection(frames, key, arrives):
    """The boxes of a detection of frame ``key`` that finishes as frame ``arrives`` comes in, while the flow
    had been carrying an earlier detection (here: of nobody) into every frame between; carried into
    ``arrives``."""
    flow = BoxFlow()
    flow.start(frames[key - 1][1], frames[key - 1][0], [])
    for t, grey, _ in frames[key:arrives]:
        flow.carry(grey, t)
    t0, grey0, box0 = frames[key]
    flow.start(grey0, t0, [detection(box0)])
    t1, grey1, _ = frames[arrives]
    return flow.carry(grey1, t1)


def test_a_late_detection_catches_up_through_the_frames_since_its_own(frames):
    """A detection 0.3 s (9 frames) late lands on the person, carried frame by frame through the frames
    since its own. Carried in one step over the whole latency (before session 20), 4 of these 5 were lost
    and the fifth came out at IoU 0.64; now IoU 0.65-0.92, mean 0.76 (a box left behind: 0.11-0.18)."""
    ious = []
    for key in (2, 5, 8, 11, 14):
        carried = late_detection(frames, key, key + 9)
        assert len(carried) == 1, key
        ious.append(iou(carried[0].as_array(), frames[key + 9][2]))
    assert min(ious) > 0.6 and np.mean(ious) > 0.7, ious


def test_a_carried_box_keeps_the_detection_size(frames):
    """The person crosses at a constant distance: carried over 12 frames (0.4 s) the box keeps the detected
    height (up to the image edge's clipping) and stays on them. Scaled by its points' vertical spread
    (before session 20) it shrank to 239 of 284 px and fell to IoU 0.68."""
    flow = BoxFlow()
    t0, grey0, box0 = frames[2]
    flow.start(grey0, t0, [detection(box0)])
    detected = detection(box0)
    for t, grey, box in frames[3:15]:
        carried = flow.carry(grey, t)
        assert len(carried) == 1
        assert abs(carried[0].height_px - detected.height_px) <= 2, (t, carried[0], detected)
        assert carried[0].width_px == detected.width_px
        assert iou(carried[0].as_array(), box) > 0.75, (t, carried[0], box)


def test_a_late_detection_catches_up_through_frames_that_were_not_published(frames):
    """While the detector lags by more than max_carry_s nothing is carried between detections (the flow
    publishes nothing in a stall): the frames that came in are remembered all the same, and the next
    detection is carried through them, not in one jump (13 frames here, 0.43 s)."""
    flow = BoxFlow()
    t0, grey0, box0 = frames[3]
    for t, grey, _ in frames[4:16]:
        flow.remember(grey, t)
    flow.start(grey0, t0, [detection(box0)])
    carried = flow.carry(frames[16][1], frames[16][0])
    assert len(carried) == 1
    assert iou(carried[0].as_array(), frames[16][2]) > 0.6
    assert iou(box0, frames[16][2]) < 0.2        # the person did move: a box left behind would be off
    flow.remember(frames[10][1], frames[10][0])  # not newer than the newest kept: ignored
    assert [t for t, _ in flow.recent][-1] == frames[16][0]


def test_catch_up_keeps_only_the_frames_a_detection_could_still_use(frames):
    flow = BoxFlow(max_carry_s=0.1)
    flow.start(frames[0][1], frames[0][0], [])
    for t, grey, _ in frames[1:10]:
        flow.carry(grey, t)
    kept_s = [t for t, _ in flow.recent]
    assert kept_s == [t for t, _, _ in frames[1:10] if t >= frames[9][0] - 0.1]


def test_boxes_older_than_max_carry_are_dropped(frames):
    flow = BoxFlow(max_carry_s=0.1)
    t0, grey0, box0 = frames[5]
    flow.start(grey0, t0, [detection(box0)])
    assert len(flow.carry(frames[7][1], frames[7][0])) == 1        # 67 ms after the detection
    assert flow.carry(frames[9][1], frames[9][0]) == []            # 133 ms: over max_carry_s


def test_the_key_frame_itself_and_older_frames(frames):
    flow = BoxFlow()
    assert flow.carry(frames[0][1], frames[0][0]) == []            # nothing detected yet
    t0, grey0, box0 = frames[5]
    flow.start(grey0, t0, [detection(box0)])
    assert flow.carry(grey0, t0) == [detection(box0)]
    assert flow.carry(frames[4][1], frames[4][0]) == []            # older than the key frame


def test_a_box_without_texture_is_not_tracked():
    grey = np.full((120, 160), 90, np.uint8)
    flow = BoxFlow()
    flow.start(grey, 0.0, [Detection(40, 20, 80, 100, 0.8)])
    assert flow.carry(grey, 0.033) == []


def test_bad_arguments():
    with pytest.raises(ValueError):
        BoxFlow(weak_fraction=1.5)
    with pytest.raises(ValueError):
        BoxFlow(max_weak_steps=-1)
    with pytest.raises(ValueError):
        BoxFlow(max_points=4, min_points=6)
    with pytest.raises(ValueError):
        BoxFlow(max_carry_s=0.0)


def run_schedule(schedule, frames_s, detections):
    """The frames published: a 30 Hz camera (frames_s), the detections {arrival time: time of their frame}."""
    published, detected_s = [], None
    for t in frames_s:
        new = t in detections
        if new:
            detected_s = detections[t]
        if schedule.wanted(t, new, detected_s):
            schedule.published(t)
            published.append(t)
    return published


def test_schedule_publishes_detections_at_once_and_the_frames_between_at_the_rate():
    frames = [k / 30.0 for k in range(13)]
    # The SSD takes 3 frames: frame 0's boxes arrive with frame 3, frame 3's with frame 6, ...
    detections = {frames[3]: frames[0], frames[6]: frames[3], frames[9]: frames[6], frames[12]: frames[9]}
    published = run_schedule(FlowSchedule(15.0), frames, detections)
    # 15 Hz grid from frame 3: points at frames 3, 5, 7, 9, 11; detections 6 and 12 take points 7 and 13
    assert [round(30 * t) for t in published] == [3, 5, 6, 9, 11, 12]
    # every frame at rate 0; nothing before the first detection
    assert [round(30 * t) for t in run_schedule(FlowSchedule(0.0), frames, detections)] == list(range(3, 13))


def published_per_second(rate_hz, camera_hz, seconds=10, detect_every=3, jitter_s=0.0, seed=0):
    """Frames published in each whole second after the first: a camera at ``camera_hz`` (stamps jittered
    by up to ``jitter_s``), the detector 2-4 frames a detection (``detect_every`` on average), each
    ready ``detect_every`` frames after its frame."""
    rng = np.random.default_rng(seed)
    frames = sorted(k / camera_hz + rng.uniform(-jitter_s, jitter_s) for k in range(camera_hz * seconds + 1))
    detections, k = {}, detect_every
    while k < len(frames):
        detections[frames[k]] = frames[k - detect_every]
        k += int(rng.integers(detect_every - 1, detect_every + 2))
    published = np.array(run_schedule(FlowSchedule(rate_hz), frames, detections))
    return [int(np.sum((published >= s) & (published < s + 1))) for s in range(1, seconds)]


def test_schedule_keeps_the_rate_on_average():
    # Before session 10 the period was counted from the last published frame: 20 Hz from a 30 Hz
    # camera published every second frame (15 a second), as did any rate from 15 to 29.
    for rate_hz, camera_hz in ((20, 30), (15, 30), (30, 30), (25, 30), (20, 25), (25, 25), (12, 25)):
        counts = published_per_second(rate_hz, camera_hz)
        assert all(abs(n - rate_hz) <= 1 for n in counts), (rate_hz, camera_hz, counts)
        counts = published_per_second(rate_hz, camera_hz, jitter_s=0.15 / camera_hz, seed=1)
        assert abs(np.mean(counts) - rate_hz) <= 1, (rate_hz, camera_hz, counts)
    # every frame at rate 0 or above the camera's rate
    assert all(n == 30 for n in published_per_second(0.0, 30))
    assert all(n == 30 for n in published_per_second(45.0, 30))


def test_schedule_detections_faster_than_the_rate_do_not_silence_the_flow_after():
    schedule = FlowSchedule(5.0)
    for k in range(30):                     # 1 s of detections on every frame of a 30 Hz camera
        t = k / 30.0
        assert schedule.wanted(t, True, t)
        schedule.published(t)
    # the detector stops: the carried boxes are published again within two periods (0.4 s), not
    # after the grid that the detections pushed on (6 s ahead)
    later = [k / 30.0 for k in range(30, 45) if schedule.wanted(k / 30.0, False, 29 / 30.0)]
    assert later and later[0] <= 29 / 30.0 + 0.4 + 1e-9


def test_schedule_never_goes_back_nor_repeats_a_stamp():
    schedule = FlowSchedule(15.0)
    assert not schedule.wanted(1.0, True, None)           # nothing detected yet
    assert not schedule.wanted(1.0, True, 1.1)            # a frame older than its detection
    assert schedule.wanted(1.0, True, 1.0)                 # the detected frame itself
    schedule.published(1.0)
    assert not schedule.wanted(1.0, True, 1.0)            # the same stamp again, even with a new detection
    assert not schedule.wanted(1.033, False, 1.0)         # not due at 15 Hz
    assert schedule.wanted(1.033, True, 1.0)               # a new detection is published at once
    assert schedule.wanted(1.067, False, 1.0)
    schedule.restart()                                     # the clock jumped back
    assert schedule.wanted(0.5, False, 0.4)
    with pytest.raises(ValueError):
        FlowSchedule(-1.0)
