"""The ``sos-mj`` command line.

Every user error ends as one line ``error: …`` on stderr and exit code 2, I/O
failures included; every output is checked before the work starts (see
:mod:`sos_mj.files`). Ctrl-C prints one line saying what was kept
and exits 130.
"""

from __future__ import annotations

from sos_mj.gl import choose_backend

choose_backend()  # before anything imports mujoco

import argparse  # noqa: E402
import io  # noqa: E402
import logging  # noqa: E402
import os  # noqa: E402
import signal  # noqa: E402
import sys  # noqa: E402
import threading  # noqa: E402
from collections.abc import Sequence  # noqa: E402
from pathlib import Path  # noqa: E402


class UsageError(Exception):
    """A problem with the user's input; printed as ``error: <message>``."""


# what an interrupted command leaves behind, for its one line on Ctrl-C
_kept = ["nothing was written"]

MAX_FPS = 120.0  # video frames per simulated second: at most this many
MIN_FPS = 1.0
MAX_PIXELS = (1920, 1080)  # one view of a video; the worlds' offscreen buffer


def _output(path, suffix: str | None = None) -> Path:
    """Check an output file before the work: UsageError (one line) if it cannot be written."""
    from sos_mj.files import OutputError, check_output

    try:
        return check_output(path, suffix)
    except OutputError as err:
        raise UsageError(str(err)) from None


def _output_dir(path, create: bool = True) -> Path:
    from sos_mj.files import OutputError, check_output_dir

    try:
        return check_output_dir(path, create=create)
    except OutputError as err:
        raise UsageError(str(err)) from None


def _cmd_validate(args: argparse.Namespace) -> int:
    from sos_mj.mapping.truth import grid_spec_for, missed_feature_warnings
    from sos_mj.scenario.format import ScenarioError
    from sos_mj.scenario.load import load_scenario

    try:
        scen = load_scenario(args.path)
    except ScenarioError as err:
        raise UsageError(str(err)) from None
    print(scen.info.summary())
    spec = grid_spec_for(scen.info)
    for warning in missed_feature_warnings(scen.info, spec):
        print(f"warning: {warning}")
    return 0


def _cmd_generate(args: argparse.Namespace) -> int:
    from sos_mj.experiments.generate import generate_scenario
    from sos_mj.scenario.generate import GenerationError, write_scenario
    from sos_mj.scenario.load import load_scenario

    out = _output(args.output)
    if args.tries is not None and not args.challenge:
        raise UsageError("--tries needs --challenge")
    options = dict(
        n_obstacles=args.obstacles,
        n_mud=args.mud,
        n_water=args.water,
        relief=args.relief,
        name=args.name,
    )
    verdict = None
    try:
        if args.challenge:
            from sos_mj.experiments.challenge import DEFAULT_TRIES, generate_challenge

            tries = DEFAULT_TRIES if args.tries is None else args.tries
            found = generate_challenge(args.seed, args.size, tries=tries, **options)
            text, verdict = found.text, f"seed {found.seed}: {found.verdict.describe()}"
        else:
            text = generate_scenario(args.seed, args.size, **options)
    except (ValueError, GenerationError) as err:
        raise UsageError(str(err)) from None
    try:
        write_scenario(text, out)
    except OSError as err:
        raise UsageError(f"{out}: {err.strerror or err}") from None
    print(load_scenario(out).info.summary())
    if verdict:
        print(f"informative: {verdict}")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from sos_mj.experiments.run import RunError, run_mission
    from sos_mj.mission.runner import MissionConfig

    config = MissionConfig(radio_loss=args.radio_loss, uav_fail_at=args.uav_fail_at)
    written = []
    if args.json:
        _output(args.json)
    if args.video:
        _output(args.video, ".mp4")
    if args.plot:
        _output_dir(args.plot)
    if args.bag:
        _output(args.bag, ".mcap")
    if args.port is not None and not args.foxglove:
        raise UsageError("--port needs --foxglove")
    try:
        if args.bag or args.foxglove:
            return _run_with_topics(args, config)
        profile = args.profile
        if args.video or args.plot:
            from sos_mj.experiments.record import run_recorded
            from sos_mj.render.recorder import VideoOptions

            options = VideoOptions(view=args.view, fps=args.fps, size=args.size)
            result, written = run_recorded(
                args.path,
                args.strategy,
                args.seed,
                config,
                video=args.video,
                video_options=options,
                plot_dir=args.plot,
                profile=profile,
                uav_settings=args.uav_param,
            )
        else:
            result = run_mission(
                args.path,
                args.strategy,
                args.seed,
                config,
                profile=profile,
                uav_settings=args.uav_param,
            )
        return _report_run(args, result, written)
    except RunError as err:
        raise UsageError(str(err)) from None


