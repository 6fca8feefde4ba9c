"""``sos-mj bench SUITE_DIR``: every scenario × strategy × seed, as in the paper's Fig. 8.

:func:`run_campaign` runs the missions on a local process pool (spawned
workers: MuJoCo and EGL do not survive a fork) or as Ray tasks, and writes into
the output folder

``results.csv``  one row per run: the mission JSON fields but the events
                 (:data:`COLUMNS`); rows are appended and flushed as runs finish,
                 so an interrupted campaign resumes where it stopped (rows already
                 there are skipped; a last line torn mid-write, even in its last
                 field, is dropped and that run made again), and the file is
                 finally rewritten sorted by (scenario, strategy, seed), so any
                 backend and any order of completion give the same file up to the
                 wall-time columns; every row carries the suite's content hash
                 (:func:`suite_version`) and the code's
                 (:func:`sos_mj.provenance.code_version`), and a results.csv of another
                 version of either (or of none) is refused rather than mixed;
``summary.md``   per environment: times and failures of each strategy, whether
                 T*_f ≤ T_f ≤ T̂_f holds (T* ideal, T̂ ugv_alone, T_f proposed) and
                 the gap closure G = (T̂ − T_f) / (T̂ − T*);
``fig8.png``     grouped bars of the mission times, failures marked (and ``fig8.pdf``).

Each run is independent and seeded, so results do not depend on the backend,
the number of workers or the order of completion.

A scenario file that does not load, or a run that fails (the simulation
diverged, a worker died), becomes a row with outcome ``error`` and its one-line
``reason``; the other runs go on and the summary lists the errors
(:attr:`CampaignReport.errors`) and why, after its table. Error rows are made
again on resume.
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import io
import logging
import math
import os
import signal
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from sos_mj import provenance
from sos_mj.experiments import plots, stats
from sos_mj.experiments.run import RunError, check_strategy, resolve_method
from sos_mj.files import write_text_atomic
from sos_mj.mission.profiles import DEFAULT_PROFILE
from sos_mj.mission.runner import MissionConfig, run
from sos_mj.mission.strategies import STRATEGIES
from sos_mj.scenario.format import ScenarioError
from sos_mj.scenario.load import load_scenario, load_scenario_text
from sos_mj.sim import paths
from sos_mj.sim.mujoco_log import route_warnings

log = logging.getLogger(__name__)

DEFAULT_SUITE = paths.SCENARIOS / "suite"
# the paper's four strategies, in its order; the default is those STRATEGIES holds
PAPER_STRATEGIES = ("proposed", "ugv_alone", "ideal", "uav_explore")
COLUMNS = (
    "scenario",
    "strategy",
    "seed",
    "outcome",
    "mission_time_s",
    "path_length_m",
    "hazard_entries",
    "reroutes",
    "sim_steps",
    "wall_time_s",
    "realtime_factor",
    "reason",  # why a run failed (outcome "error"); empty otherwise
    "dropped_deliveries",  # waypoint sets the UGV gave up
    "replays",  # predictions the UAV made again
    "suite_version",  # the suite's content hash (suite_version): results of one suite only
    "profile",  # the parameter set and any switches flipped (Resolved.label): one per file
    "code_version",  # the code that made the row (sos_mj.provenance): one per file
)
ERROR = "error"  # the outcome of a run that could not be made
WALL_COLUMNS = ("wall_time_s", "realtime_factor")  # the only columns that vary run to run
KEY = ("scenario", "strategy", "seed")
MAX_SEEDS = 1000  # seeds per scenario and strategy one campaign runs
MAX_WORKERS = 256  # processes (or Ray CPUs) one campaign asks for


class BenchError(RunError):
    """A bad campaign request (suite, strategies, output, backend); the message is one line."""


@dataclasses.dataclass(frozen=True)
class CampaignOptions:
    """What to run and where.

    strategies: names in :data:`STRATEGIES` (None: those of :data:`PAPER_STRATEGIES`
    it holds). seeds: K, runs seeds 0 … K−1. workers: processes (pool) or CPUs
    (local Ray). ray: use Ray; ray_address: a cluster to join (None: start a
    local instance).
    """

    strategies: tuple[str, ...] | None = None
    seeds: int = 1
    workers: int = 1
    ray: bool = False
    ray_address: str | None = None
    config: MissionConfig | None = None
    progress: bool = True
    profile: str = DEFAULT_PROFILE  # the parameter set (sos_mj.mission.profiles)
    paper_switches: tuple[str, ...] = ()  # switches flipped to the paper's choice beyond it
    # UAV parameters set by name, (name, value as text): sos_mj.mission.profiles.resolve
    uav_settings: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        # a bad name or value is a one-line error
        resolve_method(self.profile, self.paper_switches, None, self.uav_settings)
        if not 1 <= self.seeds <= MAX_SEEDS:
            raise BenchError(f"seeds must lie between 1 and {MAX_SEEDS}, got {self.seeds}")
        if not 1 <= self.workers <= MAX_WORKERS:
            raise BenchError(f"workers must lie between 1 and {MAX_WORKERS}, got {self.workers}")


@dataclasses.dataclass(frozen=True)
class Task:
    """One run, self-contained so it can travel to another machine: the scenario as text."""

    scenario: str  # name
    file_name: str  # the scenario file's name (its stem names a model without one)
    xml: str
    strategy: str
    seed: int
    config: MissionConfig | None = None
    include: tuple[tuple[str, bytes], ...] = ()  # the scenario's included files, by name
    assets: tuple[tuple[str, bytes], ...] = ()  # its asset files, by name
    profile: str = DEFAULT_PROFILE
    paper_switches: tuple[str, ...] = ()
    arena_area: float = 0.0  # m², for scheduling (longest_first)
    uav_settings: tuple[tuple[str, str], ...] = ()

    @property
    def key(self) -> tuple[str, str, int]:
        return self.scenario, self.strategy, self.seed


# how long a run of each strategy takes, relative to UGV Alone's, on a 2-core machine (the
# 20 × 4 suite campaign: Proposed 240 s, UAV Explore 103 s, Ideal 80 s, UGV Alone 35 s);
# only the order matters
RELATIVE_COST = {"proposed": 7.0, "uav_explore": 3.0, "ideal": 2.3, "ugv_alone": 1.0}


def longest_first(tasks: Sequence[Task]) -> list[Task]:
    """The tasks in the order a pool should take them: the longest expected first.

    A pool handed its runs in file order ends on whatever the last files hold, one worker
    driving a long Proposed mission while the others wait; longest first (LPT scheduling)
    leaves only short runs for the end. Runs scale with the arena's area and the strategy.
    """
    return sorted(tasks, key=lambda t: (-_expected_cost(t), t.key))


def _expected_cost(task: Task) -> float:
    return task.arena_area * RELATIVE_COST.get(task.strategy, max(RELATIVE_COST.values()))


@dataclasses.dataclass(frozen=True)
class CampaignReport:
    """What a campaign did: the runs made now, those found done, and the files written."""

    ran: int
    skipped: int
    rows: tuple[dict, ...]
    results: Path
    summary: Path
    figure: Path

    @property
    def errors(self) -> tuple[dict, ...]:
        """The rows of runs that failed with an error (outcome ``error``)."""
        return tuple(r for r in self.rows if r["outcome"] == ERROR)


# ---------------------------------------------------------------------- planning


def resolve_strategies(names: Sequence[str] | None) -> tuple[str, ...]:
    """The strategies to run: ``names`` checked against STRATEGIES now, or the default."""
    if names is None:
        chosen = tuple(s for s in PAPER_STRATEGIES if s in STRATEGIES)
        if not chosen:
            raise BenchError("none of the paper's strategies is available")
        return chosen
    if not names:
        raise BenchError("no strategies given")
    try:
        return tuple(dict.fromkeys(check_strategy(n) for n in names))
    except RunError as err:
        raise BenchError(str(err)) from None


def suite_files(suite: str | Path) -> list[Path]:
    """The scenario files (``*.xml``) of a suite folder, sorted by name; or one scenario
    file, a suite of its own (its version is that file's hash, not its folder's)."""
    suite = Path(suite)
    if suite.is_file():
        if suite.suffix != ".xml":
            raise BenchError(f"{suite}: not a scenario file (*.xml)")
        return [suite]
    if not suite.is_dir():
        missing = "file" if suite.suffix == ".xml" else "directory"
        raise BenchError(f"{suite}: no such {missing}")
    files = sorted(suite.glob("*.xml"))
    if not files:
        raise BenchError(f"{suite}: no scenario files (*.xml)")
    return files


def suite_version(files: Sequence[Path], tasks: Sequence[Task]) -> str:
    """The suite's content hash (12 hex digits of SHA-256) over its scenario files and the
    files they include or use as assets, each with its name: any edit, addition or removal
    gives another version."""
    extra = {(t.file_name, name, content) for t in tasks for name, content in t.include + t.assets}
    entries = [(path.name, "", path.read_bytes()) for path in files] + sorted(extra)
    return provenance.digest(
        (file_name.encode(), name.encode(), content) for file_name, name, content in sorted(entries)
    )


def plan_tasks(
    files: Sequence[Path],
    strategies: Sequence[str],
    seeds: int,
    config=None,
    profile: str = DEFAULT_PROFILE,
    paper_switches: tuple[str, ...] = (),
    uav_settings: tuple[tuple[str, str], ...] = (),
) -> tuple[list[Task], list[dict]]:
    """Every file × strategy × seed as a :class:`Task`, and the error rows of the files that
    do not load (named by their file stem); two files of one name are a BenchError."""
    tasks, failed = [], []
    names: dict[str, Path] = {}
    for path in files:
        try:
            scen = load_scenario(path)
        except ScenarioError as err:
            log.info("%s", err)  # the summary and the exit code say it, not a log line
            failed += [
                error_row((path.stem, strategy, seed), str(err))
                for strategy in strategies
                for seed in range(seeds)
            ]
            continue
        name = scen.info.name
        if name in names:
            raise BenchError(f"{path}: scenario name {name!r} already used by {names[name]}")
        names[name] = path
        for strategy in strategies:
            for seed in range(seeds):
                tasks.append(
                    Task(
                        name,
                        path.name,
                        scen.xml,
                        strategy,
                        seed,
                        config,
                        tuple(sorted(scen.include.items())),
                        tuple(sorted(scen.assets.items())),
                        profile,
                        tuple(paper_switches),
                        math.prod(scen.info.size),
                        tuple(uav_settings),
                    )
                )
    keys = {t.key for t in tasks}
    clash = next((r for r in failed if _row_key(r) in keys), None)
    if clash is not None:
        raise BenchError(f"{clash['reason'].split(': ')[0]}: its name is a scenario's name too")
    return tasks, failed


def error_row(key: tuple[str, str, int], reason: str) -> dict:
    """The results.csv row of a run that could not be made."""
    scenario, strategy, seed = key
    reason = " ".join(str(reason).split()) or "unknown error"
    return {
        "scenario": scenario,
        "strategy": strategy,
        "seed": seed,
        "outcome": ERROR,
        "mission_time_s": math.nan,
        "path_length_m": math.nan,
        "hazard_entries": 0,
        "reroutes": 0,
        "sim_steps": 0,
        "wall_time_s": 0.0,
        "realtime_factor": 0.0,
        "reason": reason,
        "dropped_deliveries": 0,
        "replays": 0,
        "suite_version": "",  # set by the campaign
        "profile": "",  # likewise
        "code_version": provenance.code_version(),  # the process's that tried it
    }


# ---------------------------------------------------------------------- running


def run_task(task: Task) -> dict:
    """Run one task (in whatever process) and return its results.csv row; a run that fails
    gives an error row with the reason."""
    route_warnings()  # a worker process, spawned or Ray's, starts with MuJoCo's handler
    try:
        return _run_task(task)
    except Exception as err:  # noqa: BLE001 - any failure of one run is that run's row
        log.info("%s %s seed %d failed: %s", task.scenario, task.strategy, task.seed, err)
        return error_row(task.key, f"{type(err).__name__}: {err}")


def _run_task(task: Task) -> dict:
    scen = load_scenario_text(
        task.xml, task.file_name, include=dict(task.include), assets=dict(task.assets)
    )
    method = resolve_method(task.profile, task.paper_switches, task.config, task.uav_settings)
    result = run(
        scen,
        method.method.strategy(task.strategy),
        task.seed,
        method.method.mission,
        profile=method.profile,
        switches=method.switches(),
    )
    record = result.to_json_dict()
    return {c: record.get(c, "") for c in COLUMNS}


def _ignore_sigint() -> None:
    """Worker initialiser: Ctrl-C is the parent's to handle (no traceback from every worker);
    the parent stops a worker with SIGTERM, which ends it at once."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _exit_quietly)


