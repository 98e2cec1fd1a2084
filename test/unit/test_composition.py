"""One composition of the detector (issue 15, item 1): nodes/person_detector and the lockstep runner
(evaluation/closed_loop.py) run the same steps, perception/detector_flow.DetectionSteps, built by the
same builder from the same parameters (detector_config.detection_steps_from_params); neither runs a
step itself. The node decides when from its threads, the runner from its stepped clock
(NewestFrameDetection); test_one_wiring.py checks the keys, test_lockstep_detector.py the schedule."""
import ast
import os

import numpy as np

from person_follower.evaluation.closed_loop import FollowerPipeline, PipelineOptions
from person_follower.perception.detector import Detection, GroundTruthBoxInput
from person_follower.perception.detector_config import detection_steps_from_params, params_from_config
from person_follower.perception.detector_flow import DetectionSteps, NewestFrameDetection
from person_follower.simulation.lockstep import LockstepRunner

from package_files import node_path
from test_perception_box_flow import crossing

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLOSED_LOOP = os.path.join(ROOT, 'src', 'person_follower', 'evaluation', 'closed_loop.py')
# What only DetectionSteps (and its builder) may do: a call of one of these methods on anything but the
# steps, or a use of one of these names, is a second composition.
STEP_METHODS = {'detect', 'carry', 'wanted', 'published'}
PART_METHODS = {'start', 'restart', 'update'}            # on a flow, schedule or tracker
PARTS = ('flow', 'schedule', 'tracker')
STEP_NAMES = {'FlowSchedule', 'BoxFlow', 'PersonTracker', 'tracker_from_params', 'box_flow_from_params'}


def source(path):
    with open(path) as f:
        return f.read()


def steps_done_here(text):
    """The detection steps the code ``text`` runs itself (not through its ``steps``)."""
    found = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            receiver = ast.unparse(node.func.value)
            if node.func.attr in STEP_METHODS and not receiver.endswith('steps'):
                found.append('%s.%s()' % (receiver, node.func.attr))
            value = node.func.value
            name = value.attr if isinstance(value, ast.Attribute) else value.id if isinstance(value, ast.Name) else ''
            if node.func.attr in PART_METHODS and any(part in name for part in PARTS):
                found.append('%s.%s()' % (receiver, node.func.attr))
        elif isinstance(node, ast.Name) and node.id in STEP_NAMES:
            found.append(node.id)
        elif isinstance(node, ast.alias) and node.name in STEP_NAMES:
            found.append('import ' + node.name)
    return found


def test_neither_the_node_nor_the_runner_runs_a_detection_step_itself():
    for path in (node_path('person_detector'), CLOSED_LOOP):
        text = source(path)
        assert 'detection_steps_from_params(' in text, path
        assert not steps_done_here(text), '%s runs detection steps itself: %s' % (
            os.path.basename(path), steps_done_here(text))


A_COPY = """
from person_follower.perception.detector_flow import FlowSchedule
def work(self, image, t):
    dets = self.tracker.update(self.detector.detect(image), t)
    self.box_flow.start(image, t, dets)
    self.steps.carry(image, t)
"""


def test_the_check_finds_a_copy_of_the_steps():
    assert sorted(steps_done_here(A_COPY)) == sorted(['import FlowSchedule', 'self.tracker.update()',
                                                      'self.detector.detect()', 'self.box_flow.start()'])


def robot_setup(tmp_path):
    return LockstepRunner(crossing(tmp_path), None).setup()


def state(obj):
    """An object's attributes, random generators by their state and nested objects by theirs."""
    out = {}
    for key, value in vars(obj).items():
        if isinstance(value, np.random.Generator):
            value = value.bit_generator.state
        elif hasattr(value, '__dict__') and not callable(value):
            value = (type(value).__name__, state(value))
        elif callable(value):
            value = type(value).__name__
        out[key] = value
    return out