def _report_run(args: argparse.Namespace, result, written) -> int:
    """Write ``--json`` (RunError if it cannot be), print the summary and what was written."""
    from sos_mj.experiments.run import write_json

    if args.json:
        write_json(result, args.json)
    print(result.summary())
    for path in written:
        print(f"wrote {path}")
    return 0


def _run_with_topics(args: argparse.Namespace, config) -> int:
    """``run`` with ``--bag`` and/or ``--foxglove`` (and the video and plots if asked)."""
    from sos_mj.experiments.run import RunError
    from sos_mj.interop.live import DEFAULT_PORT
    from sos_mj.interop.record import run_with_topics
    from sos_mj.render.recorder import VideoOptions

    def announce(server) -> None:
        print(f"streaming to Foxglove at {server.url} (Ctrl-C to stop)", flush=True)

    try:
        result, written, _ = run_with_topics(
            args.path,
            args.strategy,
            args.seed,
            config,
            bag=args.bag,
            live_port=(DEFAULT_PORT if args.port is None else args.port) if args.foxglove else None,
            on_live=announce,
            video=args.video,
            video_options=VideoOptions(view=args.view, fps=args.fps, size=args.size),
            plot_dir=args.plot,
            profile=args.profile,
            uav_settings=args.uav_param,
        )
        return _report_run(args, result, written)
    except RunError as err:
        raise UsageError(str(err)) from None


def _cmd_calibrate(args: argparse.Namespace) -> int:
    from sos_mj.interop.calibrate import CalibrationError, write_calibration
    from sos_mj.scenario.format import ScenarioError

    bag = Path(args.bag)
    if not bag.is_file():
        raise UsageError(f"{bag}: no such file")
    out = _output_dir(args.out)
    for name in ("calibration.json",):
        if (out / name).exists():
            _output(out / name)
    try:
        cal, written = write_calibration(bag, args.scenario, out)
    except (CalibrationError, ScenarioError) as err:
        raise UsageError(str(err)) from None
    for p in cal.patches:
        print(f"{p.name}: C_t = {p.value:.4f} [{p.low:.4f}, {p.high:.4f}] from {p.windows} windows")
    for p in cal.drive:
        print(f"drive {p.name} = {p.value:.4f} [{p.low:.4f}, {p.high:.4f}] ({p.windows} windows)")
    if cal.unobserved:
        print(f"not crossed in the log (kept as in the scenario): {', '.join(cal.unobserved)}")
    for path in written:
        print(f"wrote {path}")
    return 0


