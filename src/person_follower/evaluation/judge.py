"""The one judge: what happened in an episode, measured against the simulator's truth.

The lockstep evaluation, nodes/episode_recorder and the rostests all fill an
``EpisodeRecord`` (evaluation/metrics.py) and call ``judge_episode``; nothing else
decides whether the robot followed the right person. The rules:

- **A frame's choice** (the person the identifier reported as the target) is
  judged by its box, when the frame has truth: the chosen person is the true
  person whose visible box it overlaps most, by ``overlap`` = the larger of the
  IoU and the fraction of the chosen box inside the person's box (ties by IoU),
  if that is at least ``MATCH_MIN_OVERLAP`` (0.1); but a box at IoU >= ``IOU_MATCH``
  (0.5) with someone is the person of the highest IoU (a person standing in front of
  another has a visible box inside the other's: the box on them is wholly inside
  both, and only the IoU tells whose it is). The choice is correct when
  that person is the target (only when strictly ahead: a tie with someone else
  counts against the method), a *wrong-target* frame when it is someone else, and
  an *unmatched* frame when its box overlaps nobody that much (the stack followed a
  false detection: ``NOBODY``). Why not IoU >= 0.5 with the target (the rule
  before session 15): the SSD boxes the target loosely (twice as wide, shifted, its
  left half, its head, or carried by the flow past a corner as it disappears: IoU
  0.07-0.49 with its visible box in make demo's and follow_same_colour_ssd's bags,
  nobody else in the image), and that made the target's own box a wrong-target
  frame. Without a box to compare (no truth for that frame, or a choice without a
  box), the choice is correct when its map position is within
  ``POSITION_MATCH_M`` (0.5 m) of the target's true position, else wrong
  (``ELSEWHERE``). A choice that can be judged neither way is *unjudged* (counted
  apart, never as correct). Wrong-target and unmatched frames are both "not the
  target" for losses, false recoveries and following a wrong person (below); they
  are counted apart (``wrong_target_frames``, ``unmatched_choice_frames``).
  ``identity_switches`` counts the changes of the chosen true person between
  consecutive frames that chose one (unmatched frames neither switch nor break the
  chain).
- **A loss** starts when the controller leaves TRACKING for a recovery state (LOP,
  LPP, SEARCHING) or STOPPED, and lasts until the robot is TRACKING with a correct
  choice: re-entering TRACKING onto someone else is a ``false_recovery`` and the loss
  goes on. A loss never recovered is censored at the episode's horizon (its
  ``censored_time_s``), so that the time statistics keep it.
- **Following a wrong person**: a run of frames whose choice is not the target
  (another person or a false detection), ended by a correct choice or by
  ``WRONG_RUN_GAP_S`` without any such choice.
- **Reaching the destination** (the paper's success): the robot in the scenario's
  success region, the target within its radius + ``DESTINATION_TARGET_MARGIN_M``,
  the controller TRACKING and the latest choice correct.
- **success** = reached the destination, no collision, and never following a wrong
  person for ``WRONG_FOLLOW_LIMIT_S`` (0.5 s) or more. **strict_success** (FollowBench
  2.0's rule) = success and the target never out of the camera's view (no truth box
  of it) for more than ``STRICT_OUT_OF_VIEW_LIMIT_S`` (10 s) at a stretch.
- **Goals**: per loss, every goal the controller sent in LPP (the LPP, the secondary
  goal, a hypothesis, or an updated goal) is scored by the distance from the goal to
  the target's true position when the robot got there (within
  ``GOAL_REACHED_RADIUS_M``) or, if it never did, when the goal was given up; a hit
  is within ``GOAL_HIT_RADIUS_M`` (2 m).
- **Localization error** (when the stack ran a localizer and reported its estimates):
  the distance between its map -> base_link and the robot's true position at the same
  ticks, median, 95th percentile and worst.
"""
import math
import statistics
from dataclasses import dataclass
from typing import Optional

from person_follower.evaluation.metrics import (LOSS_STATE_NAMES, distance_travelled_until, path_length,
                                                sample_at, time_key)
from person_follower.geometry import box_area_px, intersection_px, iou

