"""SSD text graph: the protobuf text format (text_proto), TF's anchors, and the real model on vtest.avi.

The model tests need `make models` (run by `make setup`, hence by `make test`): they
fail, naming the command, when the files are missing, rather than passing silently.
"""
import math
import os

import cv2
import numpy as np
import pytest

from person_follower.perception import ssd_graph, text_proto
from person_follower.perception.detector import ModelFileMissing, SsdDetector, make_detector

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODEL = os.path.join(ROOT, 'models', 'ssdlite_person', 'frozen_inference_graph.pb')
GRAPH = os.path.join(ROOT, 'models', 'ssdlite_person', 'ssdlite_person.pbtxt')
VTEST = '/usr/share/doc/opencv-doc/examples/data/vtest.avi'


def require_model():
    missing = [p for p in (MODEL, GRAPH) if not os.path.isfile(p)]
    if missing:
        pytest.fail('model files missing: %s; run `make models` (part of `make setup`)' % missing)


def vtest_frames(step, size=(640, 480)):
    assert os.path.isfile(VTEST), VTEST + ' missing: install opencv-doc (make setup)'
    capture = cv2.VideoCapture(VTEST)
    frames, index = [], 0
    while True:
        ok, frame = capture.read()
        if not ok:
            break
        if index % step == 0:
            frames.append(cv2.resize(frame, size))
        index += 1
    return frames


def test_text_format_round_trip_keeps_nested_fields_and_quotes():
    text = ('node {\n  name: "a/b"\n  op: "Const"\n  attr {\n    key: "value"\n    value {\n      tensor {\n'
            '        dtype: DT_FLOAT\n        float_val: 0.5\n      }\n    }\n  }\n}\nnode {\n  name: "c"\n'
            '  op: "Mul"\n  input: "a/b"\n  input: "x:1"\n}\n')
    nodes, others = text_proto.parse_text_graph(text)
    assert [n.name for n in nodes] == ['a/b', 'c']
    assert nodes[1].inputs == ['a/b', 'x:1']
    assert nodes[0].scalar_value() == 0.5
    assert text_proto.format_text_graph(nodes, others) == text


def test_text_format_accepts_colon_before_a_message_and_rejects_unbalanced_braces():
    assert text_proto.parse_message('a: { b: 1 } c: "x y"') == [['a', [['b', '1']]], ['c', '"x y"']]
    for bad in ('a { b: 1', 'a: 1 }', 'a', 'a b'):
        with pytest.raises(ValueError):
            text_proto.parse_message(bad)


def test_quoting_round_trips_escapes():
    for text in ('plain', 'with "quotes"', 'back\\slash'):
        assert text_proto.unquote(text_proto.quote(text)) == text


def test_tensor_attribute_of_a_float_list():
    assert text_proto.attr_value([0.1, 0.2]) == [['tensor', [
        ['dtype', 'DT_FLOAT'], ['tensor_shape', [['dim', [['size', '2']]]]],
        ['float_val', '0.1'], ['float_val', '0.2']]]]
    assert text_proto.attr_value(True) == [['b', 'true']]
    assert text_proto.attr_value('CENTER_SIZE') == [['s', '"CENTER_SIZE"']]


def test_anchors_are_tensorflows_defaults():
    anchors = ssd_graph.SsdAnchorConfig()
    scales = anchors.scales()
    assert scales[:6] == pytest.approx([0.2, 0.35, 0.5, 0.65, 0.8, 0.95])
    widths, heights = anchors.box_sizes(0)
    assert widths == pytest.approx([0.1, 0.2 * math.sqrt(2), 0.2 * math.sqrt(0.5)])
    assert heights == pytest.approx([0.1, 0.2 / math.sqrt(2), 0.2 / math.sqrt(0.5)])
    widths, heights = anchors.box_sizes(1)
    assert len(widths) == 6
    assert widths[0] == pytest.approx(0.35) and heights[1] == pytest.approx(0.35 / math.sqrt(2))
    assert widths[-1] == pytest.approx(math.sqrt(0.35 * 0.5)) == heights[-1]
    feature_maps = [19, 10, 5, 3, 2, 1]
    total = sum(f * f * len(anchors.box_sizes(i)[0]) for i, f in enumerate(feature_maps))
    assert total == 1917
    assert anchors.variances() == pytest.approx([0.1, 0.1, 0.2, 0.2])