def _report_ablation(report) -> int:
    print(
        f"{report.ran} runs made, {report.skipped} already done; wrote {report.results}, "
        f"{report.csv} and {report.markdown}"
    )
    if report.errors:
        first = report.errors[0]
        raise UsageError(
            f"{len(report.errors)} runs failed with an error (first: {first['scenario']} "
            f"{first['strategy']} seed {first['seed']}: {first['reason']})"
        )
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from sos_mj.experiments.ablation import run_ablation
    from sos_mj.experiments.bench import CampaignOptions, run_campaign
    from sos_mj.experiments.run import RunError
    from sos_mj.mission.runner import MissionConfig

    strategies = None
    if args.strategies is not None:
        strategies = tuple(s.strip() for s in args.strategies.split(",") if s.strip())
    out = _output_dir(args.out)
    for name in ("results.csv", "summary.md", "fig8.png", "ablation.csv", "ablation.md"):
        if (out / name).exists():
            _output(out / name)
    try:
        options = CampaignOptions(
            profile=args.profile,
            strategies=strategies,
            seeds=args.seeds,
            workers=args.workers,
            ray=args.ray is not None,
            ray_address=None if args.ray in (None, "local") else args.ray,
            config=MissionConfig(radio_loss=args.radio_loss) if args.radio_loss else None,
            uav_settings=tuple(args.uav_param),
        )
        _kept[0] = f"{out / 'results.csv'} keeps the finished runs; run again to resume"
        if args.ablate:
            return _report_ablation(run_ablation(args.suite, args.out, options))
        report = run_campaign(args.suite, args.out, options)
    except RunError as err:
        raise UsageError(str(err)) from None
    print(
        f"{report.ran} runs made, {report.skipped} already done; wrote {report.results}, "
        f"{report.summary} and {report.figure}"
    )
    if report.errors:  # the others ran; the exit code says some did not
        first = report.errors[0]
        raise UsageError(
            f"{len(report.errors)} of {len(report.rows)} runs failed with an error, listed in "
            f"{report.summary} (first: {first['scenario']} {first['strategy']} seed "
            f"{first['seed']}: {first['reason']})"
        )
    return 0


def _cmd_survey(args: argparse.Namespace) -> int:
    from sos_mj.experiments.survey import run_survey, save_png
    from sos_mj.scenario.format import ScenarioError
    from sos_mj.sensing.camera import RenderUnavailable

    if args.json:
        _output(args.json)
    if args.png:
        _output(args.png, ".png")
    try:
        report, estimate, truth = run_survey(args.path, backend=args.backend)
    except ScenarioError as err:
        raise UsageError(str(err)) from None
    except RenderUnavailable as err:
        raise UsageError(str(err)) from None
    from sos_mj.files import write_bytes_atomic, write_json_atomic

    if args.json:
        write_json_atomic(Path(args.json), report)
    if args.png:
        # drawn into memory, then written whole to exactly that name (a full disk leaves no
        # 0-byte file)
        buf = io.BytesIO()
        save_png(estimate, truth, buf)
        write_bytes_atomic(args.png, buf.getvalue())
    scores = ", ".join(
        f"{name} P={c['precision'] if c['precision'] is None else round(c['precision'], 3)}"
        f" R={c['recall'] if c['recall'] is None else round(c['recall'], 3)}"
        for name, c in report["classes"].items()
    )
    print(f"{report['scenario']}: coverage {report['coverage']:.3f}; {scores}")
    return 0


def _check_parent(path: Path) -> None:
    _output(path)  # the folder exists and takes a file; the path is no directory or device


def _cmd_preview(args: argparse.Namespace) -> int:
    from sos_mj.render.preview import PreviewOptions, render_preview
    from sos_mj.scenario.format import ScenarioError

    out = Path(args.png)
    _check_parent(out)
    try:
        written = render_preview(args.path, out, PreviewOptions(size=args.size))
    except ScenarioError as err:
        raise UsageError(str(err)) from None
    except OSError as err:
        raise UsageError(f"{out}: {err.strerror or err}") from None
    print(f"wrote {written}")
    return 0


