"""The ``sos-mj`` command line.

Every user error ends as one line ``error: …`` on stderr and exit code 2.
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Sequence

from sos_mj.render import video


class UsageError(Exception):
    """A problem with the user's input; printed as ``error: <message>``."""


def _cmd_validate(args: argparse.Namespace) -> int:
    from sos_mj.sim.scenario import ScenarioError, load_scenario

    try:
        scen = load_scenario(args.path)
    except ScenarioError as err:
        raise UsageError(
            str(err) if str(err).startswith(str(args.path)) else f"{args.path}: {err}"
        ) from None
    print(scen.info.summary())
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from sos_mj.experiments.demo import run_demo

    out = run_demo(out=args.out, duration=args.duration)
    print(f"wrote {out}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from sos_mj.sim import paths

    parser = argparse.ArgumentParser(prog="sos-mj", description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("validate", help="check a scenario file and summarise it")
    p.add_argument("path")
    p.set_defaults(func=_cmd_validate)

    p = sub.add_parser("demo", help="render the demo video")
    p.add_argument(
        "--out", default=paths.RENDERS / "demo.mp4", help="video path (default renders/demo.mp4)"
    )
    p.add_argument(
        "--duration", type=_positive_float, default=8.0, help="simulated seconds (default 8)"
    )
    p.set_defaults(func=_cmd_demo)
    return parser


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be positive: {text!r}")
    return value


def main(argv: Sequence[str] | None = None) -> int:
    video.ensure_egl()
    parser = build_parser()
    # argparse's own usage errors already print one line and exit 2
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING, format="%(message)s"
    )
    try:
        return args.func(args)
    except UsageError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except video.RenderUnavailable as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
