"""Many-episode experiments: randomised episodes, deterministic from a seed, and their summary.

Each episode of a scenario is perturbed the same way for every strategy and model
compared (common random numbers: the perturbation depends only on the seed, the
scenario and the episode index), so that differences come from the methods. The
perturbations: the target's speed (natural walkers: one speed drawn from 1.0-1.3 m/s;
waiting walkers: the written speeds scaled by 0.85-1.15), the LiDAR and depth noise,
detector misses, jitter and false positives, and sometimes an extra standing
non-target near the target's path. The scenario's own pauses are kept as written. The
episode's seed also seeds the detector noise and the random search.
"""
import hashlib
import time
from dataclasses import dataclass, replace
from typing import Optional

import numpy as np

from follower_nav.map_io import load_map
from person_follower.evaluation.closed_loop import PipelineOptions, run_episode
from person_follower.evaluation.judge import WRONG_FOLLOW_LIMIT_S
from person_follower.evaluation.statistics import (bootstrap_quantile_ci, episode_losses, paired_ratio,
                                                   pooled_quantile, wilson_interval)
from person_follower.simulation.people import NATURAL_SPEED_RANGE_MPS, PATIENCE_MODES, with_patience
from person_follower.simulation.scenario import PersonSpec, load_scenario
from person_follower.simulation.world import LidarModel, SimulationConfig

DISTRACTOR_COLOURS = ((200, 40, 40), (40, 90, 200), (40, 160, 60), (220, 170, 30))


@dataclass(frozen=True)
class EpisodeSpec:
    scenario_path: str
    strategy: str
    model: str
    episode: int
    seed: int
    randomise: bool = True
    patience: str = 'natural'
    profile: str = 'auto'            # robot profile; auto: 'natural' for natural walkers, else 'default'
    localizer: str = 'exact'         # closed_loop.LOCALIZERS: exact map -> odom, or the particle filter
    odom_noise: float = 0.0          # odometry noise, fraction of the motion (translation and rotation)
    detector: str = 'ground_truth'   # closed_loop.DETECTORS
    detector_rate_hz: float = 0.0    # detections per second, each ready 1 / rate later (0: every frame, at once)
    config_dir: Optional[str] = None  # the config/*.yaml to run with (None: the package's config/)

    @property
    def key(self):
        method = '%s/%s' % (self.strategy, self.model)
        return method + '@pf' if self.localizer == 'pf' else method

    @property
    def robot_profile(self):
        if self.profile != 'auto':
            return self.profile
        return 'natural' if self.patience == 'natural' else 'default'


@dataclass(frozen=True)
class Perturbation:
    speed_scale: float
    natural_speed_mps: float
    scan_noise_std_m: float
    depth_noise_std_m: float
    miss_rate: float
    jitter_px: float
    false_positive_rate: float
    distractor_xy: tuple = None
    distractor_rgb: tuple = None


def episode_seed(seed, scenario_name, episode):
    """A 32-bit seed from (seed, scenario, episode) only: the same for every strategy and model."""
    digest = hashlib.sha256(('%d/%s/%d' % (seed, scenario_name, episode)).encode()).digest()
    return int.from_bytes(digest[:4], 'little')


