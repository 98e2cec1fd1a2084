"""OpenCV text graph for a TensorFlow Object Detection API SSD (frozen .pb).

OpenCV's dnn cannot run the frozen graph alone: its anchor generator and its
post-processor are TensorFlow control flow (loops, TensorArrays) that the importer
does not support ("Input layer not found: MultipleGridAnchorGenerator/Shape_5").
The usual remedy, done here, is a text graph (``.pbtxt``) read together with the
``.pb`` by ``cv2.dnn.readNetFromTensorflow(pb, pbtxt)``: it keeps the feature
extractor and the box predictors of the frozen graph (their weights stay in the
``.pb``, looked up by node name) and replaces the removed head by OpenCV layers:

- ``PriorBox`` per feature map, with the anchor widths and heights TensorFlow's
  ``ssd_anchor_generator`` computes (``SsdAnchorConfig``);
- ``Sigmoid`` on the class logits (the model was trained with sigmoid scores);
- ``DetectionOutput`` decoding the boxes (CENTER_SIZE, variances = 1 / box coder
  scales) and running per-class NMS.

``cv2.dnn.writeTextGraph`` dumps the raw graph as text; ``text_proto`` parses it into
nodes, this module rewrites the node list (``build_ssd_text_graph``) and
``text_proto`` writes it back. No TensorFlow is needed. Used by tools/build_ssd_graph.py
(``make models``); the detector only reads the resulting files.
"""
import math
import os
import tempfile
from dataclasses import dataclass

from person_follower.perception.text_proto import Node, format_text_graph, parse_text_graph

# Ops of the feature extractor and the box predictors that OpenCV imports directly.
KEEP_OPS = frozenset([
    'Conv2D', 'BiasAdd', 'Add', 'AddV2', 'Relu', 'Relu6', 'Placeholder', 'FusedBatchNorm',
    'FusedBatchNormV3', 'DepthwiseConv2dNative', 'ConcatV2', 'Mul', 'MaxPool', 'AvgPool',
    'Sub', 'ResizeNearestNeighbor', 'Pad', 'Mean'])
# The TensorFlow head, replaced by OpenCV layers; 'Preprocessor/map' resizes the image
# (blobFromImage does that), the Preprocessor's mul/sub normalisation is kept.
REMOVED_PREFIXES = ('MultipleGridAnchorGenerator/', 'Concatenate/', 'Postprocessor/', 'Preprocessor/map')
# Attributes OpenCV does not read; dropping them keeps the file small.
UNUSED_ATTRS = frozenset(['T', 'Tshape', 'N', 'Tidx', 'Tdim', 'use_cudnn_on_gpu', 'Index', 'Tperm',
                          'is_training', 'Tpaddings', '_class'])
IOU_THRESHOLD_NODE = ('Postprocessor/BatchMultiClassNonMaxSuppression/map/while/'
                      'MultiClassNonMaxSuppression/non_max_suppression/iou_threshold')
INPUT_NAME = 'image_tensor'
OUTPUT_NAME = 'detection_out'


# --- anchors

@dataclass
class SsdAnchorConfig:
    """TensorFlow's ssd_anchor_generator defaults (the pipeline.config of the model)."""
    min_scale: float = 0.2
    max_scale: float = 0.95
    num_layers: int = 6
    aspect_ratios: tuple = (1.0, 2.0, 0.5, 3.0, 0.3333)
    reduce_boxes_in_lowest_layer: bool = True
    image_size_px: int = 300
    # faster_rcnn_box_coder scales y, x, h, w = 10, 10, 5, 5 -> variances 1/scale, in x, y, w, h order.
    box_coder_scales_xywh: tuple = (10.0, 10.0, 5.0, 5.0)

    def scales(self):
        step = (self.max_scale - self.min_scale) / (self.num_layers - 1)
        return [self.min_scale + step * i for i in range(self.num_layers)] + [1.0]

    def box_sizes(self, layer):
        """(widths, heights) of the anchors of one feature map, normalised to [0, 1]."""
        if layer == 0 and self.reduce_boxes_in_lowest_layer:
            # TF: (scale 0.1, ratio 1), (min_scale, 2), (min_scale, 0.5)
            specs = [(0.1, 1.0), (self.min_scale, 2.0), (self.min_scale, 0.5)]
        else:
            scales = self.scales()
            specs = [(scales[layer], ratio) for ratio in self.aspect_ratios]
            # The interpolated box between this scale and the next, ratio 1.
            specs.append((math.sqrt(scales[layer] * scales[layer + 1]), 1.0))
        widths = [scale * math.sqrt(ratio) for scale, ratio in specs]
        heights = [scale / math.sqrt(ratio) for scale, ratio in specs]
        return widths, heights

    def variances(self):
        return [1.0 / s for s in self.box_coder_scales_xywh]