def test_the_runner_s_ground_truth_steps_are_the_node_s_under_sim_launch(tmp_path):
    runner = FollowerPipeline(PipelineOptions())       # 2 px jitter, seed 0: sim.launch's gt_jitter_px, seed
    runner.reset(robot_setup(tmp_path))
    node = detection_steps_from_params(params_from_config(backend='ground_truth', gt_jitter_px=2.0))
    steps = runner.detection.steps
    assert steps.__class__ is DetectionSteps and runner.detection.__class__ is NewestFrameDetection
    assert state(steps.detector) == state(node.detector) and state(steps.tracker) == state(node.tracker)
    assert steps.box_flow is None and node.box_flow is None
    # The same boxes in, the same tracked boxes out, frame after frame.
    image = np.zeros((480, 640, 3), np.uint8)
    for k in range(20):
        truth = [GroundTruthBoxInput(100 + 3 * k, 120, 180 + 3 * k, 400, 1.0),
                 GroundTruthBoxInput(400, 100, 470, 380, 0.9)]
        for s in (steps, node):
            s.detector.set_ground_truth(truth)
        a, b = steps.detect(image, 0.04 * k), node.detect(image, 0.04 * k)
        assert [vars(d) for d in a] == [vars(d) for d in b]


def test_the_runner_s_ssd_steps_are_the_node_s(tmp_path):
    runner = FollowerPipeline(PipelineOptions(detector='ssd', detector_rate_hz=10.0))
    runner.reset(robot_setup(tmp_path))
    node = detection_steps_from_params(params_from_config(backend='ssd'))
    steps = runner.detection.steps
    assert steps.detector.__class__ is node.detector.__class__
    assert steps.detector.score_threshold == node.detector.score_threshold
    assert state(steps.tracker) == state(node.tracker) and state(steps.box_flow) == state(node.box_flow)
    assert steps.schedule.period_s == node.schedule.period_s
    steps.restart()                                     # the clock jumped back: a fresh flow, as the node's
    assert steps.box_flow is not node.box_flow and state(steps.box_flow) == state(node.box_flow)


def test_the_steps_carry_a_detection_into_a_newer_frame_on_schedule():
    class Fixed:
        def detect(self, image):
            return [Detection(300, 200, 340, 300, 0.9)]
    from person_follower.perception.detector_flow import BoxFlow
    from person_follower.perception.tracker import PersonTracker
    steps = DetectionSteps(Fixed(), PersonTracker(), BoxFlow(), flow_rate_hz=10.0)
    rng = np.random.default_rng(1)
    grey = (rng.random((480, 640)) * 255).astype(np.uint8)
    detections = steps.detect(np.dstack([grey] * 3), 0.0)
    assert detections[0].track_id is not None
    steps.start_flow(grey, 0.0, detections)
    assert steps.flow_due(0.0, True)
    carried = steps.carry(np.roll(grey, 4, axis=1), 0.0)
    assert [(d.u_min, d.v_min) for d in carried] == [(300, 200)]        # the key frame itself
    assert not steps.flow_due(0.05, False) and steps.flow_due(0.1, False)   # 10 a second
    moved = steps.carry(np.roll(grey, 4, axis=1), 0.1)
    assert len(moved) == 1 and abs(moved[0].u_min - 304) <= 1


def test_a_stalled_detector_publishes_nothing_rather_than_frames_without_anyone():
    """The SSD starved of CPU: frames newer than the flow's max_carry_s after its last detection are
    not published (they would carry no box, read downstream as "nobody in view"); the next detection
    publishes again."""
    class Fixed:
        def detect(self, image):
            return [Detection(300, 200, 340, 300, 0.9)]
    from person_follower.perception.detector_flow import BoxFlow
    from person_follower.perception.tracker import PersonTracker
    steps = DetectionSteps(Fixed(), PersonTracker(), BoxFlow(max_carry_s=0.5), flow_rate_hz=10.0)
    grey = (np.random.default_rng(2).random((480, 640)) * 255).astype(np.uint8)
    steps.start_flow(grey, 0.0, steps.detect(np.dstack([grey] * 3), 0.0))
    assert steps.flow_due(0.0, True)
    steps.carry(grey, 0.0)
    assert steps.flow_due(0.5, False)                   # within max_carry_s: carried on
    assert len(steps.carry(grey, 0.5)) == 1
    assert not steps.flow_due(0.6, False)               # stalled: nothing, not an empty frame
    assert not steps.flow_due(1.5, False)
    steps.start_flow(grey, 1.4, steps.detect(np.dstack([grey] * 3), 1.4))    # the detector is back
    assert steps.flow_due(1.5, True) and len(steps.carry(grey, 1.5)) == 1


BLANK_FRAME = np.zeros((480, 640, 3), np.uint8)


class _Scored:
    """A detector with a threshold (0.4) and rows under it, scripted frame by frame."""

    score_threshold = 0.4

    def __init__(self, frames):
        self.frames = list(frames)

    def detect(self, image):
        return self.detect_down_to(image, self.score_threshold)

    def detect_down_to(self, image, min_score):
        return [Detection(*box, confidence=score) for box, score in self.frames.pop(0) if score >= min_score]