def test_missing_model_names_the_file_and_the_make_target(tmp_path):
    with pytest.raises(ModelFileMissing) as error:
        SsdDetector(str(tmp_path / 'nope.pb'), str(tmp_path / 'nope.pbtxt'))
    assert 'nope.pb' in str(error.value) and 'make models' in str(error.value)


def test_generated_graph_has_the_rebuilt_head(tmp_path):
    require_model()
    out = str(tmp_path / 'graph.pbtxt')
    info = ssd_graph.generate_text_graph(MODEL, out)
    assert info['num_classes'] == 1
    assert info['nms_threshold'] == pytest.approx(0.6)
    assert info['anchors_per_location'] == [3, 6, 6, 6, 6, 6]
    nodes, _ = text_proto.parse_text_graph(open(out).read())
    ops = [n.op for n in nodes]
    assert ops.count('PriorBox') == 6 and ops.count('DetectionOutput') == 1 and ops.count('Sigmoid') == 1
    assert not any(n.name.startswith(('Postprocessor/', 'MultipleGridAnchorGenerator/')) for n in nodes)
    by_name = {n.name: n for n in nodes}
    head = by_name['detection_out']
    assert head.inputs == ['BoxEncodingPredictor/concat', 'ClassPredictor/concat/sigmoid/Flatten',
                           'PriorBox/concat']
    assert all(name in by_name for name in head.inputs)
    assert by_name['Preprocessor/mul'].inputs[0] == 'image_tensor'
    # Each node comes after its inputs (OpenCV reads the text graph in order).
    seen = set()
    for node in nodes:
        assert all(name not in by_name or name in seen for name in node.inputs), node.name
        seen.add(node.name)


def test_ssd_sees_at_least_three_people_in_the_median_vtest_frame():
    require_model()
    detector = make_detector('ssd', model_path=MODEL, graph_path=GRAPH, score_threshold=0.5)
    detector.warm_up()
    frames = vtest_frames(step=40)   # 20 frames spread over the whole video
    counts = []
    for frame in frames:
        detections = detector.detect(frame)
        for d in detections:
            assert 0 <= d.u_min < d.u_max < 640 and 0 <= d.v_min < d.v_max < 480
            assert 0.5 <= d.confidence <= 1.0
            assert d.height_px > d.width_px   # standing pedestrians
        counts.append(len(detections))
    assert len(frames) >= 15
    assert np.median(counts) >= 3, counts


def test_normalising_the_input_twice_finds_nobody():
    """The graph normalises by itself: a (x - 127.5) / 127.5 blob is wrong (and gives nothing)."""
    require_model()
    net = cv2.dnn.readNetFromTensorflow(MODEL, GRAPH)
    frame = vtest_frames(step=400)[0]
    net.setInput(cv2.dnn.blobFromImage(frame, 1.0 / 127.5, (300, 300), (127.5, 127.5, 127.5), swapRB=True))
    rows = net.forward().reshape(-1, 7)
    assert int((rows[:, 2] >= 0.5).sum()) == 0
    net.setInput(cv2.dnn.blobFromImage(frame, 1.0, (300, 300), swapRB=True))
    rows = net.forward().reshape(-1, 7)
    assert int((rows[:, 2] >= 0.5).sum()) >= 1


class _FixedNet:
    """A stand-in for the dnn net: forward() gives fixed rows [batch, class, score, x1, y1, x2, y2]."""

    def __init__(self, rows):
        self.rows = np.asarray(rows, dtype=np.float32)

    def setPreferableBackend(self, backend):
        pass

    def setPreferableTarget(self, target):
        pass

    def setInput(self, blob):
        pass

    def forward(self):
        return self.rows.reshape(1, 1, -1, 7)


def _ssd_with_rows(rows, **options):
    from person_follower.perception.detector import _DnnSsdDetector
    options.setdefault('score_threshold', 0.4)
    return _DnnSsdDetector(_FixedNet(rows), 1, input_size_px=300, scale=1.0, mean=(0, 0, 0), swap_rb=True,
                           num_threads=0, **options)


