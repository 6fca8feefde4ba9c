"""Wall time of the campaign with 1 and with N workers, and the speed-up, in one run.

    python benchmarks/campaign.py [SUITE_DIR] [--workers N] [--seeds K] [--strategies a,b]
                                  [--limit M] [--ray]

Runs the suite (default ``scenarios/suite``, all 20 environments) × the
available strategies × K seeds twice into fresh temporary folders, first in
one process, then on N workers (default 2; the process pool, or local Ray with
``--ray``), checks that both give the same results.csv up to the wall-time
columns, and prints both wall times with the targets: the full campaign
≤ 10 min with N workers, speed-up ≥ 1.8× at N = 2. ``--limit M`` takes only
the first M environments (a quick look; the targets are for the full suite).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from sos_mj.gl import choose_backend  # noqa: E402

choose_backend()

from sos_mj.experiments import bench  # noqa: E402

TARGET_WALL_S = 600.0
TARGET_SPEEDUP = 1.8


def timed_campaign(suite: Path, out: Path, options: bench.CampaignOptions):
    t0 = time.perf_counter()
    report = bench.run_campaign(suite, out, options)
    return time.perf_counter() - t0, report


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("suite", nargs="?", default=str(bench.DEFAULT_SUITE))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--strategies", help="comma-separated (default: the paper's that exist)")
    ap.add_argument("--limit", type=int, help="only the first M environments")
    ap.add_argument("--ray", action="store_true", help="the parallel run on local Ray")
    args = ap.parse_args(argv)
    strategies = bench.resolve_strategies(args.strategies.split(",") if args.strategies else None)
    with tempfile.TemporaryDirectory(prefix="sos-mj-campaign-") as tmp:
        suite = Path(args.suite)
        if args.limit:
            suite = Path(tmp) / "suite"
            suite.mkdir()
            for path in bench.suite_files(args.suite)[: args.limit]:
                shutil.copy(path, suite / path.name)
        n_envs = len(bench.suite_files(suite))
        runs = n_envs * len(strategies) * args.seeds
        print(
            f"{n_envs} environments x {len(strategies)} strategies ({', '.join(strategies)}) "
            f"x {args.seeds} seeds = {runs} runs; {os.cpu_count()} cores"
        )
        base = dict(strategies=strategies, seeds=args.seeds, progress=False)
        serial_s, serial = timed_campaign(suite, Path(tmp) / "w1", bench.CampaignOptions(**base))
        backend = "ray" if args.ray else "pool"
        parallel_opts = bench.CampaignOptions(**base, workers=args.workers, ray=args.ray)
        parallel_s, parallel = timed_campaign(suite, Path(tmp) / "wn", parallel_opts)
        same = _deterministic(serial.results) == _deterministic(parallel.results)
        sim_s = sum(float(r["mission_time_s"]) for r in serial.rows)
    speedup = serial_s / parallel_s
    full = args.limit is None or args.limit >= 20
    print(f"  simulated mission time in all                     {sim_s:9.1f} s")
    print(f"  wall time, 1 worker                               {serial_s:9.1f} s")
    print(
        f"  wall time, {args.workers} workers ({backend})                      "
        f"{parallel_s:9.1f} s   target <= {TARGET_WALL_S:.0f} s: "
        f"{'met' if parallel_s <= TARGET_WALL_S else 'NOT met'}{'' if full else ' (partial)'}"
    )
    print(
        f"  speed-up                                          {speedup:9.2f} x   target >= "
        f"{TARGET_SPEEDUP} x at 2 workers: {'met' if speedup >= TARGET_SPEEDUP else 'NOT met'}"
    )
    print(f"  identical results (but wall-time columns)         {'yes' if same else 'NO'}")
    return 0 if same else 1


def _deterministic(path: Path) -> list[list[str]]:
    keep = [i for i, c in enumerate(bench.COLUMNS) if c not in bench.WALL_COLUMNS]
    return [
        [row[i] for i in keep] for row in (line.split(",") for line in path.read_text().split())
    ]


if __name__ == "__main__":
    sys.exit(main())