def test_a_tracked_person_whose_score_dips_keeps_their_box_and_an_untracked_low_box_is_not_kept():
    from person_follower.perception.tracker import PersonTracker
    person, elsewhere = (300, 200, 340, 300), (100, 150, 140, 250)
    frames = [[(person, 0.9)], [((302, 201, 342, 301), 0.3), (elsewhere, 0.3)], [((304, 202, 344, 302), 0.1)]]
    steps = DetectionSteps(_Scored(frames), PersonTracker(), track_score_threshold=0.2)
    first = steps.detect(BLANK_FRAME, 0.0)
    second = steps.detect(BLANK_FRAME, 0.1)
    assert [(d.u_min, d.track_id) for d in second] == [(302, first[0].track_id)]    # vouched for by the track
    assert steps.detect(BLANK_FRAME, 0.2) == []                                     # under 0.2: never
    off = DetectionSteps(_Scored(frames[:2]), PersonTracker(), track_score_threshold=None)
    off.detect(BLANK_FRAME, 0.0)
    assert off.detect(BLANK_FRAME, 0.1) == []                                       # off: the threshold alone


def test_no_low_box_without_a_track_nor_beside_a_confident_box_of_the_tracked_person():
    from person_follower.perception.tracker import PersonTracker
    person = (300, 200, 340, 300)
    frames = [[(person, 0.3)], [(person, 0.9)], [((301, 200, 341, 300), 0.8), ((300, 190, 345, 300), 0.35)]]
    steps = DetectionSteps(_Scored(frames), PersonTracker(), track_score_threshold=0.2)
    assert steps.detect(BLANK_FRAME, 0.0) == []                 # nobody tracked: an empty corridor stays empty
    steps.detect(BLANK_FRAME, 0.1)
    third = steps.detect(BLANK_FRAME, 0.2)
    assert [d.confidence for d in third] == [0.8]               # one person, one box


def test_the_node_and_the_runner_vouch_for_low_boxes_with_the_ssd_only():
    assert detection_steps_from_params(params_from_config(backend='ground_truth')).track_score_threshold is None
    ssd = params_from_config(backend='ssd')
    assert 0.0 < ssd.ssd_track_score_threshold < ssd.ssd_score_threshold


class _Padded(_Scored):
    """_Scored with the SSD's padded pass: rows of a padded frame come from ``padded_frames``."""

    nms_threshold = 0.5

    def __init__(self, frames, padded_frames):
        super().__init__(frames)
        self.padded_frames = list(padded_frames)
        self.pads = []

    def detect_down_to(self, image, min_score, pad_px=0):
        self.pads.append(pad_px)
        rows = self.padded_frames.pop(0) if pad_px else self.frames.pop(0)
        return [Detection(*box, confidence=score) for box, score in rows if score >= min_score]


def test_a_tracked_near_person_takes_the_padded_pass_as_well_and_a_far_one_does_not():
    from person_follower.perception.tracker import PersonTracker
    near, far = (250, 100, 420, 479), (500, 200, 540, 300)      # 380 px tall (>= 0.7 x 480), 101 px
    frames = [[(near, 0.9)], [((252, 100, 422, 479), 0.1)], [(far, 0.9)], [(far, 0.9)]]
    padded = [[((251, 110, 421, 479), 0.8), ((100, 100, 120, 140), 0.9)]]     # the second: not a near box
    steps = DetectionSteps(_Padded(frames, padded), PersonTracker(), track_score_threshold=0.2,
                           near_pad_px=80, near_height_fraction=0.7)
    assert not steps.near(480, 0.0)                               # nobody tracked yet: one pass
    first = steps.detect(BLANK_FRAME, 0.0)
    assert steps.near(480, 0.1)
    second = steps.detect(BLANK_FRAME, 0.1)                       # the plain pass scored them 0.1, the padded 0.8
    assert [(d.u_min, d.confidence, d.track_id) for d in second] == [(251, 0.8, first[0].track_id)]
    assert steps.detector.pads == [0, 0, 80]                     # a short box of the padded pass is not kept
    steps.tracker.reset()
    steps.detect(BLANK_FRAME, 0.2)
    steps.detect(BLANK_FRAME, 0.3)
    assert steps.detector.pads == [0, 0, 80, 0, 0]               # a far person: no padded pass