def draw_perturbation(rng, scenario, occupancy_map):
    target = scenario.target
    distractor_xy = distractor_rgb = None
    if target is not None and rng.random() < 0.3:
        # A bystander standing 0.8-1.5 m to the side of a random point of the target's path.
        path = np.asarray(target.path)
        for _ in range(20):
            segment = rng.integers(0, max(len(path) - 1, 1))
            a, b = path[segment], path[min(segment + 1, len(path) - 1)]
            point = a + rng.uniform(0.2, 0.8) * (b - a)
            direction = (b - a) / (np.linalg.norm(b - a) or 1.0)
            side = np.array([-direction[1], direction[0]]) * rng.choice([-1, 1]) * rng.uniform(0.8, 1.5)
            candidate = point + side
            if occupancy_map.is_free(candidate[None, :])[0] and np.min(
                    np.linalg.norm(path - candidate, axis=1)) > 0.7:
                distractor_xy = (float(candidate[0]), float(candidate[1]))
                distractor_rgb = DISTRACTOR_COLOURS[rng.integers(len(DISTRACTOR_COLOURS))]
                break
    return Perturbation(
        speed_scale=float(rng.uniform(0.85, 1.15)),
        natural_speed_mps=float(rng.uniform(*NATURAL_SPEED_RANGE_MPS)),
        scan_noise_std_m=float(rng.uniform(0.005, 0.02)),
        depth_noise_std_m=float(rng.uniform(0.0, 0.01)),
        miss_rate=float(rng.uniform(0.0, 0.1)),
        jitter_px=float(rng.uniform(1.0, 4.0)),
        false_positive_rate=float(rng.uniform(0.0, 0.05)),
        distractor_xy=distractor_xy,
        distractor_rgb=distractor_rgb,
    )


def apply_perturbation(scenario, perturbation, patience):
    people = []
    for person in scenario.people:
        if person.is_target and patience == 'waits':
            speeds = person.segment_speeds_mps or (person.speed_mps,) * max(len(person.path) - 1, 1)
            person = replace(person, segment_speeds_mps=tuple(s * perturbation.speed_scale for s in speeds))
        people.append(with_patience(person, patience, perturbation.natural_speed_mps))
    if perturbation.distractor_xy is not None:
        people.append(PersonSpec('random_bystander', (perturbation.distractor_xy,),
                                 shirt_rgb=perturbation.distractor_rgb, trouser_rgb=(70, 70, 70)))
    return scenario.with_people(people)


def episode_scenario(scenario, patience, seed):
    """The scenario as walked in ``patience`` mode without other perturbation (natural: speed from the seed)."""
    rng = np.random.default_rng(seed)
    speed = float(rng.uniform(*NATURAL_SPEED_RANGE_MPS))
    return scenario.with_people([with_patience(p, patience, speed) for p in scenario.people])


def run_spec(spec, keep_record=False):
    """One episode: returns its metrics (and the EpisodeRecord when keep_record)."""
    if spec.patience not in PATIENCE_MODES:
        raise ValueError('patience must be one of %s, got %r' % (', '.join(PATIENCE_MODES), spec.patience))
    scenario = load_scenario(spec.scenario_path)
    seed = episode_seed(spec.seed, scenario.name, spec.episode)
    odom_noise = (spec.odom_noise, spec.odom_noise)
    config = SimulationConfig(odom_noise=odom_noise)
    options = PipelineOptions(strategy=spec.strategy, model=spec.model, seed=seed, profile=spec.robot_profile,
                              localizer=spec.localizer, detector=spec.detector,
                              detector_rate_hz=spec.detector_rate_hz, config_dir=spec.config_dir)
    if spec.randomise:
        rng = np.random.default_rng(seed)
        perturbation = draw_perturbation(rng, scenario, load_map(scenario.map_path))
        scenario = apply_perturbation(scenario, perturbation, spec.patience)
        config = SimulationConfig(lidar=LidarModel(noise_std_m=perturbation.scan_noise_std_m),
                                  depth_noise_std_m=perturbation.depth_noise_std_m, odom_noise=odom_noise)
        options = replace(options, detector_miss_rate=perturbation.miss_rate,
                          detector_jitter_px=perturbation.jitter_px,
                          detector_false_positive_rate=perturbation.false_positive_rate)
    else:
        scenario = episode_scenario(scenario, spec.patience, seed)
    cpu_start = time.process_time()
    record, metrics = run_episode(scenario, options, config=config, patience=spec.patience)
    metrics['cpu_time_s'] = time.process_time() - cpu_start
    metrics['episode'] = spec.episode
    metrics['episode_seed'] = seed
    metrics['profile'] = spec.robot_profile
    metrics['detector'] = spec.detector
    return (metrics, record) if keep_record else metrics