IOU_MATCH = 0.5                       # -, a detection found a true box at this IoU or more (recall, features)
MATCH_MIN_OVERLAP = 0.1               # -, a choice's box is the person it overlaps most, at this overlap or more
POSITION_MATCH_M = 0.5                # m, without a box: a choice this close to the true target is it
WRONG_FOLLOW_LIMIT_S = 0.5            # s, following a wrong person this long fails the episode
WRONG_RUN_GAP_S = 0.5                 # s, this long without a wrong choice ends a wrong-following run
STRICT_OUT_OF_VIEW_LIMIT_S = 10.0     # s, strict success: the target never out of view longer than this
DESTINATION_TARGET_MARGIN_M = 0.5     # m, the target must be within the success radius + this
GOAL_REACHED_RADIUS_M = 0.5           # m, the robot "got to" a goal this close to it
GOAL_HIT_RADIUS_M = 2.0               # m, a goal this close to the true target when reached is a hit
MAX_FRAME_DURATION_S = 0.5            # s, a frame counts for the time to the next one, at most this
NOBODY = '(nobody)'                   # identity of a choice matching no true person's box
ELSEWHERE = '(elsewhere)'             # identity of a position-judged wrong choice


@dataclass(frozen=True)
class Verdict:
    """The judge's view of one frame's choice."""
    time_s: float
    identified: bool                 # the identifier reported someone
    correct: Optional[bool]          # that someone is the true target; None: nobody reported, or unjudged
    identity: Optional[str] = None   # who it is (a person id, NOBODY or ELSEWHERE); None when unknown
    by: str = ''                     # 'box', 'position' or '' (not judged)


def judge_choice(choice, truth_boxes, target_xy):
    """The verdict on one choice, from the frame's labelled boxes (None: unknown) and the target's position."""
    if not choice.identified:
        return Verdict(choice.time_s, False, None)
    if choice.box is not None and truth_boxes is not None:
        best = best_match(choice.box, truth_boxes)
        if best is None:
            return Verdict(choice.time_s, True, False, NOBODY, 'box')
        return Verdict(choice.time_s, True, best.is_target, best.person_id, 'box')
    if choice.position_xy is not None and target_xy is not None:
        correct = math.dist(choice.position_xy, target_xy) <= POSITION_MATCH_M
        return Verdict(choice.time_s, True, correct, 'target' if correct else ELSEWHERE, 'position')
    return Verdict(choice.time_s, True, None)


def overlap(box, person_box):
    """The larger of the IoU and the fraction of ``box`` inside ``person_box`` (a box on part of a person)."""
    return max(iou(box, person_box), intersection_px(box, person_box) / box_area_px(box))


def best_match(box, truth_boxes):
    """The labelled box that ``box`` overlaps most (``overlap`` >= MATCH_MIN_OVERLAP, ties by IoU), None if
    none does; the one of the highest IoU when that is at least IOU_MATCH. Among equal overlaps a non-target
    wins: a box the judge cannot tell apart never counts for the method.

    Why IoU first: the target standing in front of a twin it half hides (identity_twins_crossing seed 15 ep 13,
    6.68 s): the target's visible box (259, 199, 335, 479) lies inside the twin's (256, 157, 465, 479), and the
    box chosen on the target (260, 199, 339, 479, IoU 0.94 with it, 0.33 with the twin) is wholly inside the
    twin's box: by ``overlap`` alone 1.0 for the twin against 0.95: a wrong-target frame and a false
    recovery of a choice that was the target's."""
    scores = [(overlap(box, truth.box), iou(box, truth.box), not truth.is_target, index)
              for index, truth in enumerate(truth_boxes)]
    by_iou = max(((s[1], s[2], s[3]) for s in scores), default=None)
    if by_iou is not None and by_iou[0] >= IOU_MATCH:
        return truth_boxes[by_iou[2]]
    best = max(scores, default=None)
    if best is None or best[0] < MATCH_MIN_OVERLAP:
        return None
    return truth_boxes[best[3]]


def unmatched(verdict):
    """The choice overlapped no true person (a false detection was followed)."""
    return verdict.identified and verdict.correct is False and verdict.identity == NOBODY


def verdicts(record):
    """One verdict per recorded choice, in time order."""
    result = []
    for choice in sorted(record.choices, key=lambda c: c.time_s):
        sample = sample_at(record.samples, choice.time_s)
        target_xy = sample.target_xy if sample is not None else None
        result.append(judge_choice(choice, record.truth_at(choice.time_s), target_xy))
    return result