def _exit_quietly(signum, frame) -> None:
    # not SystemExit: the pool's worker loop catches BaseException around each run, reports
    # it as that run's error and takes the next queued run, so a stopped campaign waited for
    # up to two more runs per worker (minutes on a 60 × 40 m arena). A worker holds no
    # files; its results travel by the pool's queue.
    os._exit(1)


def _pool_results(tasks: Sequence[Task], workers: int) -> Iterator[dict]:
    if workers == 1:
        for task in tasks:
            yield run_task(task)
        return
    # spawn: a forked child would inherit the parent's MuJoCo/GL state
    pool = ProcessPoolExecutor(
        max_workers=workers, mp_context=get_context("spawn"), initializer=_ignore_sigint
    )
    pending: set = set()
    try:
        futures = {pool.submit(run_task, t): t for t in tasks}
        pending = set(futures)
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                try:
                    yield future.result()
                except Exception as err:  # noqa: BLE001 - e.g. the worker died
                    yield error_row(futures[future].key, f"{type(err).__name__}: {err}")
    finally:
        if pending:
            # interrupted: queued runs are dropped and running ones stopped (they are re-run
            # on resume); the rows already written stay
            for process in list(getattr(pool, "_processes", {}).values()):
                process.terminate()
        pool.shutdown(wait=True, cancel_futures=True)


