"""Campaign statistics over seeds: means with 95 % intervals, and the gap closure G.

A seed fixes every random draw of a mission (the UGV's LiDAR noise has its own
stream shared by all strategies), so the seeds of one environment pair the
strategies' runs: T*_f, T_f and T̂_f of seed k are common-random-number
samples. The mean time gets Student's t interval; G = (T̂ − T_f)/(T̂ − T*) of
the means, a ratio, gets a paired percentile bootstrap over the seeds
(``scipy.stats.bootstrap``), drawn from a fixed generator so that a summary is
the same file each time.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Sequence

import numpy as np
from scipy import stats

LEVEL = 0.95  # confidence level of every interval
RESAMPLES = 2000  # bootstrap resamples for G
BOOTSTRAP_SEED = 20240514  # fixed: the same rows give the same interval
EPS = 1e-9  # s; T̂ − T* at or below this leaves G undefined
# Eq. 2's upper half judged seed by seed (issue #16): the upper end of the 95 % interval of
# T_f − T̂_f within MEAN_SLACK of T̂_f, and no seed more than SEED_SLACK behind
MEAN_SLACK = 0.03
SEED_SLACK = 0.10


@dataclasses.dataclass(frozen=True)
class Interval:
    """An estimate with its 95 % interval (low = high = value with one sample)."""

    value: float
    low: float
    high: float
    n: int  # samples behind it

    @property
    def half_width(self) -> float:
        return 0.5 * (self.high - self.low)

    def plus_minus(self, digits: int = 1) -> str:
        """``value ± half width``, or the value alone from one sample."""
        if self.n < 2 or not math.isfinite(self.half_width):
            return f"{self.value:.{digits}f}"
        return f"{self.value:.{digits}f} ± {self.half_width:.{digits}f}"

    def bracket(self, digits: int = 2) -> str:
        """``value [low, high]``, or the value alone from one sample."""
        if self.n < 2 or not (math.isfinite(self.low) and math.isfinite(self.high)):
            return f"{self.value:.{digits}f}"
        return f"{self.value:.{digits}f} [{self.low:.{digits}f}, {self.high:.{digits}f}]"


def mean_interval(values: Sequence[float], level: float = LEVEL) -> Interval:
    """Mean of ``values`` (n,) with Student's t interval at ``level``."""
    x = np.asarray(values, dtype=float)
    if len(x) == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    mean = float(x.mean())
    if len(x) < 2:
        return Interval(mean, mean, mean, 1)
    half = float(stats.t.ppf(0.5 + level / 2, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))
    return Interval(mean, mean - half, mean + half, len(x))


def within_by_seed(
    t_f: Sequence[float],
    t_hat: Sequence[float],
    mean_slack: float = MEAN_SLACK,
    seed_slack: float = SEED_SLACK,
) -> bool:
    """T_f ≤ T̂_f seed by seed, over the seeds (k,) s both reached, paired.

    True when the upper end of the 95 % t interval of T_f − T̂_f is at most
    ``mean_slack`` × mean T̂_f (with one seed, the difference itself) and no seed's
    T_f exceeds its T̂_f by more than ``seed_slack`` of it; True with no seeds.
    """
    f, h = np.asarray(t_f, dtype=float), np.asarray(t_hat, dtype=float)
    if len(f) == 0:
        return True
    behind = mean_interval(f - h).high <= mean_slack * h.mean()
    return bool(behind and np.all(f <= (1.0 + seed_slack) * h))


def gap_closure(t_star: float, t_f: float, t_hat: float) -> float:
    """G = (T̂ − T_f)/(T̂ − T*): 1 when Proposed matches Ideal, 0 when it matches UGV Alone."""
    if not (math.isfinite(t_f) and math.isfinite(t_hat)) or t_hat - t_star <= EPS:
        return math.nan
    return (t_hat - t_f) / (t_hat - t_star)


def gap_closure_interval(
    t_star: Sequence[float], t_f: Sequence[float], t_hat: Sequence[float], level: float = LEVEL
) -> Interval:
    """G of the seed means with a paired bootstrap interval; arrays (k,) s, one per seed."""
    a, b, c = (np.asarray(v, dtype=float) for v in (t_star, t_f, t_hat))
    value = gap_closure(a.mean(), b.mean(), c.mean())
    if len(a) < 2 or not math.isfinite(value):
        return Interval(value, value, value, len(a))

    def of_means(s, f, h, axis=-1):
        den = h.mean(axis=axis) - s.mean(axis=axis)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(den > EPS, (h.mean(axis=axis) - f.mean(axis=axis)) / den, np.nan)

    with warnings.catch_warnings():  # identical seeds: a degenerate, zero-width interval
        warnings.simplefilter("ignore")
        result = stats.bootstrap(
            (a, b, c),
            of_means,
            paired=True,
            vectorized=True,
            n_resamples=RESAMPLES,
            confidence_level=level,
            method="percentile",
            rng=np.random.default_rng(BOOTSTRAP_SEED),
        )
    low, high = float(result.confidence_interval.low), float(result.confidence_interval.high)
    if not (math.isfinite(low) and math.isfinite(high)):
        low = high = value
    return Interval(value, min(low, value), max(high, value), len(a))