# --- graph surgery

def _base_name(input_name):
    """Node name of an input reference ('^ctrl', 'name:1' -> 'name')."""
    return input_name.lstrip('^').split(':')[0]


def _remove_identities(nodes):
    """Bypass Identity nodes (TF's '<weights>/read'): consumers read the Identity's input."""
    forward = {n.name: n.inputs[0] for n in nodes if n.op == 'Identity' and n.inputs}

    def resolve(name):
        seen = set()
        while _base_name(name) in forward and name not in seen:
            seen.add(name)
            name = forward[_base_name(name)]
        return name

    kept = [n for n in nodes if n.op != 'Identity']
    for node in kept:
        node.inputs = [resolve(name) for name in node.inputs]
    return kept


def _topological_order(nodes):
    """Nodes ordered so that every node follows its inputs (stable otherwise)."""
    by_name = {n.name: n for n in nodes}
    done, order = set(), []
    for root in nodes:
        stack = [(root, False)]
        while stack:
            node, expanded = stack.pop()
            if node.name in done:
                continue
            if expanded:
                done.add(node.name)
                order.append(node)
                continue
            stack.append((node, True))
            for name in reversed(node.inputs):
                parent = by_name.get(_base_name(name))
                if parent is not None and parent.name not in done:
                    stack.append((parent, False))
    return order