def _ray_results(tasks: Sequence[Task], workers: int, address: str | None) -> Iterator[dict]:
    try:
        import ray
    except ImportError:
        raise BenchError("--ray needs the ray package (pip install 'sos_mj[ray]')") from None
    started = not ray.is_initialized()
    if started:
        kwargs = dict(include_dashboard=False, log_to_driver=False, logging_level=logging.WARNING)
        try:
            if address is None:
                ray.init(num_cpus=workers, **kwargs)
            else:
                ray.init(address=address, **kwargs)
        except Exception as err:  # noqa: BLE001 - ray raises many kinds; one line for the user
            raise BenchError(f"cannot start ray ({address or 'local'}): {err}") from None
    try:
        remote = ray.remote(num_cpus=1)(run_task)
        refs = {remote.remote(t): t for t in tasks}
        pending = list(refs)
        try:
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                for ref in done:
                    try:
                        yield ray.get(ref)
                    except Exception as err:  # noqa: BLE001 - a lost worker or node
                        yield error_row(refs[ref].key, f"{type(err).__name__}: {err}")
        finally:
            for ref in pending:
                ray.cancel(ref)
    finally:
        if started:
            ray.shutdown()


# ---------------------------------------------------------------------- results file


def read_rows(path: Path) -> list[dict]:
    """Complete rows of an existing results.csv; [] if none.

    Every row is written with its line end, so a last line without one was torn
    mid-write (even if its last field still reads as a number): it is dropped,
    and that run is made again.
    """
    if not path.exists():
        return []
    try:
        text = path.read_bytes().decode("utf-8")  # line ends as written: "\r\n"
    except (OSError, UnicodeDecodeError) as err:
        raise BenchError(f"{path}: cannot read: {getattr(err, 'strerror', None) or err}") from None
    if text and not text.endswith("\n"):
        torn = text[text.rfind("\n") + 1 :]
        log.warning("%s: dropping a row torn mid-write: %r", path, torn)
        text = text[: len(text) - len(torn)]
    reader = csv.DictReader(io.StringIO(text))
    if reader.fieldnames is None:
        return []
    fields = tuple(reader.fieldnames)
    if "suite_version" not in fields and fields == COLUMNS[: len(fields)]:
        raise BenchError(
            f"{path}: holds results of suite version none (the file predates suite versions): "
            "write to another --out"
        )
    if fields != COLUMNS and fields == COLUMNS[: len(fields)]:  # an earlier version's columns
        missing = ", ".join(COLUMNS[len(fields) :])
        raise BenchError(f"{path}: predates the columns {missing}: write to another --out")
    if fields != COLUMNS:
        raise BenchError(f"{path}: not a results file of this version (columns differ)")
    rows = []
    for raw in reader:
        try:
            rows.append(_typed(raw))
        except (TypeError, ValueError):
            log.warning("%s: dropping an incomplete row %s", path, raw)
    return rows


