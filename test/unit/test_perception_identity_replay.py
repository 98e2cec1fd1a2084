"""The appearance model on features recorded from evaluation episodes (identity scenarios).

Each file in test/unit/data/identity is one episode's selector inputs as recorded by
tools/record_identity_features.py (ground_truth boxes in random order, photo-real people,
seed 1, paper/lr, waits), with the judge's truth of which candidate is the target. They are
replayed through a selector built from config/target_identifier.yaml.

lookalike_junction_ep1, lookalike_at_lop_ep2 (head to head, main be76146: the two episodes
where appearance lost the target and never re-identified it, tracking 0.04 and 0.06). The
target walked away alone in plain view; at 5.5 s (6.6 s) its legs, first seen after INIT (too
close: below the image), became a cue after their 10 frames. Nothing had learned how far the
legs of the walking target stray from their mean: the legs' spread was its floor (0.08), and
the brightness residual, now computed over the legs too, kept the torso's spread. The target
itself scored legs z 2.4-5, brightness z 2-5: P 0.0-0.5, lost, and then never certain again, so
nothing could learn otherwise (the controller went LOP, LPP, searched 20 s and stopped). Fixed:
a part that becomes mature brings the spread of its cues over the frames it was learned from
(``CueStats.widen``, never narrower).
"""
import pytest

from identity_replay import load, replay

LOST_TIMEOUT_S = 0.3     # config/follower_controller.yaml lost_timeout_s: a longer miss is a loss


def runs_not_chosen(frames):
    """Longest run (s) of frames where the true target is a candidate and nobody / somebody else is chosen."""
    longest, since = 0.0, None
    for f in frames:
        visible = any(f.is_target)
        chosen_target = f.chosen >= 0 and f.is_target[f.chosen]
        if visible and not chosen_target:
            since = f.time_s if since is None else since
            longest = max(longest, f.time_s - since)
        elif chosen_target:
            since = None
    return longest


@pytest.mark.parametrize('name', ['lookalike_junction_ep1.json.gz', 'lookalike_at_lop_ep2.json.gz'])
def test_a_part_that_joins_late_does_not_reject_the_walking_target(name):
    frames = replay(load(name))
    wrong = [f.time_s for f in frames if f.chosen >= 0 and not f.is_target[f.chosen]]
    assert wrong == []
    assert sum(1 for f in frames if any(f.is_target)) > 150
    assert runs_not_chosen(frames) < LOST_TIMEOUT_S