def in_destination(record, robot_xy, target_xy):
    """Where the paper's success condition holds: the robot, and the target, inside the destination."""
    if record.success_center is None or target_xy is None:
        return False
    return (math.dist(robot_xy, record.success_center) <= record.success_radius_m
            and math.dist(target_xy, record.success_center) <= record.success_radius_m + DESTINATION_TARGET_MARGIN_M)


def at_destination(record, robot_xy, target_xy, state, latest):
    """The paper's success condition at one instant (``latest``: the latest verdict with a choice)."""
    return (in_destination(record, robot_xy, target_xy)
            and state == 'TRACKING' and latest is not None and latest.correct is True)


def _events(record, judged):
    """Verdicts, transitions and samples merged in time order (in that order at equal times)."""
    events = [(v.time_s, 0, v) for v in judged]
    events += [(c.time_s, 1, c) for c in record.transitions]
    events += [(s.time_s, 2, s) for s in record.samples]
    events.sort(key=lambda e: (e[0], e[1]))
    return events


def success_time(record, judged=None):
    """First time the robot reached the destination following the true target; None if never."""
    if not any(in_destination(record, s.robot_xy, s.target_xy) for s in record.samples):
        # Never there, so never a success, whatever the choices: an episode_recorder or a rostest asks
        # this several times a second while the run goes on, and judging every choice so far each time
        # made that cost grow with the run (about a tenth of make demo's CPU).
        return None
    judged = verdicts(record) if judged is None else judged
    state, latest = 'INIT', None
    for time_s, kind, event in _events(record, judged):
        if kind == 0:
            if event.identified:
                latest = event
        elif kind == 1:
            state = event.current
        elif at_destination(record, event.robot_xy, event.target_xy, state, latest):
            return time_s
    return None


def _losses(record, judged, end_s):
    """The losses up to end_s, each recovered only onto the true target (see the module docstring)."""
    losses = []
    loss = None
    state, latest = 'INIT', None

    def recover(time_s):
        loss['recovered_at_s'] = time_s
    for time_s, kind, event in _events(record, judged):
        if time_s > end_s:
            break
        if kind == 0:
            if event.identified:
                latest = event
            if loss is not None and 'recovered_at_s' not in loss and state == 'TRACKING' and event.correct:
                recover(time_s)
        elif kind == 1:
            state = event.current
            if loss is None or 'recovered_at_s' in loss:
                if event.previous == 'TRACKING' and event.current in LOSS_STATE_NAMES:
                    loss = {'lost_at_s': time_s, 'states': [event.current], 'reasons': [event.reason],
                            'false_recoveries': 0, 'false_recovery_onto': []}
                    losses.append(loss)
                continue
            if event.current == 'TRACKING':
                fresh = latest is not None and latest.time_s >= loss['lost_at_s']
                if fresh and latest.correct:
                    recover(time_s)
                elif fresh and latest.correct is False:
                    loss['false_recoveries'] += 1
                    loss['false_recovery_onto'].append(latest.identity)
            loss['states'].append(event.current)
            loss['reasons'].append(event.reason)
    return losses


def _score_goals(record, loss, loss_end_s):
    """The LPP-state goals of one loss, each scored against the target's true position."""
    goals = [g for g in record.goals if g.state == 'LPP' and loss['lost_at_s'] <= g.time_s <= loss_end_s]
    left_lpp = [c.time_s for c in record.transitions if c.previous == 'LPP']
    scored = []
    for index, goal in enumerate(goals):
        ends = [loss_end_s] + [t for t in left_lpp if t >= goal.time_s]
        if index + 1 < len(goals):
            ends.append(goals[index + 1].time_s)
        given_up_s = min(ends)
        reached_s = next((s.time_s for s in record.samples if goal.time_s <= s.time_s <= given_up_s
                          and math.dist(s.robot_xy, goal.xy) <= GOAL_REACHED_RADIUS_M), None)
        at_s = reached_s if reached_s is not None else given_up_s
        sample = sample_at(record.samples, at_s)
        target_xy = sample.target_xy if sample is not None else None
        distance = math.dist(goal.xy, target_xy) if target_xy is not None else None
        reason = goal.reason
        kind = ('secondary' if 'secondary goal' in reason else 'hypothesis' if 'hypothesis' in reason else 'lpp')
        scored.append({'sent_at_s': goal.time_s, 'xy': list(goal.xy), 'kind': kind,
                       'reached': reached_s is not None, 'scored_at_s': at_s,
                       'target_xy': list(target_xy) if target_xy is not None else None,
                       'distance_m': distance,
                       'hit': distance is not None and distance <= GOAL_HIT_RADIUS_M})
    return scored