def _typed(raw: dict) -> dict:
    if None in raw or any(raw.get(c) in (None, "") for c in COLUMNS if c != "reason"):
        raise ValueError("incomplete row")
    if raw.get("reason") is None:
        raise ValueError("incomplete row")
    row: dict = dict(raw)
    for c in ("seed", "hazard_entries", "reroutes", "sim_steps", "dropped_deliveries", "replays"):
        row[c] = int(raw[c])
    for c in ("mission_time_s", "path_length_m", "wall_time_s", "realtime_factor"):
        row[c] = float(raw[c])
    return row


def _row_key(row: dict) -> tuple[str, str, int]:
    return row["scenario"], row["strategy"], int(row["seed"])


class _Appender:
    """Appends rows to results.csv, one flushed line each, the header first if new."""

    def __init__(self, path: Path, rows_kept: Sequence[dict]):
        # rewrite what was kept (this drops a torn last line), then append from there
        _write_csv(path, rows_kept)
        self._file = path.open("a", newline="")
        self._writer = csv.DictWriter(self._file, fieldnames=COLUMNS)

    def add(self, row: dict) -> None:
        self._writer.writerow(row)
        self._file.flush()

    def close(self) -> None:
        self._file.close()


def _write_csv(path: Path, rows: Iterable[dict]) -> None:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=COLUMNS)
    writer.writeheader()
    writer.writerows(rows)
    write_text_atomic(path, buf.getvalue())


