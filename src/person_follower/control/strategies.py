"""Recovery strategies: what to do after the target is lost, chosen by one parameter.

A strategy answers three questions, each with the next recovery step:
    on_lost      the target has just been lost (TRACKING -> ?)
    after_lop    the robot reached the LOP (or gave up on it) without finding the target
    after_goal   the robot reached (or failed to reach) an LPP goal without finding it
The controller handles everything else the same way for all of them (re-identification
-> TRACKING, LOP -> SEARCHING under 1 m, search timeout -> STOPPED, stale inputs), so
the strategies can be compared fairly. To add one: subclass RecoveryStrategy here and
add the class to STRATEGIES (one line). A few class attributes say how the controller
serves a strategy (how often it re-asks the predictor, whether the paper's 1 m rule
applies, which goal of a prediction it drives to).
"""
import math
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
    max_viewpoints: int = 0            # belief: viewpoints visited before searching
    lop_xy: Optional[Point2D] = None   # the last observed position (eq. 10's goal), None if unknown
    robot_xy: Optional[Point2D] = None  # where the robot is (on a loss), None if not given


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
    close_loss_searches = True   # the paper's rule: lost closer than 1 m, search at once
    fresh_prediction_each_step = False   # re-ask the predictor before after_lop / after_goal
    replans_viewpoint = False    # re-ask every viewpoint_period_s (not repredict_period_s) in LPP
    lop_turn_distance_m = 0.0    # > 0: within this of the LOP, turn to the prediction's look (goal_yaw_rad) first
    lop_look_on_navigation = False   # ... and on a navigation leg to the LOP, a look within that of the robot

    def goal_index(self, goals_tried: int) -> int:
        """Which of the prediction's ranked goals an LPP step drives to."""
        return goals_tried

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