def _mean_std(values):
    values = [v for v in values if v is not None]
    if not values:
        return None, None
    return float(np.mean(values)), float(np.std(values))


def _sum_known(values):
    """Sum of the values known (None where an episode does not tell), None if none is."""
    known = [v for v in values if v is not None]
    return int(sum(known)) if known else None


def _min_known(values):
    known = [v for v in values if v is not None]
    return float(min(known)) if known else None


def worst_episode(metrics_list):
    """The cell's worst episode, the one to look at first: failures before successes, then the
    longest loss (a loss never recovered counts its censored time), then the lowest tracking
    rate. None for an empty cell. Its episode index and seed rerun it exactly."""
    if not metrics_list:
        return None

    def longest_loss(m):
        return max((loss['censored_time_s'] for loss in m['recoveries']), default=0.0)

    worst = min(metrics_list, key=lambda m: (m['success'], -longest_loss(m), m['tracking_rate'], m['episode']))
    reasons = []
    if not worst['reached_destination']:
        reasons.append('destination not reached')
    unrecovered = sum(1 for loss in worst['recoveries'] if not loss['recovered'])
    if unrecovered:
        reasons.append('%d loss(es) never recovered' % unrecovered)
    if worst['collisions']:
        reasons.append('%d collision(s)' % worst['collisions'])
    if worst.get('longest_wrong_follow_s', 0.0) >= WRONG_FOLLOW_LIMIT_S:
        reasons.append('followed a wrong person for %.1f s' % worst['longest_wrong_follow_s'])
    if worst['false_recoveries']:
        reasons.append('%d false recovery(ies)' % worst['false_recoveries'])
    if worst['success'] and not reasons:
        reasons.append('a success: the longest loss of the cell' if worst['recoveries']
                       else 'a success without a loss: the lowest tracking rate of the cell')
    return {'episode': worst['episode'], 'episode_seed': worst.get('episode_seed'), 'success': worst['success'],
            'longest_loss_s': longest_loss(worst), 'losses': len(worst['recoveries']),
            'unrecovered_losses': unrecovered, 'tracking_rate': worst['tracking_rate'], 'why': '; '.join(reasons)}