def _cmd_view(args: argparse.Namespace) -> int:
    from sos_mj.experiments.run import RunError, check_strategy
    from sos_mj.render.view import ViewError, ViewOptions, view
    from sos_mj.scenario.format import ScenarioError
    from sos_mj.scenario.load import load_scenario

    try:
        if args.strategy is not None:
            check_strategy(args.strategy)
        load_scenario(args.path)  # a bad file is reported before any viewer starts
        options = ViewOptions(
            host=args.host, port=args.port, web=True if args.web else None, seconds=args.seconds
        )

        def announce(live) -> None:
            where = live.url or "the desktop viewer"
            print(f"viewing {Path(args.path).name} at {where} (Ctrl-C to stop)", flush=True)

        result = view(args.path, args.strategy, args.seed, options, announce)
    except (ScenarioError, RunError, ViewError, ValueError) as err:
        raise UsageError(str(err)) from None
    except KeyboardInterrupt:
        return 0
    if result is not None:
        print(result.summary())
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from sos_mj.experiments.demo import HeadlineOptions, run_demo, run_headline
    from sos_mj.experiments.run import RunError, resolve_method

    try:
        resolve_method(args.profile)
    except RunError as err:
        raise UsageError(str(err)) from None
    _output(args.out, ".mp4")
    if args.first_look:
        print(f"wrote {run_demo(out=args.out, duration=args.duration)}")
        return 0
    out, results = run_headline(Path(args.out), HeadlineOptions.for_profile(args.profile))
    for r in results:
        print(f"{r.strategy:>10} on {r.scenario}: {r.outcome} in {r.mission_time_s:.1f} s")
    proposed, alone, _ = results
    if proposed.outcome == alone.outcome == "reached":
        saving = 1.0 - proposed.mission_time_s / alone.mission_time_s
        print(f"the UAV saved {100 * saving:.0f} % of the UGV's mission time")
    print(f"wrote {out}")
    return 0


def _cmd_fidelity(args: argparse.Namespace) -> int:
    from sos_mj.experiments.fidelity import write_report

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"{out}: not a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise UsageError(f"{out}: {err.strerror}") from None
    print(f"wrote {write_report(out)}")
    return 0