def _frame_durations(times):
    """Each frame's share of time: until the next frame, at most MAX_FRAME_DURATION_S."""
    if not times:
        return []
    gaps = [b - a for a, b in zip(times, times[1:])]
    typical = statistics.median(gaps) if gaps else 0.0
    return [min(g, MAX_FRAME_DURATION_S) for g in gaps] + [min(typical, MAX_FRAME_DURATION_S)]


def _wrong_runs(judged):
    """Durations (s) of the runs of following a wrong person."""
    times = [v.time_s for v in judged]
    period = statistics.median([b - a for a, b in zip(times, times[1:])]) if len(times) > 1 else 0.0
    runs, start, last = [], None, None
    for v in judged:
        if v.identified and v.correct is False:
            if start is None or v.time_s - last > WRONG_RUN_GAP_S:
                if start is not None:
                    runs.append(last - start + period)
                start = v.time_s
            last = v.time_s
        elif v.identified and v.correct and start is not None:
            runs.append(last - start + period)
            start = None
    if start is not None:
        runs.append(last - start + period)
    return runs


def _longest_out_of_view(record, end_s):
    """Longest stretch (s) of camera frames without the target's truth box, up to end_s."""
    frames = sorted((key / 1e6, any(b.is_target for b in boxes)) for key, boxes in record.truth_frames.items()
                    if key / 1e6 <= end_s)
    longest, since = 0.0, None
    for time_s, visible in frames:
        if visible:
            if since is not None:
                longest = max(longest, time_s - since)
            since = None
        elif since is None:
            since = time_s
    if since is not None:
        longest = max(longest, end_s - since)
    return longest


def _top_speed(samples, window_s=0.5):
    """The robot's highest speed (m/s) over any ``window_s`` of the samples."""
    best, j = 0.0, 0
    for i, sample in enumerate(samples):
        while samples[j].time_s < sample.time_s - window_s:
            j += 1
        dt = sample.time_s - samples[j].time_s
        if dt >= 0.5 * window_s:
            best = max(best, math.dist(sample.robot_xy, samples[j].robot_xy) / dt)
    return best


def _identity_switches(judged):
    """Changes of the chosen true person between consecutive frames that chose one."""
    identities = [v.identity for v in judged if v.identified and v.identity is not None and v.identity != NOBODY]
    return sum(1 for a, b in zip(identities, identities[1:]) if a != b)


def localization_error(record):
    """The localizer's map -> base_link against the true robot position at the same instants:
    {'p50_m', 'p95_m', 'max_m', 'samples'}, or None when no estimate was reported."""
    truth = {time_key(s.time_s): s.robot_xy for s in record.samples}
    errors = sorted(math.dist((x, y), truth[time_key(t)]) for t, x, y in record.pose_estimates
                    if time_key(t) in truth)
    if not errors:
        return None

    def quantile(q):      # nearest rank
        return errors[min(len(errors) - 1, max(0, int(math.ceil(q * len(errors))) - 1))]
    return {'p50_m': quantile(0.5), 'p95_m': quantile(0.95), 'max_m': errors[-1], 'samples': len(errors)}


