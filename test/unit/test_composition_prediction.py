"""One policy for the belief's prediction (issue 15, item 1): nodes/trajectory_predictor and the lockstep
runner keep and serve it through prediction/belief_cache.BeliefPredictionCache. Until session 10 the
node answered ~predict with a prediction up to 1 / belief_predict_rate_hz + 0.1 s old (refreshed by
its timer) while the runner predicted afresh at every request: the runner's belief saw newer
predictions than the robot's."""
import ast
import math
import os
from types import SimpleNamespace

import pytest

from person_follower.evaluation.closed_loop import FollowerPipeline, PipelineOptions
from person_follower.prediction.belief_cache import BeliefPredictionCache
from person_follower.prediction.online import trajectory_predictor_params
from person_follower.simulation.lockstep import LockstepRunner

from package_files import config_path, node_path
from test_perception_box_flow import crossing

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLOSED_LOOP = os.path.join(ROOT, 'src', 'person_follower', 'evaluation', 'closed_loop.py')


def source(path):
    with open(path) as f:
        return f.read()


def cache_calls(text):
    """The BeliefPredictionCache methods the code ``text`` calls, and whether it builds one."""
    calls = set()
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Call):
            if isinstance(node.func, ast.Name) and node.func.id == 'BeliefPredictionCache':
                calls.add('BeliefPredictionCache')
            elif isinstance(node.func, ast.Attribute) and ast.unparse(node.func.value).endswith('belief_cache'):
                calls.add(node.func.attr)
    return calls


def test_the_node_and_the_runner_keep_and_serve_the_belief_by_the_one_policy():
    node, runner = source(node_path('trajectory_predictor')), source(CLOSED_LOOP)
    for name, text in (('nodes/trajectory_predictor', node), ('closed_loop.py', runner)):
        assert {'BeliefPredictionCache', 'answer', 'store', 'target_seen'} <= cache_calls(text), name
        assert 'belief_predict_rate_hz + 0.1' not in text, '%s computes the freshness itself' % name
    assert 'refresh_due' in cache_calls(runner)          # the node's timer, on the stepped clock
    assert 'rospy.Timer(rospy.Duration(1.0 / self.p.belief_predict_rate_hz)' in node


def test_the_policy_by_hand():
    cache = BeliefPredictionCache(2.5)                   # the config's rate: refresh 0.4 s, serve up to 0.5 s
    assert (cache.period_s, cache.max_age_s) == (0.4, pytest.approx(0.5))
    assert cache.answer(10.0, True) is None              # nothing kept yet
    cache.store('p10', 10.0, True)
    assert cache.answer(10.5, True) == 'p10' and cache.answer(10.51, True) is None
    assert cache.answer(10.2, False) is None             # the belief no longer active
    assert cache.answer(9.9, True) is None               # from after a clock jump back
    cache.target_seen()
    assert cache.answer(10.1, True) is None
    cache.store('p11', 11.0, False)                      # computed while inactive: not kept
    assert cache.answer(11.0, True) is None
    due = [t for t in (k * 0.02 for k in range(0, 101)) if cache.refresh_due(t)]
    assert due == pytest.approx([0.4, 0.8, 1.2, 1.6, 2.0])
    assert cache.refresh_due(3.3) and not cache.refresh_due(3.5) and cache.refresh_due(3.6)   # a stall skips
    with pytest.raises(ValueError):
        BeliefPredictionCache(0.0)


class CountingBelief:
    """An online predictor stand-in with an active belief: counts its predictions."""
    keeps_belief = True

    def __init__(self):
        self.predictor = SimpleNamespace(active=True)
        self.computed = []

    def predict(self, now_s=None):
        from person_follower.prediction.result import PredictionResult
        self.computed.append(now_s)
        return PredictionResult.failure('counted at %.2f' % now_s)


def test_the_runner_answers_as_the_node_would(tmp_path):
    """Ticks of 0.02 s with the target unseen: the runner refreshes every 0.4 s as the node's timer,
    and a request is answered from the kept prediction while it is at most 0.5 s old, so that a
    request at every control step computes only when the node would."""
    pipeline = FollowerPipeline(PipelineOptions(strategy='belief', model='belief'))
    pipeline.reset(LockstepRunner(crossing(tmp_path), None).setup())
    with open(config_path('trajectory_predictor')) as f:
        import yaml
        rate_hz = trajectory_predictor_params(yaml.safe_load(f), 'belief').belief_predict_rate_hz
    assert pipeline.belief_cache.period_s == pytest.approx(1.0 / rate_hz)
    pipeline.online = belief = CountingBelief()
    answers = []
    for k in range(1, 151):                               # 3 s
        t = 10.0 + 0.02 * k
        pipeline.refresh_belief(t)
        if k % 4 == 0:                                    # a request every 0.08 s
            answers.append((t, pipeline.predict(t)))
    refreshes = [t for t in belief.computed]
    assert len(answers) == 37 and len(belief.computed) <= 9       # 7 refreshes and the first request
    for t, _ in answers:
        kept = max(c for c in belief.computed if c <= t + 1e-9)
        assert t - kept <= 0.5 + 1e-9
    assert all(math.isclose(b - a, 0.4, abs_tol=0.021) for a, b in zip(refreshes[1:], refreshes[2:]))
    # The target seen: the kept prediction is dropped and the timer computes nothing while it is in view.
    pipeline.target_seen = True
    pipeline.belief_cache.target_seen()
    before = len(belief.computed)
    for k in range(1, 51):
        pipeline.refresh_belief(13.0 + 0.02 * k)
    assert len(belief.computed) == before
    pipeline.predict(14.0)
    assert len(belief.computed) == before + 1              # a request computes afresh