# the top-level --help's text, wrapped here so that no line break falls inside a command
HELP_DESCRIPTION = """\
A MuJoCo simulator of a UAV-assisted UGV in unknown terrain (Sherman & Bezzo,
IROS 2024): missions, campaigns, videos and physics reports.
Start with `sos-mj demo`; `sos-mj COMMAND -h` gives a command's options."""


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line ``error: …`` (exit 2), without the usage dump."""

    def error(self, message: str):
        print(f"error: {self.prog}: {message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    from sos_mj.sim import paths

    parser = _Parser(
        prog="sos-mj",
        description=HELP_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    sub = parser.add_subparsers(dest="command", required=True)

    def command(name: str, summary: str) -> argparse.ArgumentParser:
        """A subcommand whose ``-h`` opens with the summary the command list shows."""
        return sub.add_parser(name, help=summary, description=f"{summary[0].upper()}{summary[1:]}.")

    p = command("validate", "check a scenario file and summarise it")
    p.add_argument("path")
    p.set_defaults(func=_cmd_validate)

    p = command("generate", "write a random scenario that always has a safe path")
    p.add_argument(
        "--seed", type=_non_negative_int, required=True, help="the same seed writes the same file"
    )
    p.add_argument("-o", "--output", required=True, help="scenario file to write")
    p.add_argument(
        "--size", type=_size, default=(16.0, 10.0), help="arena WxH in metres (default 16x10)"
    )
    p.add_argument(
        "--obstacles", type=_non_negative_int, default=8, help="number of obstacles (default 8)"
    )
    p.add_argument(
        "--mud", type=_non_negative_int, default=2, help="number of mud patches (default 2)"
    )
    p.add_argument(
        "--water", type=_non_negative_int, default=2, help="number of water pools (default 2)"
    )
    p.add_argument(
        "--relief",
        type=_relief,
        default=0.0,
        metavar="M",
        help="heightfield floor with M metres of gentle relief, 0 to 0.1 (default 0: a plane)",
    )
    p.add_argument("--name", help="the model name (default random_SEED)")
    p.add_argument(
        "--challenge",
        action="store_true",
        help="keep only an informative layout: UGV Alone fails in it or takes at least 1.15 x "
        "the Ideal bound's time (one mission of each per seed tried: SEED, SEED+1, ...)",
    )
    p.add_argument(
        "--tries",
        type=_positive_int,
        metavar="N",
        help="with --challenge: seeds to try before giving up with exit 2 (default 10)",
    )
    p.set_defaults(func=_cmd_generate)

    p = command("run", "run one mission and report it")
    p.add_argument("path", help="scenario file")
    p.add_argument("--strategy", required=True, help="a mission strategy, e.g. ugv_alone, ideal")
    p.add_argument("--seed", default="0", help="non-negative integer (default 0)")
    p.add_argument("--json", help="write the mission record as JSON here")
    p.add_argument("--video", metavar="OUT.mp4", help="film the mission into this mp4")
    p.add_argument(
        "--view",
        choices=("overview", "chase", "both"),
        default="overview",
        help="camera of the video: overview (top-down, default), chase, or both side by side",
    )
    p.add_argument(
        "--fps",
        type=_fps,
        default=30.0,
        help=f"video frames per simulated second, {MIN_FPS:g} to {MAX_FPS:g} (30)",
    )
    p.add_argument(
        "--size",
        type=_pixels,
        default=(640, 480),
        help="video size of one view, WxH px, at most {}x{} (640x480)".format(*MAX_PIXELS),
    )
    p.add_argument("--plot", metavar="DIR", help="write the mission figures (PNG) into this folder")
    _add_profile(p)
    _add_uav_param(p)
    _add_radio_loss(p)
    p.add_argument(
        "--uav-fail-at",
        type=_time,
        default=None,
        metavar="T",
        help="lose the UAV at T s of simulated time; the UGV goes on with what it has",
    )
    p.add_argument(
        "--bag",
        metavar="OUT.mcap",
        help="write the mission's ROS 2 topics into this bag (MCAP storage)",
    )
    p.add_argument(
        "--foxglove",
        action="store_true",
        help="stream the same topics live to Foxglove on 127.0.0.1, at real time",
    )
    p.add_argument(
        "--port", type=_port, default=None, help="port of the --foxglove server (8765; 0: any)"
    )
    p.set_defaults(func=_cmd_run)

    p = command("calibrate", "fit each mud patch's C_t from a ROS 2 bag's commands and odometry")
    p.add_argument("bag", help="ROS 2 bag (MCAP) with odometry and velocity commands")
    p.add_argument("--scenario", required=True, help="the scenario file the log was driven on")
    p.add_argument(
        "--out",
        default="calibration",
        help="output folder (default ./calibration): calibration.json, fitted scenario, sysid/",
    )
    p.set_defaults(func=_cmd_calibrate)

    p = command("bench", "run a campaign: every scenario x strategy x seed (Fig. 8)")
    p.add_argument(
        "suite",
        nargs="?",
        default=paths.SCENARIOS / "suite",
        help="folder of scenario files, or one scenario file (default scenarios/suite)",
    )
    p.add_argument(
        "--strategies",
        help="comma-separated (default: those of proposed,ugv_alone,ideal,uav_explore that exist)",
    )
    p.add_argument(
        "--seeds", type=_positive_int, default=1, help="seeds 0 .. K-1 per run (default 1)"
    )
    p.add_argument("--out", default="bench", help="output folder (default ./bench)")
    _add_profile(p)
    _add_uav_param(p)
    p.add_argument(
        "--ablate",
        action="store_true",
        help="run Proposed with each of the default's switches flipped back to the paper's "
        "choice, one at a time; write ablation.csv and ablation.md",
    )
    _add_radio_loss(p)
    p.add_argument(
        "--workers",
        type=_positive_int,
        default=os.cpu_count() or 1,
        help="parallel processes, or the CPUs of a local Ray instance (default: all cores)",
    )
    p.add_argument(
        "--ray",
        nargs="?",
        const="local",
        metavar="ADDRESS",
        help="run the missions as Ray tasks: a local instance, or the cluster at ADDRESS",
    )
    p.set_defaults(func=_cmd_bench)

    p = command("survey", "fly the UAV over the arena and score its map")
    p.add_argument("path", help="scenario file")
    p.add_argument("--json", help="write the report as JSON here")
    p.add_argument("--png", help="write the map beside the truth as PNG here")
    p.add_argument(
        "--backend",
        choices=("render", "ray"),
        default="render",
        help="camera backend: render (EGL, default) or ray (GL-free ray casting)",
    )
    p.set_defaults(func=_cmd_survey)

    p = command(
        "preview", "render a scenario's world top-down and in perspective, without a mission"
    )
    p.add_argument("path", help="scenario file")
    p.add_argument("--png", required=True, metavar="OUT", help="PNG file to write")
    p.add_argument(
        "--size", type=_pixels, default=(640, 480), help="size of each view, WxH px (640x480)"
    )
    p.set_defaults(func=_cmd_preview)

    p = command(
        "view", "live view of a scenario's world, or of a running mission, in MuJoCo Studio"
    )
    p.add_argument("path", help="scenario file")
    p.add_argument("--strategy", help="run a mission of this strategy in the view")
    p.add_argument("--seed", default="0", help="non-negative integer (default 0)")
    p.add_argument(
        "--port",
        type=_port,
        default=0,
        help="web viewer port (default: the first free one from 8080)",
    )
    p.add_argument(
        "--host",
        default="127.0.0.1",
        help="interface the web viewer listens on (default 127.0.0.1: this machine only)",
    )
    p.add_argument("--web", action="store_true", help="the web viewer even where a display exists")
    p.add_argument(
        "--seconds",
        type=_positive_float,
        help="stop after this many seconds (default: run until Ctrl-C)",
    )
    p.set_defaults(func=_cmd_view)

    p = command("demo", "film Proposed beside UGV Alone on a wet dead end (renders/demo.mp4)")
    p.add_argument(
        "--out", default=paths.RENDERS / "demo.mp4", help="video path (default renders/demo.mp4)"
    )
    p.add_argument(
        "--first-look",
        action="store_true",
        help="instead, a short clip of the UGV on a fixed command while the UAV hovers",
    )
    p.add_argument(
        "--duration",
        type=_positive_float,
        default=8.0,
        help="simulated seconds of the --first-look clip (default 8)",
    )
    _add_profile(p)
    p.set_defaults(func=_cmd_demo)

    p = command("fidelity", "measure the physics (mud, timestep, particles, UAV) into a report")
    p.add_argument(
        "--out",
        type=Path,
        default=Path("out/fidelity"),
        help="report folder (default out/fidelity): fidelity.md, fidelity.json, PNG plots",
    )
    p.set_defaults(func=_cmd_fidelity)
    return parser


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must not be negative: {text!r}")
    return value


def _wxh(text: str, cast, what: str):
    """The one ``WxH`` parser: two numbers joined by an x, each read by ``cast``."""
    try:
        width, height = (cast(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH {what}: {text!r}") from None
    return width, height


def _size(text: str) -> tuple[float, float]:
    return _wxh(text, float, "in metres, e.g. 16x10")


def _relief(text: str) -> float:
    from sos_mj.scenario.generate import MAX_RELIEF

    value = _number(text)
    if not 0.0 <= value <= MAX_RELIEF:
        raise argparse.ArgumentTypeError(f"must lie between 0 and {MAX_RELIEF:g} m: {text!r}")
    return value


def _positive_int(text: str) -> int:
    value = _non_negative_int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be positive: {text!r}")
    return value


def _pixels(text: str) -> tuple[int, int]:
    width, height = _wxh(text, int, "pixels, e.g. 640x480")
    if min(width, height) < 16 or width % 2 or height % 2:
        raise argparse.ArgumentTypeError(f"need even sizes of at least 16 px: {text!r}")
    if width > MAX_PIXELS[0] or height > MAX_PIXELS[1]:
        raise argparse.ArgumentTypeError("at most {}x{} px: {!r}".format(*MAX_PIXELS, text))
    return width, height


def _port(text: str) -> int:
    value = _non_negative_int(text)
    if value > 65535:
        raise argparse.ArgumentTypeError(f"must lie in 0..65535: {text!r}")
    return value


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def _positive_float(text: str) -> float:
    value = _number(text)
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be positive and finite: {text!r}")
    return value


def _fps(text: str) -> float:
    value = _positive_float(text)
    if not MIN_FPS <= value <= MAX_FPS:
        raise argparse.ArgumentTypeError(f"must lie between {MIN_FPS:g} and {MAX_FPS:g}: {text!r}")
    return value


def _add_profile(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--profile",
        default="default",
        metavar="NAME",
        help="parameter set: default (our method), paper (the paper's definitions) or lab "
        "(the paper's method with its lab experiments' sensor ranges and speeds)",
    )


def _add_uav_param(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--uav-param",
        type=_setting,
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="set one of the UAV's parameters (sos_mj.agents.uav.UavParams) by name, after "
        "the profile; a dotted name sets a field of the trigger or the camera "
        "(trigger.delta_x, camera.radius); repeatable, e.g. --uav-param unknown_wall_faces=seen",
    )


def _setting(text: str) -> tuple[str, str]:
    name, equals, value = text.partition("=")
    if not (equals and name.strip() and value.strip()):
        raise argparse.ArgumentTypeError(f"must be NAME=VALUE: {text!r}")
    return name.strip(), value.strip()


def _add_radio_loss(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--radio-loss",
        type=_probability,
        default=0.0,
        metavar="P",
        help="lose each radio message between the robots with probability P, 0 <= P <= 1 (0)",
    )


def _probability(text: str) -> float:
    value = _number(text)
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must lie in [0, 1]: {text!r}")
    return value


def _time(text: str) -> float:
    value = _number(text)
    if not 0.0 <= value < float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite time of at least 0 s: {text!r}")
    return value


class _Terminated(KeyboardInterrupt):
    """SIGTERM (a job scheduler, ``timeout``, ``kill``), stopped the way Ctrl-C stops a
    command: the campaign's workers are stopped with it and its finished rows kept."""