class BeliefStrategy(RecoveryStrategy):
    """Ours: drive to the viewpoint that reveals the most of the belief's mass per second of
    travel (the belief predictor's goal, looking along goal_yaw_rad), re-chosen every
    viewpoint_period_s on the way; the LOP first only when the belief says the target is
    most likely still near it when the robot gets there; after a viewpoint, the next one
    (what the camera saw on the way has thinned the belief), up to max_viewpoints, then
    searching. A failed prediction (no belief, or one the camera has refuted) falls back
    to the paper's LOP, then searching; refuted on the way to a viewpoint, the controller
    drops the viewpoint and searches at once (a slow answer is no verdict). It searches as the
    previous work [7] does (`random`: turn, then drive a leg): the paper's rotation in place, turning
    where the camera has already looked all round, never ended (issue 12 (b))."""
    name = 'belief'
    search_mode = 'random'
    # The belief's first viewpoint this close to the LOP: drive to the LOP by eq. 10 first. The
    # belief agrees the LOP is where to look from, and eq. 10 gets there and turns the camera
    # down the target's way faster than a navigation goal (paper_single_corner: the LOP found
    # the target in 2.1 s, the viewpoint 0.6 m from it by move_base in 4.5 s).
    lop_viewpoint_radius_m = 1.5
    # ... or a viewpoint up to this far from the LOP looking at it (the LOP within this angle of its look
    # direction, less than the camera's half field of 30 deg): driving to the LOP by eq. 10 looks the same
    # way, past it. The move_base drive to such a viewpoint 0.7 m from the robot and 1.75 m short of the
    # LOP crept at 0.2 m/s, turned the camera away and looked up the corridor only 4.4 s after the loss,
    # the target then 5 m past the LOP (paper_two_corners episodes 9 and 31: 6.2 s against the LOP's 3.2 s).
    lop_look_distance_m = 3.0
    lop_look_angle_rad = 0.5
    # Within this of the LOP, eq. 10's last stretch turns the camera to the look of a viewpoint the belief
    # chose within this of the robot (the controller, RecoveryStrategy.lop_turn_distance_m), and the look
    # ends the LOP: round a corner the LOP faces the corner while the target walks off 60-90 deg to the side
    # (identity_lookalike_junction seed 15 episode 4: arrived at 18.4 s facing east, the target 4.8 m up the
    # north corridor at 86 deg; move_base then turned to the viewpoint's look and the camera saw the target
    # at 20.8 s).
    lop_turn_distance_m = 1.0
    # The same look on a navigation leg to the LOP (eq. 10's line blocked: a door's frame), once the robot is round
    # what blocked the line, whatever the LOP's distance, from a viewpoint within lop_turn_distance_m of the robot
    # (inside the door, the frame hides what the viewpoint shows): the look takes the base from move_base,
    # which turns the camera only as its path turns (paper_single_corner seed 11 episode 0: through the door at
    # 10.5 s facing east, the target 4 m down the corridor to the south; move_base's path turned the camera to
    # it at 12.3 s, 3.8 s after the loss).
    lop_look_on_navigation = True
    close_loss_searches = False
    fresh_prediction_each_step = True
    replans_viewpoint = True

    def goal_index(self, goals_tried: int) -> int:
        return 0        # always the viewpoint the belief chose last

    def on_lost(self, ctx: RecoveryContext) -> RecoveryStep:
        problem = _prediction_problem(ctx)
        if problem:
            return RecoveryStep(State.LOP, 'target lost, %s: going to the LOP' % problem)
        near = ctx.prediction.near_last_seen_probability
        if near >= 0.5:
            return RecoveryStep(State.LOP, 'target lost, most likely still near the LOP (p=%.2f): going there'
                                % near)
        goal = ctx.prediction.goal_xy
        if ctx.lop_xy is not None and goal is not None:
            distance_m = math.hypot(ctx.lop_xy[0] - goal[0], ctx.lop_xy[1] - goal[1])
            if ctx.robot_xy is not None and math.hypot(ctx.lop_xy[0] - ctx.robot_xy[0],
                                                       ctx.lop_xy[1] - ctx.robot_xy[1]) < distance_m - 0.3:
                # The robot is nearer the LOP than the viewpoint is: the viewpoint is a step back, and the drive
                # to the LOP goes the other way (fresh10_t_right_stop_by_wall episode 4: lost 1.9 m from the
                # target standing at the LOP, the viewpoint 2.1 m from it looking at it; eq. 10 took the robot to
                # 0.7 m of the target, too near to re-identify it, for the LOP's 15 s). Not a look from where the
                # robot stands (as far from the LOP as the robot, within 0.3 m: fresh13_office_stop_inside_door
                # episode 1 turned on the spot 3 m short of a LOP it looked at; eq. 10 there looks past it).
                return self._viewpoint_step(ctx, 'target lost (p=%.2f near the LOP; the robot nearer it than the '
                                            'viewpoint)' % near)
            if distance_m <= self.lop_viewpoint_radius_m:
                return RecoveryStep(State.LOP, 'target lost, the viewpoint (%.2f, %.2f) is at the LOP: going there'
                                    % (goal[0], goal[1]))
            yaw = ctx.prediction.goal_yaw_rad
            if yaw is not None and distance_m <= self.lop_look_distance_m:
                bearing = math.atan2(ctx.lop_xy[1] - goal[1], ctx.lop_xy[0] - goal[0])
                off = abs(math.remainder(bearing - yaw, 2.0 * math.pi))
                if off <= self.lop_look_angle_rad:
                    return RecoveryStep(State.LOP, 'target lost, the viewpoint (%.2f, %.2f) looks at the LOP '
                                        '(%.0f deg off its look, %.2f m): going there'
                                        % (goal[0], goal[1], math.degrees(off), distance_m))
        return self._viewpoint_step(ctx, 'target lost (p=%.2f near the LOP)' % near)

    def after_lop(self, ctx: RecoveryContext) -> RecoveryStep:
        problem = _prediction_problem(ctx)
        if problem:
            return RecoveryStep(State.SEARCHING, 'not found at the LOP, %s: searching' % problem)
        return self._viewpoint_step(ctx, 'not found at the LOP')

    def after_goal(self, ctx: RecoveryContext) -> RecoveryStep:
        problem = _prediction_problem(ctx)
        if problem:
            return RecoveryStep(State.SEARCHING, 'not found at the viewpoint, %s: searching' % problem)
        if ctx.goals_tried >= ctx.max_viewpoints:
            return RecoveryStep(State.SEARCHING, 'not found from %d viewpoints: searching' % ctx.goals_tried)
        return self._viewpoint_step(ctx, 'not found from viewpoint %d' % ctx.goals_tried)

    @staticmethod
    def _viewpoint_step(ctx: RecoveryContext, why: str) -> RecoveryStep:
        goal = ctx.prediction.goal_xy
        yaw = ctx.prediction.goal_yaw_rad
        look = '' if yaw is None else ' looking %.0f deg' % (yaw * 57.29577951308232)
        return RecoveryStep(State.LPP, '%s: viewpoint (%.2f, %.2f)%s' % (why, goal[0], goal[1], look), goal)


STRATEGIES: Dict[str, Type[RecoveryStrategy]] = {
    cls.name: cls for cls in (PaperStrategy, LopSearchStrategy, PredictiveStrategy, MapAwareStrategy,
                              BeliefStrategy)}


def make_strategy(name: str) -> RecoveryStrategy:
    if name not in STRATEGIES:
        raise ValueError('unknown recovery strategy %r (choose from %s)'
                         % (name, ', '.join(sorted(STRATEGIES))))
    return STRATEGIES[name]()