class _FakeNet:
    """cv2.dnn's Net as SsdDetector uses it: keeps the input blob, returns fixed rows
    [image, class, score, x1, y1, x2, y2] (normalised)."""

    def __init__(self, rows):
        self.rows = np.array(rows, np.float32)
        self.blob = None

    def setPreferableBackend(self, backend):
        pass

    def setPreferableTarget(self, target):
        pass

    def setInput(self, blob):
        self.blob = blob

    def forward(self):
        return self.rows


def _ssd_with_net(net, swap_rb):
    """An SsdDetector on `net` (no model file read)."""
    from person_follower.perception.detector import SsdDetector
    detector = SsdDetector.__new__(SsdDetector)
    super(SsdDetector, detector).__init__(net, 1, 0.4, 300, 1.0, (0, 0, 0), swap_rb, 0)
    return detector


def test_the_padded_pass_maps_its_boxes_back_onto_the_frame():
    from person_follower.perception.detector import PAD_GREY, padded

    # normalised to the padded 640 x 640 frame: rows 80-560 are the image
    detector = _ssd_with_net(_FakeNet([[0, 1, 0.9, 0.25, 0.25, 0.5, 1.0], [0, 1, 0.8, 0.1, 0.0, 0.2, 0.1]]), True)
    frame = np.zeros((480, 640, 3), np.uint8)
    assert padded(frame, 0) is frame
    big = padded(frame, 80)
    assert big.shape == (640, 640, 3) and (big[:80] == PAD_GREY).all() and (big[80:560] == 0).all()
    boxes = detector.detect_down_to(frame, 0.4, pad_px=80)
    assert [(d.u_min, d.v_min, d.u_max, d.v_max) for d in boxes] == [(160, 80, 320, 479)]   # the other: in the pad
    assert detector._net.blob.shape == (1, 3, 300, 300)
    assert [(d.v_min, d.v_max) for d in detector.detect_down_to(frame, 0.4)] == [(120, 479), (0, 48)]


def test_the_node_and_the_runner_take_the_padded_pass_with_the_ssd_only(monkeypatch):
    from person_follower.perception import detector_config
    assert detection_steps_from_params(params_from_config(backend='ground_truth', ssd_near_pad_px=80)).near_pad_px == 0
    ssd = params_from_config(backend='ssd')
    assert ssd.ssd_near_pad_px == 80 and 0.0 < ssd.ssd_near_height_fraction <= 1.0    # on as shipped
    monkeypatch.setattr(detector_config, 'detector_from_params', lambda p, root=None: _Scored([]))   # no model load
    assert detection_steps_from_params(ssd).near_pad_px == 80
    assert detection_steps_from_params(params_from_config(backend='ssd', ssd_near_pad_px=0)).near_pad_px == 0


class _Windowed(_Padded):
    """_Padded with the SSD's second look: the rows of each window come from ``window_rows``, and every
    window asked for is recorded."""

    def __init__(self, frames, window_rows):
        super().__init__(frames, [])
        self.window_rows = list(window_rows)
        self.windows = []

    def detect_in_window(self, image, window, min_score):
        self.windows.append(tuple(round(v, 1) for v in window))
        return [Detection(*box, confidence=score) for box, score in self.window_rows.pop(0) if score >= min_score]


def test_a_tracked_person_the_whole_frame_pass_missed_is_looked_at_again_in_a_window_round_them():
    from person_follower.perception.tracker import PersonTracker
    person = (300, 200, 340, 300)                                # 41 x 101 px
    frames = [[(person, 0.9)], [((300, 200, 340, 300), 0.1)], [(person, 0.9)]]
    windows = [[((301, 201, 341, 301), 0.7),                     # on the person: taken
                ((262, 175, 290, 260), 0.95),                    # beside the track's box: not theirs
                ((299, 199, 339, 299), 0.3)]]                    # under the detector's own 0.4: not taken
    steps = DetectionSteps(_Windowed(frames, windows), PersonTracker(), track_score_threshold=0.2,
                           crop_passes_max=2, crop_window_heights=1.6, crop_window_aspect=0.75)
    first = steps.detect(BLANK_FRAME, 0.0)
    assert steps.detector.windows == []                          # found by the whole frame: no second look
    second = steps.detect(BLANK_FRAME, 0.1)
    # 1.6 x 101 = 161.6 px tall, 0.75 x that = 121.2 px wide, on the box's centre (320, 250).
    assert steps.detector.windows == [(259.4, 169.2, 380.6, 330.8)]
    assert [(d.u_min, d.confidence, d.track_id) for d in second] == [(301, 0.7, first[0].track_id)]
    steps.detect(BLANK_FRAME, 0.2)
    assert len(steps.detector.windows) == 1 and steps.crop_passes == 1
    off = DetectionSteps(_Windowed(frames[:2], windows), PersonTracker(), track_score_threshold=0.2)
    off.detect(BLANK_FRAME, 0.0)
    assert off.detect(BLANK_FRAME, 0.1) == [] and off.detector.windows == []     # 0 passes: as before