def _on_sigterm(signum, frame) -> None:
    _check_it_stops(signum)
    raise _Terminated


SIGINT_RETRY_S = 0.05  # s: how soon a Ctrl-C held back is pressed again
# s: how soon a stop raised is checked to have reached main(), and sent again if it was lost
STOP_CHECK_S = 0.5

# set while no command runs, or once main() has caught its stop: nothing to send again
_stopped = threading.Event()
_stopped.set()


def _on_sigint(signum, frame) -> None:
    """Ctrl-C, held back while it would be lost or garbled.

    An interrupted C extension fails to initialise with an ImportError, which a library
    may swallow (mujoco skips its renderer on ImportError, and the command ran on as if
    no key had been pressed) or which ends as a traceback; and numba's compiler calls
    back into Python through ctypes, which drops an exception raised there. So inside an
    import or a JIT compilation the signal is sent again shortly, until it lands outside.
    """
    if _held_back(frame):
        _later(SIGINT_RETRY_S, os.kill, os.getpid(), signal.SIGINT)
        return
    _check_it_stops(signum)
    raise KeyboardInterrupt


def _later(delay: float, function, *args) -> None:
    timer = threading.Timer(delay, function, args)
    timer.daemon = True
    _timers.append(timer)
    timer.start()


# the signals still to be sent again; cancelled when main() returns, so that no thread
# of ours is left to wake while the interpreter shuts down
_timers: list[threading.Timer] = []