def build_ssd_text_graph(raw_text, anchors=None, confidence_threshold=0.01, top_k=100, keep_top_k=100):
    """Rewrite the raw text dump of a TF-OD-API SSD graph for OpenCV dnn.

    Returns (text, info) where info holds what was read from the graph
    (num_classes, nms_threshold, num_layers, anchors_per_location).
    """
    anchors = anchors or SsdAnchorConfig()
    nodes, _ = parse_text_graph(raw_text)
    by_name = {n.name: n for n in nodes}
    if INPUT_NAME not in by_name or by_name[INPUT_NAME].op != 'Placeholder':
        raise ValueError('graph has no Placeholder %r: not a TF Object Detection API export' % INPUT_NAME)

    iou_node = by_name.get(IOU_THRESHOLD_NODE)
    nms_threshold = iou_node.scalar_value() if iou_node is not None else None
    if nms_threshold is None:
        nms_threshold = 0.6  # the TF-OD-API default

    # Classes (background included) from the first class predictor's output channels.
    boxes_per_location = [len(anchors.box_sizes(i)[0]) for i in range(anchors.num_layers)]
    class_weights = by_name.get('BoxPredictor_0/ClassPredictor/weights')
    if class_weights is None or not class_weights.tensor_dims():
        raise ValueError('graph has no BoxPredictor_0/ClassPredictor/weights: unsupported box predictor')
    channels = class_weights.tensor_dims()[-1]
    if channels % boxes_per_location[0]:
        raise ValueError('class predictor has %d channels, not a multiple of %d anchors: anchor config wrong'
                         % (channels, boxes_per_location[0]))
    num_classes_with_bg = channels // boxes_per_location[0]

    nodes = _remove_identities(nodes)
    removed = set()
    kept = []
    for node in nodes:
        if node.op not in KEEP_OPS or node.name.startswith(REMOVED_PREFIXES):
            if node.op != 'Const':  # Const weights stay in the .pb, found there by name
                removed.add(node.name)
            continue
        for attr in UNUSED_ATTRS & set(node.attrs):
            del node.attrs[attr]
        kept.append(node)
    for node in kept:
        node.inputs = [name for name in node.inputs if _base_name(name) not in removed]
    nodes = kept
    by_name = {n.name: n for n in nodes}

    # Input: a fixed-size float image fed straight into the graph's own normalisation.
    placeholder = by_name[INPUT_NAME]
    placeholder.attrs.pop('shape', None)  # any size: PriorBox reads it from the blob
    preprocess = by_name.get('Preprocessor/mul')
    if preprocess is None:
        raise ValueError('graph has no Preprocessor/mul: unsupported preprocessing')
    preprocess.inputs = [INPUT_NAME] + [i for i in preprocess.inputs if i != INPUT_NAME]

    def add(node):
        nodes.append(node)
        by_name[node.name] = node
        return node

    def add_const(name, values):
        node = Node(name, 'Const')
        node.set_attr('value', list(values))
        return add(node)

    add_const('concat/axis_flatten', [-1])
    for label in ('ClassPredictor', 'BoxEncodingPredictor'):
        flattened = []
        for layer in range(anchors.num_layers):
            source = 'BoxPredictor_%d/%s/BiasAdd' % (layer, label)
            if source not in by_name:
                raise ValueError('graph has no %s: expected %d box predictor layers'
                                 % (source, anchors.num_layers))
            flattened.append(add(Node(source + '/Flatten', 'Flatten', [source])).name)
        add(Node('%s/concat' % label, 'ConcatV2', flattened + ['concat/axis_flatten']))

    # TF encodes boxes as (ty, tx, th, tw); OpenCV's importer reorders the conv outputs.
    for layer in range(anchors.num_layers):
        by_name['BoxPredictor_%d/BoxEncodingPredictor/Conv2D' % layer].set_attr('loc_pred_transposed', True)

    priors = []
    for layer in range(anchors.num_layers):
        widths, heights = anchors.box_sizes(layer)
        prior = Node('PriorBox_%d' % layer, 'PriorBox',
                     ['BoxPredictor_%d/BoxEncodingPredictor/BiasAdd' % layer, INPUT_NAME])
        prior.set_attr('flip', False)
        prior.set_attr('clip', False)
        prior.set_attr('width', [w * anchors.image_size_px for w in widths])
        prior.set_attr('height', [h * anchors.image_size_px for h in heights])
        prior.set_attr('variance', anchors.variances())
        priors.append(add(prior).name)
    add(Node('PriorBox/concat', 'ConcatV2', priors + ['concat/axis_flatten']))

    add_const('ClassPredictor/concat3d/shape', [0, -1, num_classes_with_bg])
    add(Node('ClassPredictor/concat3d', 'Reshape',
             ['ClassPredictor/concat', 'ClassPredictor/concat3d/shape']))
    add(Node('ClassPredictor/concat/sigmoid', 'Sigmoid', ['ClassPredictor/concat3d']))
    add(Node('ClassPredictor/concat/sigmoid/Flatten', 'Flatten', ['ClassPredictor/concat/sigmoid']))

    detection = Node(OUTPUT_NAME, 'DetectionOutput',
                     ['BoxEncodingPredictor/concat', 'ClassPredictor/concat/sigmoid/Flatten',
                      'PriorBox/concat'])
    detection.set_attr('num_classes', num_classes_with_bg)
    detection.set_attr('share_location', True)
    detection.set_attr('background_label_id', 0)
    detection.set_attr('nms_threshold', float(nms_threshold))
    detection.set_attr('confidence_threshold', float(confidence_threshold))
    detection.set_attr('top_k', int(top_k))
    detection.set_attr('keep_top_k', int(keep_top_k))
    detection.set_attr('code_type', 'CENTER_SIZE')
    add(detection)

    # Drop what no longer leads to the output (old concat/squeeze leftovers and their consts).
    needed, stack = set(), [OUTPUT_NAME]
    while stack:
        name = stack.pop()
        if name in needed or name not in by_name:
            continue
        needed.add(name)
        stack.extend(_base_name(i) for i in by_name[name].inputs)
    nodes = _topological_order([n for n in nodes if n.name in needed])

    info = {'num_classes': num_classes_with_bg - 1, 'nms_threshold': float(nms_threshold),
            'num_layers': anchors.num_layers, 'anchors_per_location': boxes_per_location}
    return format_text_graph(nodes), info


def generate_text_graph(pb_path, pbtxt_path, anchors=None, **kwargs):
    """Write the OpenCV text graph of a frozen SSD .pb; returns the info of build_ssd_text_graph."""
    import cv2  # only needed here: the surgery itself is plain text processing

    with tempfile.TemporaryDirectory() as tmp:
        raw_path = os.path.join(tmp, 'raw.pbtxt')
        cv2.dnn.writeTextGraph(pb_path, raw_path)
        with open(raw_path) as f:
            raw_text = f.read()
    text, info = build_ssd_text_graph(raw_text, anchors, **kwargs)
    tmp_out = pbtxt_path + '.tmp'
    with open(tmp_out, 'w') as f:
        f.write(text)
    os.replace(tmp_out, pbtxt_path)  # never leave a half-written graph behind
    return info
