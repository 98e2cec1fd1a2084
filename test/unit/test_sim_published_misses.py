"""bench_published_recall's counting: why a person missed in a published frame was missed, by hand."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, 'bench'))
import bench_published_recall as B  # noqa: E402
from person_follower.simulation.camera import TruthBox  # noqa: E402


def truth(person_id, u0, distance_m=4.0, visible=1.0, width=50):
    return TruthBox(person_id, u0, 100, u0 + width - 1, 299, visible, False, (0.0, 0.0), distance_m)


def test_a_person_the_key_detection_found_was_lost_by_the_flow():
    key = [truth('a', 0)]
    assert B.published_miss_cause('a', key, {'a'}, 0.3) == 'carried off the person'
    assert B.published_miss_cause('a', key, {'a'}, 0.05) == 'dropped by the flow'


def test_a_person_hidden_in_the_key_frame_is_told_from_one_cut_by_a_wall():
    behind = [truth('far', 100, distance_m=6.0, visible=0.3), truth('near', 120, distance_m=3.0)]
    assert B.published_miss_cause('far', behind, {'near'}, 0.0) == 'behind a nearer person'
    # The same overlap with the other person farther away: they hide nobody; a wall or the image cut them.
    in_front = [truth('far', 100, distance_m=6.0, visible=0.3), truth('near', 120, distance_m=7.0)]
    assert B.published_miss_cause('far', in_front, {'near'}, 0.0) == 'cut by the image or a wall'
    # A nearer person beside them, not on them (150 px apart): not hidden by a person.
    apart = [truth('far', 100, distance_m=6.0, visible=0.3), truth('near', 250, distance_m=3.0)]
    assert B.published_miss_cause('far', apart, set(), 0.0) == 'cut by the image or a wall'


def test_other_causes_come_from_the_key_frame():
    assert B.published_miss_cause('a', None, set(), 0.0) == 'before the first detection'
    assert B.published_miss_cause('a', [truth('b', 0)], {'b'}, 0.0) == 'came into view since'
    assert B.published_miss_cause('a', [truth('a', 0, distance_m=8.4)], set(), 0.0) == 'outside 1-8 m in the key frame'
    assert B.published_miss_cause('a', [truth('a', 0)], set(), 0.0) == 'missed in its frame'
    crowded = [truth('a', 100, distance_m=5.0, visible=0.6), truth('b', 130, distance_m=2.0)]
    assert B.published_miss_cause('a', crowded, {'b'}, 0.0) == 'missed in its frame, a nearer person on them'


def test_count_tallies_recall_precision_and_causes_by_hand():
    # Key frame 0.0: 'a' found, 'b' (countable) missed. Published at 0.3 with key 0.0: a box on 'a' shifted
    # 10 px (IoU 40/60 = 0.67: found), a box on nobody; 'b' missed there (its key missed it too).
    # Published at 0.4 with key 0.0: 'a' drifted 30 px (IoU 20/80 = 0.25: carried off), 'c' at 9 m not counted.
    truth_at = {0.0: [truth('a', 0), truth('b', 300)],
                0.3: [truth('a', 10), truth('b', 300)],
                0.4: [truth('a', 30), truth('b', 300), truth('c', 500, distance_m=9.0)]}
    detected = {0.0: [(0, 100, 49, 299)]}
    published = [(0.3, 0.0, [(0, 100, 49, 299), (200, 0, 249, 50)]),
                 (0.4, 0.0, [(0, 100, 49, 299)])]
    result = B.count(published, detected, truth_at)
    assert result['published_counts'] == [1, 4]
    assert result['own_frames_counts'] == [1, 2]
    assert result['published_boxes'] == 3
    assert result['published_precision'] == round(1 / 3, 4)
    assert result['boxes_on_nobody'] == 1
    assert result['misses_by_cause'] == {'missed in its frame': 2, 'carried off the person': 1}
    assert result['by_person'] == {'a': {'seen': 2, 'found': 1}, 'b': {'seen': 2, 'found': 0}}
    assert result['published_age_s_median'] == 0.35