def test_the_second_look_takes_the_tallest_just_lost_tracks_first_and_no_more_than_allowed():
    from person_follower.perception.tracker import PersonTracker
    near, far, seen = (100, 100, 180, 400), (400, 200, 430, 280), (500, 150, 560, 330)
    frames = [[(near, 0.9), (far, 0.9), (seen, 0.9)], [(seen, 0.9)], [(seen, 0.9)], [(seen, 0.9)], [], []]
    steps = DetectionSteps(_Windowed(frames, [[]]), PersonTracker(), crop_passes_max=1)
    steps.detect(BLANK_FRAME, 0.0)
    assert [d.u_min for d in steps.detect(BLANK_FRAME, 0.1)] == [500]            # nothing in the window
    # The near one's alone: its track 81 x 301 px, the window 1.6 x 301 = 481.6 tall, 361.2 wide, on (140, 250).
    assert steps.detector.windows == [(-40.6, 9.2, 320.6, 490.8)]
    # Both missed again: neither had a box in the detection before (the far one was not looked at), no look.
    assert [d.u_min for d in steps.detect(BLANK_FRAME, 0.2)] == [500] and len(steps.detector.windows) == 1
    steps.restart()                                               # the clock jumped back: no detection before
    assert [d.u_min for d in steps.detect(BLANK_FRAME, 0.05)] == [500] and len(steps.detector.windows) == 1
    steps.tracker.reset()
    assert steps.detect(BLANK_FRAME, 0.1) == [] and steps.detect(BLANK_FRAME, 0.2) == []
    assert len(steps.detector.windows) == 1                       # nobody tracked: no look


def test_the_window_pass_maps_its_boxes_back_onto_the_frame_and_pads_outside_it_grey():
    from person_follower.perception.detector import PAD_GREY, cut_window, window_around

    # normalised to the window
    detector = _ssd_with_net(_FakeNet([[0, 1, 0.9, 0.25, 0.1, 0.75, 0.9], [0, 1, 0.3, 0.0, 0.0, 0.5, 0.5]]), False)
    frame = np.full((480, 640, 3), 10, np.uint8)
    assert window_around((0, 100, 80, 400), 1.0, 2.0 / 3.0) == (-60.0, 100.0, 140.0, 400.0)
    cut, corner = cut_window(frame, (-60.0, 100.0, 140.0, 400.0))
    assert corner == (-60, 100) and cut.shape == (300, 200, 3)
    assert (cut[:, :60] == PAD_GREY).all() and (cut[:, 60:] == 10).all()
    boxes = detector.detect_in_window(frame, (-60.0, 100.0, 140.0, 400.0), 0.4)
    # u -60 + 0.25 x 200 = -10 (clipped to 0) to -60 + 150 = 90; v 100 + 30 = 130 to 100 + 270 = 370.
    assert [(d.u_min, d.v_min, d.u_max, d.v_max, round(d.confidence, 3)) for d in boxes] == [(0, 130, 90, 370, 0.9)]
    assert detector._net.blob.shape == (1, 3, 300, 300)
    assert (detector._net.blob[0, :, :, :80] == PAD_GREY).all()   # the grey 60 of 200 columns, stretched


def test_the_node_and_the_runner_take_the_second_look_with_the_ssd_only(monkeypatch):
    from person_follower.perception import detector_config
    gt = params_from_config(backend='ground_truth', ssd_crop_passes_max=2)
    assert detection_steps_from_params(gt).crop_passes_max == 0
    monkeypatch.setattr(detector_config, 'detector_from_params', lambda p, root=None: _Scored([]))   # no model load
    ssd = params_from_config(backend='ssd', ssd_crop_passes_max=2, ssd_crop_window_heights=2.0)
    steps = detection_steps_from_params(ssd)
    assert (steps.crop_passes_max, steps.crop_window_heights, steps.crop_window_aspect) == (2, 2.0, 0.75)
