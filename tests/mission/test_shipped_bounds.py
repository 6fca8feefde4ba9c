"""The paper's liveness and safety claims on every shipped scenario, under every seed.

Eq. 2 (T*_f ≤ T_f ≤ T̂_f) seed by seed (:func:`sos_mj.experiments.bench.seed_bound`):
Proposed reaches the goal dry on every seed, the upper end of the 95 % interval of
T_f − T̂_f lies within 3 % of T̂_f and no seed is more than 10 % behind UGV Alone (a
failed UGV Alone counts as ∞). T*_f ≤ T_f within 3 % on the seed means, and T_f beats
UAV Explore. The slow tests run seeds 0–9 on the shipped scenarios and the suite (about
an hour on two workers), and eq. 2 by seed on the benchmark (Proposed and UGV Alone, about
an hour and a half more); the fast one two non-zero seeds on the three environments where
Proposed came closest to UGV Alone in the 10-seed campaign (of the short ones), each seed
judged alone.
"""

import math
import shutil
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context

import pytest

from sos_mj.experiments import bench
from sos_mj.sim import paths

SHIPPED = sorted(paths.SCENARIOS.glob("*.xml")) + sorted(paths.SCENARIOS.glob("suite/*.xml"))
BENCHMARK = sorted(paths.SCENARIOS.glob("benchmark/*.xml"))
STRATEGIES = ("proposed", "ugv_alone", "ideal", "uav_explore")
# T_f − T̂_f's upper 95 % end nearest 3 % of T̂_f in the 10-seed campaigns: env13 (1.5 % in
# an earlier round's, 0.0 % since, where it matches UGV Alone on every seed as six others
# do), env09 (1.0 %, then below), env12 (−0.2 %; 1.0 % with stop 47's default)
CLOSEST = ("env09_fork_long", "env12_random_s12", "env13_random_s13")


def campaign(path, tmp_path, seeds, strategies=STRATEGIES) -> dict:
    """(strategy) → :class:`bench.Cell` of ``path`` over seeds 0 … seeds−1, two workers."""
    suite = tmp_path / "suite"
    suite.mkdir()
    shutil.copy(path, suite)
    options = bench.CampaignOptions(strategies, seeds=seeds, workers=2, progress=False)
    report = bench.run_campaign(suite, tmp_path / "out", options)
    assert not report.errors
    return {strategy: cell for (_, strategy), cell in bench.cells(report.rows).items()}


def assert_eq2(cells: dict) -> None:
    proposed, alone = cells["proposed"], cells["ugv_alone"]
    assert proposed.reached, f"Proposed failed: {proposed.failures}"
    assert bench.seed_bound(proposed, alone) == "yes", (
        f"T_f {proposed.reached_times} against T̂_f {alone.reached_times}"
    )
    if "ideal" in cells:
        assert cells["ideal"].time <= proposed.time * 1.03
    if "uav_explore" in cells:
        assert proposed.time < cells["uav_explore"].time_if_reached


# measured and not yet fixed: scenario stem -> the mechanism, as the README gives it
KNOWN_FAILURES: dict[str, str] = {
    "b60_maze": (
        "README, The benchmark, b60_maze: eq. 2 fails on its interval alone (upper end of "
        "T_f - T̂_f +11.9 s against the 3 % allowance of 7.3 s); seeds 4, 6, 7 and 9 are "
        "13-21 s behind UGV Alone, and 6, 7 and 9, as traced, lose it at wall B, sent round "
        "its closed north end, unscouted, after the UAV saw the south stretch run on"
    ),
}


def _case(path):
    reason = KNOWN_FAILURES.get(path.stem)
    marks = [pytest.mark.xfail(reason=reason, strict=True)] if reason else []
    return pytest.param(path, marks=marks, id=path.stem)


@pytest.mark.slow
@pytest.mark.parametrize("path", [_case(p) for p in SHIPPED])
def test_eq2_holds_on_every_shipped_scenario_under_seeds_0_to_9(path, tmp_path):
    assert_eq2(campaign(path, tmp_path, seeds=10))


@pytest.mark.slow
@pytest.mark.parametrize("path", [_case(p) for p in BENCHMARK])
def test_eq2_holds_by_seed_on_every_benchmark_environment_under_seeds_0_to_9(path, tmp_path):
    """The README's default table of the benchmark: eq. 2 by seed (Proposed dry on every
    seed, against UGV Alone) in all but the known failures."""
    assert_eq2(campaign(path, tmp_path, seeds=10, strategies=("proposed", "ugv_alone")))


def test_eq2_holds_on_the_closest_environments_under_seeds_1_and_2():
    """Proposed and UGV Alone on seeds 1 and 2 (seed 0 is the slow test's too), each seed
    judged alone: Proposed dry and at most 3 % behind UGV Alone (a two-seed interval says
    nothing). Twelve runs on two workers."""
    files = [paths.SCENARIOS / "suite" / f"{name}.xml" for name in CLOSEST]
    tasks, failed = bench.plan_tasks(files, ("proposed", "ugv_alone"), seeds=3)
    assert not failed
    with ProcessPoolExecutor(2, mp_context=get_context("spawn")) as pool:
        rows = list(pool.map(bench.run_task, [t for t in tasks if t.seed > 0]))
    table = bench.cells(rows)
    for name in CLOSEST:
        proposed, alone = table[(name, "proposed")], table[(name, "ugv_alone")]
        assert proposed.reached and set(proposed.reached_times) == {1, 2}, name
        for seed, t_f in proposed.reached_times.items():
            assert t_f <= 1.03 * alone.reached_times.get(seed, math.inf), (name, seed)
