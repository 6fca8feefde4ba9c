"""Small scenario files and parser lookups shared by the CLI tests."""

import argparse
from pathlib import Path


def quick_scenario(folder: Path) -> Path:
    """A valid scenario whose mission ends at once (the goal within tolerance of the start)."""
    path = folder / "quick.xml"
    path.write_text(
        '<mujoco model="quick"><worldbody><geom name="floor" type="plane" size="4 3 0.1"/>'
        '<site name="start" pos="-1 0 0"/><site name="goal" pos="-0.9 0 0"/></worldbody></mujoco>'
    )
    return path


def subcommands(parser: argparse.ArgumentParser) -> argparse._SubParsersAction:
    """The parser's one subcommand action: ``.choices`` maps each command to its parser."""
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return sub