def summarise_cell(metrics_list, patience=''):
    """The summary of one strategy/model on one scenario (see docs/evaluation.md for each key)."""
    n = len(metrics_list)
    successes = sum(1 for m in metrics_list if m['success'])
    strict = sum(1 for m in metrics_list if m['strict_success'])
    losses = [loss for m in metrics_list for loss in m['recoveries']]
    recovered = [loss for loss in losses if loss['recovered']]
    episodes = [episode_losses(m) for m in metrics_list]
    time_mean, time_std = _mean_std([loss['recovery_time_s'] for loss in recovered])
    tracking_mean, tracking_std = _mean_std([m['tracking_rate'] for m in metrics_list])
    travel_mean, travel_std = _mean_std([m['travel_time_s'] for m in metrics_list if m['success']])
    distance_mean, distance_std = _mean_std([loss['recovery_distance_m'] for loss in recovered])
    goals = [g for loss in losses for g in loss['goals']]
    scored = [g for g in goals if g['distance_m'] is not None]
    localization = [m['localization_error'] for m in metrics_list if m.get('localization_error')]
    return {
        'episodes': n,
        'patience': patience,
        'detector': metrics_list[0].get('detector', 'ground_truth') if n else None,
        'success_rate': successes / n if n else 0.0,
        'success_ci95': list(wilson_interval(successes, n)),
        'strict_success_rate': strict / n if n else 0.0,
        'strict_success_ci95': list(wilson_interval(strict, n)),
        'reached_destination_rate': sum(1 for m in metrics_list if m['reached_destination']) / n if n else 0.0,
        'losses': len(losses),
        'censored_losses': len(losses) - len(recovered),
        'recovery_success_rate': len(recovered) / len(losses) if losses else None,
        'recovery_time_s_mean': time_mean,          # over recovered losses only (the old measure)
        'recovery_time_s_std': time_std,
        'recovery_time_s_median': pooled_quantile(episodes, 0.5),   # Kaplan-Meier, censored losses kept
        'recovery_time_s_ci95': bootstrap_quantile_ci(episodes, 0.5),
        'recovery_time_s_p90': pooled_quantile(episodes, 0.9),
        'recovery_time_s_p90_ci95': bootstrap_quantile_ci(episodes, 0.9),
        # Time spent lost per episode (every loss, a censored one to its censoring time): a method
        # that loses the target often for short spells has a low median but may lose more time.
        'time_lost_s_mean': float(np.mean([sum(d for d, _ in e) for e in episodes])) if n else 0.0,
        'recovery_time_s_worst_observed': max((loss['recovery_time_s'] for loss in recovered), default=None),
        'recovery_distance_m_mean': distance_mean,
        'recovery_distance_m_std': distance_std,
        'tracking_rate_mean': tracking_mean,
        'tracking_rate_std': tracking_std,
        'travel_time_s_mean': travel_mean,
        'travel_time_s_std': travel_std,
        'top_speed_mps_mean': float(np.mean([m.get('top_speed_mps', 0.0) for m in metrics_list])) if n else 0.0,
        'collisions': int(sum(m['collisions'] for m in metrics_list)),
        'collisions_moving': _sum_known(m.get('collisions_moving') for m in metrics_list),
        'collisions_standing': _sum_known(m.get('collisions_standing') for m in metrics_list),
        'min_person_clearance_moving_m': _min_known(m.get('min_person_clearance_moving_m') for m in metrics_list),
        'wrong_target_frames': int(sum(m['wrong_target_frames'] for m in metrics_list)),
        'unmatched_choice_frames': int(sum(m.get('unmatched_choice_frames', 0) for m in metrics_list)),
        'unmatched_choice_time_fraction': float(np.mean([m.get('unmatched_choice_time_fraction', 0.0)
                                                         for m in metrics_list])) if n else 0.0,
        'false_recoveries': int(sum(m['false_recoveries'] for m in metrics_list)),
        'identity_switches': int(sum(m['identity_switches'] for m in metrics_list)),
        'wrong_target_time_fraction': float(np.mean([m['wrong_target_time_fraction'] for m in metrics_list]))
        if n else 0.0,
        'goals': len(goals),
        'goal_hits_2m': sum(1 for g in goals if g['hit']),
        'goal_hit_rate_2m': sum(1 for g in goals if g['hit']) / len(goals) if goals else None,
        'goal_distance_m_median': float(np.median([g['distance_m'] for g in scored])) if scored else None,
        'worst_episode': worst_episode(metrics_list),
        'recovery_times_s': [loss['recovery_time_s'] for loss in recovered],
        'censored_times_s': [loss['censored_time_s'] for loss in losses if not loss['recovered']],
        # The localizer's error against the truth (None with exact localization): the mean and
        # the worst of the episodes' 95th percentiles, and the worst error of all.
        'localization_error_p95_m_mean': _mean_std([e['p95_m'] for e in localization])[0],
        'localization_error_p95_m_max': max((e['p95_m'] for e in localization), default=None),
        'localization_error_max_m': max((e['max_m'] for e in localization), default=None),
    }


def summarise(results, episodes, seed, patience=''):
    """results: {(strategy/model, scenario): [metrics, ...]} -> the summary.json structure."""
    summary = {'episodes': episodes, 'seed': seed, 'patience': patience, 'results': {}}
    for (key, scenario), metrics_list in sorted(results.items()):
        cell = summarise_cell(sorted(metrics_list, key=lambda m: m['episode']), patience)
        summary['results'].setdefault(key, {})[scenario] = cell
    return summary