def judge_episode(record):
    """All the measures of one episode, as a JSON-ready dict (see the module docstring)."""
    judged = verdicts(record)
    arrived_s = success_time(record, judged)
    last_s = record.samples[-1].time_s if record.samples else 0.0
    end_s = arrived_s if arrived_s is not None else last_s
    horizon_s = max(record.horizon_s if record.horizon_s is not None else last_s, end_s)
    start_s = record.samples[0].time_s if record.samples else 0.0
    samples = [s for s in record.samples if s.time_s <= end_s]
    judged_until_end = [v for v in judged if v.time_s <= end_s]
    travel_time_s = end_s - start_s
    robot_distance_m = path_length([s.robot_xy for s in samples])

    durations = _frame_durations([v.time_s for v in judged_until_end])
    correct = [v for v in judged_until_end if v.correct is True]
    not_target = [v for v in judged_until_end if v.correct is False]
    wrong = [v for v in not_target if not unmatched(v)]
    false_detections = [v for v in not_target if unmatched(v)]
    unjudged = [v for v in judged_until_end if v.identified and v.correct is None]
    wrong_time_s = sum(d for v, d in zip(judged_until_end, durations) if v.correct is False and not unmatched(v))
    unmatched_time_s = sum(d for v, d in zip(judged_until_end, durations) if unmatched(v))
    runs = _wrong_runs(judged_until_end)
    longest_wrong_s = max(runs, default=0.0)
    out_of_view_s = _longest_out_of_view(record, end_s)

    losses = _losses(record, judged, end_s)
    for loss in losses:
        recovered_at = loss.get('recovered_at_s')
        loss['recovered'] = recovered_at is not None
        loss['tdr_lost_m'] = distance_travelled_until(record.samples, loss['lost_at_s'])
        if recovered_at is not None:
            loss['recovery_time_s'] = recovered_at - loss['lost_at_s']
            loss['censored_time_s'] = loss['recovery_time_s']
            loss['tdr_recovered_m'] = distance_travelled_until(record.samples, recovered_at)
            loss['recovery_distance_m'] = loss['tdr_recovered_m'] - loss['tdr_lost_m']
            loss['recovery_velocity_mps'] = (loss['recovery_distance_m'] / loss['recovery_time_s']
                                             if loss['recovery_time_s'] > 0 else 0.0)
        else:
            loss.update(recovered_at_s=None, recovery_time_s=None, tdr_recovered_m=None,
                        recovery_distance_m=None, recovery_velocity_mps=None,
                        censored_time_s=horizon_s - loss['lost_at_s'])
        loss['goals'] = _score_goals(record, loss, recovered_at if recovered_at is not None else end_s)

    reached = arrived_s is not None
    collisions = int(record.collisions)
    success = reached and collisions == 0 and longest_wrong_s < WRONG_FOLLOW_LIMIT_S
    frames = len(judged_until_end)
    goals = [g for loss in losses for g in loss['goals']]
    return {
        'scenario': record.scenario,
        'strategy': record.strategy,
        'model': record.model,
        'seed': record.seed,
        'patience': record.patience,
        'success': bool(success),
        'reached_destination': bool(reached),   # the paper's criterion alone
        'strict_success': bool(success and out_of_view_s <= STRICT_OUT_OF_VIEW_LIMIT_S),
        'collisions': collisions,
        'collisions_moving': record.collisions_moving,
        'collisions_standing': record.collisions_standing,
        'min_person_clearance_moving_m': record.min_person_clearance_moving_m,
        'target_distance_m': path_length([s.target_xy for s in samples if s.target_xy is not None]),
        'robot_distance_m': robot_distance_m,
        'travel_time_s': travel_time_s,
        'average_velocity_mps': robot_distance_m / travel_time_s if travel_time_s > 0 else 0.0,
        'top_speed_mps': _top_speed(samples),
        'frames': frames,
        'tracked_frames': len(correct),
        'wrong_target_frames': len(wrong),             # the choice was another true person
        'unmatched_choice_frames': len(false_detections),   # the choice overlapped nobody (a false detection)
        'unjudged_frames': len(unjudged),
        'tracking_rate': len(correct) / frames if frames else 0.0,
        'fps': frames / travel_time_s if travel_time_s > 0 else 0.0,
        'identity_switches': _identity_switches(judged_until_end),
        'wrong_target_time_fraction': wrong_time_s / travel_time_s if travel_time_s > 0 else 0.0,
        'unmatched_choice_time_fraction': unmatched_time_s / travel_time_s if travel_time_s > 0 else 0.0,
        'longest_wrong_follow_s': longest_wrong_s,
        'longest_out_of_view_s': out_of_view_s,
        'false_recoveries': int(sum(loss['false_recoveries'] for loss in losses)),
        'goals': len(goals),
        'goal_hits_2m': sum(1 for g in goals if g['hit']),
        'recoveries': losses,
        'transitions': [{'time_s': c.time_s, 'from': c.previous, 'to': c.current, 'reason': c.reason}
                        for c in record.transitions if c.time_s <= end_s],
        'localization_error': localization_error(record),
        'end_s': end_s,
        'horizon_s': horizon_s,
        'wall_time_s': record.wall_time_s,
    }