def sort_rows(rows: Iterable[dict]) -> list[dict]:
    """Rows in the campaign's fixed order: scenario, strategy, seed."""
    return sorted(rows, key=_row_key)


# ---------------------------------------------------------------------- campaign


def run_campaign(
    suite: str | Path = DEFAULT_SUITE,
    out_dir: str | Path = "bench",
    options: CampaignOptions = CampaignOptions(),
    on_row: Callable[[dict], None] | None = None,
) -> CampaignReport:
    """Run the missing runs of ``suite`` × strategies × seeds and write the three outputs."""
    strategies = resolve_strategies(options.strategies)
    files = suite_files(suite)
    tasks, failed = plan_tasks(
        files,
        strategies,
        options.seeds,
        options.config,
        options.profile,
        options.paper_switches,
        options.uav_settings,
    )
    version = suite_version(files, tasks)
    label = resolve_method(
        options.profile, options.paper_switches, None, options.uav_settings
    ).label
    for row in failed:
        row["suite_version"], row["profile"] = version, label
    out_dir = Path(out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise BenchError(f"{out_dir}: cannot create: {err.strerror}") from None
    results = out_dir / "results.csv"
    wanted = {t.key for t in tasks} | {_row_key(r) for r in failed}
    # error rows are made again: the file may have been fixed, the failure passing
    existing = read_rows(results)
    code = provenance.code_version()
    _refuse_a_mix(results, existing, version, label, code)
    found = {_row_key(r): r for r in existing if r["outcome"] != ERROR}
    todo = longest_first([t for t in tasks if t.key not in found])
    total = len(tasks) + len(failed)
    log.info("campaign: %d runs, %d already in %s", total, len(tasks) - len(todo), results)
    rows = dict(found)
    rows.update({_row_key(r): r for r in failed})
    appender = _Appender(results, sort_rows(rows.values()))
    try:
        if options.ray:
            stream = _ray_results(todo, options.workers, options.ray_address)
        else:
            stream = _pool_results(todo, options.workers)
        with contextlib.closing(stream), _progress(len(todo), options.progress) as bar:
            for row in stream:
                row["suite_version"], row["profile"] = version, label
                _warn_of_other_code(row, code)
                appender.add(row)
                rows[_row_key(row)] = row
                bar.set_postfix_str(
                    f"{row['scenario']} {row['strategy']}: {row['outcome']}", refresh=False
                )
                bar.update(1)
                if on_row is not None:
                    on_row(row)
    finally:
        appender.close()
    everything = sort_rows(rows.values())
    _write_csv(results, everything)
    mine = [r for r in everything if _row_key(r) in wanted]
    summary = out_dir / "summary.md"
    write_text_atomic(summary, summary_markdown(mine, strategies))
    # the figure shows the runs made; the summary names the errors
    figure = plots.plot_fig8(
        [r for r in mine if r["outcome"] != ERROR], strategies, out_dir / "fig8.png"
    )
    return CampaignReport(
        len(todo) + len(failed), len(tasks) - len(todo), tuple(mine), results, summary, figure
    )


def _refuse_a_mix(results: Path, rows: Sequence[dict], version: str, label: str, code: str) -> None:
    """BenchError unless the rows already in ``results`` are of this suite version, profile
    and code version."""
    _check_one(
        results, rows, "suite_version", version, "suite version", "this suite's ",
        " (a scenario was edited, added or removed)",
    )  # fmt: skip
    _check_one(results, rows, "profile", label, "profile")
    _check_one(
        results, rows, "code_version", code, "code version", "this code's ",
        " (the simulator, its models or a library changed)",
    )  # fmt: skip


def _check_one(
    results: Path, rows: Sequence[dict], column: str, value: str, name: str, whose="", why=""
) -> None:
    """BenchError unless every row of ``results`` holds ``value`` in ``column``: a file holds
    the runs of one suite, one profile and one code version, never a mix."""
    others = sorted({r[column] for r in rows} - {value})
    if others:
        raise BenchError(
            f"{results}: holds results of {name} {', '.join(others)}, not {whose}{value}{why}: "
            "write to another --out"
        )


def _warn_of_other_code(row: dict, code: str) -> None:
    """A worker that started after the code was edited runs the new code: its row says so."""
    if row["code_version"] != code:
        log.warning(
            "%s %s seed %s was made by code version %s, not this campaign's %s "
            "(the code changed while it ran)",
            row["scenario"],
            row["strategy"],
            row["seed"],
            row["code_version"],
            code,
        )


def _progress(total: int, enabled: bool):
    from tqdm import tqdm

    # None: shown on a terminal only, so a log or a pipe holds no progress lines
    disable = None if enabled else True
    return tqdm(total=total, disable=disable, unit="run", desc="campaign", dynamic_ncols=True)


# ---------------------------------------------------------------------- summary


@dataclasses.dataclass(frozen=True)
class Cell:
    """One environment × strategy over its seeds."""

    time: float  # s, mean mission time over the seeds
    failures: tuple[str, ...]  # outcomes other than reached
    # s, seed -> mission time of each run that reached the goal (pairs strategies by seed)
    reached_times: dict[int, float] = dataclasses.field(default_factory=dict)
    runs: int = 0  # runs made (error rows aside)

    @property
    def interval(self) -> stats.Interval:
        """Mean time with its 95 % interval over the seeds that reached the goal."""
        return stats.mean_interval(list(self.reached_times.values()))

    @property
    def reached(self) -> bool:
        return not self.failures

    @property
    def time_if_reached(self) -> float:
        """Mean time, or ∞ when a seed failed (a failure is worse than any time)."""
        return self.time if self.reached else math.inf


def cells(rows: Sequence[dict]) -> dict[tuple[str, str], Cell]:
    """(scenario, strategy) → :class:`Cell` of the rows."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        groups.setdefault((r["scenario"], r["strategy"]), []).append(r)
    return {
        key: Cell(
            _mean_time([r for r in rs if r["outcome"] != ERROR]),
            tuple(r["outcome"] for r in rs if r["outcome"] != "reached"),
            {int(r["seed"]): float(r["mission_time_s"]) for r in rs if r["outcome"] == "reached"},
            sum(r["outcome"] != ERROR for r in rs),
        )
        for key, rs in groups.items()
    }


def _mean_time(rows: Sequence[dict]) -> float:
    """Mean mission time of the runs made (nan if none was: all failed with an error)."""
    return float(np.mean([float(r["mission_time_s"]) for r in rows])) if rows else math.nan


def bound_and_gap(
    ideal: Cell | None, proposed: Cell | None, alone: Cell | None
) -> tuple[str, float | None]:
    """Whether T*_f ≤ T_f ≤ T̂_f holds ("yes", "no" or "n/a") and G = (T̂ − T_f)/(T̂ − T*).

    A failed cell counts as ∞: a proposed failure breaks the bound, a UGV-alone
    failure keeps its upper half. G needs all three reached and T̂ > T*.
    """
    if ideal is None or proposed is None or alone is None or not ideal.reached:
        return "n/a", None
    t_star, t_f, t_hat = ideal.time, proposed.time_if_reached, alone.time_if_reached
    holds = "yes" if t_star <= t_f + 1e-9 and t_f <= t_hat + 1e-9 else "no"
    gap = None
    if math.isfinite(t_f) and math.isfinite(t_hat) and t_hat - t_star > 1e-9:
        gap = (t_hat - t_f) / (t_hat - t_star)
    return holds, gap


def seed_bound(proposed: Cell | None, alone: Cell | None) -> str:
    """Eq. 2's upper half seed by seed ("yes", "no" or "n/a"): Proposed reached on every
    seed, and :func:`stats.within_by_seed` over the seeds UGV Alone reached too (a UGV
    Alone failure is an ∞ that any time beats)."""
    if proposed is None or alone is None:
        return "n/a"
    if not proposed.reached:
        return "no"
    seeds = sorted(set(proposed.reached_times) & set(alone.reached_times))
    times = [[c.reached_times[k] for k in seeds] for c in (proposed, alone)]
    return "yes" if stats.within_by_seed(*times) else "no"


def gap_interval(ideal: Cell | None, proposed: Cell | None, alone: Cell | None) -> stats.Interval:
    """G with its paired-bootstrap interval over the seeds all three reached (nan if none)."""
    if ideal is None or proposed is None or alone is None:
        return stats.Interval(math.nan, math.nan, math.nan, 0)
    seeds = sorted(
        set(ideal.reached_times) & set(proposed.reached_times) & set(alone.reached_times)
    )
    if not seeds:
        return stats.Interval(math.nan, math.nan, math.nan, 0)
    return stats.gap_closure_interval(
        *[[c.reached_times[k] for k in seeds] for c in (ideal, proposed, alone)]
    )


def summary_markdown(rows: Sequence[dict], strategies: Sequence[str]) -> str:
    """The campaign summary table (Markdown), one line per environment, then the totals."""
    table = cells(rows)
    envs = sorted({r["scenario"] for r in rows})
    seeds = sorted({int(r["seed"]) for r in rows})
    head = ["environment", *[f"{s} (s)" for s in strategies], "T* ≤ T_f ≤ T̂", "G", "by seed"]
    spread = (
        " With two or more seeds a time is the mean ± the half width of its 95 % t interval "
        "over the seeds that reached the goal, and G carries its 95 % interval [low, high] "
        "(a paired bootstrap over the seeds all three strategies reached)."
        if len(seeds) >= 2
        else ""
    )
    lines = [
        "# Campaign summary",
        "",
        f"Suite version {_values(rows, 'suite_version')}, profile {_values(rows, 'profile')}, "
        f"code version {_values(rows, 'code_version')}. "
        f"{len(envs)} environments × {len(strategies)} strategies × {len(seeds)} seeds "
        f"({len(rows)} runs). Times are means over the seeds; a failed seed is marked "
        "H (hazard), T (timeout), U (unreachable) or E (error: see below). T* = ideal, "
        "T̂ = ugv_alone, T_f = proposed; G = (T̂ − T_f) / (T̂ − T*). By seed: eq. 2's "
        "upper half seed by seed (Proposed reached on every seed; over the seeds UGV Alone "
        f"reached, the 95 % upper end of T_f − T̂_f within {stats.MEAN_SLACK:.0%} of T̂_f and "
        f"no seed more than {stats.SEED_SLACK:.0%} behind)." + spread,
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    holds_count, gaps = {"yes": 0, "no": 0, "n/a": 0}, []
    by_seed_count = {"yes": 0, "no": 0, "n/a": 0}
    failures = {s: 0 for s in strategies}
    made = {s: 0 for s in strategies}
    for env in envs:
        row = [env]
        for s in strategies:
            cell = table.get((env, s))
            if cell is None:
                row.append("–")
                continue
            failures[s] += len(cell.failures)
            made[s] += cell.runs
            row.append(_time_cell(cell))
        trio = tuple(table.get((env, s)) for s in ("ideal", "proposed", "ugv_alone"))
        holds, gap = bound_and_gap(*trio)
        holds_count[holds] += 1
        if gap is not None:
            gaps.append(gap)
        shown = "–" if gap is None else f"{gap:.2f}"
        if gap is not None and len(seeds) >= 2:
            shown = gap_interval(*trio).bracket()
        by_seed = seed_bound(trio[1], trio[2])
        by_seed_count[by_seed] += 1
        row += [holds, shown, by_seed]
        lines.append("| " + " | ".join(row) + " |")
    lines += ["", "Failed runs: " + ", ".join(f"{s} {n}" for s, n in failures.items()) + "."]
    lines += _count_lines([r for r in rows if r["outcome"] != ERROR], strategies)
    lines.append(
        "Success rate: "
        + ", ".join(
            f"{s} {made[s] - failures[s]}/{made[s]} ({_percent(made[s] - failures[s], made[s])})"
            for s in strategies
        )
        + "."
    )
    lines.append(
        f"Bound T* ≤ T_f ≤ T̂ holds in {holds_count['yes']} environments, fails in "
        f"{holds_count['no']}, not applicable in {holds_count['n/a']}."
    )
    lines.append(
        f"Eq. 2 by seed holds in {by_seed_count['yes']} environments, fails in "
        f"{by_seed_count['no']}, not applicable in {by_seed_count['n/a']}."
    )
    if gaps:
        mean_g = stats.mean_interval(gaps)
        interval = (
            f" (95 % interval over the environments {mean_g.low:.2f} to {mean_g.high:.2f})"
            if len(gaps) >= 2
            else ""
        )
        lines.append(
            f"Mean gap closure G = {mean_g.value:.2f} over {len(gaps)} environments{interval}."
        )
    errors = [r for r in rows if r["outcome"] == ERROR]
    if errors:
        lines += ["", f"## Errors ({len(errors)} runs)", ""]
        lines += ["| environment | strategy | seed | reason |", "|---|---|---|---|"]
        for r in sort_rows(errors):
            reason = str(r.get("reason", "")).replace("|", "\\|")
            lines.append(f"| {r['scenario']} | {r['strategy']} | {r['seed']} | {reason} |")
    return "\n".join(lines) + "\n"


def _values(rows: Sequence[dict], column: str) -> str:
    """The distinct values of ``column`` over the rows ("none" for an empty one), sorted."""
    return ", ".join(sorted({str(r.get(column) or "none") for r in rows})) or "none"


def _count_lines(rows: Sequence[dict], strategies: Sequence[str]) -> list[str]:
    """Totals of the dropped deliveries and the replays per strategy, where there are any."""
    out = []
    for column, what in (
        ("dropped_deliveries", "Deliveries dropped by the UGV"),
        ("replays", "Replays"),
    ):
        counts = {
            s: sum(int(r.get(column) or 0) for r in rows if r["strategy"] == s) for s in strategies
        }
        if any(counts.values()):
            out.append(f"{what}: " + ", ".join(f"{s} {n}" for s, n in counts.items() if n) + ".")
    return out


def _time_cell(cell: Cell) -> str:
    marks = "".join(_MARKS.get(o) or plots.FAILURE_MARKS.get(o, "?") for o in cell.failures)
    if not math.isfinite(cell.time):
        time = "–"
    elif len(cell.reached_times) >= 2:
        time = cell.interval.plus_minus()
    else:
        time = f"{cell.time:.1f}"
    return time + (f" {marks}" if marks else "")


def _percent(part: int, whole: int) -> str:
    return f"{100.0 * part / whole:.0f} %" if whole else "–"


_MARKS = {ERROR: "E"}