def ratio_row(numerator, denominator):
    """One row of Table 2: both methods' KM medians, their losses and the paired ratio."""
    value, interval = paired_ratio(numerator, denominator)
    return {'ratio': value, 'ratio_ci95': interval, 'episodes': len(numerator),
            'numerator_median_s': pooled_quantile(numerator, 0.5),
            'denominator_median_s': pooled_quantile(denominator, 0.5),
            'numerator_losses': sum(len(e) for e in numerator),
            'denominator_losses': sum(len(e) for e in denominator)}


def recovery_time_ratios(results, numerator='lop_search/lr', denominator='paper/lr'):
    """Table 2's comparison: KM median recovery time of ``numerator`` over ``denominator``, per
    scenario and pooled over all scenarios both ran, with paired-bootstrap 95 % intervals
    (the paper: 15.6 s / 4.13 s = 3.7 for the LOP + random search against prediction)."""
    def by_episode(key, scenario):
        return {m['episode']: episode_losses(m) for m in results.get((key, scenario), [])}
    scenarios = sorted({s for k, s in results if k == numerator} & {s for k, s in results if k == denominator})
    table = {}
    pooled_num, pooled_den = [], []
    for scenario in scenarios:
        num, den = by_episode(numerator, scenario), by_episode(denominator, scenario)
        common = sorted(set(num) & set(den))
        a, b = [num[i] for i in common], [den[i] for i in common]
        pooled_num += a
        pooled_den += b
        value, interval = paired_ratio(a, b)
        table[scenario] = ratio_row(a, b)
    if scenarios:
        table['all'] = ratio_row(pooled_num, pooled_den)
    return {'numerator': numerator, 'denominator': denominator, 'paper_ratio': 15.6 / 4.13, 'scenarios': table}


def against_best_other(cells, method='belief/belief'):
    """Issue 12's goals for ``method`` against the best of the other methods, per scenario and over
    the suite. ``cells``: {strategy/model: {scenario: summarise_cell(...)}} (summary.json's results).

    Per scenario: ``method``'s success rate against the best other success rate, and its time lost
    per episode (every loss, a censored one to its censoring time) against the least of the others.
    Over the scenarios every method ran: the mean recovery time of each method (time lost over
    losses, censored losses kept, so failing a hard loss cannot make a method look faster) and
    ``method``'s ratio to the best other one (the goal: at most 0.8). None when there is nothing
    to compare."""
    others = sorted(k for k in cells if k != method)
    if method not in cells or not others:
        return None
    scenarios = sorted(set(cells[method]).intersection(*(set(cells[k]) for k in others)))
    if not scenarios:
        return None
    rows = {}
    for scenario in scenarios:
        mine = cells[method][scenario]
        best_success = max(others, key=lambda k: cells[k][scenario]['success_rate'])
        least_lost = min(others, key=lambda k: cells[k][scenario]['time_lost_s_mean'])
        rows[scenario] = {
            'success_rate': mine['success_rate'],
            'best_other_success': best_success,
            'best_other_success_rate': cells[best_success][scenario]['success_rate'],
            'at_least_as_often': mine['success_rate'] >= cells[best_success][scenario]['success_rate'],
            'time_lost_s_mean': mine['time_lost_s_mean'],
            'least_other_time_lost': least_lost,
            'least_other_time_lost_s_mean': cells[least_lost][scenario]['time_lost_s_mean'],
        }

    def mean_recovery_time(key):
        lost = sum(cells[key][s]['time_lost_s_mean'] * cells[key][s]['episodes'] for s in scenarios)
        losses = sum(cells[key][s]['losses'] for s in scenarios)
        return lost / losses if losses else None
    means = {key: mean_recovery_time(key) for key in [method] + others}
    known = [k for k in others if means[k] is not None]
    best = min(known, key=lambda k: means[k]) if known else None
    ratio = (means[method] / means[best] if best is not None and means[method] is not None and means[best] > 0
             else None)
    return {'method': method, 'scenarios': rows, 'mean_recovery_time_s': means, 'best_other': best,
            'mean_recovery_time_ratio': ratio,
            'recovers_at_least_as_often_everywhere': all(r['at_least_as_often'] for r in rows.values())}
