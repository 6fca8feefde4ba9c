"""``sos-mj bench SUITE --ablate``: Proposed with each switch flipped to the paper's choice.

Every place where the default method departs from the paper is a switch
(:data:`sos_mj.mission.profiles.SWITCHES`). The ablation runs, as campaigns of
their own under ``OUT/ablation/<variant>/`` (each resumable, each of one
profile label):

``default``   Proposed, UGV Alone and Ideal with every switch ours;
``<switch>``  Proposed with that one switch flipped to the paper's choice, and
              UGV Alone or Ideal too where the switch changes them (their
              resolved parameters differ from the default's); otherwise the
              default's runs of those serve.

and writes ``OUT/ablation.csv`` and ``OUT/ablation.md``, one row per variant:
the mean T_f over the environments with its 95 % interval, the failed runs and
water entries, in how many environments T*_f ≤ T_f ≤ T̂_f holds, the mean gap
closure G with its interval, and the paired difference to the default's T_f.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
from collections.abc import Sequence
from pathlib import Path

from sos_mj.experiments import stats
from sos_mj.experiments.bench import (
    ERROR,
    BenchError,
    CampaignOptions,
    bound_and_gap,
    cells,
    run_campaign,
)
from sos_mj.experiments.run import resolve_method
from sos_mj.files import write_text_atomic
from sos_mj.mission.profiles import DEFAULT_PROFILE, SWITCHES
from sos_mj.mission.runner import resolved_config

BASELINES = ("ugv_alone", "ideal")
DEFAULT_VARIANT = "default"
ABLATION_COLUMNS = (
    "variant",  # "default" or the switch flipped to the paper's choice
    "paper",  # what the paper does there
    "environments",
    "runs",  # Proposed runs
    "failures",  # Proposed runs that did not reach the goal
    "hazard_entries",  # Proposed runs that entered water
    "mean_t_f_s",  # mean over the environments of Proposed's mean time (all seeds reached)
    "t_f_low_s",
    "t_f_high_s",
    "t_f_environments",  # environments behind mean_t_f_s
    "bound_holds",  # environments where T*_f <= T_f <= T̂_f holds on the seed means
    "bound_fails",
    "mean_g",  # mean gap closure over the environments where it is defined
    "g_low",
    "g_high",
    "g_environments",
    "delta_to_default_s",  # mean paired (environment, seed) difference of T_f to the default's
    "delta_low_s",
    "delta_high_s",
    "delta_pairs",
)


@dataclasses.dataclass(frozen=True)
class AblationReport:
    ran: int
    skipped: int
    rows: tuple[dict, ...]  # the ablation table, one dict per variant
    errors: tuple[dict, ...]  # results rows of runs that failed with an error
    results: Path  # the folder of the variants' campaigns
    csv: Path
    markdown: Path


def run_ablation(
    suite: str | Path, out_dir: str | Path, options: CampaignOptions = CampaignOptions()
) -> AblationReport:
    """Run the default and each one-switch variant on ``suite``; write the ablation table."""
    if options.profile != DEFAULT_PROFILE or options.paper_switches:
        raise BenchError(
            "--ablate flips the default's switches one at a time: use --profile default"
        )
    if options.uav_settings:
        raise BenchError("--ablate flips the default's switches one at a time: drop --uav-param")
    out_dir = Path(out_dir)
    base = dataclasses.replace(options, strategies=("proposed", *BASELINES))
    ran = skipped = 0
    results: dict[str, list[dict]] = {}
    errors: list[dict] = []
    for variant, strategies in _variants(suite, options):
        report = run_campaign(
            suite,
            out_dir / "ablation" / variant,
            dataclasses.replace(
                base,
                strategies=strategies,
                paper_switches=() if variant == DEFAULT_VARIANT else (variant,),
            ),
        )
        ran, skipped = ran + report.ran, skipped + report.skipped
        results[variant] = [r for r in report.rows if r["outcome"] != ERROR]
        errors += report.errors
    table = ablation_rows(results)
    csv_path, md_path = out_dir / "ablation.csv", out_dir / "ablation.md"
    write_text_atomic(csv_path, _csv(table))
    write_text_atomic(md_path, ablation_markdown(table, options.seeds))
    return AblationReport(
        ran, skipped, tuple(table), tuple(errors), out_dir / "ablation", csv_path, md_path
    )


def _variants(suite, options: CampaignOptions) -> list[tuple[str, tuple[str, ...]]]:
    """(variant, the strategies it must run itself): the default all three, a switch
    Proposed and whichever baselines it changes."""
    out = [(DEFAULT_VARIANT, ("proposed", *BASELINES))]
    for switch in SWITCHES:
        own = tuple(s for s in BASELINES if _changes(switch.name, s, options))
        out.append((switch.name, ("proposed", *own)))
    return out


def _changes(switch: str, strategy: str, options: CampaignOptions) -> bool:
    """Whether flipping ``switch`` changes the parameters ``strategy`` runs with."""

    def params(paper_switches: tuple[str, ...]) -> dict:
        method = resolve_method(options.profile, paper_switches, options.config).method
        config = resolved_config(method.mission, method.strategy(strategy))
        return {k: v for k, v in config.items() if k != "switches"}

    return params((switch,)) != params(())


def ablation_rows(results: dict[str, list[dict]]) -> list[dict]:
    """The ablation table from each variant's results rows (the default's under ``default``)."""
    default = results[DEFAULT_VARIANT]
    paper = {s.name: s.paper for s in SWITCHES}
    table = []
    for variant, rows in results.items():
        own = {r["strategy"] for r in rows}
        borrowed = [r for r in default if r["strategy"] in BASELINES and r["strategy"] not in own]
        table.append(_row(variant, paper.get(variant, "(our method)"), rows + borrowed, default))
    return table


def _row(variant: str, paper: str, rows: Sequence[dict], default: Sequence[dict]) -> dict:
    table = cells(rows)
    envs = sorted({r["scenario"] for r in rows if r["strategy"] == "proposed"})
    proposed = [r for r in rows if r["strategy"] == "proposed"]
    times, gaps, holds = [], [], {"yes": 0, "no": 0, "n/a": 0}
    for env in envs:
        trio = tuple(table.get((env, s)) for s in ("ideal", "proposed", "ugv_alone"))
        if trio[1] is not None and trio[1].reached:
            times.append(trio[1].time)
        bound, gap = bound_and_gap(*trio)
        holds[bound] += 1
        if gap is not None:
            gaps.append(gap)
    t_f, g = stats.mean_interval(times), stats.mean_interval(gaps)
    delta = stats.mean_interval(_paired_differences(proposed, default))
    return {
        "variant": variant,
        "paper": paper,
        "environments": len(envs),
        "runs": len(proposed),
        "failures": sum(r["outcome"] != "reached" for r in proposed),
        "hazard_entries": sum(int(r["hazard_entries"]) > 0 for r in proposed),
        "mean_t_f_s": t_f.value,
        "t_f_low_s": t_f.low,
        "t_f_high_s": t_f.high,
        "t_f_environments": t_f.n,
        "bound_holds": holds["yes"],
        "bound_fails": holds["no"],
        "mean_g": g.value,
        "g_low": g.low,
        "g_high": g.high,
        "g_environments": g.n,
        "delta_to_default_s": delta.value,
        "delta_low_s": delta.low,
        "delta_high_s": delta.high,
        "delta_pairs": delta.n,
    }


def _paired_differences(rows: Sequence[dict], default: Sequence[dict]) -> list[float]:
    """T_f − T_f(default) (s) for each (environment, seed) both reached."""
    mine = _reached_times(rows)
    theirs = _reached_times(default)
    return [mine[k] - theirs[k] for k in sorted(set(mine) & set(theirs))]


def _reached_times(rows: Sequence[dict]) -> dict[tuple[str, int], float]:
    return {
        (r["scenario"], int(r["seed"])): float(r["mission_time_s"])
        for r in rows
        if r["strategy"] == "proposed" and r["outcome"] == "reached"
    }


def _csv(table: Sequence[dict]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=ABLATION_COLUMNS)
    writer.writeheader()
    for row in table:
        writer.writerow({k: _round(v) for k, v in row.items()})
    return buf.getvalue()


def _round(value):
    return round(value, 3) if isinstance(value, float) and math.isfinite(value) else value


def ablation_markdown(table: Sequence[dict], seeds: int) -> str:
    """The ablation table (Markdown): one line per variant, the default first."""
    lines = [
        "# Ablation: each switch flipped back to the paper's choice",
        "",
        f"Proposed over {table[0]['environments']} environments × {seeds} seeds per variant. "
        "T_f is the mean over the environments whose seeds all reached the goal, with its "
        "95 % t interval across environments; the bound T*_f ≤ T_f ≤ T̂_f is judged on each "
        "environment's seed means (T*_f, T̂_f of the variant's own UGV where the switch "
        "changes it); G is the mean gap closure with its 95 % interval; Δ is the mean "
        "paired difference of T_f to the default over the (environment, seed) pairs both "
        "reached, with its 95 % interval.",
        "",
        "| variant | the paper | T_f (s) | failed | water | bound holds | G | Δ to default (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in table:
        t_f = stats.Interval(
            row["mean_t_f_s"], row["t_f_low_s"], row["t_f_high_s"], row["t_f_environments"]
        )
        g = stats.Interval(row["mean_g"], row["g_low"], row["g_high"], row["g_environments"])
        delta = stats.Interval(
            row["delta_to_default_s"], row["delta_low_s"], row["delta_high_s"], row["delta_pairs"]
        )
        judged = row["bound_holds"] + row["bound_fails"]
        lines.append(
            f"| {row['variant']} | {row['paper']} | {t_f.plus_minus()} | "
            f"{row['failures']}/{row['runs']} | {row['hazard_entries']} | "
            f"{row['bound_holds']}/{judged} | {g.bracket()} | "
            f"{'–' if row['variant'] == DEFAULT_VARIANT else delta.plus_minus()} |"
        )
    return "\n".join(lines) + "\n"