def _cancel_timers() -> None:
    while _timers:
        timer = _timers.pop()
        timer.cancel()
        timer.join()


def _check_it_stops(signum: int) -> None:
    """Send ``signum`` again unless the stop it raises reaches :func:`main`.

    A KeyboardInterrupt raised inside a finaliser (``__del__``, a weakref callback) or a
    C callback is reported as "Exception ignored" and dropped, and the command ran on to
    its end as if no key had been pressed. While the stop is still on its way up (the
    main thread handles it: ``finally`` blocks, context managers closing) it is left to
    arrive, so that cleanup is not interrupted twice.
    """
    if _stopped.is_set():
        return
    main_thread = threading.main_thread().ident

    def check() -> None:
        if _stopped.is_set():
            return
        if _handles_a_stop(sys._current_exceptions().get(main_thread)):
            _later(STOP_CHECK_S, check)
        else:
            os.kill(os.getpid(), signum)

    _later(STOP_CHECK_S, check)


def _handles_a_stop(current) -> bool:
    """Whether the exception a thread handles (``sys._current_exceptions``: an exc_info
    tuple up to Python 3.11, the exception after) is a stop or was raised by one."""
    error = current[1] if isinstance(current, tuple) else current
    while error is not None:
        if isinstance(error, KeyboardInterrupt):
            return True
        error = error.__context__
    return False


