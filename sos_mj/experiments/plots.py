"""Figures: a mission's ΔX(t) (Fig. 7) and top-down paths, and the campaign's bars (Fig. 8).

Everything draws on matplotlib's object API with an explicit Agg canvas (no
display, pyplot's global state left alone) and is written atomically, as PNG
and, beside it under the same stem, as PDF (vector).

The UAV-specific parts are data-driven: they appear when the mission record
carries them, and are left out (with a log line) when it does not. A record
carries them as

``delta_x``        (n, 2) [t s, ΔX s]: the difference metric of eq. 13;
``uav_trajectory`` (n, ≥3) [t s, x m, y m, …]: the UAV's path;
events ``self_trigger`` / ``event_trigger``: trigger times, marked on both plots;
events ``hazard_predicted`` / ``particle_split``: marked on the ΔX plot;
events ``uav_state`` (detail: the new state): shaded bands on the ΔX plot;

each looked up as an attribute of the result, then in its ``series`` mapping
(if any), then in its JSON dict (see :func:`record_series`).
"""

from __future__ import annotations

import io
import logging
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from sos_mj.experiments import stats
from sos_mj.files import write_bytes_atomic
from sos_mj.mapping.truth import grid_spec_for, terrain_truth
from sos_mj.scenario.semantics import ScenarioInfo

log = logging.getLogger(__name__)

TRIGGER_EVENTS = ("self_trigger", "event_trigger")
MARK_EVENTS = ("hazard_predicted", "particle_split")
# Terrain classes FREE, OBSTACLE, MUD, WATER as drawn on the path plot (mud and water as in
# the videos: earth-brown and blue)
_TERRAIN_RGB = np.array(
    [[0.97, 0.97, 0.95], [0.19, 0.2, 0.21], [0.72, 0.55, 0.38], [0.55, 0.7, 0.95]]
)
_TERRAIN_NAMES = ("free", "obstacle", "mud", "water")
FAILURE_MARKS = {"hazard": "H", "timeout": "T", "unreachable": "U"}
FAILURE_NAMES = {"H": "hazard", "T": "timeout", "U": "unreachable"}
FAILURE_LABEL_STEP = 0.07  # of the tallest time, between the heights of failure labels
FAILURE_LABEL_IN = 0.3  # in, a "10H" failure label's width with its box at 7 pt (0.25) and a gap
VECTOR_SUFFIX = ".pdf"  # every figure is written as PNG and as this vector format


# ---------------------------------------------------------------------- record access


def record_series(result, name: str) -> np.ndarray | None:
    """The series ``name`` (n, k) float of a result or JSON dict, or None where it has none."""
    candidates = [getattr(result, name, None)]
    series = getattr(result, "series", None)
    if isinstance(result, Mapping):
        candidates += [result.get(name), (result.get("series") or {}).get(name)]
    elif isinstance(series, Mapping):
        candidates.append(series.get(name))
    for value in candidates:
        if value is not None and len(value):
            return np.asarray(value, dtype=float).reshape(len(value), -1)
    return None


def record_events(result) -> list[tuple[float, str, str]]:
    """(t s, kind, detail) of every event of a result or JSON dict."""
    events = result["events"] if isinstance(result, Mapping) else result.events
    out = []
    for e in events:
        if isinstance(e, Mapping):
            out.append((float(e["t"]), str(e["kind"]), str(e.get("detail", ""))))
        else:
            out.append((float(e.t), e.kind, e.detail))
    return out


def event_times(result, kinds: Sequence[str]) -> dict[str, list[float]]:
    """Times (s) of the events of each kind in ``kinds`` (kinds without events left out)."""
    times: dict[str, list[float]] = {}
    for t, kind, _ in record_events(result):
        if kind in kinds:
            times.setdefault(kind, []).append(t)
    return times


# ---------------------------------------------------------------------- mission figures