# Two boxes the net's own NMS (IoU 0.6) leaves on one person (IoU 0.54; 0.53 seen on a rendered frame of
# bench_sim_detection's placements, seed 1, scores 0.91 and 0.84), and a neighbour overlapping the
# first at IoU 0.19.
ONE_PERSON_TWICE = [[0, 1, 0.91, 0.60, 0.40, 0.75, 0.98], [0, 1, 0.84, 0.555, 0.32, 0.795, 0.99],
                    [0, 1, 0.70, 0.70, 0.42, 0.85, 0.97]]


def _corners(detection):
    return (detection.u_min, detection.v_min, detection.u_max, detection.v_max)


BLANK = np.zeros((480, 640, 3), np.uint8)


def test_the_ssd_keeps_one_box_of_a_person_the_net_boxed_twice():
    from person_follower.geometry import iou
    everything = _ssd_with_rows(ONE_PERSON_TWICE, nms_threshold=1.0).detect(BLANK)   # the net's rows as they are
    assert len(everything) == 3
    a, b, c = (_corners(d) for d in everything)
    assert 0.5 <= iou(a, b) < 0.6 and 0.1 < iou(a, c) < 0.5 and iou(b, c) < 0.5
    found = _ssd_with_rows(ONE_PERSON_TWICE, nms_threshold=0.5).detect(BLANK)
    assert [round(d.confidence, 2) for d in found] == [0.91, 0.70]
    assert _corners(found[0]) == (384, 192, 480, 470)


def test_the_suppression_compares_the_boxes_as_reported_clipped_to_the_image():
    """Two boxes on a person at the image's right edge: IoU 0.36 as the net gives them, beyond the image,
    0.89 as clipped to it (what the detector reports): one box."""
    from person_follower.geometry import iou
    rows = [[0, 1, 0.90, 0.80, 0.40, 1.00, 0.98], [0, 1, 0.60, 0.82, 0.40, 1.30, 0.98]]
    everything = _ssd_with_rows(rows, nms_threshold=1.0).detect(BLANK)
    assert iou(*(_corners(d) for d in everything)) > 0.5
    assert [round(d.confidence, 2) for d in _ssd_with_rows(rows, nms_threshold=0.5).detect(BLANK)] == [0.90]


def test_the_suppression_is_by_confidence_not_by_order_and_after_the_score_threshold():
    from person_follower.perception.detector import suppress_overlaps
    everything = _ssd_with_rows(ONE_PERSON_TWICE[::-1], nms_threshold=1.0).detect(BLANK)
    assert [round(d.confidence, 2) for d in suppress_overlaps(everything, 0.5)] == [0.91, 0.70]
    assert suppress_overlaps([], 0.5) == []
    # A box below the score threshold suppresses nothing: the 0.84 box stays when the 0.91 one is
    # below the threshold.
    low = [[0, 1, 0.30] + ONE_PERSON_TWICE[0][3:], ONE_PERSON_TWICE[1]]
    assert [round(d.confidence, 2) for d in _ssd_with_rows(low, nms_threshold=0.5).detect(BLANK)] == [0.84]


def test_an_nms_threshold_outside_0_1_is_refused():
    for bad in (0.0, -0.1, 1.5):
        with pytest.raises(ValueError):
            _ssd_with_rows(ONE_PERSON_TWICE, nms_threshold=bad)


def test_the_configured_ssd_has_its_own_threshold_and_suppression():
    from person_follower.perception.detector_config import build_ssd_from_config, params_from_config
    require_model()
    p = params_from_config()
    detector = build_ssd_from_config()
    assert detector.score_threshold == p.ssd_score_threshold and detector.nms_threshold == p.ssd_nms_threshold
    assert p.ssd_nms_threshold < 0.6          # below the net's own, else it removes nothing


def test_the_ssd_gives_its_rows_under_its_threshold_only_when_asked():
    rows = [[0, 1, 0.91, 0.10, 0.10, 0.30, 0.90], [0, 1, 0.30, 0.60, 0.20, 0.80, 0.95],
            [0, 1, 0.15, 0.40, 0.20, 0.50, 0.95]]
    ssd = _ssd_with_rows(rows, nms_threshold=0.5)
    assert [round(d.confidence, 2) for d in ssd.detect(BLANK)] == [0.91]
    assert [round(d.confidence, 2) for d in ssd.detect_down_to(BLANK, 0.2)] == [0.91, 0.30]
    assert ssd.score_threshold == 0.4                      # asking does not move the threshold
