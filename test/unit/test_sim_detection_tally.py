"""bench_sim_detection's tally: recall of the goal's set (visible >= 0.7, 1-6 m) split by attribute."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, 'bench'))
import bench_sim_detection as B  # noqa: E402
from person_follower.perception.detector import Detection  # noqa: E402
from person_follower.simulation.camera import TruthBox  # noqa: E402


def truth(person_id, u0, distance_m, visible):
    return TruthBox(person_id, u0, 100, u0 + 49, 299, visible, False, (0.0, 0.0), distance_m)


def test_the_goal_set_is_split_by_each_attribute():
    tally = B.Tally()
    boxes = [truth('a', 0, 2.0, 1.0),          # found (the detection's box is its own)
             truth('b', 200, 4.0, 0.8),        # missed
             truth('c', 400, 7.0, 1.0),        # beyond 6 m: not in the goal's set
             truth('d', 500, 3.0, 0.6)]        # less visible than 0.7: not in the goal's set
    detections = [Detection(0, 100, 49, 299, 0.9), Detection(400, 100, 449, 299, 0.8)]
    attributes = [{'sprite': 'p00', 'view': 'back'}, {'sprite': 'p02', 'view': 'back'},
                  {'sprite': 'p02', 'view': 'left'}, {'sprite': 'p02', 'view': 'left'}]
    tally.add(boxes, detections, attributes)
    summary = tally.summary()
    assert summary['recall_visible_0.7_1_6m_counts'] == [1, 2]
    by = summary['recall_visible_0.7_1_6m_by']
    assert by['sprite'] == {'p00': {'seen': 1, 'found': 1, 'recall': 1.0},
                            'p02': {'seen': 1, 'found': 0, 'recall': 0.0}}
    assert by['view'] == {'back': {'seen': 2, 'found': 1, 'recall': 0.5}}
    assert summary['false_positives'] == 0
    assert summary['missed_visible_0.7_within_6m'] == [(4.0, 0.8)]


def test_without_attributes_nothing_is_split():
    tally = B.Tally()
    tally.add([truth('a', 0, 2.0, 1.0)], [])
    assert tally.summary()['recall_visible_0.7_1_6m_by'] == {}