def mission_plots(result, info: ScenarioInfo, out_dir: str | Path) -> list[Path]:
    """Write ``paths.png`` and, when the record has ΔX data, ``delta_x.png`` (each with its
    PDF); return them, PNG before PDF."""
    out_dir = Path(out_dir)
    stem = f"{result.scenario}_{result.strategy}_s{result.seed}"
    written = [plot_paths(result, info, out_dir / f"{stem}_paths.png")]
    delta = plot_delta_x(result, out_dir / f"{stem}_delta_x.png")
    if delta is None:
        log.info("no ΔX data in the %s record: delta_x plot skipped", result.strategy)
    else:
        written.append(delta)
    return [path for png in written for path in (png, vector_path(png))]


def vector_path(png: str | Path) -> Path:
    """The vector twin of a figure written as ``png``."""
    return Path(png).with_suffix(VECTOR_SUFFIX)


def plot_delta_x(result, out: str | Path, threshold: float | None = None) -> Path | None:
    """Fig. 7: ΔX(t) over the whole mission with the trigger times marked; None (nothing
    written) without ΔX data. ``threshold``: δ_X (s) drawn as a line (default: TriggerParams)."""
    fig = delta_x_figure(result, threshold)
    return None if fig is None else _save(fig, out)


def delta_x_figure(result, threshold: float | None = None):
    """The figure of :func:`plot_delta_x` (None without ΔX data)."""
    series = record_series(result, "delta_x")
    if series is None:
        return None
    if threshold is None:
        from sos_mj.planning.triggers import TriggerParams

        threshold = TriggerParams().delta_x
    end = max(float(result.mission_time_s), float(series[:, 0].max()))
    fig, ax = _figure(8.0, 3.6)
    _uav_state_bands(ax, result, end)
    ax.plot(series[:, 0], series[:, 1], color="#1f77b4", lw=1.6, label=r"$\Delta_X$")
    ax.axhline(threshold, color="k", ls="--", lw=0.9, label=rf"$\delta_X$ = {threshold:g} s")
    styles = {"self_trigger": ("#d62728", "-"), "event_trigger": ("#ff7f0e", "--")}
    styles |= {"hazard_predicted": ("#9467bd", ":"), "particle_split": ("#2ca02c", ":")}
    for kind, times in event_times(result, TRIGGER_EVENTS + MARK_EVENTS).items():
        color, ls = styles[kind]
        for i, t in enumerate(times):
            ax.axvline(
                t, color=color, ls=ls, lw=1.2, label=kind.replace("_", " ") if i == 0 else None
            )
    ax.axvline(end, color="k", lw=1.2, label=f"end: {result.outcome}")
    last = float(series[:, 0].max())
    if last < end - 1.0:
        ax.annotate(
            r"no $\Delta_X$ after this",
            (last, float(series[-1, 1])),
            xytext=(6, 8),
            textcoords="offset points",
            fontsize=8,
            color="#1f77b4",
        )
    # a mission that ends where it starts (goal within tolerance) still gets a time axis
    ax.set_xlim(0.0, max(end, 1.0) * 1.01)
    ax.set_xlabel("mission time (s)")
    ax.set_ylabel(r"$\Delta_X$ (s)")
    ax.set_title(f"difference metric, {result.strategy} on {result.scenario} (seed {result.seed})")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)
    return fig


def plot_paths(result, info: ScenarioInfo, out: str | Path) -> Path:
    """Top-down truth map with the UGV's path, the UAV's (if any), reroute and trigger points."""
    return _save(paths_figure(result, info), out)


