"""Informative scenarios: layouts where the UAV's help matters (issue #16, item 2).

A scenario is *informative* when UGV Alone (strategy ``ugv_alone``) fails in it (drives
into water, times out, finds no way) or needs at least :data:`MIN_RATIO` times the Ideal
bound's time (strategy ``ideal``): T̂_f ≥ 1.15 T*_f. Elsewhere every strategy drives about
the same route and a benchmark learns nothing from it. :func:`judge` measures that with
one MuJoCo mission of each strategy (seed :data:`MISSION_SEED`, the default profile),
made exactly as a ``sos-mj bench`` row (:func:`sos_mj.experiments.bench.run_task`), so a
layout it accepts is one the benchmark's own rows call informative.

:func:`generate_challenge` (``sos-mj generate --challenge``) draws layouts with
:func:`sos_mj.experiments.generate.generate_scenario` from the seeds ``seed``,
``seed + 1``, … (``tries`` of them) and returns the first informative one, its header
comment extended by how it was made and what was measured; when none is, it raises
:class:`~sos_mj.scenario.generate.GenerationError` (one line).
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Callable

from sos_mj.experiments import bench
from sos_mj.experiments.generate import generate_scenario
from sos_mj.scenario.generate import GenerationError
from sos_mj.scenario.load import load_scenario_text

log = logging.getLogger(__name__)

MIN_RATIO = 1.15  # T̂_f / T*_f at or above which a layout where UGV Alone reaches counts
MISSION_SEED = 0  # the mission seed of the check: the benchmark's first seed
DEFAULT_TRIES = 10  # layouts drawn by default before giving up
MAX_TRIES = 1000  # the most one request may draw (each costs two missions)
ALONE, IDEAL = "ugv_alone", "ideal"

# runs one bench task and returns its results.csv row (outcome, mission_time_s, reason …)
TaskRunner = Callable[[bench.Task], dict]


@dataclasses.dataclass(frozen=True)
class Verdict:
    """What the two missions did on a layout, and whether it is informative.

    alone_outcome / ideal_outcome: the runner's outcomes (``reached``, ``hazard``,
    ``timeout``, ``unreachable``, or ``error`` for a run that could not be made);
    alone_time_s / ideal_time_s: their mission times, s.
    """

    alone_outcome: str
    alone_time_s: float
    ideal_outcome: str
    ideal_time_s: float

    @property
    def alone_failed(self) -> bool:
        """UGV Alone ran and did not reach (a run that errored says nothing)."""
        return self.alone_outcome not in ("reached", bench.ERROR)

    @property
    def ratio(self) -> float:
        """T̂_f / T*_f when both reached; NaN otherwise."""
        if self.alone_outcome == self.ideal_outcome == "reached" and self.ideal_time_s > 0:
            return self.alone_time_s / self.ideal_time_s
        return math.nan

    @property
    def informative(self) -> bool:
        # the bound must exist: a layout the Ideal strategy cannot finish measures nothing
        if self.ideal_outcome != "reached":
            return False
        return self.alone_failed or self.ratio >= MIN_RATIO

    def describe(self) -> str:
        """One line: both times (or UGV Alone's failure) and the ratio."""
        alone = (
            f"T_alone = {self.alone_time_s:.1f} s"
            if self.alone_outcome == "reached"
            else f"UGV Alone {self.alone_outcome} at {self.alone_time_s:.1f} s"
        )
        ideal = (
            f"T_ideal = {self.ideal_time_s:.1f} s"
            if self.ideal_outcome == "reached"
            else f"Ideal {self.ideal_outcome}"
        )
        ratio = f", ratio {self.ratio:.2f}" if not math.isnan(self.ratio) else ""
        return f"{alone}, {ideal}{ratio}"


def judge(text: str, file_name: str = "challenge.xml", runner: TaskRunner | None = None) -> Verdict:
    """Run UGV Alone and Ideal (seed :data:`MISSION_SEED`) on the scenario ``text`` and
    return the :class:`Verdict`. ``runner`` makes one run (None: the bench's
    :func:`~sos_mj.experiments.bench.run_task`, looked up now)."""
    runner = runner or bench.run_task
    name = load_scenario_text(text, file_name).info.name
    rows = {
        strategy: runner(bench.Task(name, file_name, text, strategy, MISSION_SEED))
        for strategy in (ALONE, IDEAL)
    }
    verdict = Verdict(
        rows[ALONE]["outcome"],
        float(rows[ALONE]["mission_time_s"]),
        rows[IDEAL]["outcome"],
        float(rows[IDEAL]["mission_time_s"]),
    )
    log.info("%s: %s (%s)", name, verdict.describe(), _word(verdict))
    return verdict


def _word(verdict: Verdict) -> str:
    return "informative" if verdict.informative else "not informative"


@dataclasses.dataclass(frozen=True)
class Challenge:
    """An accepted layout: its MJCF text, the seed that drew it and its verdict."""

    text: str
    seed: int
    verdict: Verdict


def generate_challenge(
    seed: int,
    size: tuple[float, float] = (16.0, 10.0),
    n_obstacles: int = 8,
    n_mud: int = 2,
    n_water: int = 2,
    *,
    name: str | None = None,
    relief: float = 0.0,
    tries: int = DEFAULT_TRIES,
    runner: TaskRunner | None = None,
) -> Challenge:
    """The first informative layout of the seeds ``seed`` … ``seed + tries - 1``.

    The other arguments are those of :func:`sos_mj.experiments.generate.generate_scenario`
    (each seed's draw is byte for byte that function's text, but for the header lines
    added here). Raises ValueError for bad arguments, GenerationError when no seed gives a
    valid layout that is informative.
    """
    if isinstance(tries, bool) or not isinstance(tries, int) or not 1 <= tries <= MAX_TRIES:
        raise ValueError(f"tries must lie between 1 and {MAX_TRIES}, got {tries!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    seen = []
    for draw in range(seed, seed + tries):
        try:
            text = generate_scenario(
                draw, size, n_obstacles, n_mud, n_water, name=name, relief=relief
            )
        except GenerationError as err:
            log.info("seed %d: %s", draw, err)
            seen.append(f"{draw}: no valid layout")
            continue
        verdict = judge(text, runner=runner)
        if verdict.informative:
            return Challenge(_annotated(text, seed, tries, draw, verdict), draw, verdict)
        seen.append(f"{draw}: {verdict.describe()}")
    raise GenerationError(
        f"no informative layout in seeds {seed}..{seed + tries - 1} (UGV Alone must fail or "
        f"take at least {MIN_RATIO:g} x Ideal's time): try more --tries, or more obstacles "
        f"and water; " + "; ".join(seen[:3]) + ("; ..." if len(seen) > 3 else "")
    )


def _annotated(text: str, seed: int, tries: int, draw: int, verdict: Verdict) -> str:
    """``text`` with how it was chosen and what was measured at the end of its header."""
    head, sep, rest = text.partition("\n-->\n")
    if not sep or not head.startswith("<!--"):
        raise ValueError("generated text has no leading header comment")
    note = (
        f"Challenge (sos_mj.experiments.challenge.generate_challenge, seed={seed}, "
        f"tries={tries}): seed {draw} is the first informative draw.\n"
        f"Measured, mission seed {MISSION_SEED}, default profile: {verdict.describe()} "
        f"(informative: UGV Alone fails or T_alone >= {MIN_RATIO:g} T_ideal)."
    )
    lines = "".join(f"\n  {line}" for line in note.splitlines())
    return head + lines + sep + rest