# modules where a KeyboardInterrupt is lost or turned into another error
_HOLD_IN = ("importlib", "numba", "llvmlite")


def _held_back(frame) -> bool:
    """Whether a module of :data:`_HOLD_IN` runs on the stack below ``frame``."""
    while frame is not None:
        module = frame.f_globals.get("__name__", "")
        if module.split(".", 1)[0] in _HOLD_IN or frame.f_code.co_filename.startswith(
            "<frozen importlib"
        ):
            return True
        frame = frame.f_back
    return False


def main(argv: Sequence[str] | None = None) -> int:
    _kept[0] = "nothing was written"
    previous = _install(signal.SIGTERM, _on_sigterm), _install(signal.SIGINT, _on_sigint)
    _stopped.clear()
    try:
        return _main(argv)
    except KeyboardInterrupt as stop:
        # set here, not only in finally: the stop is no longer handled once this returns
        _stopped.set()
        terminated = isinstance(stop, _Terminated)
        print(f"{'terminated' if terminated else 'interrupted'}: {_kept[0]}", file=sys.stderr)
        return 128 + signal.SIGTERM if terminated else 130
    finally:
        _stopped.set()
        _cancel_timers()
        for signum, handler in zip((signal.SIGTERM, signal.SIGINT), previous, strict=True):
            if handler is not None:
                signal.signal(signum, handler)


def _install(signum: int, handler):
    """Install ``handler`` for ``signum``; the one it replaces, or None where it is left
    alone: off the main thread (Python allows no handler there: an embedding program keeps
    its own) and for a signal that is ignored (a background job's Ctrl-C; the caller's
    choice), as the console script's entry does while the CLI loads."""
    try:
        if signal.getsignal(signum) is signal.SIG_IGN:
            return None
        return signal.signal(signum, handler)
    except ValueError:
        return None


def _configure_logging(verbose: bool) -> None:
    """Our log at INFO with ``-v`` and WARNING without; every library's log (numpy's and
    matplotlib's warnings, captured from ``warnings`` too) at INFO with ``-v`` and its errors
    alone without, so that stderr holds the one error line. A library is quieted by where
    its record comes from, not by its name: one not foreseen here is quiet as well."""
    others = logging.INFO if verbose else logging.ERROR

    def shown(record: logging.LogRecord) -> bool:
        ours = record.name == "sos_mj" or record.name.startswith("sos_mj.")
        return ours or record.levelno >= others

    handler = logging.StreamHandler()
    handler.setFormatter(logging.Formatter("%(message)s"))
    handler.addFilter(shown)
    logging.basicConfig(level=logging.INFO if verbose else logging.WARNING, handlers=[handler])
    logging.captureWarnings(True)


def _main(argv: Sequence[str] | None) -> int:
    # imported here, not at the top: a Ctrl-C while MuJoCo loads is one line too
    from sos_mj.files import OutputError
    from sos_mj.render import video
    from sos_mj.sim.mujoco_log import route_warnings
    from sos_mj.sim.world import SimulationDiverged

    parser = build_parser()
    args = parser.parse_args(argv)
    _configure_logging(args.verbose)
    route_warnings()
    try:
        return args.func(args)
    except (UsageError, OutputError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except OSError as err:  # an I/O failure the checks could not foresee (a full disk)
        where = f"{err.filename}: " if err.filename else ""
        print(f"error: {where}{err.strerror or err}", file=sys.stderr)
        return 2
    except MemoryError:
        print("error: out of memory", file=sys.stderr)
        return 2
    except video.RenderUnavailable as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except SimulationDiverged as err:  # a physics failure, not the user's input
        print(f"error: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