def paths_figure(result, info: ScenarioInfo):
    """The figure of :func:`plot_paths`; its legend names the terrain shown."""
    spec = grid_spec_for(info, 0.05)
    classes, _ = terrain_truth(info, spec)
    x0, x1, y0, y1 = spec.bounds
    width, depth = x1 - x0, y1 - y0
    fig, ax = _figure(9.5, max(3.0, 8.0 * depth / width + 0.8))
    ax.imshow(
        _TERRAIN_RGB[classes], origin="lower", extent=(x0, x1, y0, y1), interpolation="nearest"
    )
    traj = np.asarray(result.trajectory)
    ax.plot(traj[:, 1], traj[:, 2], color="#ff7f0e", lw=2.0, label="UGV")
    uav = record_series(result, "uav_trajectory")
    if uav is not None:
        ax.plot(uav[:, 1], uav[:, 2], color="#17becf", lw=1.2, ls="--", label="UAV")
    reroutes = event_times(result, ("waypoints",)).get("waypoints", [])
    if reroutes:
        style = dict(marker="D", s=40, color="#2ca02c", zorder=5, label="reroute")
        _mark_ugv_at(ax, traj, reroutes, **style)
    for kind, times in event_times(result, TRIGGER_EVENTS).items():
        label = kind.replace("_", " ")
        _mark_ugv_at(ax, traj, times, marker="*", s=90, color="#d62728", zorder=6, label=label)
    ax.scatter(
        *info.start[:2], marker="o", s=60, color="#1f77b4", edgecolor="k", label="start", zorder=7
    )
    ax.scatter(*info.goal, marker="X", s=80, color="#1f77b4", edgecolor="k", label="goal", zorder=7)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(
        f"{result.strategy} on {result.scenario}: {result.outcome} after "
        f"{result.mission_time_s:.1f} s"
    )
    from matplotlib.patches import Patch

    present = [0, *sorted({int(c) for c in np.unique(classes)} - {0})]
    terrain = [
        Patch(facecolor=_TERRAIN_RGB[c], edgecolor="k", lw=0.5, label=_TERRAIN_NAMES[c])
        for c in present
    ]
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(
        handles=handles + terrain,
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        fontsize=8,
        borderaxespad=0.0,
    )
    return fig


def _mark_ugv_at(ax, traj: np.ndarray, times: Sequence[float], **style) -> None:
    """Markers where the UGV was at ``times`` (s) along the trajectory (n, 4)."""
    pts = _ugv_at(traj, times)
    ax.scatter(pts[:, 0], pts[:, 1], edgecolor="k", **style)


def _ugv_at(traj: np.ndarray, times: Sequence[float]) -> np.ndarray:
    """UGV positions (k, 2) m at ``times`` (s), interpolated along the trajectory (n, 4)."""
    t = np.asarray(times, dtype=float)
    return np.stack([np.interp(t, traj[:, 0], traj[:, 1]), np.interp(t, traj[:, 0], traj[:, 2])], 1)


def _uav_state_bands(ax, result, t_end: float) -> None:
    # the detail is "state: reason"; the band is the state
    changes = [(t, d.split(":")[0]) for t, kind, d in record_events(result) if kind == "uav_state"]
    if not changes:
        return
    names = sorted({d for _, d in changes})
    colors = {n: f"C{i % 10}" for i, n in enumerate(names)}
    ends = [t for t, _ in changes[1:]] + [max(t_end, changes[-1][0])]
    labelled = set()
    for (t0, state), t1 in zip(changes, ends, strict=True):
        label = None if state in labelled else state
        labelled.add(state)
        ax.axvspan(t0, t1, color=colors[state], alpha=0.12, lw=0, label=label)


# ---------------------------------------------------------------------- campaign figure


def plot_fig8(rows: Sequence[Mapping], strategies: Sequence[str], out: str | Path) -> Path:
    """Write :func:`fig8_figure` to ``out`` (and its PDF)."""
    return _save(fig8_figure(rows, strategies), out)


