"""The README agrees with the code: its CLI table, benchmark rows and switch table, and
every file its links (and the other Markdown files') name exists."""

import argparse
import re
import shlex
from pathlib import Path

from sos_mj import cli
from tests.helpers import subcommands

README = Path(__file__).parents[1] / "README.md"


def table_rows() -> dict[str, str]:
    """command name → the usage cell of each row of the README's CLI table."""
    text = README.read_text(encoding="utf-8")
    section = text[text.index("\n## CLI\n") :]
    rows = {}
    for line in section.splitlines():
        match = re.match(r"\| `sos-mj (\w+)(.*?)` \|", line)
        if match:
            rows[match.group(1)] = match.group(2).replace("\\|", "|")
    return rows


def commands() -> dict[str, argparse.ArgumentParser]:
    return dict(subcommands(cli.build_parser()).choices)


def test_the_table_lists_every_command_once():
    assert sorted(table_rows()) == sorted(commands())


def test_each_row_names_exactly_the_command_s_options_and_positionals():
    for name, usage in table_rows().items():
        actions = [a for a in commands()[name]._actions if not isinstance(a, argparse._HelpAction)]
        flags = set(re.findall(r"(?<![\w-])(-{1,2}[a-z][a-z-]*)", usage))
        for action in actions:
            if action.option_strings:
                assert flags & set(action.option_strings), f"{name}: {action.option_strings}"
        known = {s for a in actions for s in a.option_strings}
        assert flags <= known, f"{name}: the README names {sorted(flags - known)}"
        words = [w.strip("[]") for w in usage.split()]
        after_flag = {i + 1 for i, w in enumerate(words) if w.startswith("-")}
        positionals = [w for i, w in enumerate(words) if i not in after_flag and w.isupper()]
        expected = [a for a in actions if not a.option_strings]
        assert len(positionals) == len(expected), f"{name}: {positionals}"


def test_the_benchmark_rows_are_those_of_the_committed_run():
    """The README quotes benchmarks/particles.json through the benchmark's own table_rows."""
    import importlib.util
    import json

    root = README.parent
    spec = importlib.util.spec_from_file_location(
        "bench_particles", root / "benchmarks" / "particles.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    figures = json.loads((root / "benchmarks" / "particles.json").read_text())
    text = README.read_text(encoding="utf-8")
    for row in module.table_rows(figures):
        assert row in text, row


def test_the_switch_table_is_the_one_the_code_declares():
    """Each deviation from the paper is documented once, in profiles.SWITCHES."""
    from sos_mj.mission.profiles import switch_table

    assert switch_table() in README.read_text(encoding="utf-8")


def markdown_files() -> list[Path]:
    """The project's own Markdown: the README, the notebook, and the models' and
    scenarios' READMEs."""
    root = README.parent
    return [README, *sorted((root / "benchmarks").glob("*.md"))] + sorted(
        p for folder in ("models", "scenarios") for p in (root / folder).rglob("*.md")
    )


def relative_links(text: str) -> list[str]:
    """The targets of a Markdown text's links and images within the project: a path, an
    anchor kept (``notebook.md#tried-at-stop-46``), or an anchor alone (``#physics``, a
    heading of the same text); web addresses left out."""
    targets = re.findall(r"\]\(([^)\s]+)\)", text)
    return [t for t in targets if not re.match(r"[a-z]+:", t)]


def heading_anchors(text: str) -> set[str]:
    """The anchors GitHub gives a Markdown text's headings: lower case, every character but
    letters, digits, spaces, hyphens and underscores dropped, spaces made hyphens."""
    headings = re.findall(r"^#+ (.+)$", text, flags=re.MULTILINE)
    return {re.sub(r"[^\w\- ]", "", h.lower()).replace(" ", "-") for h in headings}


def broken(md: Path, target: str) -> bool:
    """Whether a link in ``md`` names a missing file, or a heading its Markdown lacks."""
    path, _, anchor = target.partition("#")
    file = md.parent / path if path else md
    if not file.exists():
        return True
    return bool(anchor) and file.suffix == ".md" and anchor not in heading_anchors(file.read_text())


def test_relative_links_finds_links_images_and_anchors_and_skips_urls():
    text = "![a](renders/a.png) [b](b.md#part) [c](https://x.org/c) [d](#here) `[e](e)`"
    assert relative_links(text) == ["renders/a.png", "b.md#part", "#here", "e"]


def test_an_anchor_alone_names_a_heading_of_its_own_file(tmp_path):
    md = tmp_path / "a.md"
    md.write_text("# Top\n## Part two\n[x](#part-two) [y](#part-three)\n")
    assert [broken(md, t) for t in relative_links(md.read_text())] == [False, True]


def test_heading_anchors_are_githubs():
    text = "# The benchmark notebook\n## Speed (issue #15)\n### Stop 46's default table\nno # here"
    assert heading_anchors(text) == {
        "the-benchmark-notebook",
        "speed-issue-15",
        "stop-46s-default-table",
    }


def test_every_relative_link_in_the_projects_markdown_names_a_file_and_heading_that_exist():
    bad = [
        f"{md.relative_to(README.parent)}: {target}"
        for md in markdown_files()
        for target in relative_links(md.read_text(encoding="utf-8"))
        if broken(md, target)
    ]
    assert len(markdown_files()) > 3
    assert bad == []


def shown_commands(text: str) -> list[list[str]]:
    """The ``sos-mj`` command lines a Markdown text's code blocks show (fenced, or indented
    four spaces or more), each as the arguments after ``sos-mj``: a line's ``&&``-joined
    commands apart, environment settings and the venv's path before the name and trailing
    comments dropped."""
    shown, fenced = [], False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if not (fenced or line.startswith("    ")):
            continue
        for part in line.split("&&"):
            match = re.match(r"\s*(?:\w+=\S+\s+)*(?:\S*/)?sos-mj(?:\s|$)(.*)", part)
            if match:
                shown.append(shlex.split(match.group(1), comments=True))
    return shown


def test_shown_commands_reads_code_blocks_only():
    text = (
        "Run `sos-mj run PATH` or:\n\n    sos-mj demo --first-look   # short\n"
        "```bash\npython3 -m venv .venv && MUJOCO_GL=egl .venv/bin/sos-mj bench x --seeds 2\n```\n"
        "  sos-mj view in a list's prose\n"
    )
    assert shown_commands(text) == [["demo", "--first-look"], ["bench", "x", "--seeds", "2"]]


def test_every_command_the_markdown_shows_parses_and_names_input_files_that_exist():
    """A reader copies these lines: each must be a command line the CLI accepts (argparse's
    own check, so a renamed option or command fails here), and each scenario or model
    path it reads must be in the repository."""
    root = README.parent
    shown = [(md, argv) for md in markdown_files() for argv in shown_commands(md.read_text())]
    assert len(shown) >= 10
    for md, argv in shown:
        where = f"{md.relative_to(root)}: sos-mj {' '.join(argv)}"
        try:
            cli.build_parser().parse_args(argv)
        except SystemExit:
            raise AssertionError(f"{where}: the CLI rejects it") from None
        inputs = [a for a in argv if a.split("/")[0] in ("scenarios", "models")]
        missing = [a for a in inputs if not (root / a).exists()]
        assert missing == [], f"{where}: no such file in the repository"
