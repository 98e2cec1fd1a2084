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


def test_each_missed_person_is_put_down_to_a_cause():
    tally = B.Tally(score_threshold=0.4)
    boxes = [truth('low', 0, 2.0, 1.0),            # a row on them at 0.3: a track would vouch for it
             truth('lower', 100, 3.0, 1.0),        # a row on them at 0.1 only
             truth('shifted', 200, 4.0, 1.0),      # a kept box 20 px to the right: IoU 30/70 = 0.43
             truth('nobody', 400, 5.0, 1.0),       # no row near them
             truth('found', 500, 2.5, 1.0)]
    scored = [Detection(0, 100, 49, 299, 0.3), Detection(100, 100, 149, 299, 0.1),
              Detection(220, 100, 269, 299, 0.8), Detection(500, 100, 549, 299, 0.9)]
    kept = [d for d in scored if d.confidence >= 0.4]
    tally.add(boxes, kept, scored=scored)
    assert tally.summary()['missed_visible_0.7_1_6m_causes'] == {
        'a kept box at IoU 0.1-0.5': 1, 'nothing there': 1, 'on the person, scored 0.05-0.2': 1,
        'on the person, scored 0.2-0.4': 1}


def test_without_attributes_nothing_is_split():
    tally = B.Tally()
    tally.add([truth('a', 0, 2.0, 1.0)], [])
    assert tally.summary()['recall_visible_0.7_1_6m_by'] == {}


class _Library:
    def __init__(self, sprite):
        self.people = [sprite]

    def __len__(self):
        return 1


class _Sprite:
    person_id = 'p07'

    def view_for(self, relative_heading_rad):
        return 'back'

    def frame_index(self, view, walked_m, moving, stride_m):
        return 4 if moving else 6


def test_a_box_is_counted_by_where_the_image_cuts_it_and_its_height():
    from person_follower.simulation.camera import PersonView
    person = PersonView('a', (3.0, 0.0), 0.22, 1.75, (0, 0, 255), (0, 255, 0), (0, 0, 0))
    library = _Library(_Sprite())

    def box(u0, v0, u1, v1):
        return TruthBox('a', u0, v0, u1, v1, 1.0, False, (3.0, 0.0), 3.0)
    whole = B.attributes(library, (0.0, 0.0), [person], box(300, 120, 380, 400))
    assert whole['cut by the image'] == 'none' and whole['height px'] == '240-320'    # 281 px
    assert whole['shirt'] == 'rgb(255,0,0)' and whole['trousers'] == 'rgb(0,255,0)'
    assert B.attributes(library, (0.0, 0.0), [person], box(300, 150, 380, 479))['cut by the image'] == 'bottom'
    assert B.attributes(library, (0.0, 0.0), [person], box(0, 150, 80, 479))['cut by the image'] == 'side'
    assert B.attributes(library, (0.0, 0.0), [person], box(300, 300, 340, 459))['height px'] == '160-240'
    assert whole['sprite frame'] == 'p07/back/6 standing'
    walking = PersonView('a', (3.0, 0.0), 0.22, 1.75, (0, 0, 255), (0, 255, 0), (0, 0, 0), speed_mps=0.8)
    assert B.attributes(library, (0.0, 0.0), [walking], box(300, 120, 380, 400))['sprite frame'] == 'p07/back/4'


def test_the_ceiling_window_enlarges_round_the_person():
    import numpy as np
    image = np.zeros((576, 768, 3), np.uint8)
    image[200:300, 400:440] = 255                       # a 100 px tall "person"
    window, box = B.ceiling_window(image, (400, 200, 439, 299), 2.4)
    assert window.shape == (480, 640, 3)
    assert box[3] - box[1] == 238 and box[1] == 120     # 2.4 x as tall, its top 120 px down
    u0, v0, u1, v1 = box
    assert window[v0 + 5:v1 - 5, u0 + 5:u1 - 5].min() == 255 and window[:v0 - 2].max() == 0
    same, same_box = B.ceiling_window(image, (400, 200, 439, 299), None)
    assert same is image and same_box == (400, 200, 439, 299)