def fig8_figure(rows: Sequence[Mapping], strategies: Sequence[str]):
    """Fig. 8: mission time per environment, one bar per strategy, about 2:1.

    rows: results.csv rows (scenario, strategy, outcome, mission_time_s). A bar
    is the mean time of the runs that reached the goal, with the half width of its
    95 % t interval over the seeds as an error bar where there are two or more. A failed
    run is no bar: a red cross on the axis in its strategy's slot, labelled H
    (hazard), T (timeout) or U (unreachable) with the count of failed seeds; labels of
    neighbouring slots take turns at up to three heights where the slots are narrow.
    """
    envs = sorted({r["scenario"] for r in rows})
    fig, ax = _figure(10.0, 5.0)
    n = max(1, len(strategies))
    width = 0.8 / n
    failed_letters: set[str] = set()
    top = max([float(r["mission_time_s"]) for r in rows] + [1.0])
    levels = _label_levels(fig, ax, len(envs) * n)
    for j, strategy in enumerate(strategies):
        for i, env in enumerate(envs):
            runs = [r for r in rows if r["scenario"] == env and r["strategy"] == strategy]
            if not runs:
                continue
            x = i - 0.4 + width * (j + 0.5)
            times = [float(r["mission_time_s"]) for r in runs if r["outcome"] == "reached"]
            if times:
                err = stats.mean_interval(times).half_width if len(times) >= 2 else None
                ax.bar(
                    x,
                    float(np.mean(times)),
                    width,
                    yerr=err,
                    capsize=1.5 if err is not None else 0,
                    error_kw={"lw": 0.8},
                    color=f"C{j}",
                    label=strategy if strategy not in ax.get_legend_handles_labels()[1] else None,
                )
            marks = "".join(FAILURE_MARKS.get(r["outcome"], "") for r in runs)
            if marks:
                failed_letters.update(marks)
                ax.scatter(
                    x, 0.0, marker="X", s=70, color="#d62728", edgecolor="k", lw=0.6,
                    zorder=6, clip_on=False,
                )  # fmt: skip
                level = 0.04 + FAILURE_LABEL_STEP * ((i * n + j) % levels)
                ax.text(
                    x, level * top, _count_marks(marks), ha="center", va="bottom", fontsize=7,
                    color="#d62728", fontweight="bold", zorder=7,
                    bbox={"facecolor": "white", "edgecolor": "#d62728", "lw": 0.5, "pad": 1.0},
                )  # fmt: skip
    for j, strategy in enumerate(strategies):  # strategies without a successful bar
        if strategy not in ax.get_legend_handles_labels()[1]:
            ax.bar(np.nan, np.nan, width, color=f"C{j}", label=strategy)
    if failed_letters:
        names = ", ".join(f"{c} {FAILURE_NAMES[c]}" for c in sorted(failed_letters))
        ax.scatter(
            [], [], marker="X", s=70, color="#d62728", edgecolor="k", lw=0.6,
            label=f"failed ({names})",
        )  # fmt: skip
    ax.set_xlim(-0.6, len(envs) - 0.4)
    ax.set_ylim(0.0, top * 1.12)
    ax.set_xticks(range(len(envs)))
    ax.set_xticklabels([_short(e) for e in envs], rotation=45, ha="right", fontsize=9)
    ax.set_xlabel("environment")
    ax.set_ylabel("mission time (s)")
    ax.set_title("mission completion time per environment")
    ax.grid(axis="y", alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda k: labels[k].startswith("failed"))
    ax.legend(
        [handles[k] for k in order],
        [labels[k] for k in order],
        fontsize=9,
        ncols=len(strategies) + (1 if failed_letters else 0),
        loc="lower center",
        bbox_to_anchor=(0.5, 1.06),
        frameon=False,
    )
    return fig


def _label_levels(fig, ax, slots: int) -> int:
    """Heights the failure labels take in turn, slot by slot, so that two at one height lie
    at least a label's width apart: at 20 environments × 4 strategies a slot is narrower
    than its "10H" label (three heights), with a few environments one height does."""
    slot_in = ax.get_position().width * fig.get_figwidth() / max(slots, 1)
    return max(1, min(3, math.ceil(FAILURE_LABEL_IN / slot_in)))


def _count_marks(marks: str) -> str:
    """``HHT`` → ``2H T``: failure letters with their counts, short enough for a bar's slot."""
    counts = {c: marks.count(c) for c in dict.fromkeys(marks)}
    return " ".join(f"{n}{c}" if n > 1 else c for c, n in counts.items())


def _short(env: str) -> str:
    """``env07_hazard_slalom`` → ``env07``; other names unchanged."""
    head = env.split("_")[0]
    return head if head.startswith("env") and head[3:].isdigit() else env


# ---------------------------------------------------------------------- plumbing


def _figure(width: float, height: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.subplots()


def _save(fig, out: str | Path, dpi: int = 150) -> Path:
    """Write ``fig`` as PNG to ``out`` and as PDF beside it, each atomically; returns ``out``."""
    out = Path(out)
    for path, fmt in ((out, "png"), (vector_path(out), VECTOR_SUFFIX[1:])):
        buffer = io.BytesIO()
        fig.savefig(
            buffer, dpi=dpi, format=fmt, metadata={"CreationDate": None} if fmt == "pdf" else None
        )
        write_bytes_atomic(path, buffer.getvalue())
        log.info("wrote %s", path)
    return out
