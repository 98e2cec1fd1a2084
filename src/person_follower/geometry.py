"""Image-box geometry: the one box overlap (IoU, from the area and intersection) and the greedy
matching of detections to true boxes.

Boxes are (u_min, v_min, u_max, v_max) pixel boxes, both ends inclusive (a box (0, 0, 9, 9) is
10 x 10 pixels). Planar angles and yaw quaternions are follower_nav.geometry's (follower_nav may
import no person_follower module).
"""


def box_area_px(box):
    """Pixels of an inclusive (u_min, v_min, u_max, v_max) box."""
    return (box[2] - box[0] + 1) * (box[3] - box[1] + 1)


def intersection_px(box_a, box_b):
    """Pixels the two inclusive boxes share."""
    iw = min(box_a[2], box_b[2]) - max(box_a[0], box_b[0]) + 1
    ih = min(box_a[3], box_b[3]) - max(box_a[1], box_b[1]) + 1
    return iw * ih if iw > 0 and ih > 0 else 0


def iou(box_a, box_b):
    """Intersection over union of two inclusive (u_min, v_min, u_max, v_max) pixel boxes."""
    inter = intersection_px(box_a, box_b)
    if inter == 0:
        return 0.0
    return float(inter) / float(box_area_px(box_a) + box_area_px(box_b) - inter)


def match_detections(detections, truths, min_iou):
    """Greedy matching, highest confidence first: each detection, given as (confidence, box), takes
    the not yet found true box it overlaps most with IoU >= min_iou. Returns (a found flag per true
    box, the number of detections matching none)."""
    found = [False] * len(truths)
    unmatched = 0
    for _, box in sorted(detections, key=lambda d: -d[0]):
        best, best_iou = None, min_iou
        for k, truth in enumerate(truths):
            overlap = iou(box, truth)
            if not found[k] and overlap >= best_iou:
                best, best_iou = k, overlap
        if best is None:
            unmatched += 1
        else:
            found[best] = True
    return found, unmatched
