"""Statistics of many episodes that keep the failures in: Kaplan-Meier and the bootstrap.

A loss of the target that is never recovered is *censored*: we know only that its
recovery time exceeds ``censored_time_s`` (the time from the loss to the episode's
end). The Kaplan-Meier (product-limit) estimate of the survival function
S(t) = P(recovery time > t) uses every loss, recovered or not, so the median and the
90th percentile of the recovery time are not the times of the easy losses alone. A
quantile that the curve never reaches (too many losses never recovered) is reported
as None: "more than the longest time observed".

Intervals are percentile bootstraps over episodes (an episode's losses stay
together), with a fixed seed. The ratio of two methods' median recovery times is
bootstrapped over paired episodes: with common random numbers, episode i of every
method is the same perturbed episode.
"""
import math

import numpy as np

BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 20210301


def kaplan_meier(durations, observed):
    """The product-limit estimate: [(t, S(t))] at each time an event happened (S falls there).

    ``durations``: recovery time or censoring time per loss; ``observed``: True where recovered.
    At a time with both, the events come first (a loss censored at t was still at risk at t).
    """
    durations = np.asarray(durations, dtype=float)
    observed = np.asarray(observed, dtype=bool)
    if durations.size == 0:
        return []
    steps, survival = [], 1.0
    for t in np.unique(durations[observed]):
        at_risk = int(np.sum(durations >= t))
        events = int(np.sum((durations == t) & observed))
        survival *= 1.0 - events / at_risk
        steps.append((float(t), survival))
    return steps


def km_quantile(durations, observed, q):
    """The smallest t with S(t) <= 1 - q (the q-quantile of the recovery time); None if never reached."""
    for t, survival in kaplan_meier(durations, observed):
        if survival <= 1.0 - q + 1e-12:
            return t
    return None


def _fast_quantile(durations, observed, q):
    """km_quantile for numpy arrays in one pass: sorted by time (events before censoring at
    ties), the product-limit estimate element by element equals the grouped one."""
    order = np.lexsort((~observed, durations))
    d, o = durations[order], observed[order]
    n = d.size
    survival = np.cumprod(np.where(o, 1.0 - 1.0 / (n - np.arange(n)), 1.0))
    hit = np.flatnonzero(o & (survival <= 1.0 - q + 1e-12))
    return float(d[hit[0]]) if hit.size else None


class _Resampler:
    """Episodes' losses as flat arrays, for many bootstrap resamples of episodes."""

    def __init__(self, episodes):
        self.durations = np.array([d for losses in episodes for d, _ in losses], dtype=float)
        self.observed = np.array([r for losses in episodes for _, r in losses], dtype=bool)
        counts = np.array([len(losses) for losses in episodes], dtype=int)
        starts = np.r_[0, np.cumsum(counts)[:-1]]
        self.ranges = [np.arange(start, start + count) for start, count in zip(starts, counts)]

    def quantile(self, index, q):
        flat = np.concatenate([self.ranges[i] for i in index])
        if flat.size == 0:
            return None
        return _fast_quantile(self.durations[flat], self.observed[flat], q)


def _losses_of(episodes):
    durations, observed = [], []
    for losses in episodes:
        for duration, recovered in losses:
            durations.append(duration)
            observed.append(recovered)
    return durations, observed


def episode_losses(metrics):
    """[(censored_time_s, recovered)] of one episode's metrics."""
    return [(loss['censored_time_s'], bool(loss['recovered'])) for loss in metrics['recoveries']]


def pooled_quantile(episodes, q):
    """The KM q-quantile of the losses of several episodes ([[(duration, recovered)], ...])."""
    durations, observed = _losses_of(episodes)
    if not durations:
        return None
    return km_quantile(durations, observed, q)


def _interval(values, level=0.95):
    """Percentile interval of bootstrap values where None means +infinity; None bounds are infinite."""
    finite = np.array([math.inf if v is None else v for v in values], dtype=float)
    finite.sort()
    lo_q, hi_q = (1.0 - level) / 2.0, 1.0 - (1.0 - level) / 2.0
    lo, hi = np.quantile(finite, lo_q, method='lower'), np.quantile(finite, hi_q, method='higher')
    return [None if not math.isfinite(lo) else float(lo), None if not math.isfinite(hi) else float(hi)]


def bootstrap_quantile_ci(episodes, q, resamples=BOOTSTRAP_RESAMPLES, seed=BOOTSTRAP_SEED):
    """95 % interval of the KM q-quantile, resampling episodes; None when there are no losses."""
    if not any(episodes):
        return None
    rng = np.random.default_rng(seed)
    n = len(episodes)
    data = _Resampler(episodes)
    values = [data.quantile(rng.integers(0, n, n), q) for _ in range(resamples)]
    return _interval(values)


def ratio(numerator, denominator):
    """numerator / denominator with None for +infinity (a quantile never reached)."""
    if numerator is None and denominator is None:
        return None
    if denominator is None:
        return 0.0
    if numerator is None:
        return math.inf
    if denominator == 0:
        return math.inf if numerator > 0 else None
    return numerator / denominator


def paired_ratio(numerator_episodes, denominator_episodes, q=0.5, resamples=BOOTSTRAP_RESAMPLES,
                 seed=BOOTSTRAP_SEED):
    """The ratio of two methods' KM q-quantiles and its 95 % paired-bootstrap interval.

    Both lists hold the same episodes (same index, same perturbation) of two methods.
    Returns (ratio, [low, high]); inf / None where a quantile is never reached.
    """
    if len(numerator_episodes) != len(denominator_episodes):
        raise ValueError('paired_ratio needs the same episodes for both methods')
    estimate = ratio(pooled_quantile(numerator_episodes, q), pooled_quantile(denominator_episodes, q))
    rng = np.random.default_rng(seed)
    n = len(numerator_episodes)
    if n == 0:
        return estimate, None
    top, bottom = _Resampler(numerator_episodes), _Resampler(denominator_episodes)
    values = []
    for _ in range(resamples):
        index = rng.integers(0, n, n)
        r = ratio(top.quantile(index, q), bottom.quantile(index, q))
        if r is not None:                      # both never reached: no ratio in this resample
            values.append(None if math.isinf(r) else r)
    if len(values) < 0.5 * resamples:
        return estimate, None
    return estimate, _interval(values)


def wilson_interval(successes, trials, z=1.96):
    """95 % Wilson score interval of a success rate."""
    if trials == 0:
        return (0.0, 0.0)
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / (1 + z * z / trials)
    return (max(0.0, centre - half), min(1.0, centre + half))
