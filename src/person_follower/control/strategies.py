"""Recovery strategies: what to do after the target is lost, chosen by one parameter.

A strategy answers three questions, each with the next recovery step:
    on_lost      the target has just been lost (TRACKING -> ?)
    after_lop    the robot reached the LOP (or gave up on it) without finding the target
    after_goal   the robot reached (or failed to reach) an LPP goal without finding it
The controller handles everything else the same way for all of them (re-identification
-> TRACKING, LOP -> SEARCHING under 1 m, search timeout -> STOPPED, stale inputs), so
the strategies can be compared fairly. To add one: subclass RecoveryStrategy here and
add the class to STRATEGIES (one line).
"""
from dataclasses import dataclass
from typing import Dict, Optional, Type

from person_follower.control.interfaces import Point2D, Prediction, State


@dataclass(frozen=True)
class RecoveryStep:
    """The next recovery state, its goal (LOP/LPP states) and why."""
    state: State
    reason: str
    goal_xy: Optional[Point2D] = None


@dataclass(frozen=True)
class RecoveryContext:
    """What a strategy may look at."""
    now_s: float
    prediction: Optional[Prediction]   # latest prediction for this loss, None if none was asked
    goals_tried: int                   # LPP goals already finished in this recovery
    confidence_threshold: float


def _prediction_problem(ctx: RecoveryContext) -> str:
    """'' when the prediction can be used, else why not."""
    if ctx.prediction is None:
        return 'no prediction available'
    if not ctx.prediction.success:
        return 'prediction failed: %s' % (ctx.prediction.reason or 'no reason given')
    if not ctx.prediction.ranked_goals():
        return 'prediction has no goal'
    return ''


def _goal_step(ctx: RecoveryContext, index: int, why: str) -> RecoveryStep:
    goal = ctx.prediction.ranked_goals()[index]
    kind = 'secondary goal' if (index == 0 and ctx.prediction.goal_is_secondary
                                and not ctx.prediction.hypotheses_xy) else 'LPP'
    return RecoveryStep(State.LPP, '%s: %s (%.2f, %.2f), confidence %.2f'
                        % (why, kind, goal[0], goal[1], ctx.prediction.confidence), goal)


class RecoveryStrategy:
    """The paper's sequence by default; subclasses override the steps that differ."""
    name = ''
    uses_prediction = True       # ask the predictor on loss
    search_mode = 'rotate'       # 'rotate' or 'random' when the config says 'strategy'

    def on_lost(self, ctx: RecoveryContext) -> RecoveryStep:
        return RecoveryStep(State.LOP, 'target lost: going to the LOP')

    def after_lop(self, ctx: RecoveryContext) -> RecoveryStep:
        problem = _prediction_problem(ctx)
        if problem:
            return RecoveryStep(State.SEARCHING, 'not found at the LOP, %s: searching' % problem)
        return _goal_step(ctx, 0, 'not found at the LOP')

    def after_goal(self, ctx: RecoveryContext) -> RecoveryStep:
        return RecoveryStep(State.SEARCHING, 'not found at the LPP: searching')


class PaperStrategy(RecoveryStrategy):
    """Section 3.6: LOP -> LPP -> SEARCHING."""
    name = 'paper'


class LopSearchStrategy(RecoveryStrategy):
    """The authors' previous work [7]: LOP, then random search (no prediction)."""
    name = 'lop_search'
    uses_prediction = False
    search_mode = 'random'

    def after_lop(self, ctx: RecoveryContext) -> RecoveryStep:
        return RecoveryStep(State.SEARCHING, 'not found at the LOP: random search')


class PredictiveStrategy(RecoveryStrategy):
    """Ours: a confident prediction sends the robot to the predicted goal at once,
    skipping the LOP (the planner goes round the corner); otherwise as the paper."""
    name = 'predictive'

    def on_lost(self, ctx: RecoveryContext) -> RecoveryStep:
        problem = _prediction_problem(ctx)
        if not problem and ctx.prediction.confidence >= ctx.confidence_threshold:
            return _goal_step(ctx, 0, 'target lost, confident prediction')
        if not problem:
            problem = 'prediction confidence %.2f < %.2f' % (ctx.prediction.confidence,
                                                             ctx.confidence_threshold)
        return RecoveryStep(State.LOP, 'target lost, %s: going to the LOP' % problem)


class MapAwareStrategy(PredictiveStrategy):
    """The map-aware predictor's ranked goal hypotheses, one after the other (e.g. both
    branches of a T-junction), then searching."""
    name = 'map_aware'

    def after_goal(self, ctx: RecoveryContext) -> RecoveryStep:
        if not _prediction_problem(ctx) and ctx.goals_tried < len(ctx.prediction.ranked_goals()):
            return _goal_step(ctx, ctx.goals_tried, 'not found at goal %d, next hypothesis %d'
                              % (ctx.goals_tried, ctx.goals_tried + 1))
        return RecoveryStep(State.SEARCHING, 'not found at any goal hypothesis: searching')


STRATEGIES: Dict[str, Type[RecoveryStrategy]] = {
    cls.name: cls for cls in (PaperStrategy, LopSearchStrategy, PredictiveStrategy, MapAwareStrategy)}


def make_strategy(name: str) -> RecoveryStrategy:
    if name not in STRATEGIES:
        raise ValueError('unknown recovery strategy %r (choose from %s)'
                         % (name, ', '.join(sorted(STRATEGIES))))
    return STRATEGIES[name]()
