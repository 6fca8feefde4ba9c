"""Campaign statistics: Student's t intervals for times, a paired bootstrap for G."""

import math

import numpy as np
import pytest
from scipy import stats as scipy_stats

from sos_mj.experiments import bench, stats


def test_mean_interval_is_students_t():
    x = [40.0, 42.0, 41.0, 43.0]
    got = stats.mean_interval(x)
    low, high = scipy_stats.t.interval(0.95, 3, loc=np.mean(x), scale=scipy_stats.sem(x))
    assert got.value == pytest.approx(41.5)
    assert (got.low, got.high) == pytest.approx((low, high))
    assert got.plus_minus() == f"41.5 ± {0.5 * (high - low):.1f}"
    one = stats.mean_interval([7.0])
    assert (one.value, one.low, one.high, one.plus_minus()) == (7.0, 7.0, 7.0, "7.0")


def test_the_t_interval_covers_the_true_mean_about_95_percent_of_the_time():
    rng = np.random.default_rng(1)
    covered = 0
    for _ in range(2000):
        i = stats.mean_interval(rng.normal(30.0, 2.0, size=10))
        covered += i.low <= 30.0 <= i.high
    assert 0.93 <= covered / 2000 <= 0.97


def test_gap_closure_ends_and_undefined_cases():
    assert stats.gap_closure(20.0, 20.0, 40.0) == 1.0  # as good as Ideal
    assert stats.gap_closure(20.0, 40.0, 40.0) == 0.0  # no better than UGV Alone
    assert stats.gap_closure(20.0, 45.0, 40.0) == -0.25
    assert math.isnan(stats.gap_closure(20.0, 25.0, 20.0))  # nothing to close
    assert math.isnan(stats.gap_closure(20.0, 25.0, math.inf))  # UGV Alone failed


def test_gap_interval_brackets_the_true_gap_and_is_reproducible():
    rng = np.random.default_rng(2)
    k = 10
    t_star = 20.0 + rng.normal(0, 0.3, k)
    t_hat = 40.0 + rng.normal(0, 1.0, k)
    t_f = 25.0 + rng.normal(0, 1.0, k)  # true G = 0.75
    first = stats.gap_closure_interval(t_star, t_f, t_hat)
    again = stats.gap_closure_interval(t_star, t_f, t_hat)
    assert first == again
    assert first.low < 0.75 < first.high and first.low < first.value < first.high
    assert first.high - first.low < 0.2
    same = stats.gap_closure_interval([20.0] * 3, [30.0] * 3, [40.0] * 3)
    assert (same.value, same.low, same.high) == (0.5, 0.5, 0.5)


def _rows(times: dict[str, list[float]], env: str = "e1") -> list[dict]:
    return [
        {"scenario": env, "strategy": s, "seed": k, "outcome": "reached", "mission_time_s": t}
        for s, ts in times.items()
        for k, t in enumerate(ts)
    ]


def test_summary_with_seeds_shows_intervals_success_rates_and_gap_bracket():
    rows = _rows({"ideal": [20.0, 21.0, 20.5], "proposed": [25.0, 27.0, 26.0],
                  "ugv_alone": [40.0, 42.0, 41.0]})  # fmt: skip
    text = bench.summary_markdown(rows, ("proposed", "ugv_alone", "ideal"))
    half = 0.5 * np.diff(scipy_stats.t.interval(0.95, 2, scale=scipy_stats.sem([25, 27, 26])))[0]
    assert f"| e1 | 26.0 ± {half:.1f} |" in text
    assert "Success rate: proposed 3/3 (100 %), ugv_alone 3/3 (100 %), ideal 3/3 (100 %)." in text
    table = bench.cells(rows)
    g = bench.gap_interval(*[table[("e1", s)] for s in ("ideal", "proposed", "ugv_alone")])
    assert g.value == pytest.approx((41.0 - 26.0) / (41.0 - 20.5))
    assert f"| yes | {g.bracket()} |" in text and "[" in g.bracket()


def test_eq2_by_seed_allows_noise_within_3_percent_but_no_seed_10_percent_behind():
    alone = [40.0, 42.0, 41.0, 40.5]
    assert stats.within_by_seed(alone, alone)
    assert stats.within_by_seed([x * 1.02 for x in alone], alone)  # 2 % behind on every seed
    assert not stats.within_by_seed([x * 1.05 for x in alone], alone)  # 5 %: the mean fails
    assert not stats.within_by_seed([30.0, 30.0, 30.0, 45.0], alone)  # ahead, but one 11 % behind
    noisy = [39.0, 43.5, 40.0, 42.0]  # behind and ahead by turns: the interval straddles 3 %
    assert stats.mean_interval(np.subtract(noisy, alone)).high > 0.03 * np.mean(alone)
    assert not stats.within_by_seed(noisy, alone)
    assert stats.within_by_seed([], [])  # UGV Alone reached on no seed: nothing to be behind
    assert stats.within_by_seed([41.0], [40.0]) and not stats.within_by_seed([41.5], [40.0])


def test_eq2_by_seed_in_the_summary_counts_a_proposed_failure_and_pairs_by_seed():
    rows = _rows({"ideal": [20.0, 20.0, 20.0], "proposed": [25.0, 26.0, 25.5],
                  "ugv_alone": [40.0, 24.0, 41.0]})  # fmt: skip
    rows[7]["outcome"] = "hazard"  # UGV Alone in water on seed 1: its 24 s pairs with nothing
    table = bench.cells(rows)
    assert bench.seed_bound(table[("e1", "proposed")], table[("e1", "ugv_alone")]) == "yes"
    rows[4]["outcome"] = "hazard"  # Proposed in water on seed 1
    table = bench.cells(rows)
    assert bench.seed_bound(table[("e1", "proposed")], table[("e1", "ugv_alone")]) == "no"
    assert bench.seed_bound(table[("e1", "proposed")], None) == "n/a"
    text = bench.summary_markdown(rows, ("proposed", "ugv_alone", "ideal"))
    assert "Eq. 2 by seed holds in 0 environments, fails in 1, not applicable in 0." in text
